#include "fcgrasp/hand/hand_grasps.h"

#include "fcgrasp/hand/pre_grasp.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <sstream>
#include <utility>

namespace fcgrasp::hand {
namespace {

using Clock = std::chrono::steady_clock;

// PlaceHand's reasons, by kind (their numbers differ from grasp to grasp).
std::string KindOf(const std::string& why) {
  if (why.rfind(kPreGraspReason, 0) == 0) return "reached with no pre-grasp";
  return why.rfind("no assignment", 0) == 0 ? "out of the fingers' reach"
                                            : "reached only with a link in collision";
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
  PlacementOptions with_pre_grasp = placement;
  if (!with_pre_grasp.pre_grasp_standoff) with_pre_grasp.pre_grasp_standoff = kPreGraspStandoff;
  // The limit counts from the caller's answer, as PlanGrasps's does; each search below gets
  // what is left of it.
  const auto start = std::min(Clock::now(), options.answer_started.value_or(Clock::now()));
  options.answer_started.reset();
  const double limit = options.time_limit_s;
  const int wanted = options.grasps;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  HandGrasps out;
  out.first_s = std::numeric_limits<double>::infinity();
  std::vector<Grasp> kept;
  // Each hand placement costs a few tenths of a second, a grasp's search microseconds: ask for
  // a few per grasp wanted, and twice as many each time they run out, up to kMaxRequest (an
  // unlimited time on an object the hand never reaches stops there).
  constexpr long kMaxRequest = 1L << 20;
  long request = std::min(kMaxRequest, std::max(8L, 4L * wanted));
  while (true) {
    options.grasps = static_cast<int>(request);
    options.time_limit_s = std::max(1e-3, limit - elapsed());
    SynthesisResult planned = PlanGrasps(object, options);
    const int found = static_cast<int>(planned.grasps.size());
    for (int g = out.tried; g < found && static_cast<int>(kept.size()) < wanted; ++g) {
      if (elapsed() > limit) {
        out.out_of_time = true;
        break;
      }
      const Grasp& grasp = planned.grasps[static_cast<size_t>(g)];
      Eigen::Matrix3Xd points(3, grasp.contacts.size()), normals(3, grasp.contacts.size());
      for (size_t c = 0; c < grasp.contacts.size(); ++c) {
        points.col(static_cast<Eigen::Index>(c)) = object.points().col(grasp.contacts[c]);
        normals.col(static_cast<Eigen::Index>(c)) = object.normals().col(grasp.contacts[c]);
      }
      std::string why;
      ++out.tried;
      if (std::optional<HandPlacement> placed =
              PlaceHand(hand, points, normals, with_pre_grasp, obstacle, &why)) {
        if (kept.empty()) out.first_s = elapsed();
        kept.push_back(grasp);
        out.placements.push_back(std::move(*placed));
      } else {
        ++out.missed[KindOf(why)];
      }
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
