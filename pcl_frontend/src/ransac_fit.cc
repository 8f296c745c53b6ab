#include "ransac_fit.h"

#include <pcl/sample_consensus/ransac.h>

namespace fcgrasp::frontend::internal {

std::optional<RansacFit> FitModel(const pcl::SampleConsensusModel<pcl::PointXYZ>::Ptr& model,
                                  double threshold, int max_iterations) {
  if (!model || !model->getInputCloud() || model->getInputCloud()->empty()) return std::nullopt;
  // SACSegmentation::initSAC: RANSAC at probability 0.99 (its default and RANSAC's), one thread.
  pcl::RandomSampleConsensus<pcl::PointXYZ> sac(model, threshold);
  sac.setMaxIterations(max_iterations);
  if (!sac.computeModel(0)) return std::nullopt;
  pcl::Indices inliers;
  sac.getInliers(inliers);
  Eigen::VectorXf coefficients;
  sac.getModelCoefficients(coefficients);
  // SACSegmentation::segment with setOptimizeCoefficients(true).
  RansacFit fit;
  model->optimizeModelCoefficients(inliers, coefficients, fit.coefficients);
  model->selectWithinDistance(fit.coefficients, threshold, inliers);
  fit.inliers.assign(inliers.begin(), inliers.end());
  return fit;
}

}  // namespace fcgrasp::frontend::internal
