#pragma once

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fcgrasp/force_half_space.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/object_model.h"

/// fcgrasp's core library (fcgrasp::core, headers <fcgrasp/*.h>): the object model, friction
/// cones and primitive wrenches, the force-closure tests, the synthesis loop of the paper's
/// section VI (PlanGrasps) and the exact checkers. Its public headers depend on Eigen only.
namespace fcgrasp {

/// Which force-closure test accepted a grasp.
enum class ClosureTestKind {
  kBasis,  ///< The paper's sufficient test (prop. 7) with the best basis of the first n-1 fingers.
  /// The complete cone test (cone_closure_test.h) with the nth finger's normal force: accepts
  /// exactly the candidates whose normal-force wrench completes the first contacts.
  kCone,
  /// The complete cone test with the nth finger's whole linearised cone: accepts exactly the
  /// candidates that close the grasp, like the classic method, at a fraction of its cost.
  kConeFull,
  kClassic,  ///< The classic complete method: a qhull 6D hull of all n m primitive wrenches.
};

/// Name used in the JSON output and on the command line ("basis", "cone", "cone-full",
/// "classic").
const char* ToString(ClosureTestKind kind);
/// The test named `name` (as ToString writes it); false when no test has that name.
bool ParseClosureTestKind(const std::string& name, ClosureTestKind* kind);
/// The names ParseClosureTestKind knows, for messages: "basis, cone, cone-full, classic".
const char* ClosureTestNames();

/// Settings of the randomised synthesis loop of section VI.
struct SynthesisOptions {
  /// Largest accepted number of fingers.
  static constexpr int kMaxFingers = 32;
  /// Number of fingers n (4 <= n <= kMaxFingers).
  int fingers = 4;
  /// Coulomb coefficient mu (> 0); the paper uses 0.5.
  double mu = 0.5;
  /// Edges m of the linearised friction cone (>= 3); the paper uses 3.
  int cone_edges = 3;
  /// The test applied to each nth-finger candidate: the paper's (kBasis), the complete cone
  /// test with the normal force (kCone) or the whole cone (kConeFull), or the classic
  /// convex-hull method (kClassic), which the paper's tables compare.
  ClosureTestKind test = ClosureTestKind::kBasis;
  /// Test every candidate of a scan (all `nbpoints` of them, or the single one of the alpha
  /// branch) and keep the accepted one with the largest test margin (Grasp::test_margin),
  /// instead of the first accepted: deeper completions, at the cost of the whole scan. Only the
  /// deepest is confirmed; should it fail, the set yields no grasp.
  bool deepest_completion = false;
  /// Number K of distinct grasps (distinct sets of contact points) to return.
  int grasps = 1;
  /// Minimum eq. 4 quality of the best basis of the first n-1 fingers, in [0, 1); the paper's Th.
  double quality_threshold = 0.0;
  /// Probability in [0, 1] of trying one random nth finger instead of scanning up to `nbpoints`
  /// (the paper's alpha: x ~ U(0,1), scan when x > alpha).
  double alpha = 0.5;
  /// Candidates scanned for the nth finger before new first fingers are drawn (>= 1).
  int nbpoints = 100;
  /// Seed of the random generator: the same seed and input give the same grasps, whatever the
  /// number of threads.
  std::uint64_t seed = 1;
  /// Threads searching for grasps in parallel (>= 0; 0 means one per hardware thread).
  int threads = 1;
  /// Reject first n-1 contacts that are already force closure, as the paper does (prop. 7's
  /// hypothesis), so that every returned grasp needs all n fingers. Checked with LpClosureTest.
  bool reject_closing_first_contacts = true;
  /// Indices of the points contacts may use; empty means all points.
  std::vector<int> region;
  /// Per finger, the points that finger's contact may use (within `region`): contact k of every
  /// grasp is then one of finger_regions[k], as when each finger of a hand reaches its own part
  /// of the object from a given palm pose. Empty: any finger, any point of `region`. When set,
  /// it has one list per finger, of point indices.
  std::vector<std::vector<int>> finger_regions;
  /// Minimum distance between any two contacts of a grasp, in the input's units (>= 0).
  double min_contact_distance = 0.0;
  /// Maximum number of first-contact sets drawn in the search for one grasp (>= 1).
  long max_iterations = 1000000;
  /// Wall-clock limit in seconds (> 0; above 86400, or infinity, means none). Reaching it ends
  /// the search early but never changes which grasps a seed produces, only how many. The
  /// search keeps 1% of it (at most 2 ms) to return its grasps by the limit.
  double time_limit_s = 10.0;
  /// When the caller's answer began, if before this call (a front end's cloud arrived, a file
  /// was read): time_limit_s then counts from there, so that it bounds the whole answer and not
  /// only the search. A search that starts past it draws no contact set and stops with
  /// StopReason::kTimeLimit. Unset: it counts from the call.
  std::optional<std::chrono::steady_clock::time_point> answer_started;
  /// Extra narrowing of every contact's cone in radians, in [0, atan(mu)): contact i plans with
  /// the cone NarrowedMu(mu, e_i + normal_margin), e_i its ObjectModel::normal_error, so that a
  /// planned force stays in the true Coulomb cone whenever the true normal is within that angle
  /// of the model's (Zheng & Qian 2005). A point whose angle reaches atan(mu) is not a contact.
  double normal_margin = 0.0;
  /// Points whose ObjectModel::orientation_confidence is below this, in [0, 1], are not
  /// contacts: a normal that may point inward gives forces that pull.
  double min_orientation_confidence = 0.99;
  /// Measure each grasp's robustness (Grasp::min_mu, Grasp::normal_tolerance,
  /// grasp_robustness.h): about 20 complete LPs per grasp, in the search threads.
  bool measure_robustness = true;
  /// Largest number of a grasp's contacts on predicted points (ObjectModel::observed false,
  /// which a shape completion added), in [0, fingers]; a negative value means no limit. A
  /// predicted point is where the completion guessed the surface to be, so every predicted
  /// contact is a finger placed on a guess. The default is what `fcgrasp bench singleview`
  /// found best on the true YCB meshes (README, "Single views"). No effect without predicted
  /// points.
  int max_predicted = 2;
  /// Before searching, run the necessary check OneSidedForces (force_half_space.h) on the
  /// region's points that can be contacts, with the cones of mu (not narrowed): when every
  /// friction cone lies in one open half-space no grasp exists, and the call returns at once
  /// with StopReason::kOneSidedForces instead of searching until a limit. With few contacts
  /// (kUnionCheckWrenches) it also checks that their wrenches together close (kNoClosingSet).
  bool check_one_sided = true;
};

/// One n-finger force-closure grasp.
struct Grasp {
  /// Index of each contact's point in the ObjectModel; the last one is the nth finger.
  std::vector<int> contacts;
  /// The m edge forces of each contact's linearised cone (3 x m). The first n-1 contacts' edges
  /// form the basis; the nth finger was tested with its normal force -n, the mean of its edges
  /// (basis and cone tests), or with all its edges (cone-full and classic), so these wrenches
  /// positively span R^6 in every case.
  std::vector<Eigen::Matrix3Xd> edges;
  /// Eq. 4 quality of the best basis of the first n-1 fingers.
  double basis_quality = 0.0;
  /// Columns (contact * m + edge, over the first n-1 contacts) of that basis.
  std::array<int, 6> basis_columns{};
  /// Depth of the acceptance: SufficientTestResult::margin for kBasis, ConeTestResult::margin
  /// (the smallest normalised facet distance) for kCone and kConeFull, qhull's epsilon for
  /// kClassic.
  double test_margin = 0.0;
  /// The test that accepted the grasp.
  ClosureTestKind test = ClosureTestKind::kBasis;
  /// Smallest friction coefficient at which these contacts are force closure, with uniform cones
  /// of cone_edges edges around the model's normals (MeasureGraspRobustness); 0 when not
  /// measured.
  double min_mu = 0.0;
  /// Largest angle (radians) by which every contact's cone of coefficient mu can be narrowed with
  /// the grasp still force closure: the normal errors it withstands at every contact at once,
  /// atan(mu) - atan(min_mu); 0 when not measured.
  double normal_tolerance = 0.0;
  /// Per contact: whether its point was seen (ObjectModel::observed) rather than predicted by
  /// a shape completion. The grasp is force closure on the model it was planned on; on the real
  /// object only as far as the predicted points are right.
  std::vector<bool> observed;
  /// Wall-clock time the search for this grasp took, in milliseconds.
  double search_ms = 0.0;
};

/// Why the synthesis loop stopped.
enum class StopReason {
  kFoundAll,        ///< All requested grasps were found.
  kIterationLimit,  ///< max_iterations first-contact sets were drawn.
  kTimeLimit,       ///< time_limit_s elapsed.
  kOneSidedForces,  ///< Every friction cone lies in one open half-space: no grasp exists.
  /// Fewer region points than fingers can be contacts once the points whose normals are too
  /// uncertain (SynthesisOptions::normal_margin, min_orientation_confidence) are excluded, or
  /// fewer seen ones than fingers - max_predicted.
  kTooFewContacts,
  /// The wrenches of all the points that can be contacts, each with its own (narrowed) cone,
  /// are not force closure together, so no subset of them is (checked when they are few:
  /// SynthesisOptions::check_one_sided, at most kUnionCheckWrenches wrenches).
  kNoClosingSet,
};

/// Most wrenches (points that can be contacts times cone edges) whose union PlanGrasps checks
/// for force closure before searching (LpClosureTest): the dense simplex's pivots grow with the
/// wrenches, and over the 762-point sphere's 2,286 it took 80 s and lost its way; 300 cost
/// about a millisecond. A region of more than 100 points almost always closes.
inline constexpr int kUnionCheckWrenches = 300;

/// One line naming the reason ("found all requested grasps", "iteration limit (1000) reached").
std::string Describe(StopReason reason, const SynthesisOptions& options);

/// Counters of the synthesis loop.
struct SynthesisStats {
  /// First-contact sets drawn (iterations of step 2).
  long iterations = 0;
  /// Sets redrawn because two contacts were closer than min_contact_distance.
  long rejected_spacing = 0;
  /// Sets rejected because their points were aligned (prop. 6 needs non-aligned contacts).
  long rejected_aligned = 0;
  /// Sets rejected because their best basis scored below the threshold (or was singular).
  long rejected_quality = 0;
  /// Sets rejected because the first n-1 contacts were already force closure: before any
  /// candidate when the test's own data tell (the basis test's B^-1 certificate,
  /// SufficientClosureTest::Certify; the cone tests' facets), otherwise by the LP when a
  /// candidate is first accepted for the set. So this count is not comparable across tests.
  long rejected_closing = 0;
  /// Sets redrawn because more than max_predicted of their contacts were predicted points.
  long rejected_predicted = 0;
  /// nth-finger candidates tested (by whichever test).
  long candidates_tested = 0;
  /// Candidates the test accepted but its confirmation did not (expected 0: the confirmation
  /// guards against round-off in B^-1, in the cone's facets or in qhull).
  long rejected_by_confirmation = 0;
  /// Region points that are not contacts because their cone narrowed to nothing: the normal's
  /// error bound plus normal_margin reaches the friction angle atan(mu).
  long excluded_normal_error = 0;
  /// Region points that are not contacts because their orientation confidence is below
  /// min_orientation_confidence (counted first when both apply).
  long excluded_orientation = 0;
  /// Wall-clock time of the whole call in milliseconds.
  double elapsed_ms = 0.0;
};

/// Outcome of PlanGrasps. Finding no grasp is a result, not an error.
struct SynthesisResult {
  /// The distinct grasps found, in the order found (at most `grasps`).
  std::vector<Grasp> grasps;
  /// Why the loop stopped.
  StopReason stop_reason = StopReason::kFoundAll;
  /// Counters.
  SynthesisStats stats;
  /// The necessary check's answer (one_sided with its direction when the stop reason is
  /// kOneSidedForces; not run, all zero, when check_one_sided is false).
  OneSidedForcesResult one_sided;
};

/// The randomised synthesis loop of section VI: draw n-1 non-aligned contacts, reject them when
/// their best basis (eq. 4) is below the threshold or they already close, then look for an nth
/// contact whose normal-force wrench passes the sufficient test (prop. 7) of that basis, either
/// scanning up to `nbpoints` candidates (probability 1 - alpha) or trying one, and start over
/// otherwise. Grasp k comes from its own random stream (seeded from `seed` and k), so `threads`
/// streams run in parallel and the result does not depend on the thread count; a stream whose
/// grasp repeats an earlier one is replaced. The search stops at the first stream that hits a
/// limit (max_iterations applies to each grasp's search, time_limit_s to the whole call, or
/// from SynthesisOptions::answer_started).
/// The other tests replace prop. 7 in the same loop (SynthesisOptions::test).
/// Every returned grasp is force closure with its contacts' linearised cones: each acceptance is
/// confirmed (the sufficient test by a backward-stable re-solve, the cone tests' and qhull's by
/// LpClosureTest). Throws
/// std::invalid_argument on invalid options, naming the option and its value.
SynthesisResult PlanGrasps(const ObjectModel& object, const SynthesisOptions& options);

/// The primitive wrenches of every edge of every contact of `grasp` (contact after contact), as
/// the exact checker or any other test should see the grasp.
WrenchMatrix GraspWrenches(const ObjectModel& object, const Grasp& grasp);

}  // namespace fcgrasp
