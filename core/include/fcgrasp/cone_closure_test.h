#pragma once

#include <vector>

#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// Verdict of the cone test on one candidate.
struct ConeTestResult {
  /// The candidate closes the grasp.
  bool force_closure = false;
  /// Smallest normalised facet distance of -gamma inside cone(W), positive when accepted; for
  /// the whole-cone test, that of its best edge or axis, or the LP margin when the LP decided.
  double margin = 0.0;
};

/// The complete test of DESIGN.md "Beyond the paper": for first contacts with wrench set W, one
/// more wrench gamma closes the grasp exactly when -gamma lies in the interior of cone(W).
/// The constructor computes the H-representation {x : H x >= 0} of cone(W) once, from the
/// hyperplanes spanned by 5 of its generators that leave every generator on one side (a facet
/// of a full-dimensional cone of k vectors in R^6 is among these C(k, 5)); a cone containing a
/// line is handled the same way (its facets contain the line). Each candidate force then costs
/// one |H| x 6 product (TestForce). The candidate's whole linearised cone (TestCone) is accepted
/// when one of its edges or its axis passes TestForce, and otherwise decided completely by
/// LpClosureTest on W and the edges together (an LP of (n-1) m + m weights; a tiny LP over the
/// m edge weights alone is left for later).
/// Tolerance policy: a hyperplane counts as a facet when no generator lies more than
/// kConeFacetTolerance (relative) on its wrong side, which can only shrink the described cone;
/// and a candidate is accepted only when every facet margin exceeds kConeAcceptMargin, so
/// round-off can turn acceptances into rejections, never the reverse.
class ConeClosureTest {
 public:
  explicit ConeClosureTest(const WrenchMatrix& first_wrenches);

  /// cone(W) is all of R^6: the first contacts already close.
  bool already_closes() const { return full_rank_ && facets_.empty(); }
  /// rank(W) < 6: no single wrench can complete the grasp.
  bool closes_nothing() const { return !full_rank_; }
  /// Number of facets found.
  int facets() const { return static_cast<int>(facets_.size()); }
  /// Unit facet normals (rows of H), one per column.
  const WrenchMatrix& facet_normals() const { return normals_; }

  /// Does the single force wrench `gamma` (the nth finger's normal force) close the grasp?
  ConeTestResult TestForce(const Wrench& gamma) const;
  /// Does some force of the nth finger's linearised cone (its edge wrenches, one per column)
  /// close the grasp? Exactly when some convex combination g of the edges has H g < 0.
  ConeTestResult TestCone(const WrenchMatrix& edge_wrenches) const;

 private:
  bool full_rank_ = false;
  WrenchMatrix first_;
  std::vector<Wrench> facets_;
  WrenchMatrix normals_;
};

}  // namespace fcgrasp
