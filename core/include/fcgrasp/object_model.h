#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "fcgrasp/candidate_kernel.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// Overrides of the torque reference and scale of an ObjectModel, and which points were seen.
struct ObjectModelOptions {
  /// Torque reference c; default: the centroid of the points.
  std::optional<Eigen::Vector3d> torque_reference;
  /// Torque scale rho > 0; default: the largest distance of a point from c.
  std::optional<double> torque_scale;
  /// Which points a sensor saw (true) and which a shape completion predicted (false), one per
  /// point (the front end's PreparedObject::observed); empty: every point was seen.
  /// SynthesisOptions::max_predicted limits the predicted contacts of a grasp.
  std::vector<bool> observed;
};

/// How far each normal can be trusted (the front end's PreparedObject has both).
struct NormalUncertainty {
  /// Bound on each normal's angular error in radians (>= 0, finite), one per point: the planner
  /// narrows that point's cone by it (SynthesisOptions). Empty: every normal is exact (0).
  Eigen::VectorXd error;
  /// Probability that each normal points to the object's outside, in [0, 1], one per point:
  /// points below SynthesisOptions::min_orientation_confidence are not contacts. Empty: 1.
  Eigen::VectorXd orientation_confidence;
};

/// An object as the paper models it (section II): points with outward unit normals.
/// The constructor validates the input and throws std::invalid_argument naming the offending
/// point and value: non-finite coordinates, zero or non-finite normals, mismatched counts, no
/// points, a non-positive torque scale, uncertainties of the wrong size or range. Normals are
/// normalised.
class ObjectModel {
 public:
  /// The object of `points` and their outward `normals` (one column per point, as many of each),
  /// with the torque reference and scale of `options` and the normal bounds of `uncertainty`.
  ObjectModel(Eigen::Matrix3Xd points, Eigen::Matrix3Xd normals,
              const ObjectModelOptions& options = {}, const NormalUncertainty& uncertainty = {});

  /// Number of points.
  int size() const { return static_cast<int>(points_.cols()); }
  /// Positions, one per column, in the input's frame and units.
  const Eigen::Matrix3Xd& points() const { return points_; }
  /// Outward unit normals, one per column.
  const Eigen::Matrix3Xd& normals() const { return normals_; }
  /// Torque reference c of the primitive wrenches.
  const Eigen::Vector3d& torque_reference() const { return torque_reference_; }
  /// Torque scale rho of the primitive wrenches.
  double torque_scale() const { return torque_scale_; }
  /// Angular error bound of each normal, radians (all 0 unless given).
  const Eigen::VectorXd& normal_error() const { return normal_error_; }
  /// Probability that each normal points outward (all 1 unless given).
  const Eigen::VectorXd& orientation_confidence() const { return orientation_confidence_; }
  /// Whether each point was seen (true) or predicted by a shape completion (false).
  const std::vector<bool>& observed() const { return observed_; }
  /// Number of predicted points (observed() false).
  int predicted_points() const { return predicted_points_; }

  /// The normal-force wrench w_i(-n_i) of every point, of unit length, as structure of arrays:
  /// the nth-finger candidates of the synthesis loop (section VI), computed once here.
  const CandidateWrenches& candidate_wrenches() const { return candidates_; }

  /// Primitive wrench of force `f` applied at point `i` (DESIGN.md).
  Wrench WrenchAt(int i, const Eigen::Vector3d& f) const {
    return PrimitiveWrench(points_.col(i), f, torque_reference_, torque_scale_);
  }

 private:
  Eigen::Matrix3Xd points_;
  Eigen::Matrix3Xd normals_;
  Eigen::Vector3d torque_reference_;
  double torque_scale_ = 1.0;
  Eigen::VectorXd normal_error_;
  Eigen::VectorXd orientation_confidence_;
  std::vector<bool> observed_;
  int predicted_points_ = 0;
  CandidateWrenches candidates_;
};

}  // namespace fcgrasp
