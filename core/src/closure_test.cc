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

// max_i (sum_j mu_j beta_j)_i over the `count` vectors beta_j.
double MixValue(const Wrench* beta, int count, const double* mu) {
  double f = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    double v = 0.0;
    for (int j = 0; j < count; ++j) v += mu[j] * beta[j](i);
    f = std::max(f, v);
  }
  return f;
}

// Constraints p x + q y <= r on the mix (x, y, 1 - x - y) of three vectors (or p x <= r, q = 0,
// on (x, 1 - x) of two): each coordinate at most the threshold, and the simplex.
struct Constraint {
  double p, q, r;
};

// The interval of x that the constraints with q = 0 leave, intersected with [*lo, *hi].
void Narrow(const Constraint& c, double* lo, double* hi) {
  if (c.p > 0) {
    *hi = std::min(*hi, c.r / c.p);
  } else if (c.p < 0) {
    *lo = std::max(*lo, c.r / c.p);
  } else if (c.r < 0) {
    *lo = std::numeric_limits<double>::infinity();  // 0 <= r fails: nothing is feasible
  }
}

// Whether some mix mu of the `count` (2 or 3) vectors beta_j (mu >= 0, sum mu = 1) has every
// coordinate of sum_j mu_j beta_j at most `threshold`; `mu` receives one (the middle of what is
// feasible). A linear program in count - 1 variables: Fourier-Motzkin elimination of y leaves
// the pairs of a lower and an upper bound on y (16 at most), then an interval of x. Enumerating
// the vertices of the pieces of max_i instead (3 + 45 + 20 points of 6 sums each) was 14% of a
// planning run's profile on the paper's sphere.
bool MixAtMost(const Wrench* beta, int count, double threshold, double* mu) {
  Constraint c[9];
  int n = 0;
  const int last = count - 1;
  for (int i = 0; i < 6; ++i) {
    const double base = beta[last](i);
    c[n++] = {beta[0](i) - base, count == 3 ? beta[1](i) - base : 0.0, threshold - base};
  }
  c[n++] = {-1.0, 0.0, 0.0};  // x >= 0
  c[n++] = {1.0, count == 3 ? 1.0 : 0.0, 1.0};  // x + y <= 1 (two vectors: x <= 1)
  if (count == 3) c[n++] = {0.0, -1.0, 0.0};  // y >= 0
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    if (c[k].q == 0.0) Narrow(c[k], &lo, &hi);
  }
  for (int l = 0; l < n; ++l) {
    if (!(c[l].q < 0.0)) continue;
    for (int u = 0; u < n; ++u) {
      if (!(c[u].q > 0.0)) continue;
      // (r_l - p_l x) / q_l <= y <= (r_u - p_u x) / q_u, times q_u (-q_l) > 0.
      Narrow({c[l].p * c[u].q - c[u].p * c[l].q, 0.0, c[l].r * c[u].q - c[u].r * c[l].q}, &lo,
             &hi);
    }
  }
  if (!(lo <= hi)) return false;
  const double x = 0.5 * (lo + hi);
  double y = 0.0;
  if (count == 3) {
    double ylo = -std::numeric_limits<double>::infinity();
    double yhi = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) {
      if (c[k].q == 0.0) continue;
      const double bound = (c[k].r - c[k].p * x) / c[k].q;
      if (c[k].q > 0.0) yhi = std::min(yhi, bound);
      if (c[k].q < 0.0) ylo = std::max(ylo, bound);
    }
    y = 0.5 * (ylo + yhi);
  }
  mu[0] = x;
  if (count == 3) mu[1] = y;
  mu[last] = 1.0 - x - y;
  return true;
}

}  // namespace

BasisCertificate SufficientClosureTest::Certify(const WrenchMatrix& wrenches,
                                                const std::array<int, 6>& basis_columns,
                                                bool complete) const {
  // Rows of B^-1 that still separate every column seen so far, one bit each.
  unsigned separating = 0x3F;
  Wrench others[3];
  int count = 0;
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
  }
  if (separating) return BasisCertificate::kDoesNotClose;
  if (!complete || count < 2 || count > 3) return BasisCertificate::kUnknown;
  // The set closes exactly when some mu >= 0 has sum_j mu_j beta_j < 0 in every coordinate
  // (then the basis takes -sum mu_j beta_j > 0); otherwise some g >= 0 has g . beta_j >= 0 for
  // every j (Gordan), and h = -g B^-1 separates. Each beta_j is scaled to max-norm 1. A mix
  // found below the margin is checked on its own sums before it is believed.
  const double margin = kSufficientTestMarginRelative;
  double mu[3];
  if (MixAtMost(others, count, -margin, mu) && MixValue(others, count, mu) < -margin) {
    return BasisCertificate::kCloses;
  }
  if (!MixAtMost(others, count, margin, mu)) return BasisCertificate::kDoesNotClose;
  return BasisCertificate::kUnknown;
}

}  // namespace fcgrasp
