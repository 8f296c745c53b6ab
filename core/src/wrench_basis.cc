#include "fcgrasp/wrench_basis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "format.h"

namespace fcgrasp {
namespace {

// sqrt(7) / 8: |det| of a regular 6-simplex with unit edges, {0, w_1..w_6}.
constexpr double kRegularSimplexDet = 0.33071891388307382;

// Index of the pair (i, j), i <= j < 9, in a packed upper triangle of 45 entries.
constexpr int PackedPair(int i, int j) { return i * 9 - i * (i - 1) / 2 + (j - i); }

// The 81 non-singular six-subsets of 9 columns (3 contacts x 3 edges): each subset's chosen
// columns, its complementary triple, and the 21 packed pairs (its 6 lengths and 15 distances)
// whose largest is the longest simplex edge h_max^2. The 3 subsets that hold all 3 edges of
// two contacts are singular by prop. 4 and are left out.
struct SubsetTable {
  static constexpr int kCount = 81;
  std::array<std::array<int, 6>, kCount> chosen;
  std::array<std::array<int, 3>, kCount> complement;
  std::array<std::array<unsigned char, 21>, kCount> pairs;
  SubsetTable() {
    int s = 0;
    for (unsigned mask = 0; mask < (1u << 9); ++mask) {
      if (__builtin_popcount(mask) != 6) continue;
      int full = 0;
      for (int contact = 0; contact < 3; ++contact) full += ((mask >> (3 * contact)) & 7u) == 7u;
      if (full == 2) continue;
      int c = 0, k = 0;
      for (int bit = 0; bit < 9; ++bit)
        (mask >> bit & 1u ? chosen[s][c++] : complement[s][k++]) = bit;
      int p = 0;
      for (int i = 0; i < 6; ++i)
        for (int j = i; j < 6; ++j)
          pairs[s][p++] = static_cast<unsigned char>(PackedPair(chosen[s][i], chosen[s][j]));
      ++s;
    }
  }
};

const SubsetTable& Subsets() {
  static const SubsetTable table;
  return table;
}

// A basis (9 x 3, row-major) of the kernel of the 6 x 9 matrix `a` (column-major, modified in
// place) by Gaussian elimination with complete pivoting. False when the rank is below 6, by the
// rank rule of Eigen's FullPivLU: a pivot at most 9 eps times the first one counts as zero.
bool Kernel6x9(double a[9][6], double n[9][3]) {
  int col_of[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};  // column at each position
  double first_pivot = 0.0;
  for (int k = 0; k < 6; ++k) {
    int pr = k, pc = k;
    double best = -1.0;
    for (int c = k; c < 9; ++c)
      for (int r = k; r < 6; ++r)
        if (std::abs(a[c][r]) > best) {
          best = std::abs(a[c][r]);
          pr = r;
          pc = c;
        }
    if (k == 0) first_pivot = best;
    if (!(best > 9.0 * std::numeric_limits<double>::epsilon() * first_pivot)) return false;
    if (pc != k) {
      for (int r = 0; r < 6; ++r) std::swap(a[k][r], a[pc][r]);
      std::swap(col_of[k], col_of[pc]);
    }
    if (pr != k)
      for (int c = 0; c < 9; ++c) std::swap(a[c][k], a[c][pr]);
    const double inv = 1.0 / a[k][k];
    for (int r = k + 1; r < 6; ++r) {
      const double f = a[k][r] * inv;
      if (f == 0.0) continue;
      for (int c = k + 1; c < 9; ++c) a[c][r] -= f * a[c][k];
    }
  }
  // For free position 6 + t: x = 1 there, 0 at the other free positions, and U x_pivot = -a_f.
  for (int t = 0; t < 3; ++t) {
    double x[6];
    for (int r = 5; r >= 0; --r) {
      double s = -a[6 + t][r];
      for (int c = r + 1; c < 6; ++c) s -= a[c][r] * x[c];
      x[r] = s / a[r][r];
    }
    for (int c = 0; c < 6; ++c) n[col_of[c]][t] = x[c];
    for (int f = 0; f < 3; ++f) n[col_of[6 + f]][t] = f == t ? 1.0 : 0.0;
  }
  return true;
}

// Scores the 81 non-singular subsets of one contact triple's 9 wrenches and merges the best two
// into `best`. The six-by-six minors of a rank-6 matrix W (6 x 9) are, up to one common factor
// and signs, the complementary three-by-three minors of a basis N (9 x 3) of its kernel
// (Grassmann-Pluecker duality: a subspace and its orthogonal complement have the same Pluecker
// coordinates), so each subset's |det| costs one 3x3 determinant; the common factor is fixed by
// one 6x6 determinant of the winner.
void ScoreTriple(const WrenchMatrix& wrenches, const int* column, const int* local,
                 const double* d2, int stride, WrenchBasis* best, int* best_local) {
  double a[9][6];
  for (int i = 0; i < 9; ++i)
    for (int r = 0; r < 6; ++r) a[i][r] = wrenches(r, column[local[i]]);
  double n[9][3];
  if (!Kernel6x9(a, n)) return;  // aligned contacts: no basis in this triple
  double packed[45];
  for (int i = 0; i < 9; ++i)
    for (int j = i; j < 9; ++j) packed[PackedPair(i, j)] = d2[local[i] * stride + local[j]];
  const SubsetTable& table = Subsets();
  double top = 0.0, second = 0.0;
  int top_subset = -1;
  for (int s = 0; s < SubsetTable::kCount; ++s) {
    const auto& k = table.complement[s];
    const double* u = n[k[0]];
    const double* v = n[k[1]];
    const double* w = n[k[2]];
    const double minor = std::abs(u[0] * (v[1] * w[2] - v[2] * w[1]) -
                                  u[1] * (v[0] * w[2] - v[2] * w[0]) +
                                  u[2] * (v[0] * w[1] - v[1] * w[0]));
    const auto& p = table.pairs[s];
    // Three independent maxima, so the loop is not one chain of dependent maxsd.
    double h2a = packed[p[0]], h2b = packed[p[1]], h2c = packed[p[2]];
    for (int i = 3; i < 21; i += 3) {
      h2a = std::max(h2a, packed[p[i]]);
      h2b = std::max(h2b, packed[p[i + 1]]);
      h2c = std::max(h2c, packed[p[i + 2]]);
    }
    const double h2 = std::max(h2a, std::max(h2b, h2c));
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
  for (int i = 0; i < 6; ++i) b.col(i) = wrenches.col(column[local[table.chosen[top_subset][i]]]);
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
