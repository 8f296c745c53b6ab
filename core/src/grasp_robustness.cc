#include "fcgrasp/grasp_robustness.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fcgrasp/friction_cone.h"
#include "fcgrasp/lp_closure_test.h"
#include "format.h"

namespace fcgrasp {
namespace {

// Edge j of a contact is -n + s d_j, so its wrench is w(-n) + s w(d_j): the wrenches of
// `contacts` at any coefficient s are base + s tangent.
void BaseAndTangent(const ObjectModel& object, const std::vector<int>& contacts, int cone_edges,
                    WrenchMatrix* base, WrenchMatrix* tangent) {
  const FrictionCone unit(1.0, cone_edges);
  const Eigen::Index columns = static_cast<Eigen::Index>(contacts.size()) * cone_edges;
  base->resize(6, columns);
  tangent->resize(6, columns);
  Eigen::Matrix3Xd edges(3, cone_edges);
  for (size_t c = 0; c < contacts.size(); ++c) {
    const int i = contacts[c];
    if (i < 0 || i >= object.size()) {
      internal::ThrowInvalid("contact index ", i, " is outside the object's ", object.size(),
                             " points");
    }
    const Eigen::Vector3d n = object.normals().col(i);
    unit.Edges(n, &edges);
    const Wrench normal = object.WrenchAt(i, -n);
    for (int j = 0; j < cone_edges; ++j) {
      const Eigen::Index col = static_cast<Eigen::Index>(c) * cone_edges + j;
      base->col(col) = normal;
      tangent->col(col) = object.WrenchAt(i, edges.col(j) + n);
    }
  }
}

}  // namespace

WrenchMatrix UniformConeWrenches(const ObjectModel& object, const std::vector<int>& contacts,
                                 double mu, int cone_edges) {
  WrenchMatrix base, tangent;
  BaseAndTangent(object, contacts, cone_edges, &base, &tangent);
  return base + mu * tangent;
}

GraspRobustness MeasureGraspRobustness(const ObjectModel& object, const std::vector<int>& contacts,
                                       double mu, int cone_edges, bool closes_at_mu) {
  const FrictionCone validated(mu, cone_edges);  // throws on a bad mu or edge count
  WrenchMatrix base, tangent;
  BaseAndTangent(object, contacts, cone_edges, &base, &tangent);
  WrenchMatrix w(6, base.cols());
  GraspRobustness out;
  const double top = std::atan(mu);
  // For every coefficient > 0 the edges of a contact span its normal and both tangents, so the
  // rank is the same at every angle: decided once.
  ClosureVerdict at_mu;
  at_mu.rank = 6;
  at_mu.force_closure = true;
  if (!closes_at_mu) {
    w = base + mu * tangent;
    at_mu = LpClosureTest(w);
  }
  auto closes = [&](double angle) {
    w = base + std::tan(angle) * tangent;
    return LpClosureTest(w, true).force_closure;
  };
  // Force closure at hi; not at lo, or only within the resolution (without friction, 7 or more
  // fingers can close: their threshold is then reported as the resolution).
  double lo = 0.0, hi = top;
  if (at_mu.rank < 6) {
    hi = std::numeric_limits<double>::infinity();
  } else if (!at_mu.force_closure) {
    lo = top;
    hi = std::atan(FrictionCone::kMaxMu);
    if (!closes(hi)) hi = std::numeric_limits<double>::infinity();
  }
  if (std::isinf(hi)) {
    out.min_mu = std::numeric_limits<double>::infinity();
    out.normal_tolerance = -std::numeric_limits<double>::infinity();
    return out;
  }
  // Contacts whose normals meet in one point (all of a sphere's) close with any friction at
  // all: one LP at the resolution settles them. The others are bisected. (The LP's margin is no
  // guide to the threshold: it measures the weights of a positive combination, and stays near
  // its value at mu until the threshold, where it drops to 0.)
  const double tiny = std::min(kRobustnessResolution, top);
  if (lo == 0.0 && closes(tiny)) hi = tiny;
  while (hi - lo > kRobustnessResolution) {
    const double mid = 0.5 * (lo + hi);
    (closes(mid) ? hi : lo) = mid;
  }
  out.min_mu = std::tan(hi);
  out.normal_tolerance = top - hi;
  return out;
}

}  // namespace fcgrasp
