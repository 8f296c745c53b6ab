// The only translation unit that includes CGAL (compile cost: see ROS1_ON_DEBIAN.md).
#include "fcgrasp/exact_checker.h"

#include <CGAL/Epick_d.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <CGAL/Triangulation.h>
#include <gmpxx.h>

#include <Eigen/QR>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcgrasp {
namespace {

using Kernel = CGAL::Epick_d<CGAL::Dimension_tag<6>>;
using Triangulation = CGAL::Triangulation<Kernel>;
using Program = CGAL::Quadratic_program<double>;

// A facet plane from double-precision QR is trusted when the smallest |R_ii| of its difference
// matrix is at least this fraction of the largest (relative): its distance is then accurate to
// about 1e-16 / 1e-4 = 1e-12 relative. Thinner (sliver) facets are computed exactly.
constexpr double kConditioned = 1e-4;

// Up to this many wrenches the verdict comes from the hull (m = 3, n = 4: 0.2 ms against 0.8 ms
// by the LP); above it, when epsilon is not wanted, from the exact LP.
constexpr int kHullVerdictMaxWrenches = 16;

// Rank of a rows x cols rational matrix (row-major) by Gauss-Jordan elimination in place: `a` is
// left in reduced row echelon form and `pivots` lists its pivot columns, so a caller can read
// off the null space.
int RationalRank(std::vector<mpq_class>* a, int rows, int cols, std::vector<int>* pivots) {
  auto at = [&](int r, int c) -> mpq_class& { return (*a)[r * cols + c]; };
  int rank = 0;
  pivots->clear();
  for (int c = 0; c < cols && rank < rows; ++c) {
    int p = rank;
    while (p < rows && sgn(at(p, c)) == 0) ++p;
    if (p == rows) continue;
    if (p != rank)
      for (int k = 0; k < cols; ++k) std::swap(at(p, k), at(rank, k));
    const mpq_class inv = 1 / at(rank, c);
    for (int k = c; k < cols; ++k) at(rank, k) *= inv;
    for (int r = 0; r < rows; ++r) {
      if (r == rank || sgn(at(r, c)) == 0) continue;
      const mpq_class f = at(r, c);
      for (int k = c; k < cols; ++k) at(r, k) -= f * at(rank, k);
    }
    pivots->push_back(c);
    ++rank;
  }
  return rank;
}

int ExactRank(const WrenchMatrix& w) {
  const int cols = static_cast<int>(w.cols());
  std::vector<mpq_class> a(6 * cols);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < cols; ++c) a[r * cols + c] = w(r, c);
  std::vector<int> pivots;
  return RationalRank(&a, 6, cols, &pivots);
}

// Exact optimum of  max t  s.t.  sum_j l_j w_j = 0, sum_j l_j = 1, l_j - t >= 0, l, t >= 0.
// Every coefficient is an input double or +-1, so the program is exactly the question asked.
// Returns false when infeasible; `t` receives the optimum.
bool ExactMargin(const WrenchMatrix& w, CGAL::Quotient<CGAL::Gmpzf>* t) {
  const int k = static_cast<int>(w.cols());
  Program lp(CGAL::EQUAL, true, 0.0, false, 0.0);
  for (int j = 0; j < k; ++j) {
    for (int r = 0; r < 6; ++r) lp.set_a(j, r, w(r, j));
    lp.set_a(j, 6, 1.0);
    lp.set_a(j, 7 + j, 1.0);
    lp.set_a(k, 7 + j, -1.0);
    lp.set_r(7 + j, CGAL::LARGER);
    lp.set_b(7 + j, 0.0);
  }
  for (int r = 0; r < 6; ++r) lp.set_b(r, 0.0);
  lp.set_b(6, 1.0);
  lp.set_c(k, -1.0);  // minimise -t
  const auto solution = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  if (solution.is_infeasible()) return false;
  *t = -solution.objective_value();
  return true;
}

