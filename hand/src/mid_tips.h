#pragma once
// The hand's fingertips at the middle of their joint limits, which the placement and the
// palm-first search both start from.
#include <Eigen/Core>

#include "fcgrasp/hand/hand_model.h"

namespace fcgrasp::hand::internal {

/// Column f: finger f's tip centre at the middle of its limits, in the hand's root frame.
inline Eigen::Matrix3Xd MidTips(const HandModel& hand) {
  const int n = static_cast<int>(hand.fingers().size());
  Eigen::Matrix3Xd tips(3, n);
  for (int f = 0; f < n; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    tips.col(f) = hand.TipCentre(f, 0.5 * (finger.lower + finger.upper));
  }
  return tips;
}

}  // namespace fcgrasp::hand::internal
