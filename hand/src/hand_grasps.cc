#include "fcgrasp/hand/hand_grasps.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fcgrasp/hand/pre_grasp.h"
#include "fcgrasp/hand/reachability.h"
#include "palm_first.h"

namespace fcgrasp::hand {
namespace {

using Clock = std::chrono::steady_clock;

// PlaceHand's reasons, by kind (their numbers differ from grasp to grasp).
std::string KindOf(const std::string& why) {
  if (why.rfind(kPreGraspReason, 0) == 0) return "reached with no pre-grasp";
  if (why == kOutOfTimeReason) return "cut short by the time limit";
  return why.rfind("no assignment", 0) == 0 ? "out of the fingers' reach"
                                            : "reached only with a link in collision";
}

// First-contact sets drawn per sampled palm: a palm whose reach holds a grasp gives it within
// a few hundred (the region is small), and one whose reach holds none should cost little. With
// postures clear of the obstacle (FreePostures), `fcgrasp bench hand` gave grasps on 10, 8 and
// 8 (free-floating, on a table, single views) at 300, against 8, 6, 5 at 100; 9, 6, 8 at 1,000;
// 7, 6, 6 at 3,000.
constexpr long kPalmIterations = 300;
// Grasps asked of the planner per palm: a few, since the hand may reach one and not another.
constexpr int kPalmGrasps = 3;
// Rounds of sampled palms at most, each the last one's lattice turned at random, before the
// contact-first search takes the time left.
constexpr int kPalmRounds = 4;
// Most region points a palm's reach is looked up for and its planner draws from: every k-th of
// a larger region. A fingertip's sphere (24 mm across on the reference hand) is larger than the
// spacing of a few thousand points on a hand-sized object, and each palm's reach and planner
// cost in proportion to the points. Summed over 3 seeds of `fcgrasp bench hand` (objects with 5
// grasps free-floating and on a table, views with a hand grasp): all points 26, 11, 24; 1,000
// points 20, 14, 33; 600 points 22, 19, 35; 400 points 21, 15, 35; 250 points fewer objects on
// the table with any grasp (15 of 30 against 23).
constexpr size_t kPalmPoints = 600;
// The obstacle grid's cells (input units: metres), about a finger link's width.
constexpr double kGridCell = 0.01;

// The grasps' contacts, one column each.
void ContactsOf(const ObjectModel& object, const Grasp& grasp, Eigen::Matrix3Xd* points,
                Eigen::Matrix3Xd* normals) {
  points->resize(3, static_cast<Eigen::Index>(grasp.contacts.size()));
  normals->resize(3, static_cast<Eigen::Index>(grasp.contacts.size()));
  for (size_t c = 0; c < grasp.contacts.size(); ++c) {
    points->col(static_cast<Eigen::Index>(c)) = object.points().col(grasp.contacts[c]);
    normals->col(static_cast<Eigen::Index>(c)) = object.normals().col(grasp.contacts[c]);
  }
}

struct Search {
  const ObjectModel& object;
  const HandModel& hand;
  const PlacementOptions& placement;
  const Eigen::Matrix3Xd* obstacle;
  HandGrasps* out;
  std::vector<Grasp>* kept;
  std::function<double()> elapsed;    // seconds since the answer began
  std::set<std::vector<int>> placed;  // the kept grasps' sorted contacts