// Squared distance from the origin to the hyperplane through six points, in exact rationals:
// the plane's normal is the null space of the 5 x 6 matrix of differences.
mpq_class ExactSquaredDistance(const std::array<const Kernel::Point_d*, 6>& v) {
  std::vector<mpq_class> d(5 * 6);
  std::array<mpq_class, 6> v0;
  for (int r = 0; r < 6; ++r) v0[r] = (*v[0])[r];
  for (int i = 1; i < 6; ++i)
    for (int r = 0; r < 6; ++r) d[(i - 1) * 6 + r] = mpq_class((*v[i])[r]) - v0[r];
  std::vector<int> pivots;
  if (RationalRank(&d, 5, 6, &pivots) != 5) return 0;  // cannot happen for a hull facet
  int free_column = 0;
  for (int c = 0, p = 0; c < 6; ++c) {
    if (p < 5 && pivots[p] == c) {
      ++p;
    } else {
      free_column = c;
    }
  }
  std::array<mpq_class, 6> a;
  a[free_column] = 1;
  for (int r = 0; r < 5; ++r) a[pivots[r]] = -d[r * 6 + free_column];
  mpq_class b = 0, norm2 = 0;
  for (int r = 0; r < 6; ++r) {
    b += a[r] * v0[r];
    norm2 += a[r] * a[r];
  }
  return b * b / norm2;
}

// Distance from the origin to the hyperplane through six points in double precision, from a
// Householder QR of the differences; `conditioned` is false for sliver facets, whose plane
// double precision cannot be trusted with.
double DoubleDistance(const std::array<const Kernel::Point_d*, 6>& v, bool* conditioned) {
  Eigen::Matrix<double, 6, 5> d;
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < 6; ++i)
    for (int r = 0; r < 6; ++r) mean(r) += (*v[i])[r] / 6.0;
  for (int i = 1; i < 6; ++i)
    for (int r = 0; r < 6; ++r) d(r, i - 1) = (*v[i])[r] - (*v[0])[r];
  const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 6, 5>> qr(d);
  const auto diag = qr.matrixR().diagonal().cwiseAbs();
  *conditioned = diag.minCoeff() > kConditioned * diag.maxCoeff();
  const Eigen::Matrix<double, 6, 6> q = qr.householderQ();
  return std::abs(q.col(5).dot(mean));
}

struct HullQuality {
  int dimension = 0;  // affine dimension of the wrenches
  bool origin_inside = false;
  double epsilon = 0.0;
  int facets = 0;
};

// The hull from CGAL's triangulation (exact predicates): each infinite cell holds one hull facet,
// and the vertex of its finite neighbour opposite that facet lies strictly inside. The origin is
// inside the hull exactly when, for every facet, it lies on that vertex's side (Orientation_d,
// exact). Epsilon is the smallest origin-facet distance: computed in double where the facet is
// well conditioned, in exact rationals for slivers and for the facets that come within a
// relative 1e-6 of the smallest, so the reported value is the exact minimum, rounded.
HullQuality ExactHull(const WrenchMatrix& w, bool distances) {
  const int k = static_cast<int>(w.cols());
  std::vector<Kernel::Point_d> points;
  points.reserve(k);
  for (int j = 0; j < k; ++j) points.emplace_back(w.col(j).data(), w.col(j).data() + 6);
  Triangulation triangulation(6);
  triangulation.insert(points.begin(), points.end());
  HullQuality out;
  out.dimension = triangulation.current_dimension();
  if (out.dimension < 6) return out;

  const auto orientation = triangulation.geom_traits().orientation_d_object();
  const Kernel::Point_d origin(6, CGAL::ORIGIN);
  struct Facet {
    std::array<const Kernel::Point_d*, 6> v;
    double distance;
  };
  std::vector<Facet> facets;
  double smallest = std::numeric_limits<double>::infinity();
  for (auto cell = triangulation.full_cells_begin(); cell != triangulation.full_cells_end();
       ++cell) {
    if (!triangulation.is_infinite(cell)) continue;
    Facet f;
    std::array<Kernel::Point_d, 7> with;
    int n = 0, infinite_index = 0;
    for (int i = 0; i <= 6; ++i) {
      const auto vertex = cell->vertex(i);
      if (triangulation.is_infinite(vertex)) {
        infinite_index = i;
        continue;
      }
      f.v[n] = &vertex->point();
      with[n++] = vertex->point();
    }
    const auto inner = cell->neighbor(infinite_index);
    with[6] = inner->vertex(cell->mirror_index(infinite_index))->point();
    const CGAL::Orientation inside = orientation(with.begin(), with.end());
    with[6] = origin;
    if (orientation(with.begin(), with.end()) != inside) return out;  // origin on or beyond
    if (!distances) {
      facets.push_back(f);
      continue;
    }
    bool conditioned = false;
    f.distance = DoubleDistance(f.v, &conditioned);
    if (!conditioned) f.distance = std::sqrt(ExactSquaredDistance(f.v).get_d());
    smallest = std::min(smallest, f.distance);
    facets.push_back(f);
  }
  out.facets = static_cast<int>(facets.size());
  out.origin_inside = !facets.empty();
  if (!distances) return out;
  bool exact_first = true;
  mpq_class best;
  for (const Facet& f : facets) {
    if (f.distance > smallest * (1.0 + 1e-6)) continue;
    const mpq_class d2 = ExactSquaredDistance(f.v);
    if (exact_first || d2 < best) best = d2;
    exact_first = false;
  }
  if (out.origin_inside) out.epsilon = std::sqrt(best.get_d());
  return out;
}

}  // namespace

