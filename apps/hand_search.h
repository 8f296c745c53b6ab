#pragma once

// `plan --hand`: the grasps a hand reaches. The planner's grasps come in the order of their
// search streams (the first N of a request for 2N are the N of a request for N), so the search
// asks for more grasps as it needs them and places each new one in that order, until enough are
// placed or the time limit is spent.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "apps/hand_placer.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::apps {

struct HandSearch {
  /// The planner's last answer, its grasps replaced by those the hand reached, its elapsed time
  /// the whole search's (planning and placing).
  SynthesisResult result;
  /// One per grasp of result.grasps.
  std::vector<PlacedHand> hands;
  /// Planned grasps the hand was tried on, and why it missed the others (reason -> count).
  int tried = 0;
  std::map<std::string, int> missed;
  /// The time limit ran out before `grasps` were placed.
  bool out_of_time = false;
};

/// Up to options.grasps grasps of `object` that `hand` reaches free of collisions with the
/// object's points and `table`, within options.time_limit_s for planning and placing together.
/// options.fingers must be the hand's.
HandSearch PlanForHand(const ObjectModel& object, SynthesisOptions options,
                       const HandPlacer& hand, const std::optional<Eigen::Vector4d>& table);

/// "the hand reached 3 of the 40 grasps tried (the others: 30 a link collides ..., 7 out of
/// reach)", the time limit named when it ran out.
std::string DescribeHandSearch(const HandSearch& search, int wanted, double time_limit_s);

}  // namespace fcgrasp::apps
