#include "fcgrasp/cone_closure_test.h"

#include <gtest/gtest.h>

#include <random>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/closure_test.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/lp_closure_test.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

TEST(ConeClosureTest, HalfSpaceConeContainsALine) {
  // +-e_0..+-e_4 and +e_5: cone(W) is the half-space x_5 >= 0, one facet, a 5-dimensional line
  // space. Only wrenches with a negative 5th component complete it.
  const WrenchMatrix w = test::CrossPolytope().leftCols(11);
  const ConeClosureTest cone(w);
  EXPECT_FALSE(cone.already_closes());
  EXPECT_FALSE(cone.closes_nothing());
  ASSERT_EQ(cone.facets(), 1);
  EXPECT_NEAR(cone.facet_normals()(5, 0), 1.0, 1e-12);
  EXPECT_TRUE(cone.TestForce(-Wrench::Unit(5)).force_closure);
  EXPECT_NEAR(cone.TestForce(-Wrench::Unit(5)).margin, 1.0, 1e-12);
  Wrench slanted = -Wrench::Unit(5) + 3.0 * Wrench::Unit(0);
  EXPECT_TRUE(cone.TestForce(slanted).force_closure);
  EXPECT_FALSE(cone.TestForce(Wrench::Unit(0)).force_closure);  // on the boundary
  EXPECT_FALSE(cone.TestForce(Wrench::Unit(5)).force_closure);
  // A cone of edges that holds one closing force closes.
  WrenchMatrix edges(6, 2);
  edges << Wrench::Unit(5), -Wrench::Unit(5) + Wrench::Unit(1);
  EXPECT_TRUE(cone.TestCone(edges).force_closure);
  EXPECT_FALSE(cone.TestCone(edges.leftCols(1)).force_closure);
}

TEST(ConeClosureTest, DegenerateSets) {
  EXPECT_TRUE(ConeClosureTest(test::CrossPolytope()).already_closes());
  WrenchMatrix flat = test::CrossPolytope();
  flat.row(2).setZero();
  const ConeClosureTest rank5(flat);
  EXPECT_TRUE(rank5.closes_nothing());
  EXPECT_FALSE(rank5.TestForce(-Wrench::Unit(2)).force_closure);
  EXPECT_TRUE(ConeClosureTest(WrenchMatrix(6, 3)).closes_nothing());
}

// Against the exact checker: the cone test is sound (never accepts a non-closing completion)
// and complete for its force set (rejects only boundary cases); it accepts whatever the paper's
// basis test accepts.
class ConeAgreementTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ConeAgreementTest, SoundCompleteAndAboveTheBasisTest) {
  const ObjectModel object = MakeBuiltinObject(GetParam());
  const FrictionCone cone(0.5, 3);
  ExactCheckOptions verdict_only;
  verdict_only.compute_epsilon = false;
  const ExactClosureChecker exact(verdict_only);
  std::mt19937_64 rng(21);
  int sets = 0, force_accepted = 0, cone_accepted = 0, basis_accepted = 0, boundary = 0;
  while (sets < 150) {
    const std::vector<int> first = test::RandomContacts(object, 3, rng);
    const WrenchMatrix w = test::GraspWrenches(object, first, cone);
    if (LpClosureTest(w).force_closure) continue;
    const ConeClosureTest test(w);
    if (test.closes_nothing()) continue;
    ++sets;
    const WrenchBasis basis = FindBestBasis(w, 3);
    for (int trial = 0; trial < 40; ++trial) {
      const int c = std::uniform_int_distribution<int>(0, object.size() - 1)(rng);
      const Wrench gamma = object.WrenchAt(c, -object.normals().col(c));
      WrenchMatrix with_force(6, 10);
      with_force << w, gamma;
      const ConeTestResult force = test.TestForce(gamma);
      const bool exact_force = exact.Check(with_force).force_closure;
      if (force.force_closure) {
        ++force_accepted;
        ASSERT_TRUE(exact_force) << GetParam() << " set " << sets << " candidate " << c;
      } else if (exact_force) {
        ++boundary;
        ASSERT_LT(force.margin, 1e-6) << "a clear completion was missed";
      }
      const WrenchMatrix edges = test::GraspWrenches(object, {c}, cone);
      WrenchMatrix with_cone(6, 12);
      with_cone << w, edges;
      const ConeTestResult full = test.TestCone(edges);
      const bool exact_cone = exact.Check(with_cone).force_closure;
      if (full.force_closure) {
        ++cone_accepted;
        ASSERT_TRUE(exact_cone) << GetParam() << " set " << sets << " candidate " << c << " first "
                                << first[0] << " " << first[1] << " " << first[2] << " margin "
                                << full.margin << " facets " << test.facets()
                                << " W closes (exact) " << exact.Check(w).force_closure;
      } else if (exact_cone) {
        ++boundary;
        ASSERT_LT(full.margin, 1e-6) << "a clear cone completion was missed";
      }
      if (force.force_closure) {
        ASSERT_TRUE(full.force_closure) << "force margin " << force.margin << " cone margin "
                                        << full.margin << " facets " << test.facets();
      }
      if (basis.quality >= kMinBasisQuality && SufficientClosureTest(basis).Accepts(gamma)) {
        ++basis_accepted;
        ASSERT_TRUE(force.force_closure) << "the cone test missed a basis-test completion";
      }
    }
  }
  EXPECT_GT(force_accepted, basis_accepted);
  EXPECT_GT(cone_accepted, force_accepted);
  // Boundary completions (exactly closing, but by a margin below the acceptance tolerance) are
  // common on the box's grid, rare on the sphere.
  EXPECT_LT(boundary, sets * 40 * 2 / 20);
  RecordProperty("boundary", boundary);
  RecordProperty("force_accepted", force_accepted);
  RecordProperty("cone_accepted", cone_accepted);
  RecordProperty("basis_accepted", basis_accepted);
}

INSTANTIATE_TEST_SUITE_P(Objects, ConeAgreementTest, ::testing::Values("sphere", "box"));

}  // namespace
}  // namespace fcgrasp
