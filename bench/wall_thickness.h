#pragma once

// How far each surface sample is from the surface's other side: the nearest sample whose normal
// points the other way. The frontend bench's orientation ceiling and the singleview bench's
// thin-walled objects both read it.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace fcgrasp::bench {

/// Per sample of `p` (normals `n`), the distance to the nearest sample whose normal makes more
/// than 143 degrees with its own (cosine below -0.8), capped at `reach` (a hash grid of cells
/// `reach` wide).
inline std::vector<double> OtherSideDistance(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& n,
                                             double reach) {
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  auto key = [&](const Eigen::Vector3d& q, int dx, int dy, int dz) {
    const auto c = [&](double v, int d) {
      return static_cast<std::uint64_t>(
                 static_cast<std::int64_t>(std::clamp(std::floor(v / reach), -1e15, 1e15)) + d +
                 (1 << 20)) &
             0x1fffff;
    };
    return (c(q.x(), dx) << 42) | (c(q.y(), dy) << 21) | c(q.z(), dz);
  };
  for (Eigen::Index i = 0; i < p.cols(); ++i)
    grid[key(p.col(i), 0, 0, 0)].push_back(static_cast<int>(i));
  std::vector<double> out(static_cast<size_t>(p.cols()), reach);
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    double& t = out[static_cast<size_t>(i)];
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(p.col(i), dx, dy, dz));
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if (n.col(i).dot(n.col(j)) < -0.8) t = std::min(t, (p.col(i) - p.col(j)).norm());
          }
        }
      }
    }
  }
  return out;
}

}  // namespace fcgrasp::bench
