#include "fcgrasp/filtered_checker.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "fcgrasp/tolerances.h"

namespace fcgrasp {
namespace {

// Lifted points and facet normals in R^7, padded with a zero to 8 for aligned vector code.
using Vector7d = Eigen::Matrix<double, 8, 1>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;
// One 64-bit zero set per facet: the filter takes up to 64 wrenches (on the stack).
constexpr int kMaxFilterWrenches = 64;
using Lifted = Vector7d[kMaxFilterWrenches];

// Bits set in z: the portable SWAR count (the default x86-64 target has no popcnt instruction,
// and Count became a library call that took a tenth of the time).
inline int Count(std::uint64_t z) {
  z = z - ((z >> 1) & 0x5555555555555555ULL);
  z = (z & 0x3333333333333333ULL) + ((z >> 2) & 0x3333333333333333ULL);
  z = (z + (z >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return static_cast<int>((z * 0x0101010101010101ULL) >> 56);
}
// More facets than this (12 wrenches have at most 112, the upper bound theorem) go exact.
constexpr int kMaxFilterFacets = 4096;
// A side value this close to 0 (relative) is a point on the facet's hyperplane: structural
// coincidences compute to about 1e-16 here, and any side value between this and kFilterMargin
// sends the set to the exact checker.
constexpr double kFilterZero = 1e-13;
// A final facet must hold its own points to this (relative; their sides are about 1e-16).
constexpr double kFacetResidual = 1e-11;

// Gram-Schmidt with column pivoting on r[0..k), the columns (scaled to unit length) overwritten
// by their residuals: picks `count` of them, the most independent first, into `cols` and the bits
// of `used`. False when a pick's residual norm is not above `min_norm` (rank < count).
template <typename Vector>
bool PivotedGramSchmidt(Vector* r, int k, int count, double min_norm, int* cols,
                        std::uint64_t* used) {
  *used = 0;
  for (int i = 0; i < count; ++i) {
    int best = -1;
    double best_norm = min_norm * min_norm;
    for (int j = 0; j < k; ++j) {
      if (*used >> j & 1) continue;
      const double norm = r[j].squaredNorm();
      if (norm > best_norm) {
        best_norm = norm;
        best = j;
      }
    }
    if (best < 0) return false;
    cols[i] = best;
    *used |= std::uint64_t{1} << best;
    const Vector q = r[best] / std::sqrt(best_norm);
    for (int j = 0; j < k; ++j) {
      if (!(*used >> j & 1)) r[j] -= q.dot(r[j]) * q;
    }
  }
  return true;
}

struct Rays {
  std::vector<Vector7d, Eigen::aligned_allocator<Vector7d>> h;  // unit facet normals (a; b)
  std::vector<std::uint64_t> zero;  // the lifted points each facet holds
  void Clear() {
    h.clear();
    zero.clear();
  }
  void Add(const Vector7d& normal, std::uint64_t z) {
    h.push_back(normal);
    zero.push_back(z);
  }
  int size() const { return static_cast<int>(zero.size()); }
};

// Facets of conv(W) by the double description method on the lifted points x_j = (w_j; 1) / |.|:
// the cone over them has the facets of conv(W) as its facets, and those are the extreme rays h
// of its polar {h : h . x_j >= 0}. Returns false when some decision is within kFilterMargin.
bool FilteredHull(const WrenchMatrix& w, Rays* rays, Rays* next, std::vector<double>* side,
                  std::vector<int>* negative) {
  const int k = static_cast<int>(w.cols());
  Lifted x, residual;
  for (int j = 0; j < k; ++j) {
    x[j] << w.col(j), 1.0, 0.0;
    x[j].normalize();
    residual[j] = x[j];
  }

  // Start from 7 generators chosen by Gram-Schmidt with column pivoting (the most independent
  // first): the polar of their cone has the rows of the inverse as its extreme rays (row i is
  // orthogonal to every generator but i).
  std::uint64_t basis_bits = 0;
  int cols[7];
  if (!PivotedGramSchmidt(residual, k, 7, 0.0, cols, &basis_bits)) return false;  // rank < 7
  Matrix7d b;
  for (int i = 0; i < 7; ++i) b.col(i) = x[cols[i]].head<7>();
  const Eigen::PartialPivLU<Matrix7d> lu(b);
  const Matrix7d inverse = lu.inverse();
  const double condition =
      b.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff();
  if (!(condition <= kFilterConditioning)) return false;  // also NaN: rank < 7
  rays->Clear();
  for (int i = 0; i < 7; ++i) {
    Vector7d h;
    h << inverse.row(i).transpose(), 0.0;
    rays->Add(h.normalized(), basis_bits & ~(std::uint64_t{1} << cols[i]));
  }

  for (int j = 0; j < k; ++j) {
    const std::uint64_t bit = std::uint64_t{1} << j;
    if (basis_bits & bit) continue;
    const int count = rays->size();
    side->resize(count);
    bool any_negative = false;
    for (int r = 0; r < count; ++r) {
      double s = rays->h[r].dot(x[j]);
      if (std::abs(s) <= kFilterZero) {
        // On the facet's hyperplane to round-off: a structural coincidence (contacts with the
        // same normal, the edges of one contact), as an exact computation would find it.
        s = 0.0;
        rays->zero[r] |= bit;
      } else if (!(std::abs(s) > kFilterMargin)) {
        return false;  // neither on the hyperplane nor clear of it: let exact arithmetic decide
      }
      (*side)[r] = s;
      any_negative = any_negative || s < 0;
    }
    if (!any_negative) continue;  // x_j is inside the hull so far (or on it), and stays so
    next->Clear();
    negative->clear();
    for (int r = 0; r < count; ++r) {
      if ((*side)[r] >= 0) {
        next->Add(rays->h[r], rays->zero[r]);
      } else {
        negative->push_back(r);
      }
    }
    for (int p = 0; p < count; ++p) {
      if (!((*side)[p] > 0)) continue;
      const std::uint64_t zp = rays->zero[p];
      const bool p_simple = Count(zp) == 6;
      for (const int q : *negative) {
        const std::uint64_t common = zp & rays->zero[q];
        // A 2-face of the polar cone in R^7 lies on at least 5 generators. For p on exactly 6,
        // that is: at most one of p's generators is missing from q's (no bit count needed).
        const std::uint64_t missing = zp & ~rays->zero[q];
        if (p_simple ? (missing & (missing - 1)) != 0 : Count(common) < 5) continue;
        const int shared = p_simple ? 6 - (missing != 0) : Count(common);
        if (!(shared == 5 && (p_simple || Count(rays->zero[q]) == 6))) {
          // A ray on exactly 6 generators (they are independent: it is extreme) shares with the
          // other 5 independent ones, which cut a 2-face whose only extreme rays the two are.
          // Without such a ray, the combinatorial test: adjacent when no third ray lies on
          // every generator both lie on.
          bool adjacent = true;
          for (int r = 0; r < count && adjacent; ++r) {
            adjacent = r == p || r == q || (rays->zero[r] & common) != common;
          }
          if (!adjacent) continue;
        }
        const double sp = (*side)[p];
        const double sq = (*side)[q];
        const Vector7d h = sp * rays->h[q] - sq * rays->h[p];
        const double norm = h.norm();
        // Cancellation between two nearly parallel rays would leave the new one inexact.
        if (!(norm > 1e-6 * (sp - sq))) return false;
        next->Add(h / norm, common | bit);
        if (next->size() > kMaxFilterFacets) return false;
      }
    }
    std::swap(*rays, *next);
  }

  // Each facet must still hold its own points: a new ray is a combination of two older ones,
  // and their round-off adds up over the steps. The other points need no second look: each one
  // is on the inner side of both rays a new one combines, by more than kFilterMargin, and so of
  // the combination.
  for (int r = 0; r < rays->size(); ++r) {
    std::uint64_t z = rays->zero[r];
    if (Count(z) < 6) return false;
    for (; z; z &= z - 1) {
      const int j = __builtin_ctzll(z);
      if (!(std::abs(rays->h[r].dot(x[j])) <= kFacetResidual)) return false;
    }
  }
  return true;
}

// Not force closure, certified: a direction d with d . w_j > kFilterMargin |d| |w_j| for every
// wrench puts them all in one open half-space. Found by a few relaxation steps from the mean
// wrench (each moves d just past the worst wrench's hyperplane), 12 dot products each for
// m = 3, n = 4; they certify about two thirds of the random sets that do not close, before the
// hull is enumerated at all.
bool OneSided(const WrenchMatrix& w) {
  constexpr int kSteps = 10;
  const int k = static_cast<int>(w.cols());
  Wrench d = Wrench::Zero();
  double norms[kMaxFilterWrenches];
  for (int j = 0; j < k; ++j) {
    norms[j] = w.col(j).norm();
    if (!(norms[j] > 0)) return false;
    d += w.col(j) / norms[j];
  }
  for (int step = 0; step <= kSteps; ++step) {
    const double d_norm = d.norm();
    if (!(d_norm > 0)) return false;
    int worst = -1;
    double worst_side = std::numeric_limits<double>::infinity();
    for (int j = 0; j < k; ++j) {
      const double side = d.dot(w.col(j)) / (d_norm * norms[j]);
      if (side < worst_side) {
        worst_side = side;
        worst = j;
      }
    }
    if (worst_side > kFilterMargin) return true;
    const Wrench u = w.col(worst) / norms[worst];
    d += (1e-3 - worst_side) * d_norm * u;
  }
  return false;
}

// Rank 6, certified: pivoted Gram-Schmidt finds 6 wrenches whose residuals all keep more than
// 1e-6 of their length (a perturbation of 1e-9, kFilterMargin, leaves them independent).
bool FullRank(const WrenchMatrix& w) {
  const int k = static_cast<int>(w.cols());
  Wrench r[kMaxFilterWrenches];
  for (int j = 0; j < k; ++j) r[j] = w.col(j) / w.col(j).norm();
  int cols[6];
  std::uint64_t used = 0;
  return PivotedGramSchmidt(r, k, 6, 1e-6, cols, &used);
}

}  // namespace

ExactCheckResult FilteredClosureChecker::Check(const WrenchMatrix& wrenches,
                                               FilteredCheckStats* stats) const {
  const int k = static_cast<int>(wrenches.cols());
  if (k >= 7 && k <= kMaxFilterWrenches && !options_.compute_lp_margin && wrenches.allFinite()) {
    if (OneSided(wrenches) && FullRank(wrenches)) {
      if (stats) ++stats->filtered;
      ExactCheckResult result;
      result.rank = 6;
      return result;  // not force closure, epsilon 0
    }
    thread_local Rays rays, next;
    thread_local std::vector<double> side;
    thread_local std::vector<int> negative;
    if (FilteredHull(wrenches, &rays, &next, &side, &negative)) {
      // The origin (0; 1) lies on the inner side of facet (a; b) when b > 0, at distance
      // b / |a| from it.
      // One facet with the origin clearly outside decides "not force closure"; "force closure"
      // needs the origin clearly inside every facet.
      bool outside = false;
      bool inside = true;
      double epsilon = std::numeric_limits<double>::infinity();
      for (int r = 0; r < rays.size() && !outside; ++r) {
        const double offset = rays.h[r](6);
        outside = offset < -kFilterMargin;
        inside = inside && offset > kFilterMargin;
        epsilon = std::min(epsilon, offset / rays.h[r].head<6>().norm());
      }
      if (outside || inside) {
        if (stats) ++stats->filtered;
        ExactCheckResult result;
        result.force_closure = !outside;
        result.rank = 6;  // the lifted points have rank 7: W spans R^6 affinely
        if (options_.compute_epsilon) {
          result.epsilon = outside ? 0.0 : epsilon;
          result.facets = rays.size();
        }
        return result;
      }
    }
  }
  if (stats) ++stats->exact;
  return exact_.Check(wrenches);
}

}  // namespace fcgrasp
