#pragma once

// What a user reads of a placed hand besides its poses: which contact each finger touches and how
// closely, and how far its joints stay from their limits. The tool's JSON and the nodelet's
// messages report these (DESIGN.md's hand card).

#include <Eigen/Core>
#include <vector>

#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/hand/hand_placement.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::hand {

/// One finger of a placement.
struct FingerContact {
  int contact = -1;        ///< the contact it touches: its column in the grasp's contacts
  double tip_error = 0.0;  ///< its tip sphere's centre from that contact's p + r n (input units)
};

/// Per finger of `hand` (in its order), the contact of `grasp` on `object` it touches in
/// `placement` (placed on that grasp). Throws std::invalid_argument when the counts disagree with
/// the hand's fingers.
std::vector<FingerContact> FingerContacts(const HandModel& hand, const HandPlacement& placement,
                                          const ObjectModel& object, const Grasp& grasp);

/// The smallest distance of a joint of `placement` from either of its limits (radians, or
/// metres for a prismatic joint); +infinity for a hand without joints.
double JointLimitMargin(const HandModel& hand, const HandPlacement& placement);

}  // namespace fcgrasp::hand
