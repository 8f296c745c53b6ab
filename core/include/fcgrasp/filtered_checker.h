#pragma once

#include "fcgrasp/exact_checker.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// Counters of FilteredClosureChecker: how many sets each path decided.
struct FilteredCheckStats {
  long filtered = 0;  ///< decided in double precision, every decision certain by its margin
  long exact = 0;     ///< sent to the exact checker (near-degenerate, near the boundary, k > 64)
};

/// The exact checker's verdict and epsilon, fast: a floating-point filter in front of
/// ExactClosureChecker, as CGAL's filtered predicates put one in front of exact arithmetic.
///  - The facets of conv(W) are the extreme rays of the polar of the cone over the lifted
///    wrenches (w_j, 1) in R^7, enumerated by the double description method in double precision
///    (the complete cone test's method, one dimension up), started from 7 generators chosen by
///    pivoted QR. The origin is inside a facet (a; b), a . w + b >= 0, when b > 0; epsilon is the
///    smallest b / |a| (Ferrari-Canny).
///  - Every sign the enumeration decides (a generator's side of a facet, the origin's) must clear
///    kFilterMargin, a million times the round-off of its computation; the hull must be
///    simplicial, the start basis well conditioned, and each final facet must hold its 6 points
///    to 1e-11 and every other point beyond kFilterMargin. Then the enumeration took the same
///    branches as an exact one would, and the verdict is the exact one.
///  - Anything else (a near-degenerate set, an origin near the hull's boundary, rank < 6, more
///    than 64 wrenches, the LP margin asked for) goes to ExactClosureChecker.
/// The verdict always equals ExactClosureChecker's; epsilon equals it to 1e-10 relative (2e-11
/// seen on sliver facets, 1e-16 usually): the exact checker rounds the exact minimum once, this
/// one computes the minimum in double. Before the hull, ten relaxation steps look for a
/// direction every wrench points along (certified "not force closure"). 8 us against 315 us
/// (median) for 12 wrenches (m = 3, n = 4); 290 us against 35 ms for 32 (m = 8).
class FilteredClosureChecker {
 public:
  /// A checker that computes what `options` asks for, as ExactClosureChecker(options) does.
  explicit FilteredClosureChecker(const ExactCheckOptions& options = {})
      : options_(options), exact_(options) {}

  /// As ExactClosureChecker::Check. `stats`, when given, counts the path taken.
  ExactCheckResult Check(const WrenchMatrix& wrenches, FilteredCheckStats* stats = nullptr) const;

 private:
  ExactCheckOptions options_;
  ExactClosureChecker exact_;
};

}  // namespace fcgrasp
