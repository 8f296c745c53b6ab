#pragma once

// Registered views for the nodelet (~fixed_frame, ~views): each cloud moved into the fixed frame
// with its tf2 transform, keeping its own sensor origin, and the last N of them kept for
// merging (frontend::PrepareViews orients each view's normals towards its own sensor, then
// merges them on one voxel grid). tf2 headers stay in this file and the nodelet's.

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/PointCloud2.h>

#include <deque>
#include <vector>

#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::ros1 {

/// The cloud's points (and normals, rotated) in the transform's target frame, with the viewpoint
/// at the origin of the cloud's own frame there: the sensor of a camera frame. Throws CloudError
/// (cloud_conversion.h) on a malformed cloud.
frontend::Surface SurfaceInFrame(const sensor_msgs::PointCloud2& cloud,
                                 const geometry_msgs::TransformStamped& cloud_to_fixed);

/// The last `capacity` views, oldest first.
class ViewHistory {
 public:
  explicit ViewHistory(int capacity = 1) : capacity_(capacity < 1 ? 1 : capacity) {}
  /// Adds a view, dropping the oldest beyond the capacity; returns the views to merge.
  std::vector<frontend::Surface> Add(frontend::Surface view);
  int size() const { return static_cast<int>(views_.size()); }

 private:
  int capacity_;
  std::deque<frontend::Surface> views_;
};

}  // namespace fcgrasp::ros1
