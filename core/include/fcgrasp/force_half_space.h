#pragma once

#include <Eigen/Core>
#include <vector>

#include "fcgrasp/object_model.h"

namespace fcgrasp {

/// Result of OneSidedForces.
struct OneSidedForcesResult {
  /// True when a unit direction d was found with d . f > 0 for every edge force f of every
  /// contact's linearised cone. Then no grasp on this object is force closure: every combination
  /// of contact forces has a positive component along d, so no set of fingers can resist a
  /// disturbance force along -d (a necessary condition, DESIGN.md "necessary check").
  bool one_sided = false;
  /// The certificate d (unit) when one_sided; zero otherwise.
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  /// min over edge forces f of d . f / |f|: the cosine of the smallest angle between d's
  /// half-space boundary and a force, i.e. sin(angular margin). Positive when one_sided.
  double margin = 0.0;
  /// With one_sided: the TRUE Coulomb cones (circular, half-angle atan(mu)) were certified to lie
  /// in one open half-space too (tried along `direction` and along the mean inward normal), so
  /// that no grasp exists whatever the linearisation. When false only the linearised cones (the
  /// planner's) are certified: more edges may reach past the plane.
  bool coulomb_one_sided = false;
  /// Passes over all edge forces the constraint-generation loop made.
  int passes = 0;
};

/// The fast necessary check of the front end: do all friction cones of the object (linearised
/// with `cone_edges` edges of coefficient `mu`, as the planner uses them) lie in one open
/// half-space of R^3? This happens for a single front view of a box, say. Solved as the LP
///   max t  s.t.  d . u_k >= t for every unit edge force u_k,  |d|_inf <= 1
/// by constraint generation: a small LP over an active set of edges, then one pass over all edges
/// that either certifies its d (every u_k . d > 0, checked directly, not trusted from the LP) or
/// adds the most violated edges. When the LP over a subset already has optimum t <= 0 the answer
/// is no. A near-boundary case (|t| below 1e-9) is reported as not one-sided: the claim "no grasp
/// exists" is made only with a certificate. `region` restricts the check to those point indices
/// (empty: all points). Throws std::invalid_argument on a bad mu or edges, or an index out of
/// range.
OneSidedForcesResult OneSidedForces(const ObjectModel& object, double mu, int cone_edges,
                                    const std::vector<int>& region = {});

}  // namespace fcgrasp
