#pragma once

// An independent force-closure check for the tests: no code shared with the planner's tests.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "fcgrasp/friction_cone.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp::test {

/// Residual ||A x - b|| of the non-negative least-squares solution (Lawson & Hanson 1974).
double NnlsResidual(const Eigen::MatrixXd& a, const Eigen::VectorXd& b);

/// True when the columns of `w` positively span R^6, decided as "each of the 12 vectors +-e_k is a
/// non-negative combination of them" (residual below `tolerance`): cone(W) holds a positively
/// spanning set exactly when it is all of R^6.
bool OraclePositivelySpans(const WrenchMatrix& w, double tolerance = 1e-9);

/// Assertion form of OraclePositivelySpans, naming the first direction that is not reached.
::testing::AssertionResult PositivelySpans(const WrenchMatrix& w, double tolerance = 1e-9);

/// The exact checker's verdict (exact_checker.h) as an assertion: the invariant every grasp a
/// planner reports must pass, whatever test accepted it.
::testing::AssertionResult ExactlyForceClosure(const WrenchMatrix& w);

/// Wrenches of the linearised cones of `contacts` of `object`, contact after contact.
WrenchMatrix GraspWrenches(const ObjectModel& object, const std::vector<int>& contacts,
                           const FrictionCone& cone);

/// `count` distinct random point indices of `object`.
std::vector<int> RandomContacts(const ObjectModel& object, int count, std::mt19937_64& rng);

/// The 12 wrenches +-s e_k: they positively span R^6, their hull is the cross-polytope whose
/// facets lie at distance s / sqrt(6) from the origin.
WrenchMatrix CrossPolytope(double s = 1.0);

/// A uniformly random rotation.
Eigen::Matrix3d RandomRotation(std::mt19937_64& rng);

/// Four points of a sphere of radius r at the vertices of a regular tetrahedron, as an object
/// (points + outward normals), for known-answer tests.
ObjectModel TetrahedronContactsOnSphere(double radius = 0.05);

}  // namespace fcgrasp::test
