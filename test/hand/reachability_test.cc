// The reference hand's reachability map: postures of the hand are found again at their own tips
// (touching a surface that faces back along the last link), nothing is reached a metre away or
// beyond the map's cells, and the map's posture lies within a few cells of what was asked and
// points its last link within 45 degrees of -n.
#include "fcgrasp/hand/reachability.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fcgrasp::hand {
namespace {

const std::string kReferenceHand =
    std::string(FCGRASP_SOURCE_DIR) + "/data/hands/allegro_left.urdf";

// The unit direction of finger f's last link at q, from two nearby tips (as a user would check
// it: the tip moves on a circle about the last joint's axis).
Eigen::Vector3d EndOf(const HandModel& hand, int f, Eigen::VectorXd q) {
  const Eigen::Vector3d tip = hand.TipCentre(f, q);
  q(q.size() - 1) += 0.05;
  const Eigen::Vector3d a = hand.TipCentre(f, q);
  q(q.size() - 1) -= 0.1;
  const Eigen::Vector3d b = hand.TipCentre(f, q);
  return (tip - (a + b) / 2).normalized();
}

TEST(ReachabilityMap, FindsTheHandsOwnPosturesAndNothingFar) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ReachabilityMap map(hand, 0.01, 5);
  ASSERT_EQ(map.fingers(), 4);
  EXPECT_EQ(map.postures(), 4 * 5 * 5 * 5 * 5);
  for (int f = 0; f < 4; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    for (const double t : {0.3, 0.6}) {
      const Eigen::VectorXd q = finger.lower + t * (finger.upper - finger.lower);
      const Eigen::Vector3d tip = hand.TipCentre(f, q), end = EndOf(hand, f, q);
      // A surface facing back along the finger: the sphere's end touches it.
      EXPECT_TRUE(map.Reaches(f, tip, -end)) << "finger " << f << " at " << t;
      const Eigen::VectorXd* stored = map.Posture(f, tip, -end);
      ASSERT_NE(stored, nullptr);
      EXPECT_LT((hand.TipCentre(f, *stored) - tip).norm(), 0.035) << "within the cell's neighbours";
      // A surface along the finger's own direction would meet its side, not its end.
      EXPECT_FALSE(map.Posture(f, tip, end) != nullptr &&
                   (EndOf(hand, f, *map.Posture(f, tip, end)).dot(-end) < std::cos(0.8)))
          << "a posture pointing its end away from the surface";
      EXPECT_FALSE(map.Reaches(f, tip + Eigen::Vector3d(1, 0, 0), -end)) << "a metre away";
      EXPECT_FALSE(map.Reaches(f, Eigen::Vector3d(1e5, 0, 0), -end)) << "beyond the cells";
    }
  }
}

TEST(ReachabilityMap, RefusesBadCellsAndSteps) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  EXPECT_THAT([&] { ReachabilityMap(hand, 0.0); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                                       ::testing::HasSubstr("cell must be > 0")));
  EXPECT_THAT([&] { ReachabilityMap(hand, 0.01, 1); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("steps must be >= 2, got 1")));
  // 10 um cells: a finger's box of cells would take terabytes.
  EXPECT_THAT([&] { ReachabilityMap(hand, 1e-5); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("is too small for finger 0's reach")));
}

}  // namespace
}  // namespace fcgrasp::hand
