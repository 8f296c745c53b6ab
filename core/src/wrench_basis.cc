#include "fcgrasp/wrench_basis.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "format.h"

namespace fcgrasp {
namespace {

// sqrt(7) / 8: |det| of a regular 6-simplex with unit edges, {0, w_1..w_6}.
constexpr double kRegularSimplexDet = 0.33071891388307382;

// Depth-first search over the six-subsets of the 9 candidate columns of one contact triple, with
// the Cholesky factor of the subset's Gram matrix grown one column at a time: det(B)^2 is the
// product of the squared pivots, so the 84 subsets share the elimination of their common
// prefixes (465 nodes of at most 6 multiply-adds per entry, instead of 84 full 6x6 LUs).
class TripleSearch {
 public:
  TripleSearch(const double* gram, const double* d2, int stride, const int* local,
               WrenchBasis* best, int* best_local)
      : gram_(gram), d2_(d2), stride_(stride), local_(local), best_(best), best_local_(best_local) {
    max_len2_ = 0.0;
    for (int i = 0; i < 9; ++i) max_len2_ = std::max(max_len2_, G(i, i));
  }

  void Run() { Visit(0, 0, 1.0, 0.0); }

 private:
  double G(int i, int j) const { return gram_[local_[i] * stride_ + local_[j]]; }
  double D2(int i, int j) const { return d2_[local_[i] * stride_ + local_[j]]; }

  // `depth` columns chosen (chosen_[0..depth)), next candidate index >= `from`, det2 and h2 of
  // the prefix.
  void Visit(int depth, int from, double det2, double h2) {
    if (depth == 6) {
      Leaf(det2, h2);
      return;
    }
    // Upper bound for any completion: each further pivot is at most its column's squared length
    // (a Schur complement never exceeds the diagonal), and h_max can only grow.
    if (depth > 0) {
      double bound2 = det2;
      for (int k = depth; k < 6; ++k) bound2 *= max_len2_;
      const double scale = h2 * h2 * h2 * kRegularSimplexDet;
      if (std::sqrt(bound2) <= best_->runner_up_quality * scale) return;
    }
    for (int j = from; j <= 9 - (6 - depth); ++j) {
      // Forward substitution: row `depth` of the Cholesky factor.
      double pivot = G(j, j);
      for (int t = 0; t < depth; ++t) {
        double x = G(chosen_[t], j);
        for (int u = 0; u < t; ++u) x -= l_[t][u] * l_[depth][u];
        x /= l_[t][t];
        l_[depth][t] = x;
        pivot -= x * x;
      }
      // A non-positive pivot: the prefix plus j is singular to round-off, and so is every
      // superset.
      if (!(pivot > 1e-300)) continue;
      l_[depth][depth] = std::sqrt(pivot);
      double h = std::max(h2, G(j, j));
      for (int t = 0; t < depth; ++t) h = std::max(h, D2(chosen_[t], j));
      chosen_[depth] = j;
      Visit(depth + 1, j + 1, det2 * pivot, h);
    }
  }

  void Leaf(double det2, double h2) {
    // All 3 edges of two contacts: singular by prop. 4 (round-off can leave a tiny pivot).
    int full = 0;
    for (int c = 0; c < 3; ++c) {
      int count = 0;
      for (int t = 0; t < 6; ++t) count += chosen_[t] / 3 == c;
      full += count == 3;
    }
    if (full == 2) return;
    const double q = std::sqrt(det2) / (h2 * h2 * h2 * kRegularSimplexDet);
    if (!std::isfinite(q) || q <= best_->runner_up_quality) return;
    if (q <= best_->quality) {
      best_->runner_up_quality = q;
      return;
    }
    best_->runner_up_quality = best_->quality;
    best_->quality = q;
    for (int t = 0; t < 6; ++t) best_local_[t] = local_[chosen_[t]];
  }

