// Placing the reference hand on contacts: postures the hand itself produced are found again (any
// assignment, checked through the forward kinematics), contacts no hand spans are refused,
// planned grasps on the 10 cm sphere are within reach, and collisions are named.
#include "fcgrasp/hand/hand_placement.h"

#include "fcgrasp/hand/hand_collision.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::hand {
namespace {

const std::string kReferenceHand = std::string(FCGRASP_SOURCE_DIR) + "/data/hands/allegro_left.urdf";

// Every tip sphere's centre at p + r n within the tolerance, every joint within its limits, each
// contact on its own finger: checked through the public kinematics, not the placement's figures.
void ExpectTouches(const HandModel& hand, const HandPlacement& p, const Eigen::Matrix3Xd& points,
                   const Eigen::Matrix3Xd& normals, double tolerance) {
  const int n = static_cast<int>(hand.fingers().size());
  ASSERT_EQ(p.finger.size(), static_cast<size_t>(n));
  std::vector<int> fingers = p.finger;
  std::sort(fingers.begin(), fingers.end());
  for (int f = 0; f < n; ++f) ASSERT_EQ(fingers[static_cast<size_t>(f)], f);
  for (int c = 0; c < n; ++c) {
    const int f = p.finger[static_cast<size_t>(c)];
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::VectorXd& q = p.joints[static_cast<size_t>(f)];
    EXPECT_TRUE((q.array() >= finger.lower.array()).all() && (q.array() <= finger.upper.array()).all())
        << "finger " << f;
    const Eigen::Vector3d target = points.col(c) + finger.tip_radius * normals.col(c).normalized();
    EXPECT_LE((p.palm * hand.TipCentre(f, q) - target).norm(), tolerance) << "contact " << c;
  }
}

// Contacts the hand itself makes: each finger at 35% of its limits from `palm`, its tip sphere
// touching a surface of normal (cos f, sin f, 0.5); contact f is finger f's, or finger 3 - f's
// with `reversed`.
struct HandMade {
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  Eigen::Matrix3Xd points = Eigen::Matrix3Xd(3, 4), normals = Eigen::Matrix3Xd(3, 4);
};
HandMade HandMadeContacts(const HandModel& hand, bool reversed) {
  HandMade m;
  m.palm.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  m.palm.translation() = Eigen::Vector3d(0.3, -0.1, 0.5);
  for (int f = 0; f < 4; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::VectorXd q = finger.lower + 0.35 * (finger.upper - finger.lower);
    const Eigen::Vector3d n = Eigen::Vector3d(std::cos(f), std::sin(f), 0.5).normalized();
    const int c = reversed ? 3 - f : f;
    m.points.col(c) = m.palm * hand.TipCentre(f, q) - finger.tip_radius * n;
    m.normals.col(c) = n;
  }
  return m;
}

TEST(PlaceHand, FindsAPostureTheHandCanTake) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  // The contacts in reverse order: the placement must find the assignment.
  const HandMade m = HandMadeContacts(hand, true);
  const std::optional<HandPlacement> p = PlaceHand(hand, m.points, m.normals);
  ASSERT_TRUE(p.has_value());
  EXPECT_LE(p->tip_error, 1e-3);
  ExpectTouches(hand, *p, m.points, m.normals, 1e-3);
}

// Past PlacementOptions::deadline no assignment is tried: the contacts the hand reaches above
// are not placed, and `why` says that the time ran out, not that the hand cannot reach them.
TEST(PlaceHand, TriesNothingPastItsDeadline) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const HandMade m = HandMadeContacts(hand, true);
  PlacementOptions o;
  o.deadline = std::chrono::steady_clock::now();
  std::string why;
  EXPECT_FALSE(PlaceHand(hand, m.points, m.normals, o, nullptr, &why).has_value());
  EXPECT_EQ(why, kOutOfTimeReason);
  o.deadline = std::chrono::steady_clock::now() + std::chrono::hours(1);
  EXPECT_TRUE(PlaceHand(hand, m.points, m.normals, o, nullptr, &why).has_value());
}

// A palm-first start (PlacementOptions::start): from near the palm that made the posture, with
// each finger on its own contact, the placement reaches them with that assignment and a palm
// near the one that made them; a start that gives a contact to two fingers is refused.
TEST(PlaceHand, StartsFromAGivenPalmAndAssignment) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const HandMade m = HandMadeContacts(hand, false);
  PlacementOptions o;
  o.start.emplace();
  o.start->palm = m.palm;
  o.start->palm.translation() += Eigen::Vector3d(0.005, -0.004, 0.003);
  o.start->order = {0, 1, 2, 3};
  const std::optional<HandPlacement> p = PlaceHand(hand, m.points, m.normals, o);
  ASSERT_TRUE(p.has_value());
  ExpectTouches(hand, *p, m.points, m.normals, 1e-3);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(p->finger[static_cast<size_t>(c)], c);
  EXPECT_LT((p->palm.translation() - m.palm.translation()).norm(), 0.01);
  // The start alone: with the contacts reversed, its assignment reaches none, where the search
  // of every assignment finds them (FindsAPostureTheHandCanTake).
  const HandMade reversed = HandMadeContacts(hand, true);
  EXPECT_FALSE(PlaceHand(hand, reversed.points, reversed.normals, o).has_value());
  EXPECT_TRUE(PlaceHand(hand, reversed.points, reversed.normals).has_value());
  o.start->order = {0, 1, 1, 3};
  EXPECT_THAT(
      [&] { PlaceHand(hand, m.points, m.normals, o); },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("got order 0,1,1,3")));
  o.start->order = {0, 1, 2, 3};
  o.start->joints = {Eigen::VectorXd::Zero(2)};
  EXPECT_THROW(PlaceHand(hand, m.points, m.normals, o), std::invalid_argument);
}