  // Places `grasp` with `options` (from a palm-first start when it has one); true when it is
  // kept. A grasp already kept is not tried again; one a palm-first start missed is, by the
  // contact-first search's every assignment and approach.
  bool Try(const Grasp& grasp, const PlacementOptions& options) {
    std::vector<int> key = grasp.contacts;
    std::sort(key.begin(), key.end());
    if (placed.count(key)) return false;
    Eigen::Matrix3Xd points, normals;
    ContactsOf(object, grasp, &points, &normals);
    std::string why;
    ++out->tried;
    std::optional<HandPlacement> p = PlaceHand(hand, points, normals, options, obstacle, &why);
    if (!p) {
      ++out->missed[KindOf(why)];
      return false;
    }
    if (kept->empty()) out->first_s = elapsed();
    placed.insert(key);
    kept->push_back(grasp);
    out->placements.push_back(std::move(*p));
    return true;
  }
};

// The palm-first search (hand_grasps.h): each sampled palm pose, the planner with each finger
// on the points it reaches from there, each grasp placed from that palm with the map's postures,
// until `wanted` are kept or `limit` seconds have passed. Returns the last planner answer.
template <typename Elapsed>
SynthesisResult PalmFirst(const ObjectModel& object, const SynthesisOptions& options,
                          const HandModel& hand, const PlacementOptions& placement,
                          const Eigen::Matrix3Xd& obstacle, int wanted, double limit,
                          const Elapsed& elapsed, Search* search) {
  SynthesisResult last;
  const size_t fingers = hand.fingers().size();
  if (fingers > 8) return last;  // a reach mask holds a bit per finger
  const ReachabilityMap map(hand);
  const internal::FingerLanes lanes = internal::LanesOf(hand);
  const internal::ObstacleGrid grid(obstacle, kGridCell);
  std::mt19937_64 turns(options.seed ^ 0x7475726E73ull);  // "turns"
  std::vector<Eigen::Isometry3d> palms = internal::PalmPoses(
      hand, obstacle, placement.collision.clearance, placement.collision.table, options.seed);
  search->out->palm_rounds = 1;
  // Every stride-th point contacts may use (the region, or every point): the fingertips' spheres
  // are larger than the spacing.
  const bool whole = options.region.empty();
  const size_t count = whole ? static_cast<size_t>(object.size()) : options.region.size();
  const size_t stride = std::max<size_t>(1, count / kPalmPoints);
  std::vector<int> allowed;
  for (size_t k = 0; k < count; k += stride) {
    allowed.push_back(whole ? static_cast<int>(k) : options.region[k]);
  }
  SynthesisOptions per_palm = options;
  per_palm.grasps = kPalmGrasps;
  per_palm.max_iterations = std::min(options.max_iterations, kPalmIterations);
  const std::uint8_t every_finger = static_cast<std::uint8_t>((1u << fingers) - 1);
  std::vector<Eigen::VectorXd> joints;
  std::mt19937_64 seeds(options.seed ^ 0x70616C6D66697273ull);  // "palmfirs"
  // The sampled palms in their order, each palm that placed a grasp followed at once by its
  // neighbours (NeighbourPalms): a palm near one that reached a grasp often reaches another.
  std::vector<Eigen::Isometry3d> near;
  const Eigen::Vector3d centre = obstacle.rowwise().mean();
  size_t sampled = 0;
  bool planned_this_round = false;  // some palm's planner call found a grasp this round
  while (static_cast<int>(search->kept->size()) < wanted) {
    if (elapsed() > limit) {
      search->out->out_of_time = true;
      break;
    }
    if (near.empty() && sampled == palms.size()) {
      // Every sampled palm tried: the same lattice turned at random, for up to kPalmRounds. A
      // round in which no palm's reach held a force-closure set ends them: the built-in
      // sphere's 768 palms found none in each of 4 rounds, 8.4 of its 11 s.
      if (search->out->palm_rounds == kPalmRounds || palms.empty() || !planned_this_round) break;
      planned_this_round = false;
      ++search->out->palm_rounds;
      palms = internal::PalmPoses(hand, obstacle, placement.collision.clearance,
                                  placement.collision.table, turns(), internal::RandomTurn(turns));
      sampled = 0;
      continue;
    }
    Eigen::Isometry3d palm;
    if (near.empty()) {
      palm = palms[sampled++];
    } else {
      palm = near.back();
      near.pop_back();
    }
    ++search->out->palms;
    internal::FreePostures free(hand, grid, placement.collision.clearance,
                                placement.collision.table, palm);
    const std::vector<std::uint8_t> mask = internal::ReachMask(
        hand, map, palm, object, placement.collision.table, &free, &allowed, &lanes);
    per_palm.region.clear();
    per_palm.finger_regions.assign(fingers, {});
    std::uint8_t reaching = 0;
    for (int i : allowed) {
      const std::uint8_t bits = mask[static_cast<size_t>(i)];
      if (!bits) continue;
      per_palm.region.push_back(i);
      reaching |= bits;
      for (size_t f = 0; f < fingers; ++f) {
        if (bits >> f & 1u) per_palm.finger_regions[f].push_back(i);
      }
    }
    // A finger that touches nothing from here, or too few points for the fingers.
    if (reaching != every_finger || per_palm.region.size() < fingers) continue;
    per_palm.seed = seeds();  // independent of the contact-first streams' seeds
    per_palm.time_limit_s = std::max(1e-3, limit - elapsed());
    SynthesisResult planned = PlanGrasps(object, per_palm);
    planned_this_round = planned_this_round || !planned.grasps.empty();
    for (const Grasp& grasp : planned.grasps) {
      if (static_cast<int>(search->kept->size()) >= wanted || elapsed() > limit) break;
      Eigen::Matrix3Xd points, normals;
      ContactsOf(object, grasp, &points, &normals);
      // Contact f is finger f's (finger_regions), from the map's posture for it.
      if (!internal::MapPostures(hand, map, palm, points, normals, &joints, &free)) {
        continue;
      }
      PlacementOptions from_palm = search->placement;
      from_palm.start.emplace();
      from_palm.start->palm = palm;
      from_palm.start->order.resize(fingers);
      std::iota(from_palm.start->order.begin(), from_palm.start->order.end(), 0);
      from_palm.start->joints = joints;
      if (search->Try(grasp, from_palm)) {
        for (const Eigen::Isometry3d& p : internal::NeighbourPalms(palm, centre)) near.push_back(p);
      }
    }
    last = std::move(planned);
  }
  return last;
}

}  // namespace

HandGrasps PlanHandGrasps(const ObjectModel& object, SynthesisOptions options,
                          const HandModel& hand, const PlacementOptions& placement,
                          const Eigen::Matrix3Xd* obstacle) {
  if (!obstacle) obstacle = &object.points();
  if (options.fingers != static_cast<int>(hand.fingers().size())) {
    throw std::invalid_argument("the planner's " + std::to_string(options.fingers) +
                                " fingers are not the hand's " +
                                std::to_string(hand.fingers().size()));
  }
  if (options.grasps < 1) {
    throw std::invalid_argument("grasps must be >= 1, got " + std::to_string(options.grasps));
  }
  if (!(options.time_limit_s > 0)) {
    throw std::invalid_argument("time limit must be > 0 s, got " +
                                std::to_string(options.time_limit_s));
  }
  // The limit counts from the caller's answer, as PlanGrasps's does; each search below gets
  // what is left of it, and each placement stops at it (a placement took up to 88 ms past a
  // 5 s limit on the YCB mug).
  const auto start = std::min(Clock::now(), options.answer_started.value_or(Clock::now()));
  options.answer_started.reset();
  const double limit = options.time_limit_s;
  PlacementOptions timed = placement;
  timed.deadline = start + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(std::min(limit, 86400.0)));
  PlacementOptions with_pre_grasp = timed;
  if (!with_pre_grasp.pre_grasp_standoff) with_pre_grasp.pre_grasp_standoff = kPreGraspStandoff;
  const int wanted = options.grasps;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  HandGrasps out;
  out.first_s = std::numeric_limits<double>::infinity();
  std::vector<Grasp> kept;
  Search search{object, hand, with_pre_grasp, obstacle, &out, &kept, elapsed, {}};
  // What the planner proves from the points alone (every cone in one half-space, too few usable
  // points, a union that does not close) no palm can change: it is the answer at once, before
  // the palm-first rounds, which would otherwise spend the time limit on it (a flat face under
  // the instrumented build ran out of its 10 s before the planner's reason was reached).
  SynthesisOptions probe = options;
  probe.grasps = 1;
  probe.max_iterations = 1;
  probe.time_limit_s = limit;
  SynthesisResult proved = PlanGrasps(object, probe);
  if (proved.stop_reason == StopReason::kOneSidedForces ||
      proved.stop_reason == StopReason::kTooFewContacts ||
      proved.stop_reason == StopReason::kNoClosingSet) {
    proved.stats.elapsed_ms = 1000 * elapsed();
    out.result = std::move(proved);
    return out;
  }
  // Palm first, then contacts first for the time left.
  SynthesisResult last =
      PalmFirst(object, options, hand, timed, *obstacle, wanted, limit, elapsed, &search);
  if (static_cast<int>(kept.size()) >= wanted || out.out_of_time) {
    last.grasps = std::move(kept);
    last.stop_reason = static_cast<int>(last.grasps.size()) >= wanted ? StopReason::kFoundAll
                                                                      : StopReason::kTimeLimit;
    last.stats.elapsed_ms = 1000 * elapsed();
    out.result = std::move(last);
    return out;
  }
  // Each hand placement costs a few tenths of a second, a grasp's search microseconds: ask for
  // a few per grasp wanted, and twice as many each time they run out, up to kMaxRequest (an
  // unlimited time on an object the hand never reaches stops there).
  constexpr long kMaxRequest = 1L << 20;
  long request = std::min(kMaxRequest, std::max(8L, 4L * wanted));
  int next = 0;  // the planner's grasps placed so far, in its order
  while (true) {
    options.grasps = static_cast<int>(request);
    options.time_limit_s = std::max(1e-3, limit - elapsed());
    SynthesisResult planned = PlanGrasps(object, options);
    const int found = static_cast<int>(planned.grasps.size());
    for (int g = next; g < found && static_cast<int>(kept.size()) < wanted; ++g, ++next) {
      if (elapsed() > limit) {
        out.out_of_time = true;
        break;
      }
      search.Try(planned.grasps[static_cast<size_t>(g)], with_pre_grasp);
    }
    const bool enough = static_cast<int>(kept.size()) >= wanted;
    // The planner ran out of time re-finding the grasps (each call searches from the first), or
    // stopped at another of its limits, or the requests reached their cap.
    const bool planner_timed_out = planned.stop_reason == StopReason::kTimeLimit;
    const bool exhausted = found < request || request >= kMaxRequest;
    if (enough || exhausted || out.out_of_time || elapsed() > limit) {
      out.out_of_time =
          !enough && (out.out_of_time || planner_timed_out || (!exhausted && elapsed() > limit));
      planned.grasps = std::move(kept);
      planned.stats.elapsed_ms = 1000 * elapsed();  // the placements too: what the user waited
      out.result = std::move(planned);
      return out;
    }
    request = std::min(kMaxRequest, 2 * request);
  }
}

std::string DescribeHandGrasps(const HandGrasps& search, int wanted, double time_limit_s) {
  std::ostringstream s;
  s << "the hand reached " << search.placements.size() << " of the " << search.tried
    << " planned grasps tried";
  if (!search.missed.empty()) {
    s << " (the others:";
    bool first = true;
    for (const auto& [kind, count] : search.missed) {
      s << (first ? " " : ", ") << count << " " << kind;
      first = false;
    }
    s << ")";
  }
  if (search.out_of_time && static_cast<int>(search.placements.size()) < wanted) {
    s << "; the time limit of " << time_limit_s << " s ran out (--time-limit)";
  }
  return s.str();
}

}  // namespace fcgrasp::hand
