#pragma once

#include <array>

#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// Normalised hypertetrahedron quality of a 6D basis (paper eq. 4):
///   Q = |det[w_1..w_6]| / (h_max^6 * sqrt(7) / 8),
/// h_max the longest edge of the simplex {0, w_1, ..., w_6}. A regular 6-simplex with edge a has
/// |det| = a^6 sqrt(7) / 8, so it scores exactly 1; a singular set scores 0.
double HypertetrahedronQuality(const Matrix6d& basis);

/// Determinant of a 6x6 matrix by Gaussian elimination with partial pivoting (a fixed-size
/// routine about twice as fast as Eigen's generic one at this size).
double Determinant6(const Matrix6d& m);

/// Only the first kMaxBasisContacts contacts take part in bases: C(10, 3) = 120 contact triples,
/// 9,720 determinants at most, whatever n. The first contacts are drawn at random, so for
/// n - 1 > 10 this scores the bases of a random subset of 10 of them.
inline constexpr int kMaxBasisContacts = 10;

/// The best-quality basis found among the wrenches of the first n-1 fingers.
struct WrenchBasis {
  /// The basis vectors b_1..b_6 as columns.
  Matrix6d vectors = Matrix6d::Zero();
  /// Column of each basis vector in the wrench matrix it was taken from.
  std::array<int, 6> columns{{-1, -1, -1, -1, -1, -1}};
  /// Normalised hypertetrahedron quality (eq. 4) of `vectors`; 0 when no basis exists.
  double quality = 0.0;
  /// Best quality among the other subsets considered (equal to `quality` when two bases tie, as
  /// they do on symmetric objects: then which one is "best" depends on the order of contacts).
  double runner_up_quality = 0.0;
  /// Number of 6-subsets whose quality was considered.
  int subsets_scored = 0;
};

/// Best basis (largest eq. 4 quality) of the wrenches of k >= 3 contacts with m edges each,
/// stored contact after contact (column i*m + j is edge j of contact i).
///
/// Selection, which stays cheap for any m and n: for every triple of contacts, and 3 edges of
/// each, all C(9,6) = 84 six-subsets are considered. By prop. 3 the lines of one contact have
/// rank 3, so a basis never holds more than 3 wrenches of one contact, and for m > 3 the edges
/// floor(k m / 3), k = 0, 1, 2 (the most evenly spread triple) represent the contact. The
/// 3 subsets that take all 3 edges of two contacts are singular by prop. 4 (all their lines meet
/// the line through the two contacts) and score 0 without computation. The other 81 |det| are the
/// complementary 3x3 minors of a kernel basis of the triple's 6 x 9 wrench matrix, up to one
/// factor that a 6x6 determinant of the winner fixes (Grassmann-Pluecker duality). For m = 3
/// and n = 4 this is exactly all 84 six-subsets of the 9 wrenches; in general it costs
/// C(min(k, kMaxBasisContacts), 3) triples of one 6x9 LU and 81 3x3 minors, independent of m
/// (m = 8 would otherwise need C(24,6) = 134,596 determinants for n = 4). Bases that mix 4 or
/// more contacts are not considered.
/// Throws std::invalid_argument when `cone_edges` < 3 or the columns are not k*m with k >= 3.
WrenchBasis FindBestBasis(const WrenchMatrix& wrenches, int cone_edges);

}  // namespace fcgrasp
