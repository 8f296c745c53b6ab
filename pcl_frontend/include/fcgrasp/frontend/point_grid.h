#pragma once

// A hash grid of points in cubic cells `cell` wide: the points near a query are those of its cell
// and of the 26 around it, so every point within `cell` of it is among them. Header-only and
// PCL-free: the completion's mirror checks and the benches' wall thickness use it.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace fcgrasp::frontend {

/// The spacing that the columns of `points` would have spread evenly over the faces of their
/// bounding box: a first guess of a grid's cell for a surface's points (0 for fewer than one).
inline double BoxFaceSpacing(const Eigen::Matrix3Xd& points) {
  if (points.cols() == 0) return 0.0;
  double e[3];  // the box's extent per axis (scalar loops: GCC 12 misreads Eigen's reductions here)
  for (int a = 0; a < 3; ++a) {
    double lo = points(a, 0), hi = lo;
    for (Eigen::Index i = 1; i < points.cols(); ++i) {
      lo = std::min(lo, points(a, i));
      hi = std::max(hi, points(a, i));
    }
    e[a] = hi - lo;
  }
  const double area = 2 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);
  return std::sqrt(area / static_cast<double>(points.cols()));
}

class PointGrid {
 public:
  /// The columns of `points` in cells `cell` (> 0) wide.
  PointGrid(const Eigen::Matrix3Xd& points, double cell) : cell_(cell) {
    for (Eigen::Index j = 0; j < points.cols(); ++j) {
      cells_[Key(points.col(j), 0, 0, 0)].push_back(static_cast<int>(j));
    }
  }

  /// Calls f(j) for each point j in the 27 cells around `q`, cell by cell, each cell's points in
  /// their order in the input.
  template <class F>
  void ForEachNear(const Eigen::Vector3d& q, F&& f) const {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(Key(q, dx, dy, dz));
          if (it == cells_.end()) continue;
          for (int j : it->second) f(j);
        }
      }
    }
  }

 private:
  // 21 bits per axis; a far coordinate is clamped before the integer conversion (whose overflow
  // would be undefined) and wraps onto some cell, which only adds candidates.
  std::uint64_t Key(const Eigen::Vector3d& q, int dx, int dy, int dz) const {
    const auto c = [this](double x, int d) {
      return static_cast<std::uint64_t>(
                 static_cast<std::int64_t>(std::clamp(std::floor(x / cell_), -1e15, 1e15)) + d +
                 (1 << 20)) &
             0x1fffff;
    };
    return (c(q.x(), dx) << 42) | (c(q.y(), dy) << 21) | c(q.z(), dz);
  }

  double cell_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

}  // namespace fcgrasp::frontend
