#pragma once

#include <string>

#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// What ExactClosureChecker computes.
struct ExactCheckOptions {
  /// Compute epsilon (facet distances); the verdict alone needs only the hull's predicates.
  bool compute_epsilon = true;
  /// Also solve the closure LP exactly for its margin (about 1 ms for 12 wrenches).
  bool compute_lp_margin = false;
};

/// Exact verdict and quality of a set of primitive wrenches.
struct ExactCheckResult {
  /// The wrenches positively span R^6 (origin strictly inside their convex hull), decided in
  /// exact arithmetic on the given doubles.
  bool force_closure = false;
  /// Exact rank of the wrench set.
  int rank = 0;
  /// Largest radius of an origin-centred ball inside the convex hull (Ferrari-Canny /
  /// Miller-Allen epsilon); 0 when not force closure or not computed.
  double epsilon = 0.0;
  /// Optimum t* of max t s.t. sum l_i w_i = 0, sum l_i = 1, l_i >= t (exact, then rounded):
  /// positive exactly for force closure of a rank-6 set; at most 1/k for k wrenches. 0 unless
  /// compute_lp_margin.
  double lp_margin = 0.0;
  /// Number of facets (simplices) of the triangulated hull; 0 when epsilon was not computed.
  int facets = 0;
  /// Why the set cannot be force closure, when it is degenerate ("rank 5 < 6", "6 wrenches,
  /// fewer than 7", "non-finite wrench entry"); empty otherwise.
  std::string degeneracy;
};

/// The complete force-closure decision of the paper's comparison, in exact arithmetic.
///  - Verdict: the hull of the wrenches from CGAL's 6D triangulation, whose predicates are
///    exact; the origin is strictly inside when an exact orientation test puts it on the inner
///    side of every hull facet. Rank is computed in exact rationals.
///  - Epsilon: the smallest origin-facet distance. Facets whose plane double precision fixes well
///    use a Householder QR; sliver facets (coplanar cone edges: all edges of one contact share a
///    plane) and every facet within 1e-6 of the minimum are recomputed in exact rationals, so
///    the result is the exact minimum, rounded once.
///  - LP margin (optional): the LP above, solved exactly with CGAL's QP solver and Gmpzf.
/// Degenerate input (fewer than 7 wrenches, rank < 6, duplicates, non-finite entries) gives
/// "not force closure" with a reason, never an exception.
class ExactClosureChecker {
 public:
  /// A checker that computes what `options` asks for in every Check.
  explicit ExactClosureChecker(const ExactCheckOptions& options = {}) : options_(options) {}

  /// Verdict, rank, LP margin and (by default) epsilon of `wrenches`. Throws
  /// std::invalid_argument when epsilon is asked of more than kMaxHullWrenches wrenches.
  ExactCheckResult Check(const WrenchMatrix& wrenches) const;

 private:
  ExactCheckOptions options_;
};

}  // namespace fcgrasp
