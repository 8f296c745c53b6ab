#pragma once
// The palm-first search (hand_grasps.cc): palm poses sampled around the object, and for each,
// the planner run on the contacts its fingers can reach from there (a reachability map), so
// that a planned grasp is one the hand can wrap, instead of any force-closure set of the object.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <unordered_map>

#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/hand/reachability.h"
#include "fcgrasp/object_model.h"
#include "obstacle_grid.h"

namespace fcgrasp::hand::internal {

/// Palm poses around `obstacle`, each with the hand's grasp facing its centre: for directions a
/// spread evenly over the sphere, at several turns about a and stand-offs, the direction of the
/// mid-limit tips' centre (in the palm's frame) turned onto -a, the palm along a so far that the
/// tips' centre lies at the obstacle's centre, or the palm's face (its root link's boxes)
/// `clearance` beyond the obstacle's furthest point along a when the obstacle is larger. Over a `table` (n . x + d = 0, the object above it), only the
/// palms that come from no lower than about horizontal, with the palm's own boxes (at mid-limit
/// postures) `clearance` above the table: on the hand bench's table, 144 of the banana's and the
/// bleach bottle's misses were a palm below it. In an order shuffled by `seed`.
/// `turn` turns the lattice of directions (identity: the lattice as it is).
std::vector<Eigen::Isometry3d> PalmPoses(const HandModel& hand, const Eigen::Matrix3Xd& obstacle,
                                         double clearance,
                                         const std::optional<Eigen::Vector4d>& table,
                                         std::uint64_t seed,
                                         const Eigen::Matrix3d& turn = Eigen::Matrix3d::Identity());

/// A rotation drawn uniformly (Shoemake's quaternion) from `gen`.
Eigen::Matrix3d RandomTurn(std::mt19937_64& gen);

/// Palms near `palm` (kNeighbourTurn = 0.2 rad either way about two axes through `centre`
/// across the palm's approach, and about the approach itself), in a fixed order: where the
/// palm-first search looks next after `palm` placed a grasp.
std::vector<Eigen::Isometry3d> NeighbourPalms(const Eigen::Isometry3d& palm,
                                              const Eigen::Vector3d& centre);

/// Whether a finger's map postures, from one palm, keep their links clear of the obstacle: every
/// link but the distal one `clearance` away from its points, as FirstCollision asks, and none
/// below a `table`. Decided once per posture, when first asked. A posture the map offers for a
/// contact is the one the placement starts that finger from: most of the palm-first search's
/// misses were contacts reached with a finger's proximal or middle link in the object (the YCB
/// mug: 237 of 344 placements tried in 1 s).
class FreePostures {
 public:
  FreePostures(const HandModel& hand, const ObstacleGrid& obstacle, double clearance,
               const std::optional<Eigen::Vector4d>& table, const Eigen::Isometry3d& palm)
      : hand_(hand), obstacle_(obstacle), clearance_(clearance), table_(table), palm_(palm),
        known_(hand.fingers().size()) {}
  /// Whether finger `f` at `q` (one of the map's postures: it is remembered by address) is clear.
  bool Free(int f, const Eigen::VectorXd* q);

 private:
  const HandModel& hand_;
  const ObstacleGrid& obstacle_;
  double clearance_;
  std::optional<Eigen::Vector4d> table_;
  Eigen::Isometry3d palm_;
  std::vector<std::unordered_map<const Eigen::VectorXd*, bool>> known_;
};

/// Where each finger may touch from its palm, side by side: fingers that stand in a row (the
/// reference hand's index, middle and ring) each keep to a lane across the row, split halfway
/// between their mid-limit tips, so that neighbours neither cross nor share a contact's side;
/// the thumb, the one finger off the row, reaches anywhere. Most of the palm-first search's
/// placements that failed with the links of two fingers intersecting were neighbours (the
/// reference hand's proximal links 1 and 5 on the YCB mug, 46 of 75) whose contacts the planner
/// drew crossed or side by side.
struct FingerLanes {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  ///< across the row, in the palm's frame
  std::vector<double> lo, hi;  ///< per finger, its lane along `axis` (+-infinity: unbounded)
  int thumb = -1;              ///< the finger off the row; -1: no row, every lane unbounded
  /// Whether finger `f` may touch at `x` (palm frame).
  bool Holds(int f, const Eigen::Vector3d& x) const {
    const double s = axis.dot(x);
    return s >= lo[static_cast<size_t>(f)] && s <= hi[static_cast<size_t>(f)];
  }
};

/// The lanes of `hand`: the row is the fingers other than the one whose removal leaves the
/// other mid-limit tips nearest a line (their rms distance to it under a quarter of their spread
/// along it); a hand of fewer than 4 fingers, or whose tips make no row, gets unbounded lanes.
FingerLanes LanesOf(const HandModel& hand);

/// Per point of `object`: bit f set when finger f's tip, its sphere touching the point from
/// outside (its centre at p + r n), lies in the map's reach from `palm`, the point's normal
/// does not face away from the palm, and, over a `table` (n . x + d = 0), the sphere stays
/// above it (its centre at least r over the plane, as FirstCollision asks). With `free`, the
/// map must also hold a clear posture for it (FreePostures::Free). With `only`, those points
/// alone (the others' bits stay 0). With `lanes`, finger f only where its lane holds the
/// sphere's centre (FingerLanes::Holds).
std::vector<std::uint8_t> ReachMask(const HandModel& hand, const ReachabilityMap& map,
                                    const Eigen::Isometry3d& palm, const ObjectModel& object,
                                    const std::optional<Eigen::Vector4d>& table,
                                    FreePostures* free = nullptr,
                                    const std::vector<int>* only = nullptr,
                                    const FingerLanes* lanes = nullptr);

/// Each finger's map posture (ReachabilityMap::Posture) for contact f, its sphere touching
/// `points`.col(f) from outside along `normals`.col(f), from `palm`; false when the map has none
/// for some finger, or, with `free`, when that posture is not clear (as ReachMask decides).
bool MapPostures(const HandModel& hand, const ReachabilityMap& map, const Eigen::Isometry3d& palm,
                 const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals,
                 std::vector<Eigen::VectorXd>* joints, FreePostures* free = nullptr);

}  // namespace fcgrasp::hand::internal
