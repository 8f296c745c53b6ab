// The hand model from URDF: the reference hand's chains against HANDS.md's published geometry,
// worked out here by hand, and one line for each kind of URDF it cannot use.
#include "fcgrasp/hand/hand_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fcgrasp::hand {
namespace {

using ::testing::HasSubstr;

const std::string kReferenceHand = std::string(FCGRASP_SOURCE_DIR) + "/data/hands/allegro_left.urdf";
constexpr double kDeg = 3.14159265358979323846 / 180;

// Fingertip `f` of a small test hand: a link with a 1 cm sphere on a one-axis joint of `type`
// from `parent`, with `extra` inside the joint (an origin, a mimic).
std::string TipOn(const std::string& parent, int f, const std::string& type = "revolute",
                  const std::string& extra = "") {
  const std::string n = std::to_string(f);
  return "<link name='tip" + n + "'><collision><geometry><sphere radius='0.01'/></geometry></collision></link>"
         "<joint name='j" + n + "' type='" + type + "'><parent link='" + parent + "'/><child link='tip" + n +
         "'/><axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='1' velocity='1'/>" + extra + "</joint>";
}

TEST(HandModel, ReferenceHandHasFourFingersOfFourJoints) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  EXPECT_EQ(hand.root_link(), "palm_link");
  ASSERT_EQ(hand.fingers().size(), 4u);
  EXPECT_EQ(hand.joint_count(), 16);
  // Leaf links by name in natural order: fingers 0, 1, 2, then the thumb.
  const char* tips[] = {"link_3_tip", "link_7_tip", "link_11_tip", "link_15_tip"};
  for (size_t f = 0; f < 4; ++f) {
    EXPECT_EQ(hand.fingers()[f].tip_link, tips[f]);
    EXPECT_EQ(hand.fingers()[f].joints.size(), 4u);
    EXPECT_DOUBLE_EQ(hand.fingers()[f].tip_radius, 0.012);
  }
  const Finger& index = hand.fingers()[0];
  EXPECT_EQ(index.joints.front(), "joint_0");
  EXPECT_EQ(index.joints.back(), "joint_3");
  EXPECT_DOUBLE_EQ(index.lower(1), -0.196);
  EXPECT_DOUBLE_EQ(index.upper(2), 1.709);
  const Finger& thumb = hand.fingers()[3];
  EXPECT_EQ(thumb.joints.front(), "joint_12");
  EXPECT_DOUBLE_EQ(thumb.lower(0), 0.263);
  EXPECT_DOUBLE_EQ(thumb.upper(0), 1.396);
}

// At zero, a finger is straight: its tip sphere's centre lies 0.1355 m along its base's z axis,
// which the base's roll (+5 degrees for finger 0) turns about x.
TEST(HandModel, StraightFingerReachesAlongItsRolledBase) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const double length = 0.0164 + 0.0540 + 0.0384 + 0.0267;
  const Eigen::Vector3d tip = hand.TipCentre(0, Eigen::VectorXd::Zero(4));  // link_3_tip
  EXPECT_NEAR(tip.x(), 0.0, 1e-12);
  EXPECT_NEAR(tip.y(), -0.0435 - length * std::sin(5 * kDeg), 1e-12);
  EXPECT_NEAR(tip.z(), -0.001542 + length * std::cos(5 * kDeg), 1e-12);
  const Eigen::Vector3d middle = hand.TipCentre(1, Eigen::VectorXd::Zero(4));  // link_7_tip
  EXPECT_NEAR((middle - Eigen::Vector3d(0, 0, 0.0007 + length)).norm(), 0.0, 1e-12);
}

// Bending joint 1 (about y) by 90 degrees lays the rest of the middle finger along +x: the tip
// moves to (0.0540 + 0.0384 + 0.0267, 0, 0.0007 + 0.0164).
TEST(HandModel, BentFingerFollowsItsJointAxis) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q(1) = 90 * kDeg;
  const Eigen::Vector3d tip = hand.TipCentre(1, q);
  EXPECT_NEAR((tip - Eigen::Vector3d(0.0540 + 0.0384 + 0.0267, 0, 0.0007 + 0.0164)).norm(), 0.0, 1e-12);
}

// The thumb through HANDS.md's own numbers, composed here with Eigen: its base pose (rpy 0,
// -95, 90 degrees: Rz(90) Ry(-95)), joint 12 about +x, 13 about -z, 14 and 15 about y.
TEST(HandModel, ThumbFollowsItsPublishedChain) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  using T = Eigen::Isometry3d;
  using A = Eigen::AngleAxisd;
  auto move = [](double x, double y, double z) { return T(Eigen::Translation3d(x, y, z)); };
  auto turn = [](double angle, const Eigen::Vector3d& axis) { return T(A(angle, axis)); };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  for (const Eigen::Vector4d& q : {Eigen::Vector4d(0, 0, 0, 0), Eigen::Vector4d(0.3, 0.4, 0.5, 0.6)}) {
    const T tip = move(-0.0182, -0.019333, -0.045987) * turn(90 * kDeg, z) * turn(-95 * kDeg, y) *
                  turn(q(0), x) * move(-0.027, -0.005, 0.0399) * turn(q(1), -z) * move(0, 0, 0.0177) *
                  turn(q(2), y) * move(0, 0, 0.0514) * turn(q(3), y) * move(0, 0, 0.0423);
    EXPECT_NEAR((hand.TipCentre(3, q) - tip.translation()).norm(), 0.0, 1e-9) << q.transpose();
  }
}

