// Euclidean clustering (as PCL's, through a hash grid), and the scan's resolution that its
// default tolerance follows (PCL's k-d tree).
#include <pcl/memory.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "fcgrasp/frontend/point_grid.h"
#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {

// Median distance from a point to its nearest neighbour, over a regular subsample of at most
// 2,000 points: the scan's resolution, which a cluster tolerance should be a few times of. Each
// nearest neighbour comes from a hash grid of cells as wide as the points would be spaced on
// their box's faces (a surface's are nearer), exact when it lies within a cell's width; PCL's
// k-d tree answers the others (a tree over all the points took 5 ms of the mug scan's 7).
// Distances are PCL's, in single precision.
double MedianSpacing(const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  if (idx.size() < 2) return 0.0;
  Cloud::Ptr cloud = ToCloud(p, idx);
  Eigen::Matrix3Xd q(3, idx.size());
  for (size_t k = 0; k < idx.size(); ++k) q.col(static_cast<Eigen::Index>(k)) = (*cloud)[k].getVector3fMap().cast<double>();
  const double extent = (q.rowwise().maxCoeff() - q.rowwise().minCoeff()).norm();
  const double cell = std::max(BoxFaceSpacing(q), 1e-12 * std::max(1.0, extent));
  const PointGrid grid(q, cell);
  std::unique_ptr<pcl::KdTreeFLANN<pcl::PointXYZ>> tree;  // built when first needed
  const size_t stride = std::max<size_t>(1, idx.size() / 2000);
  std::vector<double> d;
  pcl::Indices nb;
  std::vector<float> d2;
  for (size_t k = 0; k < idx.size(); k += stride) {
    const Eigen::Vector3f a = (*cloud)[k].getVector3fMap();
    float nearest = std::numeric_limits<float>::infinity();
    grid.ForEachNear(q.col(static_cast<Eigen::Index>(k)), [&](int j) {
      if (j == static_cast<int>(k)) return;
      const Eigen::Vector3f b = (*cloud)[static_cast<size_t>(j)].getVector3fMap();
      const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
      nearest = std::min(nearest, dx * dx + dy * dy + dz * dz);
    });
    if (std::sqrt(static_cast<double>(nearest)) <= cell) {
      d.push_back(std::sqrt(nearest));
      continue;
    }
    if (!tree) {
      tree = std::make_unique<pcl::KdTreeFLANN<pcl::PointXYZ>>();
      tree->setInputCloud(cloud);
    }
    if (tree->nearestKSearch((*cloud)[k], 2, nb, d2) == 2) d.push_back(std::sqrt(d2[1]));
  }
  return Median(std::move(d));
}

namespace {

// The clusters of PCL's EuclideanClusterExtraction: the connected components of "closer than
// `tolerance`", those of at least `min_points`, largest first. Each point's neighbours are
// found in a hash grid of cells `tolerance` wide (27 cells hold every point within it), where
// PCL's k-d tree radius searches took 94 ms on the 16,000 points the mug scan keeps off its
// table (the grid: about 20). Distances are compared in double, PCL's in float: a pair at the
// tolerance to within float rounding may be joined by one and not the other.
std::vector<std::vector<int>> EuclideanClusters(const Eigen::Matrix3Xd& p,
                                                const std::vector<int>& idx, double tolerance,
                                                int min_points) {
  const int n = static_cast<int>(idx.size());
  Eigen::Matrix3Xd q(3, n);
  for (int k = 0; k < n; ++k) q.col(k) = p.col(idx[k]);
  const PointGrid grid(q, tolerance);
  const double t2 = tolerance * tolerance;
  std::vector<char> taken(n, 0);
  std::vector<std::vector<int>> clusters;
  std::vector<int> members;
  for (int seed = 0; seed < n; ++seed) {
    if (taken[seed]) continue;
    members.assign(1, seed);
    taken[seed] = 1;
    for (size_t h = 0; h < members.size(); ++h) {
      const Eigen::Vector3d at = q.col(members[h]);
      grid.ForEachNear(at, [&](int j) {
        if (!taken[j] && (q.col(j) - at).squaredNorm() <= t2) {
          taken[j] = 1;
          members.push_back(j);
        }
      });
    }
    if (static_cast<int>(members.size()) >= min_points) clusters.push_back(members);
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace

// Euclidean clustering; keeps one cluster. Returns the number of clusters found.
int KeepCluster(const Eigen::Matrix3Xd& p, const PipelineOptions& o, double tolerance,
                std::vector<int>* idx) {
  const std::vector<std::vector<int>> clusters =
      EuclideanClusters(p, *idx, tolerance, std::max(1, o.min_cluster_points));
  if (clusters.empty()) {
    Fail("clustering found no cluster of at least ", o.min_cluster_points, " points among ",
         idx->size(), " (tolerance ", tolerance, "): raise --cluster-tolerance");
  }
  size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < clusters.size(); ++c) {
    double score = 0.0;
    if (o.cluster == ClusterChoice::kLargest) {
      score = static_cast<double>(clusters[c].size());
    } else {
      double nearest = std::numeric_limits<double>::infinity();
      for (int k : clusters[c]) {
        nearest = std::min(nearest, (p.col((*idx)[k]) - o.cluster_near).squaredNorm());
      }
      score = -nearest;
    }
    if (score > best_score) {
      best_score = score;
      best = c;
    }
  }
  std::vector<int> kept;
  kept.reserve(clusters[best].size());
  for (int k : clusters[best]) kept.push_back((*idx)[k]);
  std::sort(kept.begin(), kept.end());
  *idx = std::move(kept);
  return static_cast<int>(clusters.size());
}

}  // namespace fcgrasp::frontend::internal
