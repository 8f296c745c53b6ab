// fcgrasp.Hand and plan(..., hand=...): the grasps a hand from its URDF reaches (hand/), with the
// palm's pose, every joint, the pre-grasp's joints and which contact each finger takes.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "arrays.h"
#include "bindings.h"

#ifdef FCGRASP_WITH_HAND
#include "fcgrasp/hand/hand_grasps.h"
#include "fcgrasp/hand/hand_model.h"
#endif

namespace fcgrasp::python {
namespace {

#ifdef FCGRASP_WITH_HAND
// A URDF document when it starts with '<', a file's path otherwise.
hand::HandModel LoadHand(const std::string& urdf,
                         const std::optional<std::vector<std::string>>& tips,
                         const std::optional<std::vector<double>>& tip_radii) {
  hand::HandOptions options;
  if (tips) options.tips = *tips;
  if (tip_radii) options.tip_radii = *tip_radii;
  const size_t first = urdf.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && urdf[first] == '<') {
    return hand::HandModel::FromUrdfString(urdf, options);
  }
  return hand::HandModel::FromUrdfFile(urdf, options);  // its errors name the file
}

std::vector<std::string> JointNames(const hand::HandModel& h) {
  std::vector<std::string> names;
  for (const hand::Finger& f : h.fingers()) {
    names.insert(names.end(), f.joints.begin(), f.joints.end());
  }
  return names;
}

// Each finger's joints out of one row of all of them, finger by finger.
std::vector<Eigen::VectorXd> SplitJoints(const hand::HandModel& h, const Eigen::VectorXd& all) {
  std::vector<Eigen::VectorXd> out;
  Eigen::Index at = 0;
  for (const hand::Finger& f : h.fingers()) {
    const Eigen::Index k = static_cast<Eigen::Index>(f.joints.size());
    out.push_back(all.segment(at, k));
    at += k;
  }
  return out;
}

py::array_t<double> Limits(const hand::HandModel& h, bool upper) {
  py::array_t<double> out(h.joint_count());
  py::ssize_t at = 0;
  for (const hand::Finger& f : h.fingers()) {
    for (Eigen::Index j = 0; j < f.lower.size(); ++j) {
      out.mutable_at(at++) = upper ? f.upper(j) : f.lower(j);
    }
  }
  return out;
}
#endif

}  // namespace

HandArrays NoHandArrays(int fingers) {
  using Shape = std::vector<py::ssize_t>;
  HandArrays a;
  a.palm_pose = py::array_t<double>(Shape{0, 7});
  a.joints = py::array_t<double>(Shape{0, 0});
  a.pre_grasp_joints = py::array_t<double>(Shape{0, 0});
  a.finger_contacts = py::array_t<std::int64_t>(Shape{0, fingers});
  return a;
}

SynthesisResult PlanWithHand(const py::object& hand_object, const ObjectModel& object,
                             const SynthesisOptions& options, double clearance,
                             const std::optional<Eigen::Vector4d>& table,
                             const Eigen::Matrix3Xd* obstacles, HandArrays* arrays) {
#ifdef FCGRASP_WITH_HAND
  if (!py::isinstance<hand::HandModel>(hand_object)) {
    throw py::type_error("hand: an fcgrasp.Hand is needed, got " +
                         std::string(py::str(py::type::of(hand_object))));
  }
  const hand::HandModel& h = hand_object.cast<const hand::HandModel&>();
  const int n = static_cast<int>(h.fingers().size());
  if (options.fingers != n) {
    throw py::value_error("fingers: " + std::to_string(options.fingers) + " but the hand " +
                          h.name() + " has " + std::to_string(n) + " fingertips");
  }
  hand::PlacementOptions placement;
  placement.collision.clearance = clearance;
  placement.collision.table = table;
  hand::HandGrasps found;
  {
    py::gil_scoped_release release;
    found = hand::PlanHandGrasps(object, options, h, placement, obstacles);
  }
  arrays->summary = hand::DescribeHandGrasps(found, options.grasps, options.time_limit_s);
  const auto k = static_cast<py::ssize_t>(found.placements.size());
  const auto j = static_cast<py::ssize_t>(h.joint_count());
  arrays->palm_pose = py::array_t<double>({k, py::ssize_t{7}});
  arrays->joints = py::array_t<double>({k, j});
  arrays->pre_grasp_joints = py::array_t<double>({k, j});
  arrays->finger_contacts = py::array_t<std::int64_t>({k, py::ssize_t{n}});
  auto pose = arrays->palm_pose.mutable_unchecked<2>();
  auto joints = arrays->joints.mutable_unchecked<2>();
  auto open = arrays->pre_grasp_joints.mutable_unchecked<2>();
  auto contacts = arrays->finger_contacts.mutable_unchecked<2>();
  for (py::ssize_t g = 0; g < k; ++g) {
    const hand::HandPlacement& p = found.placements[static_cast<size_t>(g)];
    const Eigen::Quaterniond q(p.palm.rotation());
    const double values[7] = {p.palm.translation().x(), p.palm.translation().y(),
                              p.palm.translation().z(), q.x(), q.y(), q.z(), q.w()};
    for (int i = 0; i < 7; ++i) pose(g, i) = values[i];
    py::ssize_t at = 0;
    for (int f = 0; f < n; ++f) {
      const Eigen::VectorXd& closed = p.joints[static_cast<size_t>(f)];
      const Eigen::VectorXd& opened = p.pre_grasp[static_cast<size_t>(f)];
      for (Eigen::Index i = 0; i < closed.size(); ++i, ++at) {
        joints(g, at) = closed(i);
        open(g, at) = opened(i);
      }
    }
    for (int c = 0; c < n; ++c) contacts(g, p.finger[static_cast<size_t>(c)]) = c;
  }
  return std::move(found.result);
#else
  (void)hand_object;
  (void)object;
  (void)options;
  (void)clearance;
  (void)table;
  (void)obstacles;
  (void)arrays;
  throw std::runtime_error("this build of fcgrasp has no hand library (configured with "
                           "-DFCGRASP_BUILD_HAND=OFF)");
#endif
}

