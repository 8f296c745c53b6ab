#pragma once
// The obstacle's points hashed into cubic cells, so that "does any point lie in this box?" reads
// the few cells the box overlaps instead of every point: the palm-first search asks it for each
// finger posture its reach map offers, hundreds per palm, against a YCB mesh's 8,000 to
// 100,000 vertices.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "fcgrasp/hand/hand_model.h"

namespace fcgrasp::hand::internal {

class ObstacleGrid {
 public:
  /// `points` (one column each) in cells `cell` wide (> 0).
  ObstacleGrid(const Eigen::Matrix3Xd& points, double cell);
  /// Whether some point lies in `box` at `pose` (its centre and axes), each half size grown
  /// by `margin` (>= 0).
  bool AnyInBox(const LinkBox& box, const Eigen::Isometry3d& pose, double margin) const;

 private:
  std::int64_t Key(std::int64_t x, std::int64_t y, std::int64_t z) const;
  double cell_;
  Eigen::Array3d origin_;                         // the points' least coordinates
  Eigen::Array3d last_ = Eigen::Array3d::Zero();  // the greatest cell index along each axis
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector3d>> cells_;
};

}  // namespace fcgrasp::hand::internal
