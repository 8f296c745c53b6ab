// The hand's search on the built-in box: every grasp it returns is placed free of collisions
// with the box's points, and the palm-first search, once a palm has placed a grasp, looks next
// at the palms beside it, where more grasps lie than across the sampled palms at large.
#include "fcgrasp/hand/hand_grasps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <string>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/hand/hand_collision.h"
#include "fcgrasp/hand/reachability.h"
#include "palm_first.h"

namespace fcgrasp::hand {
namespace {

const std::string kReferenceHand = std::string(FCGRASP_SOURCE_DIR) + "/data/hands/allegro_left.urdf";

// 5 distinct grasps on the 10 x 6 x 4 cm box, each touching its contacts and clearing the box.
// Without the neighbours of a palm that placed a grasp (NeighbourPalms), the same seed visits
// 112 palms for them; with them, 19 (413 and 219 before the row's fingers kept to their lanes,
// PalmFirst.LanesKeepTheRowApartAndLeaveTheThumbFree).
TEST(PlanHandGrasps, LooksBesideAPalmThatPlacedAGrasp) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ObjectModel box = MakeBox();
  SynthesisOptions so;
  so.grasps = 5;
  so.seed = 1;
  so.time_limit_s = 600;
  const HandGrasps out = PlanHandGrasps(box, so, hand);
  std::cout << "5 hand grasps on the box: " << out.palms << " palms, " << out.tried
            << " grasps tried\n";
  ASSERT_EQ(out.placements.size(), 5u);
  ASSERT_EQ(out.result.grasps.size(), 5u);
  std::set<std::vector<int>> distinct;
  for (size_t g = 0; g < out.placements.size(); ++g) {
    const HandPlacement& p = out.placements[g];
    EXPECT_EQ(FindCollision(hand, p, box.points()), "") << "grasp " << g;
    std::vector<int> contacts = out.result.grasps[g].contacts;
    std::sort(contacts.begin(), contacts.end());
    distinct.insert(contacts);
    for (size_t c = 0; c < contacts.size(); ++c) {
      const int f = p.finger[c];
      const int i = out.result.grasps[g].contacts[c];
      const Eigen::Vector3d target =
          box.points().col(i) + hand.fingers()[static_cast<size_t>(f)].tip_radius * box.normals().col(i);
      EXPECT_LE((p.palm * hand.TipCentre(f, p.joints[static_cast<size_t>(f)]) - target).norm(), 1e-3);
    }
  }
  EXPECT_EQ(distinct.size(), 5u);
  EXPECT_LE(out.palms, 60);
}

// The palms beside one that placed a grasp: six, each as far from the object's centre, each
// turned 0.2 rad from it, no two alike.
TEST(PalmFirst, NeighbourPalmsTurnAboutTheCentre) {
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  palm.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  palm.translation() = Eigen::Vector3d(0.1, 0.02, 0.05);
  const Eigen::Vector3d centre(0.01, -0.01, 0.0);
  const std::vector<Eigen::Isometry3d> near = internal::NeighbourPalms(palm, centre);
  ASSERT_EQ(near.size(), 6u);
  for (size_t a = 0; a < near.size(); ++a) {
    EXPECT_NEAR((near[a].translation() - centre).norm(), (palm.translation() - centre).norm(), 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(near[a].linear() * palm.linear().transpose()).angle(), 0.2, 1e-9);
    for (size_t b = a + 1; b < near.size(); ++b) {
      EXPECT_FALSE(near[a].isApprox(near[b], 1e-6)) << a << " and " << b;
    }
  }
}

// Over a table, no finger is offered a point where its tip sphere would go below the table
// (FirstCollision would refuse it): the box resting on the table, from a palm beside it, keeps
// only points whose tip centre stands a radius above the plane; without the table, some of the
// bottom's reachable points are offered.
TEST(PalmFirst, ReachMaskKeepsTheTipsAboveTheTable) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ObjectModel box = MakeBox();
  const ReachabilityMap map(hand);
  const Eigen::Vector4d table(0, 0, 1, 0.02);  // the box's bottom face, z = -0.02
  int below = 0, dropped = 0;
  for (const Eigen::Isometry3d& palm : internal::PalmPoses(hand, box.points(), 0.002, table, 1)) {
    const std::vector<std::uint8_t> free = internal::ReachMask(hand, map, palm, box, std::nullopt);
    const std::vector<std::uint8_t> over = internal::ReachMask(hand, map, palm, box, table);
    for (int i = 0; i < box.size(); ++i) {
      for (int f = 0; f < 4; ++f) {
        const double r = hand.fingers()[static_cast<size_t>(f)].tip_radius;
        const double height = table.head<3>().dot(box.points().col(i) + r * box.normals().col(i)) + table(3);
        const bool offered = over[static_cast<size_t>(i)] >> f & 1u;
        const bool reached = free[static_cast<size_t>(i)] >> f & 1u;
        EXPECT_EQ(offered, reached && height >= r) << "point " << i << ", finger " << f;
        below += offered && height < r;
        dropped += reached && !offered;
      }
    }
    if (dropped > 0) break;
  }
  EXPECT_EQ(below, 0);
  EXPECT_GT(dropped, 0);
}

