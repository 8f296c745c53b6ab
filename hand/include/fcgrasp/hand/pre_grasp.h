#pragma once
// The posture a hand reaches a grasp from: the grasp's palm pose, each finger opened until its
// tip sphere's centre stands a stand-off further back along its contact's outward normal
// (p + (r + standoff) n), free of collisions as the grasp is. Only the two postures are
// checked: the joints' path from one to the other is not (it need not keep the tip on the
// normal, and the inverse kinematics may have chosen another branch).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/hand/hand_placement.h"

namespace fcgrasp::hand {

/// Stand-off of the pre-grasp's tips from their contacts (input units: 2 cm in metres).
constexpr double kPreGraspStandoff = 0.02;
/// How PreGrasp's reasons start ("the pre-grasp: link_7_tip cannot stand back ...").
constexpr const char* kPreGraspReason = "the pre-grasp: ";

/// Each finger's joints at the pre-grasp of `placement` on contacts `points` with outward unit
/// `normals` (the columns PlaceHand was given), reached by each finger's inverse kinematics
/// from its grasp joints, within its limits; nullopt when a tip cannot reach its stand-off point
/// within options.tolerance, or the posture collides with `object` (when given) or the table
/// (FirstCollision). `why`, when given, says which. Throws std::invalid_argument on a
/// negative or non-finite stand-off, or counts that differ from the hand's fingers.
std::optional<std::vector<Eigen::VectorXd>> PreGrasp(const HandModel& hand,
                                                     const HandPlacement& placement,
                                                     const Eigen::Matrix3Xd& points,
                                                     const Eigen::Matrix3Xd& normals,
                                                     const PlacementOptions& options = {},
                                                     const Eigen::Matrix3Xd* object = nullptr,
                                                     double standoff = kPreGraspStandoff,
                                                     std::string* why = nullptr);

}  // namespace fcgrasp::hand
