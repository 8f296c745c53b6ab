// Euclidean clustering (PCL), and the scan's resolution that its default tolerance follows.
#include <pcl/memory.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {

// Median distance from a point to its nearest neighbour, over a regular subsample of at most
// 2,000 points: the scan's resolution, which a cluster tolerance should be a few times of.
double MedianSpacing(const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  if (idx.size() < 2) return 0.0;
  Cloud::Ptr cloud = ToCloud(p, idx);
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  const size_t stride = std::max<size_t>(1, idx.size() / 2000);
  std::vector<double> d;
  pcl::Indices nb;
  std::vector<float> d2;
  for (size_t k = 0; k < idx.size(); k += stride) {
    if (tree.nearestKSearch((*cloud)[k], 2, nb, d2) == 2) d.push_back(std::sqrt(d2[1]));
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// Euclidean clustering; keeps one cluster. Returns the number of clusters found.
int KeepCluster(const Eigen::Matrix3Xd& p, const PipelineOptions& o, double tolerance,
                std::vector<int>* idx) {
  Cloud::Ptr cloud = ToCloud(p, *idx);
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(std::max(1, o.min_cluster_points));
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.extract(clusters);
  if (clusters.empty()) {
    Fail("clustering found no cluster of at least ", o.min_cluster_points, " points among ",
         idx->size(), " (tolerance ", tolerance, "): raise --cluster-tolerance");
  }
  size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < clusters.size(); ++c) {
    double score = 0.0;
    if (o.cluster == ClusterChoice::kLargest) {
      score = static_cast<double>(clusters[c].indices.size());
    } else {
      double nearest = std::numeric_limits<double>::infinity();
      for (int k : clusters[c].indices) {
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
  kept.reserve(clusters[best].indices.size());
  for (int k : clusters[best].indices) kept.push_back((*idx)[k]);
  std::sort(kept.begin(), kept.end());
  *idx = std::move(kept);
  return static_cast<int>(clusters.size());
}

}  // namespace fcgrasp::frontend::internal
