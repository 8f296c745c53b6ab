#include "palm_first.h"

#include "fcgrasp/hand/hand_collision.h"
#include "mid_tips.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <Eigen/Eigenvalues>
#include <limits>
#include <utility>

namespace fcgrasp::hand::internal {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Approach directions (a Fibonacci sphere), turns about each, and the palm's distances beyond
// the obstacle's extent: a small object is held by the fingertips with the palm back.
constexpr int kDirections = 48;
constexpr int kRolls = 8;
constexpr double kStandoffs[] = {0.0, 0.02};
// A contact whose normal makes more than about 107 degrees with the direction to the palm faces
// away from it: the finger would have to reach through the object.
constexpr double kFacing = -0.3;
// Over a table, the lowest approach kept: slightly below horizontal (sin -10 degrees), so that a
// palm beside a low object still counts.
constexpr double kLowestApproach = -0.17;
// The turn between a palm that placed a grasp and each of its neighbours (NeighbourPalms).
constexpr double kNeighbourTurn = 0.2;

// The map's posture of finger f for a tip at x touching a surface of normal n (palm frame): the
// nearest, and with `free` none unless that one is clear. (The nearest clear one instead, from
// the postures of x's cell further away, placed fewer grasps in `fcgrasp bench hand`: 9 objects
// free-floating and 5 on the table with a grasp, against 10 and 8.)
const Eigen::VectorXd* MapPosture(const ReachabilityMap& map, int f, const Eigen::Vector3d& x,
                                  const Eigen::Vector3d& n, FreePostures* free) {
  const Eigen::VectorXd* q = map.Posture(f, x, n);
  return q && (!free || free->Free(f, q)) ? q : nullptr;
}

}  // namespace

Eigen::Matrix3d RandomTurn(std::mt19937_64& gen) {
  // Uniform in [0, 1) from the top 53 bits: the same on every standard library.
  const auto uniform = [&gen] { return static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  const double u1 = uniform(), u2 = 2 * kPi * uniform(), u3 = 2 * kPi * uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3))
      .toRotationMatrix();
}

