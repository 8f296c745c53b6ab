// Statistical outlier removal (PCL) before normals are estimated.
#include <pcl/filters/statistical_outlier_removal.h>

#include <vector>

#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {

int RemoveOutliers(const Eigen::Matrix3Xd& p, const PipelineOptions& o, std::vector<int>* idx) {
  if (static_cast<int>(idx->size()) <= o.outlier_neighbours) return 0;
  Cloud::Ptr cloud = ToCloud(p, *idx);
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(cloud);
  sor.setMeanK(o.outlier_neighbours);
  sor.setStddevMulThresh(o.outlier_stddev);
  pcl::Indices inliers;
  sor.filter(inliers);
  std::vector<int> kept;
  kept.reserve(inliers.size());
  for (auto k : inliers) kept.push_back((*idx)[k]);
  const int removed = static_cast<int>(idx->size() - kept.size());
  *idx = std::move(kept);
  return removed;
}

}  // namespace fcgrasp::frontend::internal
