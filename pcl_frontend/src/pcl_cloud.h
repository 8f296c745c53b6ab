// The PCL cloud the stages that search neighbours build from the pipeline's points (included
// only by those stages' files).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <vector>

namespace fcgrasp::frontend::internal {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// The given columns of `p`, in single precision.
inline Cloud::Ptr ToCloud(const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  Cloud::Ptr cloud(new Cloud);
  cloud->resize(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3d& q = p.col(idx[k]);
    (*cloud)[k] = pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                static_cast<float>(q.z()));
  }
  return cloud;
}

}  // namespace fcgrasp::frontend::internal
