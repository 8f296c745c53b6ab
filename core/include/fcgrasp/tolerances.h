#pragma once

// Every numerical tolerance of fcgrasp, with its unit, its kind and why it has that value.

namespace fcgrasp {

/// Smallest accepted length of an input normal, absolute, in the input's units. Shorter normals
/// have no reliable direction and are rejected as invalid input rather than normalised.
inline constexpr double kMinNormalNorm = 1e-12;
/// Absolute: a normal whose norm is within this of 1 counts as unit and is not divided by its
/// norm (4 ulp at 1; the round-off of normalising a vector is about 1 ulp).
inline constexpr double kUnitNormTolerance = 4 * 2.220446049250313e-16;

/// Points are "aligned" (prop. 6 does not apply) when the largest triangle they span has an
/// area below this fraction of rho^2 (relative to the squared torque scale). 1e-8 rho^2 is a
/// triangle whose height is about 1e-8 of the object size: far below any sensor resolution, so
/// only truly collinear or coincident contacts are rejected.
inline constexpr double kAlignedAreaRelative = 1e-8;

/// A basis whose normalised hypertetrahedron quality (eq. 4, regular simplex = 1) is below this
/// is treated as singular and never used by the sufficient test. Q bounds cond(B) from above by
/// roughly 1/Q, so with Q >= 1e-6 a backward-stable solve would err by about 1e-10 relative; the
/// explicit B^-1 of the hot path can err by up to cond^2 * eps (about 1e-4) in the worst case,
/// which is why every acceptance is re-decided by SufficientClosureTest::Confirms (LU solve).
inline constexpr double kMinBasisQuality = 1e-6;

/// The sufficient test (prop. 7) accepts only when every beta_i < -kSufficientTestMarginRelative
/// * max_i |beta_i| (relative). The margin can only turn a borderline acceptance into a
/// rejection, never the reverse, so the fast test stays sound under round-off.
inline constexpr double kSufficientTestMarginRelative = 1e-6;

/// Rank decisions on wrench sets: a singular value below this fraction of the largest one is
/// treated as zero (relative). Primitive wrenches are O(1) after the torque scaling of
/// DESIGN.md, so 1e-9 separates true rank deficiency from round-off (about 1e-15) with room.
inline constexpr double kRankRelative = 1e-9;

/// The LP closure test declares force closure when its optimal weight margin t* (the smallest
/// convex weight of a wrench in a zero-sum combination, at most 1/k for k wrenches) exceeds
/// this value (absolute, dimensionless). Smaller margins are boundary cases, reported as not
/// force closure.
inline constexpr double kLpMarginAbsolute = 1e-10;

/// The double description of cone(W) (cone_closure_test.h) counts a generator as on a ray's
/// hyperplane when their unit vectors' dot product, in the coordinates of the basis B, is within
/// this (absolute). Round-off there is about 1e-15. A generator truly that close to a hyperplane
/// (a degenerate, nearly flat ridge) can be misclassified, which may drop a facet and enlarge
/// the described cone; that is why the planner re-decides every cone-test acceptance by the
/// complete LP. On the test objects the facets equal a brute-force enumeration.
inline constexpr double kConeFacetTolerance = 1e-10;

/// The cone test accepts -gamma only when every unit facet normal h has h.(-gamma) above this
/// fraction of |gamma| (relative): far above the round-off of the facet normals.
inline constexpr double kConeAcceptMargin = 1e-8;

/// Pivot tolerance of the dense simplex method (absolute, on O(1) scaled tableau entries). At
/// 1e-12 the degenerate LPs of grid objects (the box) pivoted on near-zero entries and ended on
/// infeasible points (residual 7e-5); at 1e-9 every solve certified (A x = b, x >= 0 to 1e-9).
inline constexpr double kSimplexPivot = 1e-9;

/// FilteredClosureChecker: relative (to |facet normal| |lifted point|, both about 1). A side
/// value of the double description must be at least this far from 0 to be trusted: the
/// round-off of a side is about 1e-15 for a start basis within kFilterConditioning, so this is
/// a million times it; a set with a closer value goes to the exact checker.
inline constexpr double kFilterMargin = 1e-9;
/// FilteredClosureChecker: largest 1-norm condition number of the 7 x 7 start basis it trusts.
inline constexpr double kFilterConditioning = 1e6;

}  // namespace fcgrasp
