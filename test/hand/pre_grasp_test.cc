// The pre-grasp of a placed hand: the grasp's palm, each tip 2 cm back along its contact's
// normal (checked through the forward kinematics), joints within their limits; a posture that
// meets the object, or a stand-off no finger reaches, is refused with its reason.
#include "fcgrasp/hand/pre_grasp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace fcgrasp::hand {
namespace {

using ::testing::HasSubstr;

const std::string kReferenceHand =
    std::string(FCGRASP_SOURCE_DIR) + "/data/hands/allegro_left.urdf";

// A grasp the hand itself closed on: each finger's joints at 45% of their range, each contact's
// normal the direction its tip moves back when the finger opens towards 30%, so that the tip 2 cm
// back lies on the finger's own path.
struct ClosedGrasp {
  HandPlacement placement;
  Eigen::Matrix3Xd points{3, 4}, normals{3, 4};
};

ClosedGrasp CloseHand(const HandModel& hand) {
  ClosedGrasp g;
  g.placement.palm.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  for (int f = 0; f < 4; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::VectorXd closed = finger.lower + 0.45 * (finger.upper - finger.lower);
    const Eigen::VectorXd opened = finger.lower + 0.3 * (finger.upper - finger.lower);
    const Eigen::Vector3d tip = g.placement.palm * hand.TipCentre(f, closed);
    const Eigen::Vector3d n = (g.placement.palm * hand.TipCentre(f, opened) - tip).normalized();
    g.points.col(f) = tip - finger.tip_radius * n;
    g.normals.col(f) = n;
    g.placement.finger.push_back(f);
    g.placement.joints.push_back(closed);
  }
  return g;
}

TEST(PreGrasp, StandsEachTipBackAlongItsNormal) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ClosedGrasp g = CloseHand(hand);
  std::string why;
  const auto open = PreGrasp(hand, g.placement, g.points, g.normals, {}, nullptr,
                             kPreGraspStandoff, &why);
  ASSERT_TRUE(open.has_value()) << why;
  ASSERT_EQ(open->size(), 4u);
  for (int f = 0; f < 4; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::VectorXd& q = (*open)[static_cast<size_t>(f)];
    EXPECT_TRUE((q.array() >= finger.lower.array()).all() &&
                (q.array() <= finger.upper.array()).all());
    const Eigen::Vector3d want =
        g.points.col(f) + (finger.tip_radius + kPreGraspStandoff) * g.normals.col(f);
    EXPECT_LE((g.placement.palm * hand.TipCentre(f, q) - want).norm(), 1e-3) << finger.tip_link;
  }
}

TEST(PreGrasp, APostureThatMeetsTheObjectOrCannotStandBackIsRefused) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ClosedGrasp g = CloseHand(hand);
  // An object point where the first tip would stand: it sinks into that tip's sphere (or meets
  // a link there), but the tip reaches its stand-off.
  const Finger& first = hand.fingers()[0];
  const Eigen::Matrix3Xd object =
      g.points.col(0) + (first.tip_radius + kPreGraspStandoff) * g.normals.col(0);
  std::string why;
  EXPECT_FALSE(
      PreGrasp(hand, g.placement, g.points, g.normals, {}, &object, kPreGraspStandoff, &why));
  EXPECT_THAT(why, HasSubstr(kPreGraspReason));
  EXPECT_THAT(why, ::testing::Not(HasSubstr("cannot stand back")));
  EXPECT_THAT(why, ::testing::AnyOf(HasSubstr("sinks into"), HasSubstr("meets")));
  // A metre back is out of every finger's reach.
  EXPECT_FALSE(PreGrasp(hand, g.placement, g.points, g.normals, {}, nullptr, 1.0, &why));
  EXPECT_THAT(why, HasSubstr("cannot stand back from its contact"));
}

// Asked for one, the placement keeps only a posture with a pre-grasp, and carries it.
TEST(PreGrasp, APlacementAskedForOneCarriesIt) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ClosedGrasp g = CloseHand(hand);
  PlacementOptions o;
  o.pre_grasp_standoff = kPreGraspStandoff;
  std::string why;
  const std::optional<HandPlacement> p = PlaceHand(hand, g.points, g.normals, o, nullptr, &why);
  ASSERT_TRUE(p.has_value()) << why;
  ASSERT_EQ(p->pre_grasp.size(), 4u);
  for (int c = 0; c < 4; ++c) {
    const int f = p->finger[static_cast<size_t>(c)];
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::Vector3d want =
        g.points.col(c) + (finger.tip_radius + kPreGraspStandoff) * g.normals.col(c);
    EXPECT_LE((p->palm * hand.TipCentre(f, p->pre_grasp[static_cast<size_t>(f)]) - want).norm(),
              1e-3);
  }
  o.pre_grasp_standoff = 1.0;
  EXPECT_FALSE(PlaceHand(hand, g.points, g.normals, o, nullptr, &why).has_value());
  EXPECT_THAT(why, HasSubstr("the pre-grasp: "));
  EXPECT_THAT(why, HasSubstr("none with a pre-grasp"));
}

TEST(PreGrasp, ChecksItsInput) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ClosedGrasp g = CloseHand(hand);
  EXPECT_THROW(PreGrasp(hand, g.placement, g.points, g.normals, {}, nullptr, -0.01),
               std::invalid_argument);
  EXPECT_THROW(PreGrasp(hand, g.placement, g.points.leftCols(3), g.normals.leftCols(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace fcgrasp::hand
