#include "fcgrasp/grasp_robustness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

bool ExactlyCloses(const ObjectModel& object, const Grasp& g, double mu, int m) {
  static const ExactClosureChecker exact;
  return exact.Check(UniformConeWrenches(object, g.contacts, mu, m)).force_closure;
}

// Not force closure, or only by the rounding of the wrenches' doubles: the box's grasps with two
// coaxial opposite contacts sit on the boundary below their threshold (the LP's margin is
// +-1e-19 there), where the exact checker decides the rounded input, with epsilon < 1e-17.
bool DoesNotClose(const ObjectModel& object, const Grasp& g, double mu, int m) {
  static const ExactClosureChecker exact;
  const ExactCheckResult e = exact.Check(UniformConeWrenches(object, g.contacts, mu, m));
  return !e.force_closure || e.epsilon < 1e-15;
}

// (object, mu, cone edges)
class RobustnessFigures : public ::testing::TestWithParam<std::tuple<std::string, double, int>> {};

// Every reported figure is a threshold of the exact checker: force closure with every cone
// narrowed by normal_tolerance - 0.01 deg, not with normal_tolerance + 0.01 deg; the same at
// min_mu, 0.01 deg of half-angle either side; and the two figures agree with each other.
TEST_P(RobustnessFigures, AreThresholdsOfTheExactChecker) {
  const auto [name, mu, m] = GetParam();
  const ObjectModel object = MakeBuiltinObject(name);
  SynthesisOptions o;
  o.mu = mu;
  o.cone_edges = m;
  o.grasps = 12;
  o.seed = 7;
  const SynthesisResult r = PlanGrasps(object, o);
  ASSERT_EQ(r.grasps.size(), 12u);
  for (const Grasp& g : r.grasps) {
    SCOPED_TRACE(::testing::Message() << "grasp " << g.contacts[0] << " " << g.contacts[1] << " "
                                      << g.contacts[2] << " " << g.contacts[3]);
    ASSERT_GT(g.normal_tolerance, 0.0);
    ASSERT_LT(g.min_mu, mu);
    EXPECT_NEAR(g.normal_tolerance, std::atan(mu) - std::atan(g.min_mu), 1e-12);
    const double tol = g.normal_tolerance;
    EXPECT_TRUE(ExactlyCloses(object, g, NarrowedMu(mu, tol - 0.01 * kDeg), m));
    EXPECT_TRUE(DoesNotClose(object, g, NarrowedMu(mu, tol + 0.01 * kDeg), m));
    const double half = std::atan(g.min_mu);
    EXPECT_TRUE(ExactlyCloses(object, g, std::tan(half + 0.01 * kDeg), m));
    // Contacts whose normals meet at one point (a sphere's) close with any friction at all.
    if (half > 0.01 * kDeg) {
      EXPECT_TRUE(DoesNotClose(object, g, std::tan(half - 0.01 * kDeg), m));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Objects, RobustnessFigures,
                         ::testing::Values(std::make_tuple("sphere", 0.5, 3),
                                           std::make_tuple("box", 0.5, 3),
                                           std::make_tuple("cylinder", 0.3, 3),
                                           std::make_tuple("sphere", 0.8, 8)));

// Contacts that do not close at mu: the tolerance is negative (they need more friction) and
// min_mu is still the exact threshold above mu.
TEST(GraspRobustness, ContactsThatNeedMoreFrictionGetANegativeTolerance) {
  const ObjectModel box = MakeBuiltinObject("box");
  SynthesisOptions o;
  o.mu = 0.6;
  o.grasps = 20;
  o.measure_robustness = false;
  const SynthesisResult r = PlanGrasps(box, o);
  int needing_more = 0, measured = 0;
  for (const Grasp& g : r.grasps) {
    const GraspRobustness at_mu = MeasureGraspRobustness(box, g.contacts, 0.6, 3);
    if (at_mu.min_mu < 1e-3) continue;  // closes with almost no friction
    ++measured;
    const double low_mu = 0.5 * at_mu.min_mu;  // below the threshold
    const GraspRobustness rb = MeasureGraspRobustness(box, g.contacts, low_mu, 3);
    EXPECT_LT(rb.normal_tolerance, 0.0);
    EXPECT_NEAR(rb.min_mu, at_mu.min_mu, 1e-6 * (1 + at_mu.min_mu));
    needing_more += rb.normal_tolerance < 0;
  }
  EXPECT_EQ(needing_more, measured);
  EXPECT_GE(measured, 10);
}

// Contacts that no friction can close (all on one face of the box: their forces push one way).
TEST(GraspRobustness, ContactsThatNeverCloseNeedInfiniteFriction) {
  const ObjectModel box = MakeBuiltinObject("box");
  std::vector<int> face;
  for (int i = 0; i < box.size() && face.size() < 4; ++i) {
    if (box.normals().col(i).z() > 0.999) face.push_back(i);
  }
  ASSERT_EQ(face.size(), 4u);
  const GraspRobustness r = MeasureGraspRobustness(box, face, 0.5, 3);
  EXPECT_TRUE(std::isinf(r.min_mu));
  EXPECT_LT(r.normal_tolerance, 0.0);
}

TEST(GraspRobustness, RejectsBadInput) {
  const ObjectModel box = MakeBuiltinObject("box");
  EXPECT_THROW(MeasureGraspRobustness(box, {0, 1, 2, box.size()}, 0.5, 3), std::invalid_argument);
  EXPECT_THROW(MeasureGraspRobustness(box, {0, 1, 2, 3}, 0.0, 3), std::invalid_argument);
  EXPECT_THROW(MeasureGraspRobustness(box, {0, 1, 2, 3}, 0.5, 2), std::invalid_argument);
}

}  // namespace
}  // namespace fcgrasp
