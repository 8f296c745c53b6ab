// The hand's search on the built-in box: every grasp it returns is placed free of collisions
// with the box's points, and the palm-first search, once a palm has placed a grasp, looks next
// at the palms beside it, where more grasps lie than across the sampled palms at large.
#include "fcgrasp/hand/hand_grasps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <set>
#include <string>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/hand/hand_collision.h"

namespace fcgrasp::hand {
namespace {

const std::string kReferenceHand = std::string(FCGRASP_SOURCE_DIR) + "/data/hands/allegro_left.urdf";

// 5 distinct grasps on the 10 x 6 x 4 cm box, each touching its contacts and clearing the box.
// Without the neighbours of a palm that placed a grasp (NeighbourPalms), the same seed visits
// 413 palms for them; with them, 224.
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
  EXPECT_LE(out.palms, 300);
}

}  // namespace
}  // namespace fcgrasp::hand
