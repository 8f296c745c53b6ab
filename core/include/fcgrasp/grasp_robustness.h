#pragma once

#include <vector>

#include "fcgrasp/object_model.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// How much friction a grasp needs and how much normal error it withstands, both with UNIFORM
/// cones (every contact the same coefficient) linearised with `cone_edges` edges around the
/// model's normals, as the planner linearises. Force closure of such cones grows with the
/// coefficient (each pyramid contains the narrower ones), so each figure is a threshold.
struct GraspRobustness {
  /// The smallest coefficient at which the contacts are force closure (the friction-sweep
  /// metric of the GraspNet-1Billion API); +infinity when they are not even at FrictionCone's
  /// kMaxMu.
  double min_mu = 0.0;
  /// atan(mu) - atan(min_mu), radians: the largest angle by which every contact's cone of
  /// coefficient mu can be narrowed with the grasp still force closure, that is the normal
  /// errors, up to that angle at every contact at once, that it withstands (Zheng & Qian 2005).
  /// Negative when the contacts are not force closure at mu.
  double normal_tolerance = 0.0;
};

/// Angular resolution of MeasureGraspRobustness, radians (absolute): the search stops when its
/// bracket is this narrow, 6e-5 degrees, well inside the 0.01 degrees that the tests check
/// on each side with the exact checker.
inline constexpr double kRobustnessResolution = 1e-6;

/// The primitive wrenches of `contacts`, each with the cone of coefficient `mu` (>= 0) and
/// `cone_edges` edges around its model normal, contact after contact.
WrenchMatrix UniformConeWrenches(const ObjectModel& object, const std::vector<int>& contacts,
                                 double mu, int cone_edges);

/// Both figures, by bisection on the cone's half-angle with the complete LP (LpClosureTest) as
/// the decision: 2 LPs for contacts that close with any friction (a sphere's), about 20 for
/// the others. `mu` is the user's coefficient the tolerance is measured
/// from. `closes_at_mu`: the caller knows the contacts are force closure at mu (the planner's
/// grasps are, with cones no wider), which saves the rank and one LP. Throws
/// std::invalid_argument on an index outside the object, mu or cone_edges that FrictionCone
/// rejects.
GraspRobustness MeasureGraspRobustness(const ObjectModel& object, const std::vector<int>& contacts,
                                       double mu, int cone_edges, bool closes_at_mu = false);

}  // namespace fcgrasp
