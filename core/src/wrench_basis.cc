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

// The 84 six-subsets of 9 columns (3 contacts x 3 edges) as bit masks, and whether the subset
// holds all 3 edges of two contacts (singular by prop. 4).
struct SubsetTable {
  std::vector<unsigned> masks;
  std::vector<bool> singular;
  SubsetTable() {
    for (unsigned mask = 0; mask < (1u << 9); ++mask) {
      if (__builtin_popcount(mask) != 6) continue;
      int full_contacts = 0;
      for (int c = 0; c < 3; ++c) full_contacts += ((mask >> (3 * c)) & 7u) == 7u;
      masks.push_back(mask);
      singular.push_back(full_contacts == 2);
    }
  }
};

const SubsetTable& Subsets() {
  static const SubsetTable table;
  return table;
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

  // Candidate columns (3 per contact) and their squared lengths and pairwise squared distances:
  // the simplex edges of every subset come from these, computed once.
  const int n = 3 * contacts;
  std::vector<int> column(n);
  for (int i = 0; i < contacts; ++i)
    for (int r = 0; r < 3; ++r) column[3 * i + r] = i * cone_edges + reps[r];
  std::vector<double> d2(static_cast<size_t>(n) * n);
  std::vector<double> len2(n);
  for (int i = 0; i < n; ++i) {
    len2[i] = wrenches.col(column[i]).squaredNorm();
    for (int j = 0; j < n; ++j)
      d2[i * n + j] = (wrenches.col(column[i]) - wrenches.col(column[j])).squaredNorm();
  }

  WrenchBasis best;
  const SubsetTable& table = Subsets();
  Matrix6d m;
  int local[9];
  int chosen[6];
  for (int a = 0; a < contacts; ++a) {
    for (int b = a + 1; b < contacts; ++b) {
      for (int c = b + 1; c < contacts; ++c) {
        for (int r = 0; r < 3; ++r) {
          local[r] = 3 * a + r;
          local[3 + r] = 3 * b + r;
          local[6 + r] = 3 * c + r;
        }
        for (size_t s = 0; s < table.masks.size(); ++s) {
          ++best.subsets_scored;
          if (table.singular[s]) continue;  // Q = 0 by prop. 4.
          int k = 0;
          for (int bit = 0; bit < 9; ++bit)
            if (table.masks[s] >> bit & 1u) chosen[k++] = local[bit];
          double h2 = 0.0;
          double hadamard = 1.0;  // |det| <= product of column lengths.
          for (int i = 0; i < 6; ++i) {
            h2 = std::max(h2, len2[chosen[i]]);
            hadamard *= len2[chosen[i]];
            for (int j = i + 1; j < 6; ++j) h2 = std::max(h2, d2[chosen[i] * n + chosen[j]]);
          }
          const double scale = h2 * h2 * h2 * kRegularSimplexDet;
          // Cannot beat the runner-up, so cannot change either of the two best.
          if (std::sqrt(hadamard) <= best.runner_up_quality * scale) continue;
          for (int i = 0; i < 6; ++i) m.col(i) = wrenches.col(column[chosen[i]]);
          const double q = std::abs(Determinant6(m)) / scale;
          // Overflow (inf / inf) on absurd input gives NaN: such a subset is no basis.
          if (!std::isfinite(q) || q <= best.runner_up_quality) continue;
          if (q <= best.quality) {
            best.runner_up_quality = q;
          } else {
            best.runner_up_quality = best.quality;
            best.quality = q;
            best.vectors = m;
            for (int i = 0; i < 6; ++i) best.columns[i] = column[chosen[i]];
          }
        }
      }
    }
  }
  return best;
}

}  // namespace fcgrasp
