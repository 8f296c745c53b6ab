// How far each estimated normal can be trusted, from the estimator's own neighbourhoods.
//
// The bound on a normal's angular error adds two terms:
// - the noise: a plane fitted to N points whose in-plane spread is l1 (the middle eigenvalue of
//   their covariance) and whose residual variance along the normal is l0 (the smallest) tilts
//   by a standard error of sqrt(l0 / (N l1)) radians in its weaker direction, as a regression
//   slope does; three standard errors are taken (a 2D Gaussian error exceeds 3 sigma with
//   probability exp(-4.5) = 1.1%);
// - the bias: where the surface bends within the neighbourhood (an edge, a corner, a thin
//   part), PCA averages normals that differ, and the estimate lies between them. Its size shows
//   in the spread of the neighbours' own normals: the largest angle between this normal and a
//   neighbour's is taken. The noise term alone misses this: on a cube's edge the fit is tilted
//   by up to 45 degrees while its residual says 3. The largest angle, not the 90th percentile:
//   over the ten shared YCB objects (bench frontend, 30,000 noisy samples each) the bound then
//   covers the true error at 92-100% of the points instead of 88-100%, and 180 of 180 grasps
//   hold with the true normals instead of 179 (the power drill's edges); grasps per second fell
//   from 85% to 84% of planning without bounds. On a coarse cloud whose neighbourhoods span a
//   large part of the object (the 762-point sphere at k = 100) the bound excludes most points:
//   fewer neighbours (--normal-k) or --normal-confidence off, which the message says.
// Eigenvalues alone (the surface variation) measure the bending but not its direction; the
// neighbours' spread alone misses the noise, since neighbouring estimates share most of their
// points and so most of their error. `fcgrasp bench frontend` reports how often the true error
// stays within the bound (the coverage).
//
// The orientation confidence is the chance that the normal points to its own side, Phi(t / 2
// sigma): t is the distance to the nearest neighbour whose normal points the other way (the
// surface's other side, or a normal flipped by the orientation), sigma the noise. Noise puts a
// point past the mid-plane of a wall of thickness t with probability Phi(-t / 2 sigma), where no
// estimator can tell its side; the same quantity is the bench's ceiling, there with the true
// normals. (A file's normals that the front end re-oriented do not get it: on clean samples of
// the bowl the orientation errs in whole patches, where no neighbour disagrees, and leaving out
// the points it doubts made 9 of 20 grasps hold instead of 18 of 20.)
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {
namespace {

// The standard errors of the noise term.
constexpr double kNoiseSigmas = 3.0;
// Neighbours whose normals make more than 120 degrees with this one point the other way.
constexpr double kOppositeCosine = -0.5;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

NormalConfidence EstimateNormalConfidence(const Eigen::Matrix3Xd& points,
                                          const Eigen::Matrix3Xd& normals,
                                          const std::vector<int>& queries, int neighbours,
                                          double radius, double noise) {
  const int n = static_cast<int>(points.cols());
  const int q = static_cast<int>(queries.size());
  NormalConfidence out;
  out.error = Eigen::VectorXd::Zero(q);
  out.orientation = Eigen::VectorXd::Ones(q);
  if (n < 3 || q == 0) return out;
  const Cloud::Ptr cloud = ToCloud(points);
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  const int k = std::min(neighbours, n);

  std::vector<double> residual(q), standard_error(q), spread(q), opposite(q), nearest(q);
  pcl::Indices nb;
  std::vector<float> d2;
  std::vector<double> angles;
  for (int r = 0; r < q; ++r) {
    const int i = queries[r];
    if (radius > 0) {
      tree.radiusSearch((*cloud)[i], radius, nb, d2);
    } else {
      tree.nearestKSearch((*cloud)[i], k, nb, d2);
    }
    const Eigen::Vector3d p = points.col(i);
    const Eigen::Vector3d ni = normals.col(i);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto j : nb) c += points.col(j);
    const double count = static_cast<double>(nb.size());
    c /= std::max(1.0, count);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    angles.clear();
    double t = std::numeric_limits<double>::infinity();
    nearest[r] = std::numeric_limits<double>::infinity();
    for (auto j : nb) {
      const Eigen::Vector3d d = points.col(j) - c;
      cov += d * d.transpose();
      if (static_cast<int>(j) == i) continue;
      nearest[r] = std::min(nearest[r], (points.col(j) - p).norm());
      const double cosine = std::clamp(ni.dot(normals.col(j)), -1.0, 1.0);
      angles.push_back(std::acos(cosine));
      if (cosine < kOppositeCosine) t = std::min(t, (points.col(j) - p).norm());
    }
    cov /= std::max(1.0, count);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);  // ascending
    residual[r] = std::sqrt(l(0));
    standard_error[r] = l(1) > 0 && count > 3 ? std::sqrt(l(0) / (count * l(1))) : M_PI;
    if (angles.empty()) {
      spread[r] = M_PI;
    } else {
      spread[r] = *std::max_element(angles.begin(), angles.end());
    }
    opposite[r] = t;
  }
  out.noise = noise > 0 ? noise : Median(residual);
  // The orientation itself resolves no finer than the points' spacing (OrientOutward's depth
  // test and neighbourhoods): on clean samples of a wall thinner than about two spacings it
  // can err as noise makes it err, so the width used is at least half the median spacing.
  for (double& d : nearest) {
    if (!std::isfinite(d)) d = 0.0;
  }
  const double width = std::max(out.noise, 0.5 * Median(nearest));
  for (int r = 0; r < q; ++r) {
    out.error(r) = std::min(M_PI, kNoiseSigmas * standard_error[r] + spread[r]);
    if (std::isfinite(opposite[r])) {
      const double z = width > 0 ? opposite[r] / (2.0 * width)
                                 : std::numeric_limits<double>::infinity();
      out.orientation(r) = 0.5 * std::erfc(-z / std::sqrt(2.0));
    }
  }
  return out;
}

}  // namespace fcgrasp::frontend::internal
