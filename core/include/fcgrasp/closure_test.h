#pragma once

#include <array>

#include "fcgrasp/tolerances.h"
#include "fcgrasp/wrench.h"
#include "fcgrasp/wrench_basis.h"

namespace fcgrasp {

/// Verdict of the sufficient test on one candidate wrench.
struct SufficientTestResult {
  /// True when the candidate provably closes the grasp (prop. 7).
  bool force_closure = false;
  /// -max_i beta_i / max_i |beta_i| with beta = B^-1 gamma: in (0, 1] when all beta_i < 0, the
  /// depth of the acceptance; <= 0 otherwise.
  double margin = 0.0;
};

/// What B^-1 alone proves about a wrench set that holds the basis (SufficientClosureTest::
/// Certify).
enum class BasisCertificate {
  kUnknown,       ///< Neither certificate applies: a complete test (LpClosureTest) must decide.
  kCloses,        ///< Some wrench w of the set passes Accepts: {B, w} positively span R^6.
  kDoesNotClose,  ///< A row of B^-1 separates the set: it lies in a closed half-space.
};

/// The sufficient force-closure test of prop. 7. Given a basis B of the wrenches of the first
/// n-1 fingers, a wrench gamma of the nth finger closes the grasp when gamma = B beta with every
/// beta_i < 0: then {b_1..b_6, gamma} positively span R^6 (prop. 2). The test is sound, not
/// complete: it may miss closing candidates, and it accepts only when every beta_i is below
/// -kSufficientTestMarginRelative * max|beta_i|, so small round-off can only make it reject.
/// B^-1 is computed once; each candidate then costs one 6x6 matrix-vector product. The explicit
/// inverse can err by cond(B)^2 eps; Confirms re-solves one accepted candidate by a
/// backward-stable LU (error about cond(B) eps, under 1e-9 relative for Q >= kMinBasisQuality,
/// three orders below the margin), which is what makes an acceptance sound.
class SufficientClosureTest {
 public:
  /// Throws std::invalid_argument when the basis quality is below kMinBasisQuality (singular or
  /// near-singular basis: prop. 6 requires non-aligned contacts).
  explicit SufficientClosureTest(const WrenchBasis& basis);

  /// Full verdict for candidate `gamma`.
  SufficientTestResult Test(const Wrench& gamma) const;
  /// The hot path: true when `gamma` closes the grasp.
  bool Accepts(const Wrench& gamma) const { return AcceptsCoordinates(inverse_ * gamma); }

  /// The acceptance of `gamma` re-decided with beta from a partial-pivoting LU solve of B.
  bool Confirms(const Wrench& gamma) const;

  /// Is the set `wrenches`, whose columns `basis_columns` are the basis vectors, already force
  /// closure? Decided from beta_j = B^-1 w_j of the other columns (6 x 6 products each):
  /// kCloses when some beta_j passes the acceptance rule (prop. 7); kDoesNotClose when some row
  /// i has beta_j,i > kSufficientTestMarginRelative max|beta_j| for every j, since h = -(row i
  /// of B^-1) then has h . b_k <= 0 for the basis and h . w_j < 0 for the others. With
  /// `complete`, a set with 2 or 3 columns outside the basis (the default n = 4, m = 3) is
  /// decided whenever it is not within the margin of the boundary: it closes exactly when some
  /// mu >= 0 has sum_j mu_j beta_j < 0, a minimum of a piecewise-linear function over a
  /// triangle found by enumerating its vertices (about a tenth of LpClosureTest's time).
  /// kUnknown otherwise: the complete LP must decide. The planner asks the simple certificates
  /// of the first n-1 contacts before scanning candidates, and the complete one at the first
  /// acceptance. Like Accepts, the explicit inverse can err near the boundary: a verdict
  /// decides which first contacts are kept, never whether a returned grasp is force closure.
  BasisCertificate Certify(const WrenchMatrix& wrenches, const std::array<int, 6>& basis_columns,
                           bool complete = false) const;

  /// B^-1.
  const Matrix6d& inverse() const { return inverse_; }

  /// The acceptance rule on beta = B^-1 gamma, shared by Accepts, Test and the scalar reference
  /// of the candidate kernels (candidate_kernel.h).
  static bool AcceptsCoordinates(const Wrench& beta) {
    return beta.maxCoeff() < -kSufficientTestMarginRelative * beta.cwiseAbs().maxCoeff();
  }

 private:
  Matrix6d basis_;
  Matrix6d inverse_;
};

}  // namespace fcgrasp
