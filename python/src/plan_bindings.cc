// fcgrasp.plan: the randomised synthesis loop of section VI on numpy arrays.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::python {
namespace {

/// What plan() returns: K grasps of n contacts with m cone edges each, as arrays.
struct PlanResult {
  py::array_t<std::int64_t> contacts;
  py::array_t<double> edges;
  py::array_t<double> wrenches;
  py::array_t<double> basis_quality;
  py::array_t<double> epsilon;
  py::array_t<double> test_margin;
  py::array_t<double> search_ms;
  py::array_t<double> normal_tolerance_deg;
  py::array_t<double> min_mu;
  py::array_t<bool> observed;
  py::list tests;
  std::string stop_reason;
  std::string message;
  py::dict stats;
  py::object one_sided_direction = py::none();
  py::array_t<double> torque_reference;
  double torque_scale = 0.0;
  HandArrays hand;
};

const char* StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kFoundAll:
      return "found_all";
    case StopReason::kIterationLimit:
      return "iteration_limit";
    case StopReason::kTimeLimit:
      return "time_limit";
    case StopReason::kOneSidedForces:
      return "one_sided_forces";
    case StopReason::kTooFewContacts:
      return "too_few_contacts";
    case StopReason::kNoClosingSet:
      return "no_closing_set";
  }
  return "unknown";
}

// A table plane (nx, ny, nz, d) from Python, or nullopt for None.
std::optional<Eigen::Vector4d> TablePlane(const py::object& value) {
  if (value.is_none()) return std::nullopt;
  std::vector<double> v;
  try {
    v = value.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw py::value_error("table: 4 numbers (nx, ny, nz, d) are needed");
  }
  if (v.size() != 4) {
    throw py::value_error("table: 4 numbers (nx, ny, nz, d) are needed, got " +
                          std::to_string(v.size()));
  }
  const Eigen::Vector4d plane(v[0], v[1], v[2], v[3]);
  if (!plane.allFinite() || std::abs(plane.head<3>().norm() - 1.0) > 1e-6) {
    std::ostringstream text;
    text << "table: needs a finite unit normal, got (" << v[0] << ", " << v[1] << ", " << v[2]
         << ", " << v[3] << ")";
    throw py::value_error(text.str());
  }
  return plane;
}