// A palm-first start whose palm comes within the clearance of the object (a point 1 mm off the
// palm's face, towards the fingers' tips): no finger's other posture moves the palm, so the
// placement is found by moving the palm off the point (the nudges), its tips still on their
// contacts, free of collisions, and its palm within 2 cm of the start.
TEST(PlaceHand, MovesAPalmFirstStartOffTheObject) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const HandMade m = HandMadeContacts(hand, false);
  std::vector<Eigen::VectorXd> joints;
  Eigen::Vector3d tips = Eigen::Vector3d::Zero();
  for (int f = 0; f < 4; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    joints.push_back(finger.lower + 0.35 * (finger.upper - finger.lower));
    tips += hand.TipCentre(f, joints.back()) / 4;
  }
  const std::vector<LinkBox> boxes = hand.Boxes(joints);
  const auto palm_box = std::find_if(boxes.begin(), boxes.end(), [](const LinkBox& b) { return b.finger < 0; });
  ASSERT_NE(palm_box, boxes.end());
  // Where the ray from the palm box's centre towards the tips leaves the box, 1 mm further.
  const Eigen::Vector3d d = palm_box->pose.linear().transpose() * (tips - palm_box->pose.translation()).normalized();
  double leave = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d(a)) > 1e-9) leave = std::min(leave, 0.5 * palm_box->size(a) / std::abs(d(a)));
  }
  const Eigen::Matrix3Xd obstacle = m.palm * palm_box->pose * ((leave + 0.001) * d);
  PlacementOptions o;
  o.start.emplace();
  o.start->palm = m.palm;
  o.start->order = {0, 1, 2, 3};
  o.start->joints = joints;
  HandPlacement stuck;
  stuck.palm = m.palm;
  stuck.joints = joints;
  stuck.finger = {0, 1, 2, 3};
  ASSERT_THAT(FindCollision(hand, stuck, obstacle, o.collision), ::testing::HasSubstr("palm"));
  const std::optional<HandPlacement> p = PlaceHand(hand, m.points, m.normals, o, &obstacle);
  ASSERT_TRUE(p.has_value());
  ExpectTouches(hand, *p, m.points, m.normals, 1e-3);
  EXPECT_EQ(FindCollision(hand, *p, obstacle, o.collision), "");
  EXPECT_GT((p->palm.translation() - m.palm.translation()).norm(), 1e-3);
  EXPECT_LT((p->palm.translation() - m.palm.translation()).norm(), 0.02);
}

TEST(PlaceHand, RefusesContactsNoHandSpans) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  Eigen::Matrix3Xd points(3, 4), normals(3, 4);
  points << 0, 0.4, 0.4, 0, 0, 0, 0.4, 0.4, 0, 0, 0, 0;
  normals << -1, 1, 1, -1, -1, -1, 1, 1, 0, 0, 0, 0;
  EXPECT_FALSE(PlaceHand(hand, points, normals).has_value());
}

TEST(PlaceHand, ChecksItsInput) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  EXPECT_THROW(PlaceHand(hand, Eigen::Matrix3Xd::Zero(3, 3), Eigen::Matrix3Xd::Ones(3, 3)),
               std::invalid_argument);
  Eigen::Matrix3Xd points = Eigen::Matrix3Xd::Zero(3, 4), normals = Eigen::Matrix3Xd::Ones(3, 4);
  normals(0, 2) = std::nan("");
  EXPECT_THROW(PlaceHand(hand, points, normals), std::invalid_argument);
  normals.col(2).setZero();
  EXPECT_THROW(PlaceHand(hand, points, normals), std::invalid_argument);
}

