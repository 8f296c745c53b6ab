#pragma once

// How far each surface sample is from the surface's other side: the nearest sample whose normal
// points the other way. The frontend bench's orientation ceiling and the singleview bench's
// thin-walled objects both read it.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "fcgrasp/frontend/point_grid.h"

namespace fcgrasp::bench {

/// Per sample of `p` (normals `n`), the distance to the nearest sample whose normal makes more
/// than 143 degrees with its own (cosine below -0.8), capped at `reach` (a hash grid of cells
/// `reach` wide).
inline std::vector<double> OtherSideDistance(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& n,
                                             double reach) {
  const frontend::PointGrid grid(p, reach);
  std::vector<double> out(static_cast<size_t>(p.cols()), reach);
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    double& t = out[static_cast<size_t>(i)];
    grid.ForEachNear(p.col(i), [&](int j) {
      if (n.col(i).dot(n.col(j)) < -0.8) t = std::min(t, (p.col(i) - p.col(j)).norm());
    });
  }
  return out;
}

/// The chance that Gaussian noise of `sigma` along the normal leaves a point on its own side of
/// the mid-plane of a wall `t` thick, Phi(t / 2 sigma): beyond it no estimator can tell the point
/// from one of the other sheet.
inline double OwnSideChance(double t, double sigma) {
  return 0.5 * std::erfc(-t / (2 * sigma) / std::sqrt(2.0));
}

}  // namespace fcgrasp::bench