ExactCheckResult ExactClosureChecker::Check(const WrenchMatrix& wrenches) const {
  ExactCheckResult result;
  const int k = static_cast<int>(wrenches.cols());
  if (!wrenches.allFinite()) {
    result.degeneracy = "non-finite wrench entry";
    return result;
  }
  if (options_.compute_epsilon && k > kMaxHullWrenches) {
    throw std::invalid_argument("epsilon needs the 6D hull of " + std::to_string(k) +
                                " wrenches, more than the " + std::to_string(kMaxHullWrenches) +
                                " accepted: use fewer fingers or cone edges");
  }
  if (k < 7) {
    result.rank = k > 0 ? ExactRank(wrenches) : 0;
    result.degeneracy = std::to_string(k) + " wrenches, fewer than 7";
    return result;
  }
  // Without epsilon, large sets are decided faster by the exact LP than by the hull: the
  // coplanar edges of fine cones make the triangulation's predicates fall back to exact
  // arithmetic again and again (measured at m = 8, n = 4: 17 ms by the hull, 5 ms by the LP).
  const bool by_lp = !options_.compute_epsilon && k > kHullVerdictMaxWrenches;
  CGAL::Quotient<CGAL::Gmpzf> t;
  bool feasible = false;
  if (by_lp || options_.compute_lp_margin) {
    feasible = ExactMargin(wrenches, &t);
    if (feasible) result.lp_margin = CGAL::to_double(t);
  }
  if (by_lp) {
    result.rank = ExactRank(wrenches);
    if (result.rank < 6) {
      result.degeneracy = "rank " + std::to_string(result.rank) + " < 6";
      result.lp_margin = 0.0;
      return result;
    }
    result.force_closure = feasible && CGAL::is_positive(t);
    return result;
  }
  const HullQuality hull = ExactHull(wrenches, options_.compute_epsilon);
  // A 6-dimensional hull has rank 6; only a flatter one needs the (costlier) exact rank.
  result.rank = hull.dimension == 6 ? 6 : ExactRank(wrenches);
  if (result.rank < 6) {
    result.degeneracy = "rank " + std::to_string(result.rank) + " < 6";
    result.lp_margin = 0.0;
    return result;
  }
  result.force_closure = hull.origin_inside;
  if (options_.compute_epsilon) {
    result.facets = hull.facets;
    result.epsilon = hull.epsilon;
  }
  return result;
}

}  // namespace fcgrasp
