// The point-cloud pipeline's stages that live in files of their own (cloud_pipeline.cc runs
// them in order). Eigen types only: each stage that searches neighbours builds its own PCL tree.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "fcgrasp/frontend/cloud_pipeline.h"

namespace fcgrasp::frontend::internal {

// normal_orientation.cc

/// Outward orientation of a complete object's normals (visibility votes from 64 directions, then
/// propagation over the neighbour graph, Hoppe et al. 1992); `local_neighbours` is the
/// neighbourhood that decides walls seen from both sides. `accurate_axes`: the normals' lines are
/// exact (a file's), so the visibility test can be as fine as the points' own scatter. Zero or
/// NaN normals stay zero.
void OrientOutward(const Eigen::Matrix3Xd& points, int local_neighbours, Eigen::Matrix3Xd* normals,
                   bool accurate_axes = false);

/// What OrientLikeTheFrontEnd found.
struct FileOrientation {
  int disagreeing = 0;      ///< the file's normals that the front end would orient the other way
  bool reoriented = false;  ///< all replaced by the front end's orientation
};

/// A file's normals checked against the front end's own orientation of the same lines: towards
/// `sensor` when there is one, outward otherwise. When more than kReorientFraction of them
/// disagree, every normal is replaced by the front end's orientation of it; otherwise each one
/// that disagrees is marked in `disagrees`. Neither happens where the front end's orientation
/// is the less consistent of the two between neighbours (a one-sided sheet, which is seen from
/// both sides): the file's normals then stand, unmarked.
FileOrientation OrientLikeTheFrontEnd(const Eigen::Matrix3Xd& points,
                                      const std::optional<Eigen::Vector3d>& sensor,
                                      int local_neighbours, Eigen::Matrix3Xd* normals,
                                      std::vector<char>* disagrees);

// normal_confidence.cc

/// Each normal's error bound and orientation confidence (PreparedObject).
struct NormalConfidence {
  Eigen::VectorXd error;        ///< radians
  Eigen::VectorXd orientation;  ///< probability in [0.5, 1]
  double noise = 0.0;           ///< the noise used, given or estimated
};

/// The confidence of the estimated normals at `queries` (columns of `points`), from the
/// neighbourhoods the estimator used (k nearest, or `radius` when > 0) over the whole object
/// `points` with its normals; `noise` <= 0 is estimated.
NormalConfidence EstimateNormalConfidence(const Eigen::Matrix3Xd& points,
                                          const Eigen::Matrix3Xd& normals,
                                          const std::vector<int>& queries, int neighbours,
                                          double radius, double noise);

}  // namespace fcgrasp::frontend::internal
