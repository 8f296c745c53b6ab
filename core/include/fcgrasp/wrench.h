#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fcgrasp {

/// A 6D wrench (force; torque / rho), paper section III-B.
using Wrench = Eigen::Matrix<double, 6, 1>;
/// A set of wrenches, one per column.
using WrenchMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;
/// Six wrenches as columns: a candidate basis of R^6.
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Most wrenches a 6D convex hull (the classic test, epsilon) is built from: 128 wrenches take
/// about 1 s for the exact epsilon and 0.2 s for qhull here, and the hull's size grows roughly
/// with the cube of the count beyond that.
inline constexpr int kMaxHullWrenches = 128;

/// Primitive wrench of force `f` applied at `p` (DESIGN.md): w = (f ; (p - c) x f / rho), with c
/// the torque reference and rho the torque scale. Dividing by rho makes force and torque
/// commensurable, so the quality numbers do not depend on the object's units.
inline Wrench PrimitiveWrench(const Eigen::Vector3d& p, const Eigen::Vector3d& f,
                              const Eigen::Vector3d& c, double rho) {
  Wrench w;
  w.head<3>() = f;
  w.tail<3>() = (p - c).cross(f) / rho;
  return w;
}

/// Primitive wrenches of the forces `edges` (one per column) applied at `p`.
WrenchMatrix PrimitiveWrenches(const Eigen::Vector3d& p, const Eigen::Matrix3Xd& edges,
                               const Eigen::Vector3d& c, double rho);

}  // namespace fcgrasp
