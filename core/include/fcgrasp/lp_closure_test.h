#pragma once

#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// Verdict of a complete force-closure test on a set of wrenches.
struct ClosureVerdict {
  /// True when the wrenches positively span R^6 (the origin is strictly inside their hull).
  bool force_closure = false;
  /// Rank of the wrench set (force closure needs 6).
  int rank = 0;
  /// Optimal t* of the LP below: the largest t such that some combination sum_i l_i w_i = 0 with
  /// sum_i l_i = 1 has every l_i >= t. Positive exactly for force closure (given rank 6).
  double margin = 0.0;
};

/// Complete force-closure decision by linear programming (double precision). The wrenches
/// w_1..w_k positively span R^6 exactly when they have rank 6 and some combination with every
/// weight strictly positive sums to zero (Goldman & Tucker; paper prop. 1-2). This solves
///   max t  s.t.  sum_i l_i w_i = 0,  sum_i l_i = 1,  l_i >= t >= 0
/// with a dense two-phase simplex (Dantzig's rule, then Bland's), and reports force closure
/// when rank == 6 and t* > kLpMarginAbsolute. Boundary cases (origin on the hull) are reported
/// as not force closure. Fewer than 7 wrenches, or any non-finite entry, give "not force closure".
/// It is the complete test the synthesis loop uses to reject first n-1 contacts that already
/// close; a few microseconds for 9 wrenches.
/// `known_full_rank`: the caller knows the wrenches have rank 6 (they hold a basis of quality
/// >= kMinBasisQuality), so the rank-revealing QR is skipped and `rank` reports 6.
ClosureVerdict LpClosureTest(const WrenchMatrix& wrenches, bool known_full_rank = false);

}  // namespace fcgrasp
