// PCL's RANSAC on one sample-consensus model, run as pcl::SACSegmentation::segment runs it with
// optimised coefficients (the same model, seeds and refinement: the same answers), through
// libpcl_sample_consensus alone. pcl::SACSegmentation lives in libpcl_segmentation, which loads
// libpcl_features, filters, search, octree and ml with it: their 130,000 symbol relocations
// (Debian links PCL with -z now) took 95-135 ms of every `fcgrasp plan` on a cloud before it read
// a file.
#pragma once

#include <pcl/sample_consensus/sac_model.h>

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace fcgrasp::frontend::internal {

/// A fitted model: its coefficients (PCL's layout for the model) and its inliers, indices into
/// the model's cloud.
struct RansacFit {
  Eigen::VectorXf coefficients;
  std::vector<int> inliers;
};

/// RANSAC on `model` (built on its cloud with all its indices) with inlier distance `threshold`
/// and at most `max_iterations` iterations, success probability 0.99; then the coefficients
/// refined on the inliers and the inliers taken again within `threshold` of them. Nothing when
/// RANSAC finds no model.
std::optional<RansacFit> FitModel(const pcl::SampleConsensusModel<pcl::PointXYZ>::Ptr& model,
                                  double threshold, int max_iterations);

}  // namespace fcgrasp::frontend::internal
