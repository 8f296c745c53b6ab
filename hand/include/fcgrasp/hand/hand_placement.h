#pragma once
// Where the hand goes for a set of contacts: a palm pose, which finger takes which contact, and
// each finger's joint values, so that every fingertip sphere touches its contact from outside
// (its centre at p + r n, the contact normal the sphere's).
//
// Every assignment of contacts to fingers is tried (n! of them: 24 for four fingers). For each,
// the palm is placed by alternating two least-squares steps until the tips meet their targets:
// each finger's inverse kinematics towards its target in the palm's frame (HandModel::ReachTip),
// then the rigid motion that best carries the tips the fingers reached onto the targets (Kabsch's
// SVD solution). The start is the rigid motion that carries the fingers' tips at the middle of
// their joint limits onto the targets. Of the assignments that reach, the first whose hand is
// free of collisions (FindCollision), and with a pre-grasp when one is asked for, is kept.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "fcgrasp/hand/hand_model.h"

namespace fcgrasp::hand {

/// The hand placed on a set of contacts (PlaceHand): its palm pose, which finger touches which
/// contact, and each finger's joint values.
struct HandPlacement {
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();  ///< the root link's frame, object frame
  std::vector<int> finger;                ///< per contact: the finger that touches it
  std::vector<Eigen::VectorXd> joints;    ///< per finger: its joint values, within its limits
  double tip_error = 0.0;                 ///< largest distance of a tip's centre from its target
  /// Per finger: its joints at the pre-grasp (pre_grasp.h), when the placement was asked for one
  /// (PlacementOptions::pre_grasp_standoff); empty otherwise.
  std::vector<Eigen::VectorXd> pre_grasp;
};

/// What a placement must keep clear of (hand_collision.h).
struct CollisionOptions {
  double clearance = 0.002;    ///< palm and proximal links from the object (input units)
  /// Deepest an object point may lie inside a tip sphere. (3 mm, with the distal boxes allowed
  /// as much, gave hand grasps on 55 single views of `fcgrasp bench hand` over seeds 1-3
  /// against 53: within what its time budget varies; the front end already moves a sensor's
  /// points onto their local planes, PreparedObject::object_points.)
  double penetration = 0.001;
  /// A table n . x + d = 0 (n unit, the object above it): nothing of the hand below it.
  std::optional<Eigen::Vector4d> table;
};

/// Where a palm-first search (hand_grasps.h) starts a placement: its sampled palm pose, the
/// contact each finger takes (order[f], a column of the contacts) and each finger's starting
/// joints (empty: the middle of their limits).
struct PlacementStart {
  /// The sampled palm pose: the root link's frame, in the object's frame.
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  /// Per finger f: order[f], the column of the contacts that finger takes.
  std::vector<int> order;
  /// Per finger: its starting joint values; empty: every finger at the middle of its limits.
  std::vector<Eigen::VectorXd> joints;
};

/// PlaceHand's `why` when PlacementOptions::deadline passed before it had tried everything.
constexpr const char* kOutOfTimeReason =
    "the time limit ran out before every assignment and approach was tried";

/// Settings of PlaceHand (and PreGrasp): how close the tips must come, how long each
/// assignment is tried, what the hand keeps clear of, and the optional pre-grasp, start and
/// deadline.
struct PlacementOptions {
  double tolerance = 1e-3;  ///< largest tip error accepted (input units: 1 mm in metres)
  int rounds = 60;          ///< alternations of the two steps per assignment, at most
  /// What the placed hand must keep clear of: the object's points, the table, itself.
  CollisionOptions collision;
  /// When set, a placement is kept only with a pre-grasp at this stand-off (pre_grasp.h), which
  /// it then carries in HandPlacement::pre_grasp: the search goes on to the next assignment
  /// and start when one has none.
  std::optional<double> pre_grasp_standoff;
  /// When set, the placement tries that start alone (PlacementStart), instead of every
  /// assignment and approach; when it reaches the contacts with a link against the object, it
  /// tries again from 13 small moves of its palm (backed off, shifted, turned) before it gives up.
  std::optional<PlacementStart> start;
  /// When set, no assignment or approach is tried past it (the placement then has none, and
  /// says that the time ran out): a search's time limit holds within one placement, which
  /// tries up to 24 assignments and 54 approaches.
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

/// The placement of `hand` on contacts `points` with outward unit `normals` (one column per
/// finger), or nullopt when no assignment brings every tip within `options.tolerance` of its
/// target, free of collisions with `object` (its points, when given; FindCollision) and the
/// table. `why`, when given, says why none was found. Throws std::invalid_argument when the
/// counts differ from the hand's fingers or a value is not finite.
std::optional<HandPlacement> PlaceHand(const HandModel& hand, const Eigen::Matrix3Xd& points,
                                       const Eigen::Matrix3Xd& normals,
                                       const PlacementOptions& options = {},
                                       const Eigen::Matrix3Xd* object = nullptr,
                                       std::string* why = nullptr);

}  // namespace fcgrasp::hand
