#include "fcgrasp/lp_closure_test.h"

#include <Eigen/QR>
#include <vector>

#include "fcgrasp/tolerances.h"

namespace fcgrasp {
namespace {

// Dense tableau simplex for  max c^T x  s.t.  A x = b, x >= 0  with b >= 0, two phases, Bland's
// rule (no cycling on the heavily degenerate b = (0, .., 0, 1) of the closure LP). Returns false
// when infeasible; the problems solved here are never unbounded.
class Simplex {
 public:
  Simplex(const Eigen::MatrixXd& a, const Eigen::VectorXd& b)
      : rows_(static_cast<int>(a.rows())), vars_(static_cast<int>(a.cols())) {
    // Columns: structural, artificial, right-hand side. Last row: objective (z_j - c_j).
    t_ = Eigen::MatrixXd::Zero(rows_ + 1, vars_ + rows_ + 1);
    t_.topLeftCorner(rows_, vars_) = a;
    t_.block(0, vars_, rows_, rows_).setIdentity();
    t_.col(vars_ + rows_).head(rows_) = b;
    basis_.resize(rows_);
    for (int i = 0; i < rows_; ++i) basis_[i] = vars_ + i;
  }

  // Maximises c^T x over the structural variables; false when infeasible or when the iteration
  // cap was hit (round-off), which the caller reports as "not force closure".
  bool Solve(const Eigen::VectorXd& c, double* optimum) {
    const int rhs = vars_ + rows_;
    // Phase 1: max -sum(artificials). With the artificials basic, z_j - c_j = -sum_i a_ij.
    t_.row(rows_).setZero();
    for (int i = 0; i < rows_; ++i) t_.row(rows_) -= t_.row(i);
    t_.block(rows_, vars_, 1, rows_).setZero();
    if (!Iterate(vars_ + rows_)) return false;
    if (t_(rows_, rhs) < -kFeasibility) return false;
    // Drive artificials at level zero out of the basis (or leave a redundant row).
    for (int i = 0; i < rows_; ++i) {
      if (basis_[i] < vars_) continue;
      for (int j = 0; j < vars_; ++j) {
        if (std::abs(t_(i, j)) > kFeasibility) {
          Pivot(i, j);
          break;
        }
      }
    }
    // Phase 2 on the structural columns only.
    t_.row(rows_).setZero();
    t_.block(rows_, 0, 1, vars_) = -c.transpose();
    for (int i = 0; i < rows_; ++i) {
      const int j = basis_[i];
      if (j < vars_ && t_(rows_, j) != 0.0) t_.row(rows_) -= t_(rows_, j) * t_.row(i);
    }
    if (!Iterate(vars_)) return false;
    *optimum = t_(rows_, rhs);
    return true;
  }

 private:
  // Phase 1 residuals below this count as feasible (absolute, on O(1) scaled data).
  static constexpr double kFeasibility = 1e-9;

  // True when optimal; false when the step cap was hit.
  bool Iterate(int allowed) {
    const int rhs = vars_ + rows_;
    // Bland's rule terminates; the cap only guards against round-off loops.
    for (int step = 0; step < 50 * (rows_ + vars_); ++step) {
      int enter = -1;
      for (int j = 0; j < allowed; ++j) {
        if (t_(rows_, j) < -kSimplexPivot) {
          enter = j;
          break;
        }
      }
      if (enter < 0) return true;
      int leave = -1;
      double best_ratio = 0.0;
      for (int i = 0; i < rows_; ++i) {
        const double p = t_(i, enter);
        if (p <= kSimplexPivot) continue;
        const double ratio = t_(i, rhs) / p;
        if (leave < 0 || ratio < best_ratio - 1e-15 ||
            (ratio <= best_ratio + 1e-15 && basis_[i] < basis_[leave])) {
          leave = i;
          best_ratio = ratio;
        }
      }
      if (leave < 0) return false;  // unbounded: cannot happen for the closure LP
      Pivot(leave, enter);
    }
    return false;
  }

  void Pivot(int row, int col) {
    t_.row(row) /= t_(row, col);
    for (int i = 0; i <= rows_; ++i) {
      if (i != row && t_(i, col) != 0.0) t_.row(i) -= t_(i, col) * t_.row(row);
    }
    basis_[row] = col;
  }

  int rows_;
  int vars_;
  Eigen::MatrixXd t_;
  std::vector<int> basis_;
};

}  // namespace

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
  a.block(0, k, 6, 1) = wrenches.rowwise().sum();
  a.row(6).head(k).setOnes();
  a(6, k) = static_cast<double>(k);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(7);
  b(6) = 1.0;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(k + 1);
  c(k) = 1.0;
  Simplex simplex(a, b);
  double t = 0.0;
  if (!simplex.Solve(c, &t)) return verdict;
  verdict.margin = t;
  verdict.force_closure = t > kLpMarginAbsolute;
  return verdict;
}

}  // namespace fcgrasp
