#pragma once

// A small dense simplex method shared by the LP-based tests (private to the core library).

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "fcgrasp/tolerances.h"

namespace fcgrasp::internal {

// The tableaus are row-major: a pivot is a sequence of row operations, which then run over
// contiguous memory (with column-major storage they took a third of a cone-full run at m = 8).
using Tableau = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Bland's rule for the leaving row of a dense tableau t (constraint rows 0..rows-1, right-hand
// side in column rhs): the smallest ratio rhs / pivot over pivots above kSimplexPivot, ties
// (within 1e-15) to the smallest basic variable. -1 when no row qualifies (unbounded).
inline int BlandLeavingRow(const Tableau& t, int rows, int enter, int rhs,
                           const std::vector<int>& basis) {
  int leave = -1;
  double best_ratio = 0.0;
  for (int i = 0; i < rows; ++i) {
    const double p = t(i, enter);
    if (p <= kSimplexPivot) continue;
    const double ratio = t(i, rhs) / p;
    if (leave < 0 || ratio < best_ratio - 1e-15 ||
        (ratio <= best_ratio + 1e-15 && basis[i] < basis[leave])) {
      leave = i;
      best_ratio = ratio;
    }
  }
  return leave;
}

// Pivots tableau t (all its rows, the objective included) on (row, col); col becomes basic.
inline void PivotTableau(Tableau* t, int row, int col, std::vector<int>* basis) {
  t->row(row) /= (*t)(row, col);
  for (int i = 0; i < t->rows(); ++i) {
    if (i != row && (*t)(i, col) != 0.0) t->row(i) -= (*t)(i, col) * t->row(row);
  }
  (*basis)[row] = col;
}

// Dense tableau simplex for  max c^T x  s.t.  A x = b, x >= 0  with b >= 0, two phases. Each
// phase enters the most negative reduced cost (Dantzig's rule) for its first rows + columns
// steps, then the first negative one (Bland's rule, which cannot cycle on the heavily degenerate
// b = (0, .., 0, 1) of the closure LP). Bland's rule alone took 18.8 pivots per closure LP of
// 20,000 sphere grasps' robustness figures, and this 9.5; the figures agree within the bisection's
// resolution but where round-off decides (contacts that close with any friction, read as
// closing at mu 1e-6 or at a few 1e-4), and --verify confirms them. Returns false when
// infeasible; the problems solved here are never unbounded.
//
// Phase 1 starts from the artificial basis, and an artificial that leaves never enters again,
// so the tableau keeps no artificial columns: their identity is implicit, and only the rows of
// artificials still basic (basis_ >= vars_) stand for them. The columns held are the
// structural ones and the right-hand side: 14 instead of 21 for the closure LP of 4 contacts
// with 3 edges, whose robustness figure is one such LP per grasp.
class Simplex {
 public:
  Simplex() = default;
  Simplex(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) { Reset(a, b); }

  // A new problem on the same storage: a run of LPs of one size allocates nothing after the
  // first. `a` and `b` must outlive the Solve that follows (the answer is checked against them).
  void Reset(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
    rows_ = static_cast<int>(a.rows());
    vars_ = static_cast<int>(a.cols());
    a_ = &a;
    b_ = &b;
    // Columns: structural, right-hand side. Last row: objective (z_j - c_j).
    t_.resize(rows_ + 1, vars_ + 1);
    t_.topLeftCorner(rows_, vars_) = a;
    t_.col(vars_).head(rows_) = b;
    t_.row(rows_).setZero();
    basis_.resize(rows_);
    for (int i = 0; i < rows_; ++i) basis_[i] = vars_ + i;  // the artificials
  }

  // Maximises c^T x over the structural variables; false when infeasible or when the iteration
  // cap was hit (round-off), which the caller reports as "not force closure".
  bool Solve(const Eigen::VectorXd& c, double* optimum) {
    const int rhs = vars_;
    // Phase 1: max -sum(artificials). With the artificials basic, z_j - c_j = -sum_i a_ij.
    t_.row(rows_).setZero();
    for (int i = 0; i < rows_; ++i) t_.row(rows_) -= t_.row(i);
    if (!Iterate()) return false;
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
    // Phase 2.
    t_.row(rows_).setZero();
    t_.block(rows_, 0, 1, vars_) = -c.transpose();
    for (int i = 0; i < rows_; ++i) {
      const int j = basis_[i];
      if (j < vars_ && t_(rows_, j) != 0.0) t_.row(rows_) -= t_(rows_, j) * t_.row(i);
    }
    if (!Iterate()) return false;
    // Certify the answer: the primal point read off the final basis must satisfy A x = b and
    // x >= 0 (to 1e-9, on O(1) data). Round-off on degenerate problems can otherwise leave an
    // artificial variable basic and the point infeasible; such a run reports no solution.
    x_.setZero(vars_);
    for (int i = 0; i < rows_; ++i) {
      if (basis_[i] < vars_) x_(basis_[i]) = t_(i, rhs);
    }
    if (x_.minCoeff() < -kFeasibility) return false;
    for (int i = 0; i < rows_; ++i) {
      if (std::abs(a_->row(i).dot(x_) - (*b_)(i)) > kFeasibility) return false;
    }
    *optimum = c.dot(x_);
    return true;
  }

  /// The certified solution of the last successful Solve.
  const Eigen::VectorXd& solution() const { return x_; }

 private:
  // Phase 1 residuals below this count as feasible (absolute, on O(1) scaled data).
  static constexpr double kFeasibility = 1e-9;

  // True when optimal; false when the step cap was hit. Only structural columns enter.
  bool Iterate() {
    const int rhs = vars_;
    // Bland's rule terminates; the cap only guards against round-off loops.
    for (int step = 0; step < 50 * (rows_ + vars_); ++step) {
      int enter = -1;
      if (step < rows_ + vars_) {  // Dantzig's rule: fewer pivots, but it may cycle
        double most = -kSimplexPivot;
        for (int j = 0; j < vars_; ++j) {
          if (t_(rows_, j) < most) {
            most = t_(rows_, j);
            enter = j;
          }
        }
      } else {
        for (int j = 0; j < vars_; ++j) {
          if (t_(rows_, j) < -kSimplexPivot) {
            enter = j;
            break;
          }
        }
      }
      if (enter < 0) return true;
      const int leave = BlandLeavingRow(t_, rows_, enter, rhs, basis_);
      if (leave < 0) return false;  // unbounded: cannot happen for the closure LP
      Pivot(leave, enter);
    }
    return false;
  }

  void Pivot(int row, int col) { PivotTableau(&t_, row, col, &basis_); }

  int rows_ = 0;
  int vars_ = 0;
  const Eigen::MatrixXd* a_ = nullptr;
  const Eigen::VectorXd* b_ = nullptr;
  Eigen::VectorXd x_;
  Tableau t_;
  std::vector<int> basis_;
};

}  // namespace fcgrasp::internal
