#pragma once

#include <array>

#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// Verdict of the cone test on one candidate.
struct ConeTestResult {
  /// The candidate closes the grasp.
  bool force_closure = false;
  /// Smallest normalised facet distance min_f h_f . (-g) / |g| of the tested force's wrench g
  /// inside cone(W) (for the whole cone, of the best of the forces tried: edges, axis, a few
  /// fixed weights, the LP's): in (0, 1] when accepted, the depth of the completion; <= 0 when
  /// rejected. When the complete LP decided (overflowed(), or round-off in the game), that LP's
  /// weight margin instead.
  double margin = 0.0;
};

/// The complete test of DESIGN.md "Beyond the paper": for first contacts with wrench set W, one
/// more wrench gamma closes the grasp exactly when -gamma lies in the interior of cone(W).
///
/// The constructor computes the H-representation {x : H x >= 0} of cone(W) once: the facet
/// normals are the extreme rays of the polar cone {h : W^T h >= 0}, found by the double
/// description method (Motzkin; Fukuda & Prodon 1996) started from the simplicial cone of a
/// basis B of W and adding the other generators one at a time, with the combinatorial adjacency
/// test. It works in B^-1 coordinates, where the basis generators are the unit vectors, so the
/// arithmetic is as well conditioned as B. A cone(W) that contains a line is handled the same
/// way (the polar cone is then lower-dimensional, still pointed since rank W = 6).
///
/// Each candidate force then costs at most |H| dot products of length 6, stopping at the first
/// facet it violates (Accepts). For the nth finger's whole linearised cone (TestCone, edge
/// wrenches e_1..e_m) the candidate closes the grasp exactly when some convex combination of
/// the edges has -g in int cone(W): with M = -H E, when max over the simplex of min_f (M l)_f is
/// positive, a tiny LP over the m edge weights; a row of M with no positive entry rejects at
/// once and an edge or the axis that passes accepts at once, so the LP runs only in between.
///
/// Tolerance policy (tolerances.h): a generator counts as on a hyperplane when its normalised
/// distance is below kConeFacetTolerance; a candidate is accepted only when every facet margin
/// exceeds kConeAcceptMargin (relative to |g|), so round-off turns borderline acceptances into
/// rejections. Generators misclassified near a hyperplane could drop a facet (see
/// kConeFacetTolerance), so an acceptance is not a proof by itself: the planner re-decides every
/// acceptance it reports by the complete LP, and callers of this class should do the same.
///
/// Not thread-safe: Accepts reorders its facet visit (the last facet that rejected a candidate
/// is tried first), which changes the cost, never the verdict, and TestCone keeps scratch
/// matrices. One instance per thread.
class ConeClosureTest {
 public:
  /// Most generators (first-contact wrenches) and facets the enumeration takes; beyond them
  /// (only for large (n-1) m) the test decides every candidate with the complete LP instead
  /// (overflowed()), which is slower, not less exact.
  static constexpr int kMaxGenerators = 64;
  /// Most facets the enumeration keeps; one more and the test overflows (see kMaxGenerators).
  static constexpr int kMaxFacets = 4096;

  /// `basis_columns`: six columns of `first_wrenches` that form a well-conditioned basis (the
  /// planner passes FindBestBasis's). When they are singular the test reports closes_nothing()
  /// if rank W < 6, and otherwise picks its own basis.
  ConeClosureTest(const WrenchMatrix& first_wrenches, const std::array<int, 6>& basis_columns);
  /// Picks a basis by column-pivoted QR.
  explicit ConeClosureTest(const WrenchMatrix& first_wrenches);

  /// cone(W) is all of R^6: the first contacts already close.
  bool already_closes() const { return full_rank_ && !overflow_ && normals_.cols() == 0; }
  /// rank(W) < 6 (or W holds a NaN or an infinity): no single wrench can complete the grasp.
  bool closes_nothing() const { return !full_rank_; }
  /// More than kMaxFacets facets: candidates are decided by the complete LP.
  bool overflowed() const { return overflow_; }
  /// Number of facets found.
  int facets() const { return static_cast<int>(normals_.cols()); }
  /// Unit facet normals (rows of H), one per column.
  const WrenchMatrix& facet_normals() const { return normals_; }
  /// TestCone calls that needed the game LP, and those of them that round-off sent on to the
  /// complete LP (expected 0): what the tests watch.
  long games() const { return games_; }
  /// TestCone calls whose game LP round-off sent on to the complete LP (expected 0).
  long lp_fallbacks() const { return lp_fallbacks_; }

  /// The hot path for a force wrench of unit length (the planner normalises its candidates
  /// once): true when -unit_gamma lies in cone(W) with every facet margin above
  /// kConeAcceptMargin. Same verdict as TestForce(unit_gamma).force_closure.
  bool Accepts(const Wrench& unit_gamma) const;
  /// Does the single force wrench `gamma` (the nth finger's normal force) close the grasp?
  ConeTestResult TestForce(const Wrench& gamma) const;
  /// Does some force of the nth finger's linearised cone (its edge wrenches, one per column)
  /// close the grasp?
  ConeTestResult TestCone(const WrenchMatrix& edge_wrenches) const;

 private:
  void Build(const WrenchMatrix& w, const std::array<int, 6>& basis_columns);
  ConeTestResult LpFallback(const WrenchMatrix& extra) const;

  bool full_rank_ = false;
  bool overflow_ = false;
  WrenchMatrix first_;
  WrenchMatrix normals_;
  mutable int first_facet_ = 0;
  mutable long games_ = 0;
  mutable long lp_fallbacks_ = 0;
  mutable WrenchMatrix unit_;    // TestCone's unit edges
  mutable Eigen::MatrixXd depth_;  // and their facet depths
};

}  // namespace fcgrasp