// Fingers mounted on a fixed link they share: its box is the palm's, added once, so the fingers
// do not collide with copies of it; a zero axis is refused.
TEST(HandModel, SharedMountIsThePalms) {
  std::string u = "<robot name='h'><link name='base'/><link name='mount'><collision><geometry>"
                  "<box size='0.01 0.01 0.01'/></geometry></collision></link>"
                  "<joint name='m' type='fixed'><parent link='base'/><child link='mount'/>"
                  "<origin xyz='0 0 0.5'/></joint>";
  for (int f = 0; f < 4; ++f) u += TipOn("mount", f, "revolute", "<origin xyz='" + std::to_string(0.1 * f) + " 0 0'/>");
  const HandModel hand = HandModel::FromUrdfString(u + "</robot>");
  const std::vector<LinkBox> boxes = hand.Boxes(std::vector<Eigen::VectorXd>(4, Eigen::VectorXd::Zero(1)));
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].link, "mount");
  EXPECT_EQ(boxes[0].finger, -1);
  EXPECT_NEAR((boxes[0].pose.translation() - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-12);
  std::string zero = u + "</robot>";
  zero.replace(zero.find("<axis xyz='0 1 0'/>"), 19, "<axis xyz='0 0 0'/>");
  try {
    HandModel::FromUrdfString(zero);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint 'j0' has a zero axis"));
  }
}

TEST(HandModel, TipsAndRadiiCanBeNamed) {
  HandOptions o;
  o.tips = {"link_3_tip", "link_7_tip", "link_11_tip", "link_15_tip"};
  o.tip_radii = {0.01, 0.01, 0.01, 0.014};
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand, o);
  EXPECT_EQ(hand.fingers()[3].tip_link, "link_15_tip");
  EXPECT_DOUBLE_EQ(hand.fingers()[3].tip_radius, 0.014);
}

std::string ErrorOf(const std::string& urdf, const HandOptions& o = {}) {
  try {
    HandModel::FromUrdfString(urdf, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A hand of `fingers` one-joint fingers, each joint of type `type`.
std::string SmallHand(int fingers, const std::string& type = "revolute", const std::string& extra = "") {
  std::string u = "<robot name='h'><link name='palm'/>";
  for (int f = 0; f < fingers; ++f) u += f == 0 ? TipOn("palm", f, type, extra) : TipOn("palm", f);
  return u + "</robot>";
}

TEST(HandModel, BadUrdfsGetOneLineNamingTheProblem) {
  EXPECT_EQ(ErrorOf(SmallHand(4)), "");
  EXPECT_THAT(ErrorOf("<robot"), HasSubstr("not a URDF"));
  // urdfdom's own reason comes with it, on the same line: a revolute joint needs its limits.
  std::string no_limits = SmallHand(4);
  no_limits.replace(no_limits.find("<limit"), std::string("<limit lower='-1' upper='1' effort='1' velocity='1'/>").size(), "");
  const std::string reason = ErrorOf(no_limits);
  EXPECT_THAT(reason, HasSubstr("not a URDF urdfdom can read: "));
  EXPECT_THAT(reason, HasSubstr("limit"));
  EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
  EXPECT_THAT(ErrorOf(SmallHand(3)), HasSubstr("3 fingertips; the method needs at least 4"));
  EXPECT_THAT(ErrorOf(SmallHand(4, "continuous")), HasSubstr("joint 'j0' is continuous"));
  EXPECT_THAT(ErrorOf(SmallHand(4, "floating")), HasSubstr("joint 'j0' is floating or planar"));
  EXPECT_THAT(ErrorOf(SmallHand(5, "revolute", "<mimic joint='j1'/>")), HasSubstr("joint 'j0' mimics 'j1'"));
  HandOptions o;
  o.tips = {"tip0", "tip1", "tip2", "palm"};
  EXPECT_THAT(ErrorOf(SmallHand(4), o), HasSubstr("fingertip link 'palm' is not a leaf"));
  o.tips = {"tip0", "tip1", "tip2", "nail"};
  EXPECT_THAT(ErrorOf(SmallHand(4), o), HasSubstr("no link 'nail'"));
  o.tips = {"tip0", "tip1", "tip2", "tip3"};
  o.tip_radii = {0.01, 0.01, 0.01, -1};
  EXPECT_THAT(ErrorOf(SmallHand(4), o), HasSubstr("tip radius of 'tip3' must be > 0"));
  std::string no_sphere = SmallHand(4);
  no_sphere.replace(no_sphere.find("<sphere radius='0.01'/>"), 23, "<box size='0.01 0.01 0.01'/>");
  EXPECT_THAT(ErrorOf(no_sphere), HasSubstr("'tip0' has no collision sphere"));
  EXPECT_THAT(ErrorOf(SmallHand(4), HandOptions{{}, {0.01}}), HasSubstr("1 tip radii for 4 tips"));
  try {
    HandModel::FromUrdfFile("/nonexistent/hand.urdf");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot read '/nonexistent/hand.urdf'"));
  }
}

// Two fingertips under one moving joint: a finger's joints would move another's tip.
TEST(HandModel, SharedJointIsRefused) {
  std::string u = "<robot name='h'><link name='palm'/><link name='knuckle'/>"
                  "<joint name='shared' type='revolute'><parent link='palm'/><child link='knuckle'/>"
                  "<axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>";
  for (int f = 0; f < 4; ++f) u += TipOn("knuckle", f);
  EXPECT_THAT(ErrorOf(u + "</robot>"), HasSubstr("joint 'shared' moves two fingertips"));
}

TEST(HandModel, TipCentreChecksItsArguments) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  EXPECT_THROW(hand.TipCentre(4, Eigen::VectorXd::Zero(4)), std::invalid_argument);
  EXPECT_THROW(hand.TipCentre(0, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace fcgrasp::hand