std::vector<Eigen::Isometry3d> PalmPoses(const HandModel& hand, const Eigen::Matrix3Xd& obstacle,
                                         double clearance,
                                         const std::optional<Eigen::Vector4d>& table,
                                         std::uint64_t seed, const Eigen::Matrix3d& turn) {
  std::vector<Eigen::Isometry3d> poses;
  if (obstacle.cols() == 0) return poses;
  const int n = static_cast<int>(hand.fingers().size());
  // The hand's grasp: where its mid-limit tips gather, in the palm's frame (on the reference
  // hand 10 cm out, mostly along the palm's +x, where the fingers curl to).
  Eigen::Vector3d tips_centre = Eigen::Vector3d::Zero();
  for (int f = 0; f < n; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    tips_centre += hand.TipCentre(f, 0.5 * (finger.lower + finger.upper)) / n;
  }
  const double grasp = tips_centre.norm();
  if (!(grasp > 0)) return poses;
  const Eigen::Vector3d g = tips_centre / grasp;
  // The palm's own boxes (the root link's), whose corners must stay above a table, and how far
  // they reach towards the grasp (the reference hand's palm face: 11 mm along g).
  std::vector<Eigen::Vector3d> palm_corners;
  double front = 0.0;
  std::vector<Eigen::VectorXd> mid;
  for (const Finger& finger : hand.fingers()) mid.push_back(0.5 * (finger.lower + finger.upper));
  for (const LinkBox& box : hand.Boxes(mid)) {
    if (box.finger >= 0) continue;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d sign(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
      palm_corners.push_back(box.pose * (0.5 * box.size.cwiseProduct(sign)));
      front = std::max(front, palm_corners.back().dot(g));
    }
  }
  const auto above_table = [&](const Eigen::Isometry3d& palm) {
    for (const Eigen::Vector3d& c : palm_corners) {
      if (table->head<3>().dot(palm * c) + (*table)(3) < clearance) return false;
    }
    return true;
  };
  // The points' mean, though a single view's seen side is denser than its predicted one: the
  // centre of their bounding box (single views 14 of 31 with a hand grasp against 18) or of
  // their occupied 5 mm or 10 mm cells (17, 14) did worse in `fcgrasp bench hand`.
  const Eigen::Vector3d centre = obstacle.rowwise().mean();
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < kDirections; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / kDirections;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d a = turn * Eigen::Vector3d(rho * std::cos(golden * k), rho * std::sin(golden * k), z);
    // From under the table's plane: the palm would pass under the object's support.
    if (table && a.dot(table->head<3>()) < kLowestApproach) continue;
    const double reach = ((a.transpose() * obstacle).array() - a.dot(centre)).maxCoeff();
    // The grasp's direction turned onto -a: the tips gather towards the object's centre.
    const Eigen::Matrix3d onto = Eigen::Quaterniond::FromTwoVectors(g, -a).toRotationMatrix();
    for (int r = 0; r < kRolls; ++r) {
      const Eigen::Matrix3d axes = Eigen::AngleAxisd(2 * kPi * r / kRolls, a) * onto;
      for (const double standoff : kStandoffs) {
        // The tips' centre at the object's centre, or the palm's face just beyond the object
        // when it is larger than the hand's grasp. (The frame's origin there instead put the
        // reference hand's face 9 mm into the object: of a standing cracker box's 432 palms in
        // 1 s, 2 planned a grasp and none was placed.)
        Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
        palm.linear() = axes;
        palm.translation() = centre + a * (std::max(grasp, reach + clearance + front) + standoff);
        if (table && !above_table(palm)) continue;  // the palm itself under the table
        poses.push_back(palm);
      }
    }
  }
  // Fisher-Yates with the fully specified mt19937_64 (std::shuffle's order differs between
  // standard libraries): the same palms in the same order on every machine.
  std::mt19937_64 gen(seed);
  for (size_t i = poses.size(); i > 1; --i) std::swap(poses[i - 1], poses[gen() % i]);
  return poses;
}

FingerLanes LanesOf(const HandModel& hand) {
  const int n = static_cast<int>(hand.fingers().size());
  FingerLanes lanes;
  lanes.lo.assign(static_cast<size_t>(n), -std::numeric_limits<double>::infinity());
  lanes.hi.assign(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  if (n < 4) return lanes;
  const Eigen::Matrix3Xd mid = MidTips(hand);
  // Each finger left out in turn: the line through the others' tips (their principal axis), and
  // how far they lie from it against how far they spread along it.
  double best = std::numeric_limits<double>::infinity();
  for (int t = 0; t < n; ++t) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int f = 0; f < n; ++f) {
      if (f != t) mean += mid.col(f) / (n - 1);
    }
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int f = 0; f < n; ++f) {
      if (f == t) continue;
      const Eigen::Vector3d d = mid.col(f) - mean;
      cov += d * d.transpose() / (n - 1);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);  // ascending
    const double off = std::sqrt(l(0) + l(1)), along = std::sqrt(l(2));
    if (along > 0 && off < 0.25 * along && off / along < best) {
      best = off / along;
      lanes.thumb = t;
      lanes.axis = eig.eigenvectors().col(2);
    }
  }
  if (lanes.thumb < 0) return lanes;
  // The row in order across it, each lane from halfway to one neighbour to halfway to the other.
  std::vector<std::pair<double, int>> row;
  for (int f = 0; f < n; ++f) {
    if (f != lanes.thumb) row.push_back({lanes.axis.dot(mid.col(f)), f});
  }
  std::sort(row.begin(), row.end());
  for (size_t k = 0; k + 1 < row.size(); ++k) {
    const double split = 0.5 * (row[k].first + row[k + 1].first);
    lanes.hi[static_cast<size_t>(row[k].second)] = split;
    lanes.lo[static_cast<size_t>(row[k + 1].second)] = split;
  }
  return lanes;
}

