#pragma once

// Each part of the module defines its functions and classes on the module object.

#include <pybind11/pybind11.h>

namespace fcgrasp::python {

/// plan() and PlanResult (plan_bindings.cc).
void DefinePlan(pybind11::module_& m);
/// check(), epsilon(), is_force_closure() and CheckResult (check_bindings.cc).
void DefineCheck(pybind11::module_& m);
/// load() and builtin_object() (front_end_bindings.cc).
void DefineFrontEnd(pybind11::module_& m);

}  // namespace fcgrasp::python
