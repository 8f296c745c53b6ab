#include "fcgrasp/force_half_space.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "fcgrasp/friction_cone.h"
#include "format.h"
#include "simplex.h"

namespace fcgrasp {
namespace {

// Certificates need every u_k . d above this (unit vectors; absolute): one part in 1e9 of a
// right angle is well above the round-off of a 3-vector dot product.
constexpr double kCertificate = 1e-9;
// Edges added to the active set per pass, and passes at most: each pass is one O(N m) scan.
constexpr int kAddedPerPass = 8;
constexpr int kMaxPasses = 200;

// max t s.t. u_k . d - t >= 0 (k in the active set), -1 <= d_i <= 1, t >= 0.
// Standard form for the simplex: d = p - q (p, q >= 0), slack s_k for each edge, r_i for the box.
// Variables: p(3) q(3) t s(k) r(3); rows: k edge rows, 3 box rows.
bool SolveActive(const std::vector<Eigen::Vector3d>& active, Eigen::Vector3d* d, double* t) {
  const int k = static_cast<int>(active.size());
  const int vars = 7 + k + 3;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k + 3, vars);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(k + 3);
  for (int i = 0; i < k; ++i) {
    a.block(i, 0, 1, 3) = active[i].transpose();
    a.block(i, 3, 1, 3) = -active[i].transpose();
    a(i, 6) = -1.0;
    a(i, 7 + i) = -1.0;
  }
  for (int i = 0; i < 3; ++i) {
    a(k + i, i) = 1.0;
    a(k + i, 3 + i) = 1.0;
    a(k + i, 7 + k + i) = 1.0;
    b(k + i) = 1.0;
  }
  // The edge rows have b = 0 and read u.d - t - s = 0; the simplex wants rows with b >= 0,
  // which they are. Feasible at d = 0, t = 0.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(vars);
  c(6) = 1.0;
  internal::Simplex simplex(a, b);
  if (!simplex.Solve(c, t)) return false;
  const Eigen::VectorXd& x = simplex.solution();
  *d = x.segment<3>(0) - x.segment<3>(3);
  return true;
}

}  // namespace

OneSidedForcesResult OneSidedForces(const ObjectModel& object, double mu, int cone_edges,
                                    const std::vector<int>& region) {
  const FrictionCone cone(mu, cone_edges);
  std::vector<int> points = region;
  if (points.empty()) {
    points.resize(object.size());
    for (int i = 0; i < object.size(); ++i) points[i] = i;
  }
  for (int i : points) {
    if (i < 0 || i >= object.size()) {
      internal::ThrowInvalid("region index ", i, " is outside the object's ", object.size(),
                             " points");
    }
  }
  const int n = static_cast<int>(points.size());
  const int m = cone.edges();
  OneSidedForcesResult result;
  if (n == 0) return result;
  // All unit edge forces, once: 3 N m doubles.
  Eigen::Matrix3Xd edges(3, static_cast<Eigen::Index>(n) * m);
  Eigen::Matrix3Xd normals(3, n);
  Eigen::Matrix3Xd e;
  for (int i = 0; i < n; ++i) {
    normals.col(i) = object.normals().col(points[i]);
    cone.Edges(normals.col(i), &e);
    edges.middleCols(static_cast<Eigen::Index>(i) * m, m) = e.colwise().normalized();
  }

  // Start from a few evenly spread edges of the points whose inward normals are extreme along
  // each axis; the passes add whatever else is violated. All m edges of them made the first LP
  // 6 m rows by as many columns, a dense tableau: 5 s on 762 points at m = 128 (fuzz_planner's
  // timeout, fuzz/regressions/fuzz_planner/one_sided_lp_slow.bin).
  constexpr int kStartEdges = 4;
  std::vector<Eigen::Vector3d> active;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Index lo = 0, hi = 0;
    normals.row(axis).minCoeff(&lo);
    normals.row(axis).maxCoeff(&hi);
    for (Eigen::Index i : {lo, hi}) {
      const int take = std::min(m, kStartEdges);
      for (int j = 0; j < take; ++j) active.push_back(edges.col(i * m + j * m / take));
    }
  }
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    Eigen::Vector3d d;
    double t = 0.0;
    if (!SolveActive(active, &d, &t)) return result;  // round-off: make no claim
    result.passes = pass + 1;
    if (t <= kCertificate || d.norm() == 0.0) return result;  // a subset already spans
    d.normalize();
    const Eigen::RowVectorXd dots = d.transpose() * edges;
    const double worst = dots.minCoeff();
    if (worst > kCertificate) {
      result.one_sided = true;
      result.direction = d;
      result.margin = worst;
      // The true circular cone of half-angle atan(mu) around -n lies in the half-space too when
      // d . (-n) > sin(atan(mu)) for every point.
      // Tried with the LP's d and with the mean inward normal (the best direction for a
      // symmetric cap); either certifies.
      const double sin_half_angle = mu / std::sqrt(1.0 + mu * mu);
      const Eigen::Vector3d mean = -normals.rowwise().sum();
      for (const Eigen::Vector3d& c : {d, mean.norm() > 0 ? Eigen::Vector3d(mean.normalized()) : d}) {
        if ((-(c.transpose() * normals)).minCoeff() > sin_half_angle + kCertificate) {
          result.coulomb_one_sided = true;
        }
      }
      return result;
    }
    // Add the most violated edges (smallest u . d), a few per pass.
    std::vector<Eigen::Index> order;
    for (Eigen::Index k = 0; k < dots.size(); ++k) {
      if (dots(k) <= kCertificate) order.push_back(k);
    }
    const size_t take = std::min<size_t>(kAddedPerPass, order.size());
    std::partial_sort(order.begin(), order.begin() + take, order.end(),
                      [&](Eigen::Index x, Eigen::Index y) { return dots(x) < dots(y); });
    for (size_t i = 0; i < take; ++i) active.push_back(edges.col(order[i]));
  }
  return result;
}

}  // namespace fcgrasp
