#include "fcgrasp/friction_cone.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "format.h"

namespace fcgrasp {

void TangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2) {
  // Cross with the coordinate axis least aligned with n: the product is then never shorter than
  // sqrt(2/3), so the basis is well conditioned for every direction.
  Eigen::Index axis;
  n.cwiseAbs().minCoeff(&axis);
  *t1 = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
  *t2 = n.cross(*t1);
}

FrictionCone::FrictionCone(double mu, int edges) : mu_(mu) {
  if (!(std::isfinite(mu) && mu > 0.0)) {
    internal::ThrowInvalid("friction coefficient mu must be finite and > 0, got ", mu);
  }
  if (mu > kMaxMu) {
    internal::ThrowInvalid("friction coefficient mu must be <= ", kMaxMu,
                           " (that cone is within 0.06 degrees of a half-space), got ", mu);
  }
  if (edges < 3) {
    internal::ThrowInvalid("friction cone needs at least 3 edges, got ", edges);
  }
  if (edges > kMaxConeEdges) {
    internal::ThrowInvalid("friction cone takes at most ", kMaxConeEdges,
                           " edges (finer pyramids differ from the cone by < 3e-4), got ", edges);
  }
  cos_.resize(edges);
  sin_.resize(edges);
  for (int j = 0; j < edges; ++j) {
    const double theta = 2.0 * M_PI * j / edges;
    cos_[j] = std::cos(theta);
    sin_[j] = std::sin(theta);
  }
}

Eigen::Matrix3Xd FrictionCone::Edges(const Eigen::Vector3d& n) const {
  Eigen::Matrix3Xd out(3, edges());
  Edges(n, &out);
  return out;
}

void FrictionCone::Edges(const Eigen::Vector3d& n, Eigen::Matrix3Xd* out) const {
  Edges(n, mu_, out);
}

void FrictionCone::Edges(const Eigen::Vector3d& n, double mu, Eigen::Matrix3Xd* out) const {
  Eigen::Vector3d t1, t2;
  TangentBasis(n, &t1, &t2);
  out->resize(3, edges());
  for (int j = 0; j < edges(); ++j) {
    out->col(j) = -n + mu * (cos_[j] * t1 + sin_[j] * t2);
  }
}

double NarrowedMu(double mu, double angle) {
  if (angle == 0.0) return mu;
  const double half_angle = std::atan(mu) - angle;
  // At most mu: tan(atan(mu) - tiny) may round an ulp above it.
  return half_angle > 0.0 ? std::min(mu, std::tan(half_angle)) : 0.0;
}

}  // namespace fcgrasp