std::vector<Eigen::Isometry3d> NeighbourPalms(const Eigen::Isometry3d& palm,
                                              const Eigen::Vector3d& centre) {
  const Eigen::Vector3d approach = (palm.translation() - centre).normalized();
  const Eigen::Vector3d across = approach.unitOrthogonal(), other = approach.cross(across);
  std::vector<Eigen::Isometry3d> out;
  for (const Eigen::Vector3d& axis : {across, other, approach}) {
    for (const double angle : {-kNeighbourTurn, kNeighbourTurn}) {
      out.push_back(Eigen::Translation3d(centre) * Eigen::AngleAxisd(angle, axis) *
                    Eigen::Translation3d(-centre) * palm);
    }
  }
  return out;
}

bool FreePostures::Free(int f, const Eigen::VectorXd* q) {
  auto& known = known_[static_cast<size_t>(f)];
  const auto it = known.find(q);
  if (it != known.end()) return it->second;
  bool free = true;
  for (const LinkBox& box : hand_.FingerBoxes(f, *q)) {
    if (box.distal) continue;  // it may touch where its tip does: the placement decides
    const Eigen::Isometry3d pose = palm_ * box.pose;
    if (obstacle_.AnyInBox(box, pose, clearance_) ||
        (table_ && BelowTable(box, pose, *table_))) {
      free = false;
      break;
    }
  }
  known.emplace(q, free);
  return free;
}

std::vector<std::uint8_t> ReachMask(const HandModel& hand, const ReachabilityMap& map,
                                    const Eigen::Isometry3d& palm, const ObjectModel& object,
                                    const std::optional<Eigen::Vector4d>& table,
                                    FreePostures* free, const std::vector<int>* only,
                                    const FingerLanes* lanes) {
  const Eigen::Isometry3d to_palm = palm.inverse();
  const Eigen::Vector3d origin = palm.translation();
  const int n = static_cast<int>(hand.fingers().size());
  std::vector<std::uint8_t> mask(static_cast<size_t>(object.size()), 0);
  const int count = only ? static_cast<int>(only->size()) : object.size();
  for (int k = 0; k < count; ++k) {
    const int i = only ? (*only)[static_cast<size_t>(k)] : k;
    const Eigen::Vector3d p = object.points().col(i), normal = object.normals().col(i);
    const Eigen::Vector3d to = origin - p;
    if (normal.dot(to) < kFacing * to.norm()) continue;
    const Eigen::Vector3d local_normal = to_palm.linear() * normal;
    for (int f = 0; f < n; ++f) {
      const double r = hand.fingers()[static_cast<size_t>(f)].tip_radius;
      const Eigen::Vector3d target = p + r * normal;
      if (table && table->head<3>().dot(target) + (*table)(3) < r) continue;
      const Eigen::Vector3d local = to_palm * target;
      if (lanes && !lanes->Holds(f, local)) continue;
      if (MapPosture(map, f, local, local_normal, free)) {
        mask[static_cast<size_t>(i)] |= std::uint8_t(1u << f);
      }
    }
  }
  return mask;
}

bool MapPostures(const HandModel& hand, const ReachabilityMap& map, const Eigen::Isometry3d& palm,
                 const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals,
                 std::vector<Eigen::VectorXd>* joints, FreePostures* free) {
  const Eigen::Isometry3d to_palm = palm.inverse();
  joints->clear();
  for (int f = 0; f < static_cast<int>(hand.fingers().size()); ++f) {
    const double r = hand.fingers()[static_cast<size_t>(f)].tip_radius;
    const Eigen::VectorXd* q = MapPosture(map, f, to_palm * (points.col(f) + r * normals.col(f)),
                                          to_palm.linear() * normals.col(f), free);
    if (!q) return false;
    joints->push_back(*q);
  }
  return true;
}

}  // namespace fcgrasp::hand::internal
