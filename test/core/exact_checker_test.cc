#include "fcgrasp/exact_checker.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <random>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/classic_closure_test.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

using ::testing::HasSubstr;

ExactCheckResult Check(const WrenchMatrix& w) {
  ExactCheckOptions o;
  o.compute_lp_margin = true;
  return ExactClosureChecker(o).Check(w);
}

// Hand-derived: the facets of the cross-polytope conv(+-s e_k) are x . (+-1, .., +-1) = s, at
// distance s / sqrt(6) from the origin; equal weights 1/12 solve the LP.
TEST(ExactClosureCheckerTest, CrossPolytopeEpsilonIsSOverSqrt6) {
  for (double s : {1.0, 0.1, 3.0}) {
    const ExactCheckResult r = Check(test::CrossPolytope(s));
    EXPECT_TRUE(r.force_closure);
    EXPECT_EQ(r.rank, 6);
    EXPECT_NEAR(r.epsilon, s / std::sqrt(6.0), 1e-15 * s);
    EXPECT_NEAR(r.lp_margin, 1.0 / 12.0, 1e-15);
    EXPECT_EQ(r.facets, 64);  // 2^6 simplicial facets
    EXPECT_TRUE(r.degeneracy.empty());
  }
}

// Hand-derived: a regular 6-simplex centred at the origin with circumradius R has inradius R / 6.
TEST(ExactClosureCheckerTest, RegularSimplexEpsilonIsCircumradiusOverSix) {
  // Vertices e_i - (1/7) 1 in R^7, written in a basis of the hyperplane sum = 0.
  Eigen::Matrix<double, 7, 7> a = Eigen::Matrix<double, 7, 7>::Identity();
  a.col(0).setOnes();
  const Eigen::Matrix<double, 7, 7> q = a.householderQr().householderQ();
  WrenchMatrix w(6, 7);
  for (int i = 0; i < 7; ++i) {
    Eigen::Matrix<double, 7, 1> v = -Eigen::Matrix<double, 7, 1>::Constant(1.0 / 7.0);
    v(i) += 1.0;
    w.col(i) = q.rightCols<6>().transpose() * v;
  }
  const double circumradius = w.col(0).norm();
  const ExactCheckResult r = Check(w);
  EXPECT_TRUE(r.force_closure);
  EXPECT_NEAR(r.epsilon, circumradius / 6.0, 1e-14);
  EXPECT_EQ(r.facets, 7);
}

TEST(ExactClosureCheckerTest, KnownGrasps) {
  const FrictionCone cone(0.5, 3);
  const ObjectModel tetra = test::TetrahedronContactsOnSphere();
  const ExactCheckResult closes = Check(test::GraspWrenches(tetra, {0, 1, 2, 3}, cone));
  EXPECT_TRUE(closes.force_closure);
  EXPECT_GT(closes.epsilon, 0.0);
  EXPECT_GT(closes.lp_margin, 0.0);
  const ObjectModel box = MakeBox();
  std::vector<int> face;
  for (int i = 0; i < box.size() && face.size() < 4; ++i)
    if (box.normals()(2, i) > 0.5 && i % 5 == 0) face.push_back(i);
  const ExactCheckResult open = Check(test::GraspWrenches(box, face, cone));
  EXPECT_FALSE(open.force_closure);
  EXPECT_EQ(open.epsilon, 0.0);
  EXPECT_EQ(open.rank, 6);
}

TEST(ExactClosureCheckerTest, DegenerateInputIsAResultNotACrash) {
  WrenchMatrix w = test::CrossPolytope();
  // The origin on a facet: not force closure, epsilon 0, LP margin 0 exactly.
  const WrenchMatrix boundary = w.leftCols(11);
  const ExactCheckResult b = Check(boundary);
  EXPECT_FALSE(b.force_closure);
  EXPECT_EQ(b.epsilon, 0.0);
  EXPECT_EQ(b.lp_margin, 0.0);
  EXPECT_THAT(Check(w.leftCols(6)).degeneracy, HasSubstr("6 wrenches, fewer than 7"));
  EXPECT_THAT(Check(WrenchMatrix(6, 0)).degeneracy, HasSubstr("0 wrenches"));
  WrenchMatrix flat = w;
  flat.row(4).setZero();
  const ExactCheckResult f = Check(flat);
  EXPECT_FALSE(f.force_closure);
  EXPECT_EQ(f.rank, 5);
  EXPECT_THAT(f.degeneracy, HasSubstr("rank 5 < 6"));
  // Duplicate contacts: the same wrenches twice.
  WrenchMatrix twice(6, 24);
  twice << w, w;
  const ExactCheckResult d = Check(twice);
  EXPECT_TRUE(d.force_closure);
  EXPECT_NEAR(d.epsilon, 1.0 / std::sqrt(6.0), 1e-15);
  const FrictionCone cone(0.5, 3);
  const ObjectModel sphere = MakeSphere();
  EXPECT_FALSE(Check(test::GraspWrenches(sphere, {5, 5, 5, 5}, cone)).force_closure);
  w(2, 3) = std::nan("");
  EXPECT_THAT(Check(w).degeneracy, HasSubstr("non-finite"));
  // Too many wrenches for a hull: a clear error for epsilon, an LP verdict without it.
  WrenchMatrix many(6, kMaxHullWrenches + 4);
  for (Eigen::Index j = 0; j < many.cols(); ++j) many.col(j) = test::CrossPolytope().col(j % 12);
  try {
    ExactClosureChecker().Check(many);
    FAIL() << "no error for " << many.cols() << " wrenches";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("132 wrenches, more than the 128 accepted"));
  }
  ExactCheckOptions verdict_only;
  verdict_only.compute_epsilon = false;
  EXPECT_TRUE(ExactClosureChecker(verdict_only).Check(many).force_closure);
}