// The obstacle grid answers "is any point in this box?" as a scan of every point does: random
// points in and around a 10 cm cube, boxes of random sizes, poses and margins, some beyond the
// points' extent.
TEST(PalmFirst, ObstacleGridAnswersAsAScan) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> coord(-0.05, 0.05), size(0.002, 0.06), margin(0.0, 0.004);
  Eigen::Matrix3Xd points(3, 2000);
  for (Eigen::Index i = 0; i < points.cols(); ++i) points.col(i) = Eigen::Vector3d(coord(gen), coord(gen), coord(gen));
  const internal::ObstacleGrid grid(points, 0.01);
  int hits = 0, misses = 0;
  for (int t = 0; t < 3000; ++t) {
    LinkBox box;
    box.size = Eigen::Vector3d(size(gen), size(gen), size(gen));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = internal::RandomTurn(gen);
    pose.translation() = 1.4 * Eigen::Vector3d(coord(gen), coord(gen), coord(gen));
    const double m = margin(gen);
    const Eigen::Array3d half = 0.5 * box.size.array() + m;
    bool scan = false;
    for (Eigen::Index i = 0; i < points.cols() && !scan; ++i) {
      scan = ((pose.inverse() * points.col(i)).array().abs() <= half).all();
    }
    EXPECT_EQ(grid.AnyInBox(box, pose, m), scan) << "box " << t;
    (scan ? hits : misses) += 1;
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 300);
  EXPECT_FALSE(internal::ObstacleGrid(Eigen::Matrix3Xd(3, 0), 0.01).AnyInBox(LinkBox{}, Eigen::Isometry3d::Identity(), 1.0));
  EXPECT_THROW(internal::ObstacleGrid(points, 0.0), std::invalid_argument);
}

