// Removal of the table plane (PCL's RANSAC plane model).
#include <pcl/sample_consensus/sac_model_plane.h>

#include <optional>
#include <vector>

#include "pcl_cloud.h"
#include "ransac_fit.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {

// Removes the largest plane (RANSAC on a subsample, then every point within `distance` of it)
// and the points on its far side from the sensor; returns how many points went.
int RemovePlane(const Eigen::Matrix3Xd& p, const std::optional<Eigen::Vector3d>& sensor,
                double distance, std::vector<int>* idx, Eigen::Vector4d* plane) {
  // RANSAC's cost is iterations x points: a regular subsample of at most 50,000 points finds the
  // same plane, and PCL's deterministic generator makes it reproducible.
  constexpr size_t kSample = 50000;
  std::vector<int> sample;
  const size_t stride = std::max<size_t>(1, idx->size() / kSample);
  for (size_t k = 0; k < idx->size(); k += stride) sample.push_back((*idx)[k]);
  Cloud::Ptr cloud = ToCloud(p, sample);
  const std::optional<RansacFit> fit = FitModel(
      pcl::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(cloud), distance, 500);
  if (!fit || fit->inliers.size() < 3 || fit->coefficients.size() != 4) {
    Fail("no plane found to remove (RANSAC distance ", distance, ")");
  }
  const Eigen::VectorXf& coefficients = fit->coefficients;
  Eigen::Vector3d n(coefficients[0], coefficients[1], coefficients[2]);
  double d = coefficients[3];
  const double scale = n.norm();
  n /= scale;
  d /= scale;
  // The objects are on the sensor's side; without a sensor, on the side with more points.
  double side = 0.0;
  if (sensor) {
    side = n.dot(*sensor) + d >= 0 ? 1.0 : -1.0;
  } else {
    long above = 0;
    for (int i : *idx) above += (n.dot(p.col(i)) + d > distance) ? 1 : 0;
    long below = 0;
    for (int i : *idx) below += (n.dot(p.col(i)) + d < -distance) ? 1 : 0;
    side = above >= below ? 1.0 : -1.0;
  }
  std::vector<int> kept;
  for (int i : *idx) {
    if (side * (n.dot(p.col(i)) + d) > distance) kept.push_back(i);
  }
  const int removed = static_cast<int>(idx->size() - kept.size());
  if (plane) *plane << side * n, side * d;
  *idx = std::move(kept);
  return removed;
}

}  // namespace fcgrasp::frontend::internal