PlanResult Plan(const py::object& points_or_object, const py::object& normals_or_none,
                int fingers, double mu, int edges, int grasps, const std::string& test,
                std::uint64_t seed, int threads, double threshold, double alpha, int nbpoints,
                double min_distance, long max_iterations, double time_limit,
                bool allow_closing_first, bool deepest, const py::object& region,
                py::object torque_reference, py::object torque_scale, bool verify,
                py::object normal_error_deg, py::object orientation_confidence,
                double normal_margin_deg, py::object observed, int max_predicted,
                const py::object& hand, double hand_clearance, py::object table,
                py::object obstacles) {
  // A loaded object fills what its report holds; with a hand, its table and full object too.
  py::object no_table = py::none(), no_obstacles = py::none();
  const Inputs in = Unpack("plan", points_or_object, normals_or_none,
                           {{"torque_reference", &torque_reference},
                            {"torque_scale", &torque_scale},
                            {"normal_error_deg", &normal_error_deg},
                            {"orientation_confidence", &orientation_confidence},
                            {"observed", &observed},
                            {"table", hand.is_none() ? &no_table : &table},
                            {"full_object", hand.is_none() ? &no_obstacles : &obstacles}});
  const py::object& points = in.points;
  const py::object& normals = in.normals;
  SynthesisOptions options;
  options.fingers = fingers;
  options.mu = mu;
  options.cone_edges = edges;
  options.grasps = grasps;
  if (!ParseClosureTestKind(test, &options.test)) {
    throw py::value_error("test: unknown test '" + test + "' (known: " + ClosureTestNames() + ")");
  }
  options.seed = seed;
  options.threads = threads;
  options.quality_threshold = threshold;
  options.alpha = alpha;
  options.nbpoints = nbpoints;
  options.min_contact_distance = min_distance;
  options.max_iterations = max_iterations;
  options.time_limit_s = time_limit;
  options.reject_closing_first_contacts = !allow_closing_first;
  options.deepest_completion = deepest;
  options.max_predicted = max_predicted;
  if (verify && fingers * edges > kMaxHullWrenches) {
    throw py::value_error(
        "verify needs the hull of fingers x edges = " + std::to_string(fingers * edges) +
        " wrenches, more than the " + std::to_string(kMaxHullWrenches) + " accepted");
  }

  if (!(normal_margin_deg >= 0 && std::isfinite(normal_margin_deg))) {
    throw py::value_error("normal_margin_deg: must be finite and >= 0, got " +
                          std::to_string(normal_margin_deg));
  }
  options.normal_margin = normal_margin_deg * 3.14159265358979323846 / 180;
  const ObjectModel object = ModelFromArrays(points, normals, torque_reference, torque_scale,
                                             normal_error_deg, orientation_confidence, observed);
  options.region = IndexList(region, "region", object.size());
  SynthesisResult result;
  std::vector<WrenchMatrix> wrenches;
  std::vector<ExactCheckResult> exact;
  if (!(std::isfinite(hand_clearance) && hand_clearance >= 0)) {
    throw py::value_error("hand_clearance: must be finite and >= 0, got " +
                          std::to_string(hand_clearance));
  }
  if (hand.is_none() && !(table.is_none() && obstacles.is_none())) {
    throw py::value_error(std::string(table.is_none() ? "obstacles" : "table") +
                          ": only with hand= (the hand's collisions)");
  }
  const std::optional<Eigen::Vector4d> table_plane = TablePlane(table);
  std::optional<Eigen::Matrix3Xd> obstacle_points;
  if (!obstacles.is_none()) {
    obstacle_points = PointColumns(obstacles, "obstacles");
    for (Eigen::Index i = 0; i < obstacle_points->cols(); ++i) {
      if (!obstacle_points->col(i).allFinite()) {
        throw py::value_error("obstacles: row " + std::to_string(i) + " is not finite");
      }
    }
  }
  HandArrays hand_arrays = NoHandArrays(std::max(0, fingers));
  if (!hand.is_none()) {
    result = PlanWithHand(hand, object, options, hand_clearance, table_plane,
                          obstacle_points ? &*obstacle_points : nullptr, &hand_arrays);
  }
  {
    py::gil_scoped_release release;
    if (hand.is_none()) result = PlanGrasps(object, options);
    // Each grasp's wrenches once: the result array, and the exact checker's input with verify.
    for (const Grasp& g : result.grasps) wrenches.push_back(GraspWrenches(object, g));
    if (verify) {
      const ExactClosureChecker checker;
      for (const WrenchMatrix& w : wrenches) exact.push_back(checker.Check(w));
    }
  }
  for (size_t g = 0; g < exact.size(); ++g) {
    if (!exact[g].force_closure) {
      throw std::runtime_error("internal error: grasp " + std::to_string(g) +
                               " is not force closure by the exact checker (" +
                               exact[g].degeneracy + "); please report it with this call");
    }
  }

  const auto k = static_cast<py::ssize_t>(result.grasps.size());
  const py::ssize_t n = fingers;
  const py::ssize_t m = edges;
  PlanResult out;
  out.contacts = py::array_t<std::int64_t>({k, n});
  out.edges = py::array_t<double>({k, n, m, py::ssize_t{3}});
  out.wrenches = py::array_t<double>({k, py::ssize_t{6}, n * m});
  out.basis_quality = py::array_t<double>(k);
  out.epsilon = py::array_t<double>(k);
  out.test_margin = py::array_t<double>(k);
  out.search_ms = py::array_t<double>(k);
  out.normal_tolerance_deg = py::array_t<double>(k);
  out.min_mu = py::array_t<double>(k);
  out.observed = py::array_t<bool>({k, n});
  auto seen = out.observed.mutable_unchecked<2>();
  auto contacts = out.contacts.mutable_unchecked<2>();
  auto edge_values = out.edges.mutable_unchecked<4>();
  auto wrench_values = out.wrenches.mutable_unchecked<3>();
  for (py::ssize_t g = 0; g < k; ++g) {
    const Grasp& grasp = result.grasps[g];
    for (py::ssize_t c = 0; c < n; ++c) {
      contacts(g, c) = grasp.contacts[c];
      seen(g, c) = grasp.observed[c];
      for (py::ssize_t e = 0; e < m; ++e) {
        for (int i = 0; i < 3; ++i) edge_values(g, c, e, i) = grasp.edges[c](i, e);
      }
    }
    const WrenchMatrix& w = wrenches[g];
    for (int i = 0; i < 6; ++i) {
      for (py::ssize_t j = 0; j < n * m; ++j) wrench_values(g, i, j) = w(i, j);
    }
    out.basis_quality.mutable_at(g) = grasp.basis_quality;
    out.epsilon.mutable_at(g) = verify ? exact[g].epsilon : std::nan("");
    out.test_margin.mutable_at(g) = grasp.test_margin;
    out.search_ms.mutable_at(g) = grasp.search_ms;
    out.normal_tolerance_deg.mutable_at(g) = grasp.normal_tolerance * 180 / 3.14159265358979323846;
    out.min_mu.mutable_at(g) = grasp.min_mu;
    out.tests.append(ToString(grasp.test));
  }
  out.stop_reason = StopReasonName(result.stop_reason);
  out.message = Describe(result.stop_reason, options);
  // Fewer grasps than asked for with a hand: the hand's own account of the others.
  if (!hand.is_none() && static_cast<int>(result.grasps.size()) < grasps) {
    out.message = hand_arrays.summary;
  }
  out.hand = std::move(hand_arrays);
  const SynthesisStats& s = result.stats;
  out.stats["iterations"] = s.iterations;
  out.stats["rejected_spacing"] = s.rejected_spacing;
  out.stats["rejected_aligned"] = s.rejected_aligned;
  out.stats["rejected_quality"] = s.rejected_quality;
  out.stats["rejected_closing"] = s.rejected_closing;
  out.stats["candidates_tested"] = s.candidates_tested;
  out.stats["rejected_by_confirmation"] = s.rejected_by_confirmation;
  out.stats["excluded_orientation"] = s.excluded_orientation;
  out.stats["excluded_normal_error"] = s.excluded_normal_error;
  out.stats["elapsed_ms"] = s.elapsed_ms;
  if (result.stop_reason == StopReason::kOneSidedForces) {
    out.one_sided_direction = VectorArray(result.one_sided.direction);
  }
  out.torque_reference = VectorArray(object.torque_reference());
  out.torque_scale = object.torque_scale();
  return out;
}

}  // namespace