// With FreePostures, a finger is offered a point only when the map's posture for it keeps the
// finger's links other than the distal one 2 mm clear of the obstacle (here the cylinder's own
// points): every offer is checked by a scan of the finger's boxes, and some points the map
// reaches are withdrawn, each because its posture's links come within the clearance.
TEST(PalmFirst, ReachMaskOffersOnlyPosturesClearOfTheObstacle) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ObjectModel cylinder = MakeCylinder();
  const ReachabilityMap map(hand);
  const internal::ObstacleGrid grid(cylinder.points(), 0.01);
  constexpr double kClearance = 0.002;
  const auto clear = [&](const Eigen::Isometry3d& palm, int f, const Eigen::VectorXd& q) {
    for (const LinkBox& box : hand.FingerBoxes(f, q)) {
      if (box.distal) continue;
      const Eigen::Isometry3d to_box = (palm * box.pose).inverse();
      const Eigen::Array3d half = 0.5 * box.size.array() + kClearance;
      for (Eigen::Index i = 0; i < cylinder.points().cols(); ++i) {
        if (((to_box * cylinder.points().col(i)).array().abs() <= half).all()) return false;
      }
    }
    return true;
  };
  int offered = 0, withdrawn = 0;
  const std::vector<Eigen::Isometry3d> palms = internal::PalmPoses(hand, cylinder.points(), kClearance, std::nullopt, 1);
  for (size_t k = 0; k < palms.size() && k < 40; ++k) {
    const Eigen::Isometry3d& palm = palms[k];
    internal::FreePostures free(hand, grid, kClearance, std::nullopt, palm);
    const std::vector<std::uint8_t> all = internal::ReachMask(hand, map, palm, cylinder, std::nullopt);
    const std::vector<std::uint8_t> kept = internal::ReachMask(hand, map, palm, cylinder, std::nullopt, &free);
    const Eigen::Isometry3d to_palm = palm.inverse();
    for (int i = 0; i < cylinder.size(); ++i) {
      for (int f = 0; f < 4; ++f) {
        const bool reached = all[static_cast<size_t>(i)] >> f & 1u;
        const bool offer = kept[static_cast<size_t>(i)] >> f & 1u;
        ASSERT_TRUE(reached || !offer) << "point " << i << ", finger " << f;
        if (!reached) continue;
        const double r = hand.fingers()[static_cast<size_t>(f)].tip_radius;
        const Eigen::VectorXd* q = map.Posture(f, to_palm * (cylinder.points().col(i) + r * cylinder.normals().col(i)),
                                               to_palm.linear() * cylinder.normals().col(i));
        ASSERT_NE(q, nullptr);
        EXPECT_EQ(offer, clear(palm, f, *q)) << "point " << i << ", finger " << f << ", palm " << k;
        offered += offer;
        withdrawn += !offer;
      }
    }
  }
  EXPECT_GT(offered, 100);
  EXPECT_GT(withdrawn, 100);
}

// On the built-in cylinder (6 cm across, 12 cm tall), most contact sets the reach map offered
// were reached with a proximal or middle link inside the cylinder. Offered only contacts whose
// postures clear it, the search places 5 grasps after 42 tries, 25 of them with a link in
// collision; offered every contact the tips reach, it took 82 tries, 62 of them in collision.
// With the row's fingers kept to their lanes as well (FingerLanes), 26 tries.
TEST(PlanHandGrasps, OffersTheFingersContactsTheirLinksClear) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ObjectModel cylinder = MakeCylinder();
  SynthesisOptions so;
  so.grasps = 5;
  so.seed = 1;
  so.time_limit_s = 600;
  const HandGrasps out = PlanHandGrasps(cylinder, so, hand);
  std::cout << "5 hand grasps on the cylinder: " << out.palms << " palms, " << out.tried
            << " grasps tried\n";
  ASSERT_EQ(out.placements.size(), 5u);
  for (const HandPlacement& p : out.placements) EXPECT_EQ(FindCollision(hand, p, cylinder.points()), "");
  EXPECT_LE(out.tried, 35);
  const auto collided = out.missed.find("reached only with a link in collision");
  EXPECT_LE(collided == out.missed.end() ? 0 : collided->second, 25);
}

