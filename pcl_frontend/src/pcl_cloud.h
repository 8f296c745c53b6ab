// The PCL cloud the stages that search neighbours build from the pipeline's points (included
// only by those stages' files).
#pragma once

#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <vector>

namespace fcgrasp::frontend::internal {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Every PCL object the stages create is allocated with pcl::make_shared, as PCL's own code
// allocates it (Eigen's aligned allocator): a `new Cloud` in C++17 takes the global operator
// new, while PCL's libraries, built as C++14, free a PointCloud with Eigen's aligned delete.
// AddressSanitizer caught that mismatch in the nodelet (alloc-dealloc-mismatch).

/// The given columns of `p`, in single precision.
inline Cloud::Ptr ToCloud(const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  Cloud::Ptr cloud = pcl::make_shared<Cloud>();
  cloud->resize(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3d& q = p.col(idx[k]);
    (*cloud)[k] = pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                static_cast<float>(q.z()));
  }
  return cloud;
}

/// Every column of `p`, in single precision.
inline Cloud::Ptr ToCloud(const Eigen::Matrix3Xd& p) {
  Cloud::Ptr cloud = pcl::make_shared<Cloud>();
  cloud->resize(static_cast<size_t>(p.cols()));
  for (Eigen::Index i = 0; i < p.cols(); ++i) (*cloud)[i].getVector3fMap() = p.col(i).cast<float>();
  return cloud;
}

}  // namespace fcgrasp::frontend::internal
