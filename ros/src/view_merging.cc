#include "view_merging.h"

#include <tf2_eigen/tf2_eigen.h>

#include <Eigen/Geometry>

#include "cloud_conversion.h"

namespace fcgrasp::ros1 {

frontend::Surface SurfaceInFrame(const sensor_msgs::PointCloud2& cloud,
                                 const geometry_msgs::TransformStamped& cloud_to_fixed) {
  frontend::Surface s = SurfaceFromCloud(cloud);
  // tf2_sensor_msgs' doTransform moves x y z only; a cloud's normals must turn with it, so both
  // are moved here with the transform as an Eigen isometry.
  const Eigen::Isometry3d t = tf2::transformToEigen(cloud_to_fixed);
  s.points = (t.linear() * s.points).colwise() + t.translation();
  if (s.normals.cols() > 0) s.normals = t.linear() * s.normals;
  s.viewpoint = t.translation();
  s.viewpoint_is_default = false;
  return s;
}

std::vector<frontend::Surface> ViewHistory::Add(frontend::Surface view) {
  views_.push_back(std::move(view));
  while (static_cast<int>(views_.size()) > capacity_) views_.pop_front();
  return {views_.begin(), views_.end()};
}

}  // namespace fcgrasp::ros1