  const double* gram_;
  const double* d2_;
  int stride_;
  const int* local_;
  WrenchBasis* best_;
  int* best_local_;
  double max_len2_;
  int chosen_[6] = {};
  double l_[6][6] = {};
};

}  // namespace

double Determinant6(const Matrix6d& m) {
  double a[6][6];
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) a[r][c] = m(r, c);
  double det = 1.0;
  for (int k = 0; k < 6; ++k) {
    int pivot = k;
    double best = std::abs(a[k][k]);
    for (int r = k + 1; r < 6; ++r) {
      if (std::abs(a[r][k]) > best) {
        best = std::abs(a[r][k]);
        pivot = r;
      }
    }
    if (best == 0.0) return 0.0;
    if (pivot != k) {
      for (int c = k; c < 6; ++c) std::swap(a[k][c], a[pivot][c]);
      det = -det;
    }
    det *= a[k][k];
    const double inv = 1.0 / a[k][k];
    for (int r = k + 1; r < 6; ++r) {
      const double f = a[r][k] * inv;
      for (int c = k + 1; c < 6; ++c) a[r][c] -= f * a[k][c];
    }
  }
  return det;
}

double HypertetrahedronQuality(const Matrix6d& basis) {
  double h2 = 0.0;
  for (int i = 0; i < 6; ++i) {
    h2 = std::max(h2, basis.col(i).squaredNorm());
    for (int j = i + 1; j < 6; ++j) h2 = std::max(h2, (basis.col(i) - basis.col(j)).squaredNorm());
  }
  if (h2 == 0.0) return 0.0;
  return std::abs(Determinant6(basis)) / (h2 * h2 * h2 * kRegularSimplexDet);
}

WrenchBasis FindBestBasis(const WrenchMatrix& wrenches, int cone_edges) {
  if (cone_edges < 3) internal::ThrowInvalid("cone_edges must be >= 3, got ", cone_edges);
  const Eigen::Index cols = wrenches.cols();
  if (cols % cone_edges != 0 || cols / cone_edges < 3) {
    internal::ThrowInvalid("FindBestBasis needs the wrenches of at least 3 contacts with ",
                           cone_edges, " edges each, got ", cols, " columns");
  }
  const int contacts = std::min(static_cast<int>(cols / cone_edges), kMaxBasisContacts);
  const int reps[3] = {0, cone_edges / 3, (2 * cone_edges) / 3};

  // Candidate columns (3 per contact), their Gram matrix and pairwise squared distances: every
  // subset's determinant and simplex edges come from these, computed once.
  constexpr int kMaxColumns = 3 * kMaxBasisContacts;
  const int n = 3 * contacts;
  int column[kMaxColumns];
  for (int i = 0; i < contacts; ++i)
    for (int r = 0; r < 3; ++r) column[3 * i + r] = i * cone_edges + reps[r];
  double gram[kMaxColumns * kMaxColumns];
  double d2[kMaxColumns * kMaxColumns];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      gram[i * n + j] = gram[j * n + i] = wrenches.col(column[i]).dot(wrenches.col(column[j]));
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      d2[i * n + j] = gram[i * n + i] + gram[j * n + j] - 2 * gram[i * n + j];

  WrenchBasis best;
  int best_local[6] = {-1, -1, -1, -1, -1, -1};
  int local[9];
  for (int a = 0; a < contacts; ++a) {
    for (int b = a + 1; b < contacts; ++b) {
      for (int c = b + 1; c < contacts; ++c) {
        for (int r = 0; r < 3; ++r) {
          local[r] = 3 * a + r;
          local[3 + r] = 3 * b + r;
          local[6 + r] = 3 * c + r;
        }
        best.subsets_scored += 84;
        TripleSearch(gram, d2, n, local, &best, best_local).Run();
      }
    }
  }
  if (best_local[0] < 0) {
    best.quality = best.runner_up_quality = 0.0;
    return best;
  }
  for (int i = 0; i < 6; ++i) {
    best.columns[i] = column[best_local[i]];
    best.vectors.col(i) = wrenches.col(best.columns[i]);
  }
  // Report the quality of eq. 4 as HypertetrahedronQuality computes it (by LU, not from the
  // Gram matrix), so the number does not depend on how the search ranked the subsets.
  best.quality = HypertetrahedronQuality(best.vectors);
  return best;
}

}  // namespace fcgrasp
