#pragma once

// Grasps a hand reaches, in two searches, until enough are placed or the time limit is spent.
//
// Palm first (palm_first.h): palm poses sampled around the object; for each, the points each
// finger's tip can touch from there with its end (a reachability map of the hand), and the
// planner run with each finger on its own points (SynthesisOptions::finger_regions); each grasp
// placed from that palm, each finger from the map's posture (PlacementOptions::start). Most
// force-closure sets of an object are out of any hand's reach: on the YCB meshes (fcgrasp bench
// hand) the contact-first search alone placed no grasp within 1 s on any of the 10, the palm-first
// one places grasps on 8 of them (free-floating, at ebf1883). A palm that placed a grasp is
// followed at once by the six palms beside it (turned 0.2 rad about the object's centre): in
// the same bench, 37 grasps free-floating instead of 30 (7 objects with 5 within 1 s instead of
// 4) and 17 on a table instead of 11 (3 objects with 5 instead of 1). Over a table, no finger is
// offered a point where its tip sphere would go below it: 7 objects with a grasp on the table
// instead of 5 (18 grasps instead of 17). When every sampled palm has been tried, the lattice is
// turned at random and sampled again, up to 4 rounds (over a table one round holds about 250
// palms, tried within the second on most of the meshes): 23 grasps on a table instead of 18,
// and 10 of the 24 single views with a hand grasp instead of 7. A round in which no palm's
// planner call found a force-closure set ends the rounds: the built-in sphere's 768 palms found
// none in any of 4 rounds (8.4 of its 11 s before its contact-first grasps; 6.1 s now).
//
// Then contacts first, for the rest of the time (after the 4 rounds): the planner's grasps come in the order of their
// search streams (the first N of a request for 2N are the N of a request for N), so the search
// asks for more grasps as it needs them and places each new one in that order (PlaceHand, every
// assignment and approach).

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/hand/hand_placement.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

/// fcgrasp's hand library (fcgrasp::hand, headers <fcgrasp/hand/*.h>): a multi-finger hand
/// from its URDF (HandModel), placing it on a grasp's contacts free of collisions (PlaceHand,
/// PreGrasp) and planning the grasps it reaches (PlanHandGrasps). KDL and FCL stay out of its
/// headers.
namespace fcgrasp::hand {

/// What PlanHandGrasps found: the grasps the hand reached, their placements and the search's
/// counts.
struct HandGrasps {
  /// The planner's last answer, its grasps replaced by those the hand reached, its elapsed time
  /// the whole search's (planning and placing).
  SynthesisResult result;
  /// One per grasp of result.grasps.
  std::vector<HandPlacement> placements;
  /// Planned grasps the hand was tried on, and why it missed the others (kind -> count).
  int tried = 0;
  /// Palm poses sampled by the palm-first search (each planned on the contacts its fingers
  /// reach) before the contact-first one.
  int palms = 0;
  /// Rounds of the palm-first search's sampled palms: each time every one was tried, the
  /// lattice turned at random and sampled again, up to 4 rounds, unless no palm's planner
  /// call found a force-closure set in the round just ended.
  int palm_rounds = 0;
  /// The tried grasps the hand missed, counted by kind ("out of the fingers' reach", "reached
  /// only with a link in collision", "reached with no pre-grasp", "cut short by the time
  /// limit").
  std::map<std::string, int> missed;
  /// The time limit ran out before options.grasps were placed.
  bool out_of_time = false;
  /// Seconds from the call (or from options.answer_started, when earlier) to the first placed
  /// grasp, its placement included (infinite when none was placed).
  double first_s = 0.0;
};

/// Up to options.grasps grasps of `object` that `hand` reaches, and reaches from a pre-grasp
/// (pre_grasp.h, in each placement's pre_grasp; at placement.pre_grasp_standoff, by default
/// kPreGraspStandoff), free of collisions with
/// `obstacle` (default: the object's own points; pass the object at full resolution when the
/// model is a downsampled region of it: on the YCB apple a link that cleared 3,000 points met one
/// of the mesh's vertices) and placement.collision's table, within options.time_limit_s for
/// planning and placing together. options.fingers must be the hand's, options.grasps >= 1 and
/// options.time_limit_s > 0 (std::invalid_argument otherwise).
HandGrasps PlanHandGrasps(const ObjectModel& object, SynthesisOptions options,
                          const HandModel& hand, const PlacementOptions& placement = {},
                          const Eigen::Matrix3Xd* obstacle = nullptr);

/// "the hand reached 3 of the 40 planned grasps tried (the others: 30 reached only with a link
/// in collision, 5 reached with no pre-grasp, 2 out of the fingers' reach)", the time limit
/// named when it ran out.
std::string DescribeHandGrasps(const HandGrasps& search, int wanted, double time_limit_s);

}  // namespace fcgrasp::hand