// The reference hand's index, middle and ring fingers stand in a row: each keeps to its lane,
// split halfway between the mid-limit tips, in order across the row; the thumb, off the row,
// keeps none. The reach mask with the lanes offers a row finger only points in its lane, takes
// nothing from the thumb, and withdraws some points that the fingers reach.
TEST(PalmFirst, LanesKeepTheRowApartAndLeaveTheThumbFree) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const internal::FingerLanes lanes = internal::LanesOf(hand);
  ASSERT_EQ(lanes.thumb, 3);
  const auto mid = [&](int f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    return hand.TipCentre(f, 0.5 * (finger.lower + finger.upper));
  };
  EXPECT_TRUE(std::isinf(lanes.lo[3]) && std::isinf(lanes.hi[3]));
  for (int f = 0; f < 3; ++f) {
    EXPECT_TRUE(lanes.Holds(f, mid(f))) << "finger " << f;
    for (int g = 0; g < 3; ++g) {
      if (g != f) {
        EXPECT_FALSE(lanes.Holds(f, mid(g))) << "finger " << f << " at " << g << "'s tip";
      }
    }
  }
  // Across the row (the palm's y on this hand), index, middle and ring, touching end to end.
  EXPECT_GT(std::abs(lanes.axis.y()), 0.99);
  const double sign = lanes.axis.y() > 0 ? 1.0 : -1.0;
  const int first = sign > 0 ? 0 : 2, last = 2 - first;
  EXPECT_EQ(lanes.hi[static_cast<size_t>(first)], lanes.lo[1]);
  EXPECT_EQ(lanes.hi[1], lanes.lo[static_cast<size_t>(last)]);
  EXPECT_NEAR(lanes.lo[1], 0.5 * lanes.axis.dot(mid(first) + mid(1)), 1e-12);

  const ObjectModel cylinder = MakeCylinder();
  const ReachabilityMap map(hand);
  int withdrawn = 0;
  const std::vector<Eigen::Isometry3d> palms = internal::PalmPoses(hand, cylinder.points(), 0.002, std::nullopt, 1);
  for (size_t k = 0; k < palms.size() && k < 40; ++k) {
    const std::vector<std::uint8_t> all = internal::ReachMask(hand, map, palms[k], cylinder, std::nullopt);
    const std::vector<std::uint8_t> laned =
        internal::ReachMask(hand, map, palms[k], cylinder, std::nullopt, nullptr, nullptr, &lanes);
    const Eigen::Isometry3d to_palm = palms[k].inverse();
    for (int i = 0; i < cylinder.size(); ++i) {
      for (int f = 0; f < 4; ++f) {
        const bool reached = all[static_cast<size_t>(i)] >> f & 1u;
        const bool offered = laned[static_cast<size_t>(i)] >> f & 1u;
        const double r = hand.fingers()[static_cast<size_t>(f)].tip_radius;
        const Eigen::Vector3d centre = to_palm * (cylinder.points().col(i) + r * cylinder.normals().col(i));
        EXPECT_EQ(offered, reached && lanes.Holds(f, centre)) << "point " << i << ", finger " << f;
        if (f == lanes.thumb) {
          EXPECT_EQ(offered, reached) << "point " << i;
        }
        withdrawn += reached && !offered;
      }
    }
  }
  EXPECT_GT(withdrawn, 100);
}

