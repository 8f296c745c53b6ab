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
  // Each thread keeps its problem's storage: the robustness figures solve one LP of the same size
  // per grasp, and their allocations were a fifth of its time.
  struct Workspace {
    Eigen::MatrixXd a;
    Eigen::VectorXd b, c;
    internal::Simplex simplex;
  };
  thread_local Workspace ws;
  Eigen::MatrixXd& a = ws.a;
  a.resize(7, k + 1);
  a.topLeftCorner(6, k) = wrenches;
  // Through an aligned temporary: Eigen 3.4's packet path asserts ("data is not aligned") when a
  // row-wise sum is written straight into a column at an odd offset (builds without NDEBUG).
  const Wrench total = wrenches.rowwise().sum();
  a.block(0, k, 6, 1) = total;
  a.row(6).head(k).setOnes();
  a(6, k) = static_cast<double>(k);
  ws.b.setZero(7);
  ws.b(6) = 1.0;
  ws.c.setZero(k + 1);
  ws.c(k) = 1.0;
  internal::Simplex& simplex = ws.simplex;
  simplex.Reset(a, ws.b);
  double t = 0.0;
  if (!simplex.Solve(ws.c, &t)) return verdict;
  verdict.margin = t;
  verdict.force_closure = t > kLpMarginAbsolute;
  return verdict;
}

}  // namespace fcgrasp
