#include "fcgrasp/lp_closure_test.h"

#include <Eigen/QR>
#include <vector>

#include "fcgrasp/tolerances.h"
#include "simplex.h"

namespace fcgrasp {

ClosureVerdict LpClosureTest(const WrenchMatrix& wrenches, bool known_full_rank) {
  ClosureVerdict verdict;
  const Eigen::Index k = wrenches.cols();
  if (k == 0 || !wrenches.allFinite()) return verdict;
  if (known_full_rank) {
    verdict.rank = 6;
  } else {
    Eigen::ColPivHouseholderQR<WrenchMatrix> qr(wrenches);
    qr.setThreshold(kRankRelative);
    verdict.rank = static_cast<int>(qr.rank());
  }
  if (verdict.rank < 6 || k < 7) return verdict;

  // Substitute l_i = t + s_i (s_i >= 0, t >= 0): W s + t W 1 = 0 and 1^T s + k t = 1.
  Eigen::MatrixXd a(7, k + 1);
  a.topLeftCorner(6, k) = wrenches;
  // Through an aligned temporary: Eigen 3.4's packet path asserts ("data is not aligned") when a
  // row-wise sum is written straight into a column at an odd offset (builds without NDEBUG).
  const Wrench total = wrenches.rowwise().sum();
  a.block(0, k, 6, 1) = total;
  a.row(6).head(k).setOnes();
  a(6, k) = static_cast<double>(k);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(7);
  b(6) = 1.0;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(k + 1);
  c(k) = 1.0;
  internal::Simplex simplex(a, b);
  double t = 0.0;
  if (!simplex.Solve(c, &t)) return verdict;
  verdict.margin = t;
  verdict.force_closure = t > kLpMarginAbsolute;
  return verdict;
}

}  // namespace fcgrasp
