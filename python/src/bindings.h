#pragma once

// Each part of the module defines its functions and classes on the module object.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <initializer_list>
#include <utility>
#include <optional>
#include <string>

#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::python {

/// What load() returns: the planner's points and normals and the front end's report, which
/// plan() and check() take as they are (their arrays fill the options a file's plan needs) and
/// which unpacks as the tuple (points, normals, report) load() returned before.
struct LoadedObject {
  pybind11::object points;   ///< N x 3 float64
  pybind11::object normals;  ///< N x 3 float64, outward unit normals
  pybind11::dict report;     ///< what each front-end step did (load()'s documentation)
  /// (points, normals, report): what it unpacks, slices and pickles as.
  pybind11::tuple Tuple() const { return pybind11::make_tuple(points, normals, report); }
  /// report[key], or None when the report has no such key.
  pybind11::object Get(const char* key) const {
    return report.contains(key) ? pybind11::object(report[key]) : pybind11::object(pybind11::none());
  }
};

/// The arrays a plan or check is given: `points` and `normals` as passed, or, when `points` is a
/// LoadedObject (and `normals` then None: a TypeError otherwise, naming `function`), its arrays,
/// with each of `defaults` that is None replaced by the report's entry of the same key.
struct Inputs {
  pybind11::object points, normals;
};
Inputs Unpack(const char* function, const pybind11::object& points,
              const pybind11::object& normals,
              std::initializer_list<std::pair<const char*, pybind11::object*>> defaults);

/// A plan's hand figures, one row per grasp (hand_bindings.cc).
struct HandArrays {
  pybind11::array_t<double> palm_pose;         ///< K x 7: x y z, quaternion x y z w
  pybind11::array_t<double> joints;            ///< K x J, Hand.joint_names' order
  pybind11::array_t<double> pre_grasp_joints;  ///< K x J
  pybind11::array_t<std::int64_t> finger_contacts;  ///< K x n: each finger's contact
  std::string summary;                          ///< DescribeHandGrasps's line; "" without hand
};
/// Empty hand arrays: a plan without a hand.
HandArrays NoHandArrays(int fingers);
/// The grasps of `object` that the fcgrasp.Hand `hand` reaches (hand::PlanHandGrasps), their
/// hand figures in `arrays`.
/// `table`: a plane n . x + d = 0 (n unit) nothing of the hand may go below; `obstacles`: the
/// points its links keep clear of (nullptr: the object's own).
SynthesisResult PlanWithHand(const pybind11::object& hand, const ObjectModel& object,
                             const SynthesisOptions& options, double clearance,
                             const std::optional<Eigen::Vector4d>& table,
                             const Eigen::Matrix3Xd* obstacles, HandArrays* arrays);
/// fcgrasp.Hand (hand_bindings.cc).
void DefineHand(pybind11::module_& m);

/// plan() and PlanResult (plan_bindings.cc).
void DefinePlan(pybind11::module_& m);
/// check(), epsilon(), is_force_closure() and CheckResult (check_bindings.cc).
void DefineCheck(pybind11::module_& m);
/// load() and builtin_object() (front_end_bindings.cc).
void DefineFrontEnd(pybind11::module_& m);

}  // namespace fcgrasp::python
