#include "fcgrasp/closure_test.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "fcgrasp/tolerances.h"
#include "format.h"

namespace fcgrasp {
namespace {

// B^-1 by Gauss-Jordan elimination with partial pivoting: the same round-off as Eigen's LU
// inverse, at about a quarter of its time for this fixed size (its generic triangular solves
// were 6% of a planning run's profile).
Matrix6d Inverse6(const Matrix6d& b) {
  double a[6][12];  // [B | I], row-major
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) {
      a[r][c] = b(r, c);
      a[r][6 + c] = r == c ? 1.0 : 0.0;
    }
  for (int k = 0; k < 6; ++k) {
    int pivot = k;
    for (int r = k + 1; r < 6; ++r)
      if (std::abs(a[r][k]) > std::abs(a[pivot][k])) pivot = r;
    if (pivot != k)
      for (int c = 0; c < 12; ++c) std::swap(a[k][c], a[pivot][c]);
    const double inv = 1.0 / a[k][k];
    for (int c = k; c < 12; ++c) a[k][c] *= inv;
    for (int r = 0; r < 6; ++r) {
      if (r == k) continue;
      const double f = a[r][k];
      if (f == 0.0) continue;
      for (int c = k; c < 12; ++c) a[r][c] -= f * a[k][c];
    }
  }
  Matrix6d out;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out(r, c) = a[r][6 + c];
  return out;
}

}  // namespace

SufficientClosureTest::SufficientClosureTest(const WrenchBasis& basis) {
  if (!(basis.quality >= kMinBasisQuality)) {
    internal::ThrowInvalid("basis quality ", basis.quality, " is below ", kMinBasisQuality,
                           ": the basis is singular (aligned contacts?)");
  }
  basis_ = basis.vectors;
  inverse_ = Inverse6(basis.vectors);
}

SufficientTestResult SufficientClosureTest::Test(const Wrench& gamma) const {
  const Wrench beta = inverse_ * gamma;
  const double largest = beta.cwiseAbs().maxCoeff();
  SufficientTestResult result;
  result.force_closure = AcceptsCoordinates(beta);
  result.margin = largest > 0.0 ? -beta.maxCoeff() / largest : 0.0;
  return result;
}

bool SufficientClosureTest::Confirms(const Wrench& gamma) const {
  return AcceptsCoordinates(basis_.partialPivLu().solve(gamma));
}

namespace {

// min over the simplex {mu >= 0, sum mu = 1} of F(mu) = max_i (sum_j mu_j beta_j)_i, for 2 or 3
// vectors beta_j. F is convex and piecewise linear, so its minimum lies on a vertex of the
// arrangement of its pieces within the simplex: a corner, a point of an edge where two pieces
// are equal, or an interior point where three are. Each of these (3 + 45 + 20 at most) is
// evaluated; the search stops at the first point below `stop`.
double MinMaxOverSimplex(const Wrench* beta, int count, double stop) {
  auto value = [&](const double* mu) {
    double f = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < 6; ++i) {
      double v = 0.0;
      for (int j = 0; j < count; ++j) v += mu[j] * beta[j](i);
      f = std::max(f, v);
    }
    return f;
  };
  double best = std::numeric_limits<double>::infinity();
  double mu[3];
  for (int j = 0; j < count; ++j) {
    for (int k = 0; k < count; ++k) mu[k] = k == j ? 1.0 : 0.0;
    best = std::min(best, value(mu));
  }
  for (int j = 0; j < count; ++j) {
    for (int k = j + 1; k < count; ++k) {
      for (int i = 0; i < 6; ++i) {
        for (int l = i + 1; l < 6; ++l) {
          // t beta_j + (1 - t) beta_k with equal coordinates i and l.
          const double den = (beta[j](i) - beta[k](i)) - (beta[j](l) - beta[k](l));
          if (den == 0.0) continue;
          const double t = (beta[k](l) - beta[k](i)) / den;
          if (!(t > 0.0 && t < 1.0)) continue;
          for (int q = 0; q < count; ++q) mu[q] = q == j ? t : q == k ? 1.0 - t : 0.0;
          best = std::min(best, value(mu));
          if (best < stop) return best;
        }
      }
    }
  }
  if (count == 3) {
    for (int i = 0; i < 6; ++i) {
      for (int l = i + 1; l < 6; ++l) {
        for (int q = l + 1; q < 6; ++q) {
          // Rows: coordinate i - l = 0, i - q = 0, sum mu = 1 (Cramer's rule).
          double a[3][3];
          for (int j = 0; j < 3; ++j) {
            a[0][j] = beta[j](i) - beta[j](l);
            a[1][j] = beta[j](i) - beta[j](q);
            a[2][j] = 1.0;
          }
          auto det3 = [](const double m[3][3]) {
            return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                   m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                   m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
          };
          const double d = det3(a);
          if (d == 0.0) continue;
          bool inside = true;
          for (int j = 0; j < 3 && inside; ++j) {
            double b[3][3];
            for (int r = 0; r < 3; ++r)
              for (int c = 0; c < 3; ++c) b[r][c] = c == j ? (r == 2 ? 1.0 : 0.0) : a[r][c];
            mu[j] = det3(b) / d;
            inside = mu[j] > 0.0;
          }
          if (inside) best = std::min(best, value(mu));
          if (best < stop) return best;
        }
      }
    }
  }
  return best;
}

}  // namespace

BasisCertificate SufficientClosureTest::Certify(const WrenchMatrix& wrenches,
                                                const std::array<int, 6>& basis_columns,
                                                bool complete) const {
  // Rows of B^-1 that still separate every column seen so far, one bit each.
  unsigned separating = 0x3F;
  Wrench others[3];
  int count = 0;
  double scale = 0.0;
  for (Eigen::Index j = 0; j < wrenches.cols(); ++j) {
    if (std::find(basis_columns.begin(), basis_columns.end(), j) != basis_columns.end()) continue;
    const Wrench beta = inverse_ * wrenches.col(j);
    if (!beta.allFinite()) return BasisCertificate::kUnknown;
    if (AcceptsCoordinates(beta)) return BasisCertificate::kCloses;
    const double largest = beta.cwiseAbs().maxCoeff();
    const double floor = kSufficientTestMarginRelative * largest;
    for (int i = 0; i < 6; ++i)
      if (!(beta(i) > floor)) separating &= ~(1u << i);
    if (count < 3) others[count] = beta / largest;
    ++count;
    scale = std::max(scale, largest);
  }
  if (separating) return BasisCertificate::kDoesNotClose;
  if (!complete || count < 2 || count > 3) return BasisCertificate::kUnknown;
  // The set closes exactly when some mu >= 0 has sum_j mu_j beta_j < 0 in every coordinate
  // (then the basis takes -sum mu_j beta_j > 0); otherwise some g >= 0 has g . beta_j >= 0 for
  // every j (Gordan), and h = -g B^-1 separates. Each beta_j is scaled to max-norm 1.
  const double f = MinMaxOverSimplex(others, count, -kSufficientTestMarginRelative);
  if (f < -kSufficientTestMarginRelative) return BasisCertificate::kCloses;
  if (f > kSufficientTestMarginRelative) return BasisCertificate::kDoesNotClose;
  return BasisCertificate::kUnknown;
}

}  // namespace fcgrasp