void DefineHand(py::module_& m) {
#ifdef FCGRASP_WITH_HAND
  py::class_<hand::HandModel>(m, "Hand",
                              "A multi-finger hand from its URDF: one KDL chain per fingertip, "
                              "from the root link (the palm), for plan(..., hand=...).")
      .def(py::init(&LoadHand), py::arg("urdf"), py::arg("tips") = py::none(),
           py::arg("tip_radii") = py::none(),
           R"doc(The hand of a URDF: a file's path, or the document itself (a robot_description
string, which starts with '<'). tips: the fingertip links (default: the URDF's leaf links);
tip_radii: their sphere radii (default: each tip link's collision sphere).
Raises ValueError with one line naming the problem (an unreadable file, no tips, a tip that is
not a leaf, a continuous or mimic joint, fewer than 4 fingers).)doc")
      .def_property_readonly("name", &hand::HandModel::name, "the URDF's robot name")
      .def_property_readonly("root_link", &hand::HandModel::root_link,
                             "the palm: every pose is this link's frame")
      .def_property_readonly(
          "fingers", [](const hand::HandModel& h) { return h.fingers().size(); },
          "the number of fingertips: plan()'s fingers")
      .def_property_readonly("tips", [](const hand::HandModel& h) {
        std::vector<std::string> tips;
        for (const hand::Finger& f : h.fingers()) tips.push_back(f.tip_link);
        return tips;
      }, "the fingertip links, one per finger, in the hand's order")
      .def_property_readonly("tip_radii", [](const hand::HandModel& h) {
        std::vector<double> radii;
        for (const hand::Finger& f : h.fingers()) radii.push_back(f.tip_radius);
        return radii;
      }, "each fingertip sphere's radius")
      .def_property_readonly("joint_names", &JointNames,
                             "every moving joint, finger by finger from the root: the columns of "
                             "PlanResult.hand_joints")
      .def_property_readonly("lower", [](const hand::HandModel& h) { return Limits(h, false); },
                             "each joint's lower limit, in joint_names' order")
      .def_property_readonly("upper", [](const hand::HandModel& h) { return Limits(h, true); },
                             "each joint's upper limit, in joint_names' order")
      .def("tip_centres", [](const hand::HandModel& h, const Eigen::VectorXd& joints) {
        if (joints.size() != h.joint_count()) {
          throw py::value_error("tip_centres: " + std::to_string(h.joint_count()) +
                                " joint values needed, got " + std::to_string(joints.size()));
        }
        if (!joints.allFinite()) throw py::value_error("tip_centres: joint values must be finite");
        const std::vector<Eigen::VectorXd> q = SplitJoints(h, joints);
        Eigen::Matrix3Xd centres(3, static_cast<Eigen::Index>(q.size()));
        for (size_t f = 0; f < q.size(); ++f) {
          centres.col(static_cast<Eigen::Index>(f)) = h.TipCentre(static_cast<int>(f), q[f]);
        }
        return RowsArray(centres);
      }, py::arg("joints"),
      "fingers x 3: each tip sphere's centre in the root link's frame at these joint values "
      "(joint_names' order), by forward kinematics")
      .def("__repr__", [](const hand::HandModel& h) {
        return "<fcgrasp.Hand " + h.name() + ": " + std::to_string(h.fingers().size()) +
               " fingers, " + std::to_string(h.joint_count()) + " joints>";
      });
#else
  m.def("Hand", [](const py::args&, const py::kwargs&) {
    throw std::runtime_error("this build of fcgrasp has no hand library (configured with "
                             "-DFCGRASP_BUILD_HAND=OFF)");
  });
#endif
}

}  // namespace fcgrasp::python
