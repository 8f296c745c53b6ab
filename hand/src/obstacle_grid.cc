#include "obstacle_grid.h"

#include <cmath>
#include <stdexcept>

namespace fcgrasp::hand::internal {
namespace {

// Cell coordinates are packed 21 bits each: an obstacle 2 million cells across is out of range
// (20 km at 1 cm). A query reads only the cells between the points' least and greatest.
constexpr std::int64_t kSpan = 1 << 21;

}  // namespace

ObstacleGrid::ObstacleGrid(const Eigen::Matrix3Xd& points, double cell) : cell_(cell) {
  if (!(cell > 0) || !std::isfinite(cell)) {
    throw std::invalid_argument("an obstacle grid's cell must be finite and > 0, got " +
                                std::to_string(cell));
  }
  origin_ = points.cols() ? Eigen::Array3d(points.rowwise().minCoeff()) : Eigen::Array3d::Zero();
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Array3d c = ((points.col(i).array() - origin_) / cell_).floor();
    if (!c.allFinite() || (c >= kSpan).any()) {
      throw std::invalid_argument("the obstacle spans more than " + std::to_string(kSpan) +
                                  " cells of " + std::to_string(cell));
    }
    cells_[Key(static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()),
               static_cast<std::int64_t>(c.z()))]
        .push_back(points.col(i));
    last_ = last_.max(c);
  }
}

std::int64_t ObstacleGrid::Key(std::int64_t x, std::int64_t y, std::int64_t z) const {
  return (x * kSpan + y) * kSpan + z;
}

bool ObstacleGrid::AnyInBox(const LinkBox& box, const Eigen::Isometry3d& pose,
                            double margin) const {
  if (cells_.empty()) return false;
  const Eigen::Array3d half = 0.5 * box.size.array() + margin;
  // The grown box's bounds along the grid's axes: |R| half about its centre.
  const Eigen::Array3d extent = pose.linear().cwiseAbs() * half.matrix();
  const Eigen::Array3d centre = pose.translation().array();
  const Eigen::Array3d lo = ((centre - extent - origin_) / cell_).floor().max(0.0);
  // Only the occupied cells' range: a box reaching past the points reads no empty cells there.
  const Eigen::Array3d hi = ((centre + extent - origin_) / cell_).floor().min(last_);
  if ((lo > hi).any()) return false;
  const Eigen::Isometry3d to_box = pose.inverse();
  for (auto x = static_cast<std::int64_t>(lo.x()); x <= static_cast<std::int64_t>(hi.x()); ++x) {
    for (auto y = static_cast<std::int64_t>(lo.y()); y <= static_cast<std::int64_t>(hi.y()); ++y) {
      for (auto z = static_cast<std::int64_t>(lo.z()); z <= static_cast<std::int64_t>(hi.z()); ++z) {
        const auto it = cells_.find(Key(x, y, z));
        if (it == cells_.end()) continue;
        for (const Eigen::Vector3d& p : it->second) {
          if (((to_box * p).array().abs() <= half).all()) return true;
        }
      }
    }
  }
  return false;
}

}  // namespace fcgrasp::hand::internal