void DefinePlan(py::module_& m) {
  py::class_<PlanResult>(m, "PlanResult",
                         "The grasps plan() found, K of them, with n contacts and m cone edges "
                         "each, and why the search stopped.")
      .def_readonly("contacts", &PlanResult::contacts,
                    "K x n int64: point indices of each grasp's contacts; the last is the nth "
                    "finger")
      .def_readonly("edges", &PlanResult::edges,
                    "K x n x m x 3: the edge forces f_j = -n + mu (cos t_j t1 + sin t_j t2) of "
                    "each contact's linearised cone (inscribed pyramid, section III-A)")
      .def_readonly(
          "wrenches", &PlanResult::wrenches,
          "K x 6 x (n m): the primitive wrenches (f; (p - c) x f / rho) of every edge, "
          "contact after contact (section III-B): what epsilon() and is_force_closure() take")
      .def_readonly("basis_quality", &PlanResult::basis_quality,
                    "K: eq. 4 quality (the hypertetrahedron criterion) of the best basis of the "
                    "first n-1 fingers")
      .def_readonly("epsilon", &PlanResult::epsilon,
                    "K: the exact checker's epsilon (largest origin-centred ball in the wrench "
                    "hull) with verify=True; NaN otherwise")
      .def_readonly("test_margin", &PlanResult::test_margin,
                    "K: depth of the acceptance: -max beta_i / max |beta_i| of prop. 7 for the "
                    "basis test, the smallest normalised facet distance for the cone tests, "
                    "qhull's epsilon for the classic one")
      .def_readonly("search_ms", &PlanResult::search_ms, "K: wall time of each grasp's search")
      .def_readonly("normal_tolerance_deg", &PlanResult::normal_tolerance_deg,
                    "K: normal error (degrees) at every contact at once that each grasp withstands")
      .def_readonly("min_mu", &PlanResult::min_mu,
                    "K: smallest friction coefficient at which each grasp is force closure")
      .def_readonly("observed", &PlanResult::observed,
                    "K x n: whether each contact's point was seen, not predicted by a completion "
                    "(plan()'s observed)")
      .def_readonly("tests", &PlanResult::tests, "K: the test that accepted each grasp")
      .def_readonly("stop_reason", &PlanResult::stop_reason,
                    "found_all, iteration_limit, time_limit, one_sided_forces (no grasp "
                    "exists: every friction cone lies in one open half-space), "
                    "too_few_contacts (the uncertain normals excluded) or no_closing_set (the "
                    "wrenches of all the points that can be contacts, with their cones, do "
                    "not close together)")
      .def_readonly("message", &PlanResult::message, "the stop reason as one line")
      .def_readonly("stats", &PlanResult::stats,
                    "counters of the loop (iterations, rejections, candidates_tested) and "
                    "elapsed_ms, the planner's own wall time")
      .def_readonly("one_sided_direction", &PlanResult::one_sided_direction,
                    "with stop_reason one_sided_forces, the direction d every contact force "
                    "pushes along; None otherwise")
      .def_readonly("torque_reference", &PlanResult::torque_reference,
                    "the torque reference c of the wrenches")
      .def_readonly("torque_scale", &PlanResult::torque_scale,
                    "the torque scale rho of the wrenches")
      .def_property_readonly(
          "palm_pose", [](const PlanResult& r) { return r.hand.palm_pose; },
          "with hand=: K x 7, each grasp's palm (the hand's root link) in the points' frame: "
          "x y z, then its quaternion x y z w; 0 x 7 without a hand")
      .def_property_readonly(
          "hand_joints", [](const PlanResult& r) { return r.hand.joints; },
          "with hand=: K x J, every joint's value (radians), in Hand.joint_names' order, each "
          "within its limits")
      .def_property_readonly(
          "pre_grasp_joints", [](const PlanResult& r) { return r.hand.pre_grasp_joints; },
          "with hand=: K x J, the joints at the pre-grasp: the same palm, each tip 2 cm further "
          "back along its contact's normal")
      .def_property_readonly(
          "finger_contacts", [](const PlanResult& r) { return r.hand.finger_contacts; },
          "with hand=: K x n, per finger (Hand.tips' order) the position in `contacts` of the "
          "contact it touches")
      .def_property_readonly(
          "hand_summary", [](const PlanResult& r) { return r.hand.summary; },
          "with hand=: how many planned grasps the hand was tried on and why it missed the "
          "others; '' without a hand")
      .def("__len__", [](const PlanResult& r) { return r.contacts.shape(0); })
      .def("__repr__", [](const PlanResult& r) {
        return "<fcgrasp.PlanResult: " + std::to_string(r.contacts.shape(0)) + " grasps, " +
               r.message + ">";
      });

  m.def("plan", &Plan, py::arg("points"), py::arg("normals") = py::none(), py::kw_only(), py::arg("fingers") = 4,
        py::arg("mu") = 0.5, py::arg("edges") = 3, py::arg("grasps") = 1, py::arg("test") = "basis",
        py::arg("seed") = 1, py::arg("threads") = 1, py::arg("threshold") = 0.0,
        py::arg("alpha") = 0.5, py::arg("nbpoints") = 100, py::arg("min_distance") = 0.0,
        py::arg("max_iterations") = 1000000, py::arg("time_limit") = 10.0,
        py::arg("allow_closing_first") = false, py::arg("deepest") = false,
        py::arg("region") = py::none(), py::arg("torque_reference") = py::none(),
        py::arg("torque_scale") = py::none(), py::arg("verify") = false,
        py::arg("normal_error_deg") = py::none(), py::arg("orientation_confidence") = py::none(),
        py::arg("normal_margin_deg") = 0.0, py::arg("observed") = py::none(),
        py::arg("max_predicted") = SynthesisOptions{}.max_predicted,
        py::arg("hand") = py::none(), py::arg("hand_clearance") = 0.002,
        py::arg("table") = py::none(), py::arg("obstacles") = py::none(),
        R"doc(Plan n-finger force-closure grasps on points with outward normals.

The randomised loop of section VI: draw n-1 non-aligned contacts, keep them when the best basis
of their cone edges has eq. 4 quality >= threshold and they do not already close, then look for
an nth contact whose normal force passes the sufficient test of prop. 7 (B^-1 gamma < 0),
scanning up to nbpoints candidates with probability 1 - alpha. Every returned grasp is force
closure with its linearised cones (each acceptance is re-confirmed).

points, normals: N x 3 float64 arrays (C or Fortran order); or points is the object load()
returned, alone: plan(fcgrasp.load("mug.ply"), grasps=5) plans as `fcgrasp plan mug.ply` does,
with the report's torque_reference, torque_scale, normal_error_deg, orientation_confidence and
observed (and with hand=, its table and full_object as obstacles) for the keywords left None.
The options are those of `fcgrasp plan`: the same seed and options give the same grasps, to the
bit, whatever `threads` is. torque_reference and torque_scale default to the centroid of the
points and their largest distance from it; pass those of load()'s report to plan on a file as
the command-line tool does. region: point indices contacts may use. verify: re-check every
grasp with the exact checker and fill `epsilon`. normal_error_deg, orientation_confidence: the
normals' uncertainty per point, as load()'s report gives it (each contact's cone is narrowed by
its own bound; points whose orientation confidence is below 0.99 are not contacts);
normal_margin_deg narrows every cone by that much more (`--normal-error`). Each grasp's
normal_tolerance_deg and min_mu are in the result. observed: N booleans, which points a sensor
saw (load()'s report, with complete=...); max_predicted: at most that many contacts of a grasp on
the others (-1: any), and the result's `observed` flags each contact. hand: an fcgrasp.Hand;
only grasps it reaches from a pre-grasp, free of collisions with the points (its palm and
non-distal links hand_clearance away), are returned, with palm_pose, hand_joints,
pre_grasp_joints and finger_contacts; fingers must be the hand's, and time_limit covers the
placements too. With hand=, table: (nx, ny, nz, d), a plane n . x + d = 0 with n a unit normal
pointing to the object's side, that no link may go below (load()'s report["table"] once
remove_plane found one); obstacles: M x 3 points the links keep clear of instead of `points`
(load(..., full_object=True)'s report["full_object"]: the object at full resolution,
completed points included).
Raises ValueError on bad input (shapes, NaN, mu <= 0, fewer points than fingers).)doc");
}

}  // namespace fcgrasp::python