// A drawn turn is a rotation, the same for the same seed; PalmPoses turns its lattice of
// approach directions by it (the same shuffle, so palm k of one is palm k of the other turned).
TEST(PalmFirst, PalmPosesTurnTheirLattice) {
  std::mt19937_64 a(7), b(7);
  const Eigen::Matrix3d turn = internal::RandomTurn(a);
  EXPECT_TRUE(turn.isApprox(internal::RandomTurn(b)));
  EXPECT_TRUE((turn * turn.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(turn.determinant(), 1.0, 1e-12);
  EXPECT_FALSE(turn.isApprox(internal::RandomTurn(a), 1e-3));
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ObjectModel box = MakeBox();
  const Eigen::Vector3d centre = box.points().rowwise().mean();
  const auto plain = internal::PalmPoses(hand, box.points(), 0.002, std::nullopt, 3);
  const auto turned = internal::PalmPoses(hand, box.points(), 0.002, std::nullopt, 3, turn);
  ASSERT_EQ(plain.size(), turned.size());
  ASSERT_FALSE(plain.empty());
  for (size_t k = 0; k < plain.size(); ++k) {
    const Eigen::Vector3d from = (plain[k].translation() - centre).normalized();
    const Eigen::Vector3d to = (turned[k].translation() - centre).normalized();
    ASSERT_LT((turn * from - to).norm(), 1e-9) << "palm " << k;
  }
}

// A thin plate on a table with one first-contact set per palm: no palm's planner call finds a
// force-closure set in the first round, and the rounds end there (the lattice turned again
// would be sampled for nothing: the built-in sphere spent 8.4 of its 11 s on 3 such rounds);
// the contact-first search after it ends when its planner finds fewer grasps than asked, not
// at a time limit (the instrumented build runs this some 30 times slower).
TEST(PlanHandGrasps, ARoundWithoutAPlannedGraspEndsThePalmRounds) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ObjectModel plate = MakeBox(Eigen::Vector3d(0.2, 0.2, 0.01));
  PlacementOptions placement;
  placement.collision.table = Eigen::Vector4d(0, 0, 1, 0.005);
  SynthesisOptions so;
  so.grasps = 1;
  so.seed = 1;
  so.time_limit_s = 600;
  so.max_iterations = 1;
  const HandGrasps out = PlanHandGrasps(plate, so, hand, placement);
  const size_t lattice = internal::PalmPoses(hand, plate.points(), placement.collision.clearance,
                                             placement.collision.table, 1).size();
  std::cout << "the plate on a table: " << out.placements.size() << " placed, " << out.palms
            << " palms in " << out.palm_rounds << " rounds (a lattice holds " << lattice << ")\n";
  EXPECT_EQ(out.palm_rounds, 1);
  EXPECT_EQ(static_cast<size_t>(out.palms), lattice);
  EXPECT_FALSE(out.out_of_time);
}

// A flat face, every cone in one half-space: the planner's proof that no grasp exists is the
// answer, before any palm is sampled or any grasp tried.
TEST(PlanHandGrasps, AProofThatNoGraspExistsComesFirst) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  Eigen::Matrix3Xd points(3, 400), normals(3, 400);
  for (int i = 0; i < 400; ++i) {
    points.col(i) = Eigen::Vector3d(0.01 * (i % 20), 0.01 * (i / 20), 0.0);
    normals.col(i) = Eigen::Vector3d::UnitZ();
  }
  const ObjectModel face(points, normals);
  SynthesisOptions so;
  so.grasps = 1;
  so.time_limit_s = 600;
  const HandGrasps out = PlanHandGrasps(face, so, hand);
  EXPECT_EQ(out.result.stop_reason, StopReason::kOneSidedForces);
  EXPECT_TRUE(out.result.grasps.empty());
  EXPECT_EQ(out.palms, 0);
  EXPECT_EQ(out.tried, 0);
  EXPECT_FALSE(out.out_of_time);
}

// An object larger than the hand's grasp (a standing 7 x 16 x 21 cm box, as the YCB cracker box):
// every sampled palm's face, its root link's boxes, stands the clearance clear of the points,
// with or without a table. (With the palm's frame origin there instead, the face lay 9 mm inside
// the box, and the YCB cracker box on the hand bench's table placed no grasp in 1 s.)
TEST(PalmFirst, APalmBesideALargeObjectStartsClearOfIt) {
  const HandModel hand = HandModel::FromUrdfFile(kReferenceHand);
  const ObjectModel box = MakeBox(Eigen::Vector3d(0.07, 0.16, 0.21));
  const Eigen::Vector4d table(0, 0, 1, 0.105);  // the box's bottom face
  constexpr double kClearance = 0.002;
  std::vector<Eigen::VectorXd> mid;
  for (const Finger& finger : hand.fingers()) mid.push_back(0.5 * (finger.lower + finger.upper));
  for (const std::optional<Eigen::Vector4d>& support : {std::optional<Eigen::Vector4d>(), std::optional<Eigen::Vector4d>(table)}) {
    const std::vector<Eigen::Isometry3d> palms = internal::PalmPoses(hand, box.points(), kClearance, support, 1);
    ASSERT_GT(palms.size(), 100u);
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Isometry3d& palm : palms) {
      for (const LinkBox& link : hand.Boxes(mid)) {
        if (link.finger >= 0) continue;
        const Eigen::Isometry3d pose = palm * link.pose;
        for (Eigen::Index i = 0; i < box.points().cols(); ++i) {
          const Eigen::Vector3d local = pose.inverse() * box.points().col(i);
          const double d = (local.cwiseAbs() - 0.5 * link.size).cwiseMax(0.0).norm();
          nearest = std::min(nearest, d);
        }
      }
    }
    EXPECT_GE(nearest, kClearance - 1e-9) << (support ? "over the table" : "free-floating");
  }
}

}  // namespace
}  // namespace fcgrasp::hand
