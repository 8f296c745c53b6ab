#pragma once

#include <Eigen/Core>
#include <vector>

namespace fcgrasp {

/// A right-handed orthonormal tangent basis (t1, t2) of the plane orthogonal to the unit vector
/// `n`, chosen deterministically from n alone.
void TangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2);

/// The Coulomb friction cone of coefficient mu, linearised as an m-sided pyramid INSCRIBED in it
/// (DESIGN.md): edge j of a contact with outward normal n is
///   f_j = -n + mu (cos(theta_j) t1 + sin(theta_j) t2),  theta_j = 2 pi j / m.
/// Every edge has tangential/normal ratio exactly mu, so every force of the pyramid is a force the
/// true cone allows, and force closure of the linearised grasp implies that of the real one.
/// The paper uses m = 3 (section VI): by prop. 3 three edges already span all lines through
/// the contact point.
class FrictionCone {
 public:
  /// Most edges accepted: the inscribed 128-gon's inradius is 1 - 3e-4 of the cone's radius,
  /// and the complete LP over (n-1) m wrenches stays a few milliseconds per call.
  static constexpr int kMaxConeEdges = 128;
  /// Largest accepted mu: a cone of half-angle atan(1e3) is 0.06 degrees short of a half-space.
  static constexpr double kMaxMu = 1e3;

  /// Throws std::invalid_argument unless 0 < mu <= kMaxMu and 3 <= edges <= kMaxConeEdges.
  explicit FrictionCone(double mu = 0.5, int edges = 3);

  /// Coulomb coefficient.
  double mu() const { return mu_; }
  /// Number m of pyramid edges.
  int edges() const { return static_cast<int>(cos_.size()); }

  /// The m edge forces of a contact with outward unit normal `n`, one per column.
  Eigen::Matrix3Xd Edges(const Eigen::Vector3d& n) const;
  /// Same, written into `out` (3 x m), without allocating when `out` already has that size.
  void Edges(const Eigen::Vector3d& n, Eigen::Matrix3Xd* out) const;
  /// The same pyramid's edges for another coefficient `mu` (>= 0; 0 gives m copies of -n): a
  /// contact whose own cone is narrower (NarrowedMu) keeps this cone's edge directions.
  void Edges(const Eigen::Vector3d& n, double mu, Eigen::Matrix3Xd* out) const;

 private:
  double mu_;
  std::vector<double> cos_;
  std::vector<double> sin_;
};

/// The coefficient of the cone narrowed by `angle` radians, tan(atan(mu) - angle) (DESIGN.md's
/// narrowing rule): a force in it stays in the Coulomb cone of mu around any normal within
/// `angle` of the given one. Exactly `mu` when angle is 0; 0 when the angle reaches atan(mu).
double NarrowedMu(double mu, double angle);

}  // namespace fcgrasp
