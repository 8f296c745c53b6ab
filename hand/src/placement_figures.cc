#include "fcgrasp/hand/placement_figures.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace fcgrasp::hand {

std::vector<FingerContact> FingerContacts(const HandModel& hand, const HandPlacement& placement,
                                          const ObjectModel& object, const Grasp& grasp) {
  const size_t fingers = hand.fingers().size();
  if (placement.finger.size() != fingers || placement.joints.size() != fingers ||
      grasp.contacts.size() != fingers) {
    throw std::invalid_argument("FingerContacts: the hand has " + std::to_string(fingers) +
                                " fingers, the placement " +
                                std::to_string(placement.finger.size()) + " and the grasp " +
                                std::to_string(grasp.contacts.size()));
  }
  std::vector<FingerContact> out(fingers);
  for (size_t c = 0; c < fingers; ++c) {
    const int f = placement.finger[c];
    if (f < 0 || static_cast<size_t>(f) >= fingers) {
      throw std::invalid_argument("FingerContacts: contact " + std::to_string(c) +
                                  " has no finger of the hand (" + std::to_string(f) + ")");
    }
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const int i = grasp.contacts[c];
    const Eigen::Vector3d target =
        object.points().col(i) + finger.tip_radius * object.normals().col(i);
    const Eigen::Vector3d centre =
        placement.palm * hand.TipCentre(f, placement.joints[static_cast<size_t>(f)]);
    out[static_cast<size_t>(f)] = {static_cast<int>(c), (centre - target).norm()};
  }
  return out;
}

double JointLimitMargin(const HandModel& hand, const HandPlacement& placement) {
  double margin = std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < hand.fingers().size() && f < placement.joints.size(); ++f) {
    const Finger& finger = hand.fingers()[f];
    const Eigen::VectorXd& q = placement.joints[f];
    for (Eigen::Index k = 0; k < q.size() && k < finger.lower.size(); ++k) {
      margin = std::min({margin, q(k) - finger.lower(k), finger.upper(k) - q(k)});
    }
  }
  return margin;
}

}  // namespace fcgrasp::hand
