#pragma once

// Every numerical tolerance of fcgrasp, with its unit, its kind and why it has that value.

namespace fcgrasp {

/// Smallest accepted length of an input normal, absolute, in the input's units. Shorter normals
/// have no reliable direction and are rejected as invalid input rather than normalised.
inline constexpr double kMinNormalNorm = 1e-12;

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

/// Pivot tolerance of the dense simplex method (absolute, on O(1) scaled tableau entries).
inline constexpr double kSimplexPivot = 1e-12;

}  // namespace fcgrasp
