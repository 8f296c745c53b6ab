// The compiled part of the `fcgrasp` Python package (fcgrasp/__init__.py re-exports it).

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "fcgrasp/frontend/surface.h"

PYBIND11_MODULE(_fcgrasp, m) {
  m.doc() =
      "fcgrasp: robust n-finger force-closure grasps of 3D objects (El-Khoury & Sahbani, \"On "
      "Computing Robust N-Finger Force-Closure Grasps of 3D Objects\"), on numpy arrays.";
  m.attr("__version__") = FCGRASP_VERSION;
  // A file that cannot be read is bad input, as a malformed array is.
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fcgrasp::frontend::LoadError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  fcgrasp::python::DefineFrontEnd(m);
  fcgrasp::python::DefineHand(m);
  fcgrasp::python::DefinePlan(m);
  fcgrasp::python::DefineCheck(m);
}
