#include "fcgrasp/object_model.h"

#include <algorithm>
#include <cmath>

#include "fcgrasp/tolerances.h"
#include "format.h"

namespace fcgrasp {

using internal::FormatVector;
using internal::ThrowInvalid;

ObjectModel::ObjectModel(Eigen::Matrix3Xd points, Eigen::Matrix3Xd normals,
                         const ObjectModelOptions& options, const NormalUncertainty& uncertainty)
    : points_(std::move(points)), normals_(std::move(normals)) {
  if (points_.cols() == 0) ThrowInvalid("object has no points");
  if (normals_.cols() != points_.cols()) {
    ThrowInvalid("object has ", points_.cols(), " points but ", normals_.cols(), " normals");
  }
  for (Eigen::Index i = 0; i < points_.cols(); ++i) {
    if (!points_.col(i).allFinite()) {
      ThrowInvalid("point ", i, " has a non-finite coordinate ", FormatVector(points_.col(i)));
    }
    if (!normals_.col(i).allFinite()) {
      ThrowInvalid("normal ", i, " has a non-finite component ", FormatVector(normals_.col(i)));
    }
    // norm() is a third of stableNorm()'s cost, and exact enough unless its square overflows or
    // underflows; then stableNorm() decides.
    double norm = normals_.col(i).norm();
    if (!(norm > 1e-150 && norm < 1e150)) norm = normals_.col(i).stableNorm();
    if (!(norm >= kMinNormalNorm)) {
      ThrowInvalid("normal ", i, " has zero length ", FormatVector(normals_.col(i)),
                   " (|n| = ", norm, ")");
    }
    // A normal that is already unit to rounding (|n| within 4 ulp of 1) is kept bit for bit, so
    // that a model built from another model's normals (the Python module's, a plan file's) is
    // the same model and gives the same grasps for a seed.
    if (std::abs(norm - 1.0) > kUnitNormTolerance) normals_.col(i) /= norm;
  }

  if (options.torque_reference) {
    if (!options.torque_reference->allFinite()) {
      ThrowInvalid("torque reference ", FormatVector(*options.torque_reference), " is not finite");
    }
    torque_reference_ = *options.torque_reference;
  } else {
    torque_reference_ = points_.rowwise().mean();
  }

  if (options.torque_scale) {
    const double rho = *options.torque_scale;
    if (!(std::isfinite(rho) && rho > 0.0)) {
      ThrowInvalid("torque scale must be finite and > 0, got ", rho);
    }
    torque_scale_ = rho;
  } else {
    torque_scale_ = 0.0;
    for (Eigen::Index i = 0; i < points_.cols(); ++i) {
      torque_scale_ = std::max(torque_scale_, (points_.col(i) - torque_reference_).stableNorm());
    }
    if (torque_scale_ == 0.0) {
      ThrowInvalid("all ", points_.cols(), " points coincide at ", FormatVector(points_.col(0)),
                   ": the torque scale would be 0");
    }
    if (!std::isfinite(torque_scale_) || !torque_reference_.allFinite()) {
      ThrowInvalid("coordinates are too large for double precision: the torque reference is ",
                   FormatVector(torque_reference_), " and the torque scale ", torque_scale_);
    }
  }
  const Eigen::Index n = points_.cols();
  normal_error_ = uncertainty.error.size() ? uncertainty.error : Eigen::VectorXd::Zero(n);
  if (normal_error_.size() != n) {
    ThrowInvalid("object has ", n, " points but ", normal_error_.size(), " normal error bounds");
  }
  orientation_confidence_ = uncertainty.orientation_confidence.size()
                                ? uncertainty.orientation_confidence
                                : Eigen::VectorXd::Ones(n);
  if (orientation_confidence_.size() != n) {
    ThrowInvalid("object has ", n, " points but ", orientation_confidence_.size(),
                 " orientation confidences");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(std::isfinite(normal_error_(i)) && normal_error_(i) >= 0.0)) {
      ThrowInvalid("normal error bound ", i, " must be finite and >= 0 radians, got ",
                   normal_error_(i));
    }
    if (!(orientation_confidence_(i) >= 0.0 && orientation_confidence_(i) <= 1.0)) {
      ThrowInvalid("orientation confidence ", i, " must be in [0, 1], got ",
                   orientation_confidence_(i));
    }
  }
  observed_ = options.observed.empty() ? std::vector<bool>(n, true) : options.observed;
  if (static_cast<Eigen::Index>(observed_.size()) != n) {
    ThrowInvalid("object has ", n, " points but ", observed_.size(), " observed flags");
  }
  predicted_points_ = static_cast<int>(std::count(observed_.begin(), observed_.end(), false));
  WrenchMatrix normal_forces(6, points_.cols());
  for (Eigen::Index i = 0; i < points_.cols(); ++i) {
    normal_forces.col(i) = WrenchAt(static_cast<int>(i), -normals_.col(i));
  }
  candidates_ = CandidateWrenches(normal_forces);
}

}  // namespace fcgrasp
