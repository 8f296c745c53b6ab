// What one depth sensor saw: a depth image around the object, for the completion's visibility
// test (a predicted point in front of a measured depth lies where the sensor saw nothing).
#include <algorithm>
#include <cmath>
#include <limits>

#include "stages.h"

namespace fcgrasp::frontend::internal {

namespace {
// Largest image side: a 640 x 480 camera's object fills far less; this bounds the memory when
// the spacing is tiny against the extent.
constexpr int kMaxSide = 2048;
}  // namespace

SensorView::SensorView(const Eigen::Matrix3Xd& p, const std::vector<int>& idx,
                       const Eigen::Vector3d& sensor, const Eigen::Vector3d& target, double pixel,
                       double extent)
    : sensor_(sensor) {
  Eigen::Vector3d axis = target - sensor;
  const double distance = axis.norm();
  if (!(distance > 0)) Fail("the sensor origin coincides with the object's centre");
  axis /= distance;
  // Image x and y: any orthonormal pair across the axis.
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = axis.cross(helper).normalized();
  const Eigen::Vector3d y = axis.cross(x);
  axes_.row(0) = x;
  axes_.row(1) = y;
  axes_.row(2) = axis;
  // The image covers the object twice over, in tangent units at its distance.
  const double half = std::min(0.95, extent / distance);
  pixel_ = std::max(pixel, 2.0 * half / kMaxSide);
  width_ = height_ = static_cast<int>(std::ceil(2.0 * half / pixel_));
  u0_ = v0_ = -half;
  depth_.assign(static_cast<size_t>(width_) * height_, std::numeric_limits<float>::infinity());
  for (int i : idx) {
    const Eigen::Vector3d c = axes_ * (p.col(i) - sensor_);
    int u, v;
    if (!Pixel(c, &u, &v)) continue;
    float& d = depth_[static_cast<size_t>(v) * width_ + u];
    d = std::min(d, static_cast<float>(c.z()));
  }
  // Classify asks for the nearest depth over a pixel and its 8 neighbours, for every predicted
  // point of every plane the completion tries: that minimum is taken once here, per pixel (a
  // 3 x 3 minimum, rows then columns).
  std::vector<float> rows(depth_.size(), std::numeric_limits<float>::infinity());
  for (int v = 0; v < height_; ++v) {
    const float* in = depth_.data() + static_cast<size_t>(v) * width_;
    float* out = rows.data() + static_cast<size_t>(v) * width_;
    for (int u = 1; u + 1 < width_; ++u) out[u] = std::min({in[u - 1], in[u], in[u + 1]});
  }
  for (int v = 1; v + 1 < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const size_t at = static_cast<size_t>(v) * width_ + u;
      depth_[at] = std::min({rows[at - width_], rows[at], rows[at + width_]});
    }
  }
}

}  // namespace fcgrasp::frontend::internal