// The planner's first 5 grasps on the 10 cm sphere (10 took 68 s in the instrumented build):
// all within the hand's reach and joint limits (each placement verified through the
// kinematics). With the sphere's points as obstacles, some are placed free of collisions
// (verified again; the count is printed), and each refusal says that every reaching placement
// collided.
TEST(PlaceHand, ReachesPlannedGraspsOnTheSphere) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions so;
  so.grasps = 5;
  so.seed = 1;
  const SynthesisResult r = PlanGrasps(sphere, so);
  ASSERT_EQ(r.grasps.size(), 5u);
  int reached = 0, free = 0;
  for (const Grasp& g : r.grasps) {
    Eigen::Matrix3Xd points(3, 4), normals(3, 4);
    for (int c = 0; c < 4; ++c) {
      points.col(c) = sphere.points().col(g.contacts[static_cast<size_t>(c)]);
      normals.col(c) = sphere.normals().col(g.contacts[static_cast<size_t>(c)]);
    }
    const std::optional<HandPlacement> p = PlaceHand(hand, points, normals);
    if (!p) continue;
    ++reached;
    ExpectTouches(hand, *p, points, normals, 1e-3);
    std::string why;
    const std::optional<HandPlacement> clear = PlaceHand(hand, points, normals, {}, &sphere.points(), &why);
    if (clear) {
      ++free;
      ExpectTouches(hand, *clear, points, normals, 1e-3);
      EXPECT_EQ(FindCollision(hand, *clear, sphere.points()), "");
    } else {
      EXPECT_THAT(why, ::testing::HasSubstr("without a collision")) << why;
    }
  }
  std::cout << "of 5 planned grasps on the sphere: " << reached << " within reach, " << free
            << " of them free of collisions\n";
  EXPECT_EQ(reached, 5);
  EXPECT_GE(free, 1);
}

// A hand whose palm stands in the object, a table over the hand, a clear hand, and fingers that
// meet each other: by their boxes, by their tip spheres, a tip sphere against a box, and a tip
// sphere in the palm.
TEST(FindCollision, NamesWhatTheHandMeets) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  HandPlacement p;
  for (const Finger& f : hand.fingers()) p.joints.push_back(Eigen::VectorXd::Zero(f.lower.size()));
  p.finger = {0, 1, 2, 3};
  Eigen::Matrix3Xd far(3, 1);
  far << 1.0, 1.0, 1.0;
  EXPECT_EQ(FindCollision(hand, p, far), "");
  Eigen::Matrix3Xd in_palm(3, 1);
  in_palm << -0.0093, 0.0, -0.0475;  // the palm box's centre
  EXPECT_THAT(FindCollision(hand, p, in_palm), ::testing::HasSubstr("link 'palm_link'"));
  CollisionOptions o;
  o.table = Eigen::Vector4d(0, 0, 1, 0.0);  // z = 0: the palm's box reaches down to -0.095
  EXPECT_THAT(FindCollision(hand, p, far, o), ::testing::HasSubstr("below the table"));
  o.table = Eigen::Vector4d(0, 0, 2, 0.0);
  EXPECT_THROW(FindCollision(hand, p, far, o), std::invalid_argument);
  o = CollisionOptions();
  o.clearance = -1;
  EXPECT_THROW(FindCollision(hand, p, far, o), std::invalid_argument);
  o = CollisionOptions();
  Eigen::Matrix3Xd nan = far;
  nan(0, 0) = std::nan("");
  EXPECT_THROW(FindCollision(hand, p, nan, o), std::invalid_argument);
  // Fingers 0 and 1 bent flat at their second joint and turned towards each other at their
  // first: their links cross about 4 cm in front of the palm.
  p.joints[0] << hand.fingers()[0].upper(0), 1.57, 0, 0;
  p.joints[1] << hand.fingers()[1].lower(0), 1.57, 0, 0;
  EXPECT_THAT(FindCollision(hand, p, far), ::testing::HasSubstr("of two fingers intersect"));
  // Postures drawn at random in the joint limits, where no two fingers' boxes meet: the thumb's
  // tip sphere inside the middle finger's, and the thumb's tip against the index's distal box.
  p.joints[0] << -0.378, 1.333, 0.833, 1.616;
  p.joints[1] << 0.220, 1.481, 0.993, 0.297;
  p.joints[2] << 0.053, 0.418, 0.948, 1.350;
  p.joints[3] << 1.238, 0.995, 0.527, 0.932;
  EXPECT_EQ(FindCollision(hand, p, far), "fingertips 'link_7_tip' and 'link_15_tip' overlap");
  p.joints[0] << 0.009, 0.933, 1.168, 1.594;
  p.joints[1] << -0.344, 0.623, 0.207, 1.529;
  p.joints[2] << -0.105, 1.086, 1.381, 0.080;
  p.joints[3] << 0.703, 0.427, 0.884, 0.676;
  EXPECT_EQ(FindCollision(hand, p, far), "fingertip 'link_15_tip' meets link 'link_3' of another finger");
  // The thumb folded against the palm: its tip sphere in the palm's box.
  p.joints[0] << 0.005, 0.753, 0.551, 0.909;
  p.joints[1] << -0.037, -0.055, -0.134, 1.167;
  p.joints[2] << -0.288, 0.272, 0.144, 0.015;
  p.joints[3] << 1.111, -0.091, 1.224, 1.614;
  EXPECT_EQ(FindCollision(hand, p, far), "fingertip 'link_15_tip' meets link 'palm_link' of the palm");
}

}  // namespace
}  // namespace fcgrasp::hand
