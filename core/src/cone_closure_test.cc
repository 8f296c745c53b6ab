#include "fcgrasp/cone_closure_test.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fcgrasp/lp_closure_test.h"
#include "fcgrasp/tolerances.h"
#include "simplex.h"

namespace fcgrasp {
namespace {

// h . g for two 6-vectors stored contiguously (the hot loop; Eigen's dot of two maps is the
// same code, this keeps the data pointers plain).
inline double Dot6(const double* h, const double* g) {
  return h[0] * g[0] + h[1] * g[1] + h[2] * g[2] + h[3] * g[3] + h[4] * g[4] + h[5] * g[5];
}

// The rays of the double description: unit vectors h' (B^-1 coordinates) and, per ray, the set
// of processed generators it is orthogonal to (bit j for generator j; at most 64 generators).
struct Rays {
  std::vector<Wrench> h;
  std::vector<std::uint64_t> zero;

  int size() const { return static_cast<int>(h.size()); }
  void Add(const Wrench& ray, std::uint64_t zero_set) {
    h.push_back(ray);
    zero.push_back(zero_set);
  }
  void Clear() {
    h.clear();
    zero.clear();
  }
  void Reserve(int rays) {
    h.reserve(rays);
    zero.reserve(rays);
  }
};

// The matrix game v = max over the simplex of l of min_f (d l)_f for a count x m matrix d with
// entries in [-1, 1], solved as its dual  min w  s.t. (d + 1)^T y + s = w 1, 1^T y = 1,
// y, s, w >= 0  (then v = w - 1) by a dense tableau simplex with Bland's rule, m + 1 rows
// whatever the count. It starts from a feasible basis, so it needs no phase 1 (a phase 1 on this
// degenerate system wandered for thousands of steps): y = e_f0 for the facet whose largest entry
// is smallest, w that entry + 1, every slack but the one of that entry's column.
// Returns false when the step cap was hit or round-off left no usable y. Otherwise `upper` = max_j (d^T y)_j for the final,
// feasible y: a certified upper bound on v; `weights` = the simplex multipliers of the first m
// rows, the primal's l (uncertified: the caller checks what they give).
bool SolveGame(const Eigen::MatrixXd& d, Eigen::VectorXd* weights, double* upper) {
  const int count = static_cast<int>(d.rows());
  const int m = static_cast<int>(d.cols());
  // Columns: y (count), w, slacks (m), right-hand side. Rows: the m game rows, 1^T y = 1, then
  // the objective (reduced costs of "maximise -w").
  const int w_col = count, slack = count + 1, rhs = count + 1 + m;
  internal::Tableau t = internal::Tableau::Zero(m + 2, rhs + 1);
  t.topLeftCorner(m, count) = d.transpose().array() + 1.0;
  t.block(0, w_col, m, 1).setConstant(-1.0);
  t.block(0, slack, m, m).setIdentity();
  t.block(m, 0, 1, count).setOnes();
  t(m, rhs) = 1.0;
  t(m + 1, w_col) = 1.0;  // z_j - c_j with c_w = -1
  std::vector<int> basis(m + 1);
  for (int j = 0; j < m; ++j) basis[j] = slack + j;
  auto pivot = [&](int row, int col) { internal::PivotTableau(&t, row, col, &basis); };
  Eigen::Index f0 = 0, j_star = 0;
  d.rowwise().maxCoeff().minCoeff(&f0);
  d.row(f0).maxCoeff(&j_star);
  pivot(m, static_cast<int>(f0));
  pivot(static_cast<int>(j_star), w_col);
  bool optimal = false;
  for (int step = 0; step < 50 * (m + 1 + rhs) && !optimal; ++step) {
    int enter = -1;
    for (int j = 0; j < rhs && enter < 0; ++j) {
      if (t(m + 1, j) < -kSimplexPivot) enter = j;
    }
    if (enter < 0) {
      optimal = true;
      break;
    }
    const int leave = internal::BlandLeavingRow(t, m + 1, enter, rhs, basis);
    if (leave < 0) return false;  // unbounded: impossible, w >= 0 bounds it
    pivot(leave, enter);
  }
  if (!optimal) return false;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(count);
  for (int i = 0; i <= m; ++i) {
    if (basis[i] < count) y(basis[i]) = std::max(0.0, t(i, rhs));
  }
  if (!(y.sum() > 0.0)) return false;
  y /= y.sum();
  *upper = (d.transpose() * y).maxCoeff();
  *weights = t.block(m + 1, slack, 1, m).transpose().cwiseMax(0.0);
  const double total = weights->sum();
  if (total > 0.0) *weights /= total;
  return true;
}

}  // namespace

ConeClosureTest::ConeClosureTest(const WrenchMatrix& w, const std::array<int, 6>& basis_columns) {
  Build(w, basis_columns);
}

ConeClosureTest::ConeClosureTest(const WrenchMatrix& w) {
  std::array<int, 6> columns{{0, 1, 2, 3, 4, 5}};
  if (w.cols() >= 6 && w.allFinite()) {
    Eigen::ColPivHouseholderQR<WrenchMatrix> qr(w);
    qr.setThreshold(kRankRelative);
    if (qr.rank() < 6) return;
    for (int i = 0; i < 6; ++i) columns[i] = static_cast<int>(qr.colsPermutation().indices()(i));
  }
  Build(w, columns);
}

void ConeClosureTest::Build(const WrenchMatrix& w, const std::array<int, 6>& basis_columns) {
  const int k = static_cast<int>(w.cols());
  if (k < 6 || !w.allFinite()) return;
  std::array<int, 6> cols = basis_columns;
  Matrix6d b;
  bool usable = true;
  for (int i = 0; i < 6; ++i) {
    usable = usable && cols[i] >= 0 && cols[i] < k;
    if (usable) b.col(i) = w.col(cols[i]);
  }
  Eigen::FullPivLU<Matrix6d> lu;
  if (usable) {
    lu.compute(b);
    lu.setThreshold(kRankRelative);
    usable = lu.rank() == 6;
  }
  if (!usable) {
    // The given columns are no basis: W may still have rank 6 elsewhere.
    Eigen::ColPivHouseholderQR<WrenchMatrix> qr(w);
    qr.setThreshold(kRankRelative);
    if (qr.rank() < 6) return;
    for (int i = 0; i < 6; ++i) {
      cols[i] = static_cast<int>(qr.colsPermutation().indices()(i));
      b.col(i) = w.col(cols[i]);
    }
    lu.compute(b);
  }
  full_rank_ = true;
  first_ = w;

  // Generators in basis coordinates, normalised: the basis ones are the unit vectors. B is
  // well conditioned (the planner's has eq. 4 quality >= kMinBasisQuality), so its explicit
  // inverse serves both ways; round-off in it moves facets by far less than kConeAcceptMargin.
  const Matrix6d inverse = lu.inverse();
  WrenchMatrix g = inverse * w;
  std::vector<char> pending(k, 1);
  for (int i = 0; i < 6; ++i) pending[cols[i]] = 0;
  for (int j = 0; j < k; ++j) {
    const double norm = g.col(j).norm();
    if (norm > 0.0) {
      g.col(j) /= norm;
    } else {
      pending[j] = 0;  // a zero wrench adds nothing to the cone
    }
  }

  if (k > kMaxGenerators) {  // beyond one 64-bit zero set: decide by the LP
    overflow_ = true;
    return;
  }
  // Polar cone of cone(B): its extreme rays are the unit vectors, e_i orthogonal to every basis
  // generator but the ith.
  Rays rays, next;
  rays.Reserve(64);
  next.Reserve(64);
  for (int i = 0; i < 6; ++i) {
    std::uint64_t z = 0;
    for (int other = 0; other < 6; ++other) {
      if (other != i) z |= std::uint64_t{1} << cols[other];
    }
    rays.Add(Wrench::Unit(i), z);
  }

  std::vector<double> side;
  std::vector<int> positive, negative;
  side.reserve(64);
  positive.reserve(64);
  negative.reserve(64);
  for (int j = 0; j < k; ++j) {
    if (!pending[j]) continue;
    const int count = rays.size();
    side.resize(count);
    positive.clear();
    negative.clear();
    const std::uint64_t bit = std::uint64_t{1} << j;
    for (int r = 0; r < count; ++r) {
      side[r] = g.col(j).dot(rays.h[r]);
      if (side[r] > kConeFacetTolerance) {
        positive.push_back(r);
      } else if (side[r] < -kConeFacetTolerance) {
        negative.push_back(r);
      } else {
        rays.zero[r] |= bit;  // on the new hyperplane: kept
      }
    }
    if (negative.empty()) continue;

    // New rays: one per adjacent pair (positive, negative), on the hyperplane g_j . h = 0. Two
    // rays are adjacent when no third ray is orthogonal to every generator both are.
    next.Clear();
    for (int r = 0; r < count; ++r) {
      if (side[r] >= -kConeFacetTolerance) next.Add(rays.h[r], rays.zero[r]);
    }
    for (int p : positive) {
      for (int q : negative) {
        const std::uint64_t common = rays.zero[p] & rays.zero[q];
        // A ridge of the polar cone in R^6 lies on at least 4 generators.
        if (__builtin_popcountll(common) < 4) continue;
        bool adjacent = true;
        for (int r = 0; r < count && adjacent; ++r) {
          adjacent = r == p || r == q || (rays.zero[r] & common) != common;
        }
        if (!adjacent) continue;
        next.Add((side[p] * rays.h[q] - side[q] * rays.h[p]).normalized(), common | bit);
        if (next.size() > kMaxFacets) {
          overflow_ = true;
          return;
        }
      }
    }
    std::swap(rays, next);
  }

  // Back to wrench coordinates: g' = B^-1 w and h' . g' >= 0 give h = B^-T h'.
  normals_.resize(6, rays.size());
  for (int r = 0; r < rays.size(); ++r) normals_.col(r) = (inverse.transpose() * rays.h[r]).normalized();
}

bool ConeClosureTest::Accepts(const Wrench& unit_gamma) const {
  if (!full_rank_) return false;
  if (overflow_) return LpFallback(unit_gamma).force_closure;
  const int count = static_cast<int>(normals_.cols());
  const double* h = normals_.data();
  const double* g = unit_gamma.data();
  if (count == 0) return unit_gamma.allFinite() && unit_gamma.squaredNorm() > 0.0;
  // -gamma strictly inside facet f: h_f . (-gamma) > kConeAcceptMargin (written so that a NaN
  // rejects).
  const int start = first_facet_ < count ? first_facet_ : 0;
  if (!(Dot6(h + 6 * start, g) < -kConeAcceptMargin)) return false;
  for (int f = 0; f < count; ++f) {
    if (f != start && !(Dot6(h + 6 * f, g) < -kConeAcceptMargin)) {
      first_facet_ = f;
      return false;
    }
  }
  return unit_gamma.allFinite();  // an infinity can pass every facet; checked on acceptance only
}

ConeTestResult ConeClosureTest::TestForce(const Wrench& gamma) const {
  ConeTestResult r;
  if (!full_rank_) return r;
  const double norm = gamma.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return r;
  if (overflow_) return LpFallback(gamma);
  if (normals_.cols() == 0) {  // cone(W) = R^6: any wrench completes (the first contacts close)
    r.force_closure = true;
    r.margin = 1.0;
    return r;
  }
  r.margin = (-(normals_.transpose() * gamma)).minCoeff() / norm;
  r.force_closure = r.margin > kConeAcceptMargin;
  return r;
}

ConeTestResult ConeClosureTest::TestCone(const WrenchMatrix& edges) const {
  ConeTestResult r;
  const int m = static_cast<int>(edges.cols());
  if (!full_rank_ || m == 0 || !edges.allFinite()) return r;
  if (overflow_) return LpFallback(edges);
  const int count = static_cast<int>(normals_.cols());
  if (count == 0) {
    r.force_closure = true;
    r.margin = 1.0;
    return r;
  }
  // Unit edges; depth_fj = h_f . (-e_j). Scratch members: no allocation per candidate.
  WrenchMatrix& unit = unit_;
  unit.resize(6, m);
  for (int j = 0; j < m; ++j) {
    const double norm = edges.col(j).norm();
    if (!(norm > 0.0)) return r;
    unit.col(j) = edges.col(j) / norm;
  }
  Eigen::MatrixXd& depth = depth_;
  depth.resize(count, m);
  depth.noalias() = -(normals_.transpose() * unit);
  // A facet that every edge is on the wrong side of (or on) rejects every force of the cone.
  if ((depth.rowwise().maxCoeff().array() <= 0.0).any()) {
    r.margin = depth.rowwise().maxCoeff().minCoeff();
    return r;
  }
  // An edge or the axis inside: accept with the best of their margins.
  auto margin_of = [&](const Wrench& g) {
    return (-(normals_.transpose() * g)).minCoeff() / g.norm();
  };
  double best = -1.0;
  for (int j = 0; j < m; ++j) best = std::max(best, depth.col(j).minCoeff());
  const Wrench axis = unit.rowwise().mean();
  if (axis.norm() > 0.0) best = std::max(best, margin_of(axis));
  // A few more convex weights before the LP: for m = 3 the points of the simplex with
  // denominator 4, otherwise the midpoints of edge pairs. min_f (depth l)_f bounds the
  // normalised margin of the force unit * l from below (|unit * l| <= 1), so a positive value
  // is an acceptance as good as the LP's. This halves the LPs on the sphere.
  if (best <= kConeAcceptMargin) {
    Eigen::VectorXd l = Eigen::VectorXd::Zero(m), winner;
    auto try_weights = [&](const Eigen::VectorXd& weights) {
      if ((depth * weights).minCoeff() > kConeAcceptMargin) winner = weights;
    };
    if (m == 3) {
      for (int i = 0; i <= 4 && winner.size() == 0; ++i) {
        for (int j = 0; i + j <= 4 && winner.size() == 0; ++j) {
          l << 0.25 * i, 0.25 * j, 0.25 * (4 - i - j);
          try_weights(l);
        }
      }
    } else {
      for (int i = 0; i < m && winner.size() == 0; ++i) {
        for (int j = i + 1; j < m && winner.size() == 0; ++j) {
          l.setZero();
          l(i) = l(j) = 0.5;
          try_weights(l);
        }
      }
    }
    // The margin reported is that of the winning force, normalised like the others.
    if (winner.size() > 0) best = std::max(best, margin_of(unit * winner));
  }
  if (best > kConeAcceptMargin) {
    r.force_closure = true;
    r.margin = best;
    return r;
  }
  // The tiny LP: the value of the matrix game max over the simplex of l of min_f (depth l)_f.
  ++games_;
  r.margin = best;
  Eigen::VectorXd weights;
  double upper = 0.0;
  if (SolveGame(depth, &weights, &upper)) {
    // A convex combination of facets that no edge is strictly inside: no force of the cone
    // completes W (with these facets).
    if (upper <= kConeAcceptMargin) return r;
    // Otherwise certify an acceptance directly, on the force the weights give.
    const Wrench g = unit * weights;
    if (g.norm() > 0.0) {
      r.margin = std::max(best, margin_of(g));
      if (r.margin > kConeAcceptMargin) {
        r.force_closure = true;
        return r;
      }
    }
  }
  // Round-off left the game undecided (never seen on the test objects): the complete LP.
  ++lp_fallbacks_;
  return LpFallback(edges);
}

ConeTestResult ConeClosureTest::LpFallback(const WrenchMatrix& extra) const {
  WrenchMatrix all(6, first_.cols() + extra.cols());
  all << first_, extra;
  const ClosureVerdict lp = LpClosureTest(all, true);
  ConeTestResult r;
  r.force_closure = lp.force_closure;
  r.margin = lp.margin;
  return r;
}

}  // namespace fcgrasp