// Epsilon is invariant under a rigid motion of the object (points, normals, forces and the torque
// reference move together), invariant under a uniform scaling of the object (the torque scale
// follows it), and linear in the force magnitude.
TEST(ExactClosureCheckerTest, EpsilonInvariances) {
  const ObjectModel sphere = MakeSphere();
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(3);
  int closing = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::vector<int> c = test::RandomContacts(sphere, 4, rng);
    const Eigen::Matrix3d r = test::RandomRotation(rng);
    const Eigen::Vector3d t(1.0, -2.0, 0.5);
    const double s = 7.5;
    WrenchMatrix w0(6, 12), moved(6, 12), scaled(6, 12), stronger(6, 12);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = sphere.points().col(c[i]);
      const Eigen::Matrix3Xd e = cone.Edges(sphere.normals().col(c[i]));
      const Eigen::Vector3d ref = sphere.torque_reference();
      const double rho = sphere.torque_scale();
      w0.middleCols(3 * i, 3) = PrimitiveWrenches(p, e, ref, rho);
      moved.middleCols(3 * i, 3) = PrimitiveWrenches(r * p + t, r * e, r * ref + t, rho);
      scaled.middleCols(3 * i, 3) = PrimitiveWrenches(s * p, e, s * ref, s * rho);
      stronger.middleCols(3 * i, 3) = PrimitiveWrenches(p, 2.0 * e, ref, rho);
    }
    const ExactCheckResult a = Check(w0);
    ASSERT_EQ(Check(moved).force_closure, a.force_closure);
    if (!a.force_closure) continue;
    ++closing;
    EXPECT_NEAR(Check(moved).epsilon, a.epsilon, 1e-12 * a.epsilon);
    EXPECT_NEAR(Check(scaled).epsilon, a.epsilon, 1e-12 * a.epsilon);
    EXPECT_NEAR(Check(stronger).epsilon, 2.0 * a.epsilon, 1e-12 * a.epsilon);
  }
  EXPECT_GT(closing, 10);
}

// With a doubled torque scale the torque rows halve: epsilon is that of the rescaled wrenches, and
// never larger than before (the hull shrinks towards the force subspace).
TEST(ExactClosureCheckerTest, EpsilonFollowsTheTorqueScale) {
  const ObjectModel sphere = MakeSphere();
  const ObjectModel wide(sphere.points(), sphere.normals(),
                         {sphere.torque_reference(), 2.0 * sphere.torque_scale(), {}});
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(4);
  int closing = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<int> c = test::RandomContacts(sphere, 4, rng);
    WrenchMatrix w = test::GraspWrenches(sphere, c, cone);
    const ExactCheckResult a = Check(w);
    const ExactCheckResult b = Check(test::GraspWrenches(wide, c, cone));
    ASSERT_EQ(a.force_closure, b.force_closure);
    if (!a.force_closure) continue;
    ++closing;
    w.bottomRows(3) *= 0.5;
    EXPECT_NEAR(b.epsilon, Check(w).epsilon, 1e-12);
    EXPECT_LE(b.epsilon, a.epsilon * (1 + 1e-12));
  }
  EXPECT_GT(closing, 5);
}

// Epsilon matches qhull's "Qt" largest-ball radius wherever qhull has no precision problem.
TEST(ExactClosureCheckerTest, EpsilonMatchesQhull) {
  std::mt19937_64 rng(5);
  int compared = 0;
  for (const std::string& name : BuiltinObjectNames()) {
    const ObjectModel object = MakeBuiltinObject(name);
    for (int m : {3, 8}) {
      const FrictionCone cone(0.5, m);
      for (int trial = 0; trial < (m == 3 ? 300 : 20); ++trial) {
        const WrenchMatrix w =
            test::GraspWrenches(object, test::RandomContacts(object, 4, rng), cone);
        const ClassicTestResult q = ClassicClosureTest(w);
        if (q.status != QhullStatus::kOk) continue;
        const ExactCheckResult e = ExactClosureChecker().Check(w);
        ASSERT_EQ(e.force_closure, q.force_closure)
            << name << " m=" << m << " qhull epsilon " << q.epsilon << " exact margin "
            << ExactClosureChecker({false, true}).Check(w).lp_margin;
        if (!e.force_closure || q.epsilon < 1e-12) continue;
        EXPECT_NEAR(e.epsilon, q.epsilon, 1e-9) << name << " m=" << m;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 300);
}

}  // namespace
}  // namespace fcgrasp
