#include "fcgrasp/wrench_basis.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "format.h"

namespace fcgrasp {
namespace {

// sqrt(7) / 8: |det| of a regular 6-simplex with unit edges, {0, w_1..w_6}.
constexpr double kRegularSimplexDet = 0.33071891388307382;

// The 84 six-subsets of 9 columns (3 contacts x 3 edges), each with its complementary triple
// and whether it holds all 3 edges of two contacts (singular by prop. 4).
struct SubsetTable {
  std::array<std::array<int, 6>, 84> chosen;
  std::array<std::array<int, 3>, 84> complement;
  std::array<bool, 84> singular;
  SubsetTable() {
    int s = 0;
    for (unsigned mask = 0; mask < (1u << 9); ++mask) {
      if (__builtin_popcount(mask) != 6) continue;
      int c = 0, k = 0, full = 0;
      for (int bit = 0; bit < 9; ++bit)
        (mask >> bit & 1u ? chosen[s][c++] : complement[s][k++]) = bit;
      for (int contact = 0; contact < 3; ++contact) full += ((mask >> (3 * contact)) & 7u) == 7u;
      singular[s] = full == 2;
      ++s;
    }
  }
};

const SubsetTable& Subsets() {
  static const SubsetTable table;
  return table;
}

// Scores the 84 subsets of one contact triple's 9 wrenches and merges the best two into `best`.
// The six-by-six minors of a rank-6 matrix W (6 x 9) are, up to one common factor and signs, the
// complementary three-by-three minors of a basis N (9 x 3) of its kernel (Grassmann-Pluecker
// duality: a subspace and its orthogonal complement have the same Pluecker coordinates), so
// each subset's |det| costs one 3x3 determinant; the common factor is fixed by one 6x6
// determinant of the winner.
void ScoreTriple(const WrenchMatrix& wrenches, const int* column, const int* local,
                 const double* d2, int stride, WrenchBasis* best, int* best_local) {
  Eigen::Matrix<double, 6, 9> w9;
  for (int i = 0; i < 9; ++i) w9.col(i) = wrenches.col(column[local[i]]);
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 9>> lu(w9);
  if (lu.rank() < 6) return;  // aligned contacts: no basis in this triple
  const Eigen::Matrix<double, 9, 3> n = lu.kernel();
  const SubsetTable& table = Subsets();
  double top = 0.0, second = 0.0;
  int top_subset = -1;
  for (int s = 0; s < 84; ++s) {
    if (table.singular[s]) continue;
    const auto& k = table.complement[s];
    const double minor = std::abs(n.row(k[0]).dot(n.row(k[1]).cross(n.row(k[2]))));
    const auto& c = table.chosen[s];
    double h2 = 0.0;
    for (int i = 0; i < 6; ++i) {
      const int li = local[c[i]];
      h2 = std::max(h2, d2[li * stride + li]);  // squared length (distance to the origin)
      for (int j = i + 1; j < 6; ++j) h2 = std::max(h2, d2[li * stride + local[c[j]]]);
    }
    const double score = minor / (h2 * h2 * h2);
    if (!(score > second)) continue;
    if (score > top) {
      second = top;
      top = score;
      top_subset = s;
    } else {
      second = score;
    }
  }
  if (top_subset < 0) return;
  Matrix6d b;
  for (int i = 0; i < 6; ++i) b.col(i) = w9.col(table.chosen[top_subset][i]);
  const double q1 = HypertetrahedronQuality(b);
  if (!std::isfinite(q1) || q1 <= 0.0) return;
  const double q2 = second * (q1 / top);
  if (q1 > best->quality) {
    best->runner_up_quality = std::max(best->quality, q2);
    best->quality = q1;
    best->vectors = b;
    for (int i = 0; i < 6; ++i) best_local[i] = local[table.chosen[top_subset][i]];
  } else {
    best->runner_up_quality = std::max(best->runner_up_quality, q1);
  }
}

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

  // Candidate columns (3 per contact) and their squared lengths (diagonal) and pairwise squared
  // distances: the simplex edges of every subset, computed once.
  constexpr int kMaxColumns = 3 * kMaxBasisContacts;
  const int n = 3 * contacts;
  int column[kMaxColumns];
  for (int i = 0; i < contacts; ++i)
    for (int r = 0; r < 3; ++r) column[3 * i + r] = i * cone_edges + reps[r];
  double d2[kMaxColumns * kMaxColumns];
  for (int i = 0; i < n; ++i) {
    d2[i * n + i] = wrenches.col(column[i]).squaredNorm();
    for (int j = 0; j < i; ++j) {
      d2[i * n + j] = d2[j * n + i] =
          (wrenches.col(column[i]) - wrenches.col(column[j])).squaredNorm();
    }
  }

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
        ScoreTriple(wrenches, column, local, d2, n, &best, best_local);
      }
    }
  }
  if (best_local[0] < 0) {
    best.quality = best.runner_up_quality = 0.0;
    return best;
  }
  for (int i = 0; i < 6; ++i) best.columns[i] = column[best_local[i]];
  return best;
}

}  // namespace fcgrasp
