#include "fcgrasp/lp_closure_test.h"

#include <gtest/gtest.h>

#include <random>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

TEST(LpClosureTest, AxesAndTheirOppositesCloseWithTheLargestMargin) {
  const ClosureVerdict v = LpClosureTest(test::CrossPolytope());
  EXPECT_TRUE(v.force_closure);
  EXPECT_EQ(v.rank, 6);
  // Equal weights 1/12 are optimal: t* = 1/k.
  EXPECT_NEAR(v.margin, 1.0 / 12.0, 1e-12);
}

// Any number of wrenches, odd ones too: the fuzzers' build (assertions on) found Eigen aborting
// ("data is not aligned") when the column sum went into the LP's tableau at an odd offset.
TEST(LpClosureTest, EveryWrenchCountFromSevenToFifteen) {
  const WrenchMatrix cross = test::CrossPolytope();
  for (int k = 7; k <= 15; ++k) {
    WrenchMatrix w(6, k);
    for (int j = 0; j < k; ++j) w.col(j) = cross.col(j % 12) * (1.0 + 0.1 * j);
    const ClosureVerdict v = LpClosureTest(w);
    EXPECT_EQ(v.force_closure, k >= 12) << k << " wrenches";
    if (k >= 12) {
      EXPECT_TRUE(LpClosureTest(w, true).force_closure) << k << " wrenches";
    }
  }
}

TEST(LpClosureTest, DegenerateSetsAreNotForceClosure) {
  WrenchMatrix w = test::CrossPolytope();
  // Remove -e_5: the origin is on the boundary.
  WrenchMatrix boundary(6, 11);
  boundary << w.leftCols(11);
  EXPECT_FALSE(LpClosureTest(boundary).force_closure);
  // Rank 5.
  WrenchMatrix flat = w;
  flat.row(5).setZero();
  const ClosureVerdict v = LpClosureTest(flat);
  EXPECT_FALSE(v.force_closure);
  EXPECT_EQ(v.rank, 5);
  // Too few wrenches, empty, non-finite.
  EXPECT_FALSE(LpClosureTest(w.leftCols(6)).force_closure);
  EXPECT_FALSE(LpClosureTest(WrenchMatrix(6, 0)).force_closure);
  w(3, 3) = std::nan("");
  EXPECT_FALSE(LpClosureTest(w).force_closure);
  // All in one half-space: infeasible LP.
  WrenchMatrix half = test::CrossPolytope();
  half.row(0) = half.row(0).cwiseAbs();
  half(0, 0) += 1.0;
  EXPECT_FALSE(LpClosureTest(half).force_closure);
}

TEST(LpClosureTest, KnownGrasps) {
  // Four contacts at the vertices of a regular tetrahedron on a sphere, mu = 0.5: closes.
  const ObjectModel tetra = test::TetrahedronContactsOnSphere();
  const FrictionCone cone(0.5, 3);
  EXPECT_TRUE(LpClosureTest(test::GraspWrenches(tetra, {0, 1, 2, 3}, cone)).force_closure);
  EXPECT_TRUE(test::PositivelySpans(test::GraspWrenches(tetra, {0, 1, 2, 3}, cone)));
  // Three of them already close with mu = 0.5 (friction lets the three push the sphere towards
  // the fourth vertex: the tangential reach 0.5 sin(acos(1/3)) = 0.47 beats the normal's 1/3),
  // but not with mu = 0.3 (0.28 < 1/3).
  EXPECT_TRUE(LpClosureTest(test::GraspWrenches(tetra, {0, 1, 2}, cone)).force_closure);
  EXPECT_TRUE(test::PositivelySpans(test::GraspWrenches(tetra, {0, 1, 2}, cone)));
  const FrictionCone low(0.3, 3);
  EXPECT_FALSE(LpClosureTest(test::GraspWrenches(tetra, {0, 1, 2}, low)).force_closure);
  EXPECT_FALSE(test::OraclePositivelySpans(test::GraspWrenches(tetra, {0, 1, 2}, low)));
  // Four contacts on one face of a box never close: every force pushes into -n.
  const ObjectModel box = MakeBox();
  std::vector<int> top;
  for (int i = 0; i < box.size() && top.size() < 4; ++i)
    if (box.normals()(0, i) > 0.5 && i % 7 == 0) top.push_back(i);
  ASSERT_EQ(top.size(), 4u);
  EXPECT_FALSE(LpClosureTest(test::GraspWrenches(box, top, cone)).force_closure);
  EXPECT_FALSE(test::OraclePositivelySpans(test::GraspWrenches(box, top, cone)));
}

// Agreement with the independent NNLS oracle on random grasps of the three objects.
TEST(LpClosureTest, AgreesWithTheNnlsOracle) {
  std::mt19937_64 rng(31);
  int closing = 0, total = 0;
  for (const std::string& name : BuiltinObjectNames()) {
    const ObjectModel object = MakeBuiltinObject(name);
    for (int m : {3, 6}) {
      const FrictionCone cone(0.5, m);
      for (int fingers : {3, 4, 5}) {
        for (int trial = 0; trial < 150; ++trial) {
          const WrenchMatrix w =
              test::GraspWrenches(object, test::RandomContacts(object, fingers, rng), cone);
          const ClosureVerdict v = LpClosureTest(w);
          // Boundary cases (margin ~ 0) may legitimately go either way.
          if (v.margin > 1e-10 && v.margin < 1e-6) continue;
          ASSERT_EQ(v.force_closure, test::OraclePositivelySpans(w, 1e-9))
              << name << " m=" << m << " fingers=" << fingers << " margin " << v.margin;
          closing += v.force_closure;
          ++total;
        }
      }
    }
  }
  EXPECT_GT(closing, total / 20);
  EXPECT_LT(closing, total);
}

// The planner's n-1 finger check is this LP: over first-contact sets of 3 and 4 fingers it gives
// the exact checker's verdict, but for boundary cases (origin on the hull to double precision, LP
// margin below 1e-9), and it never accepts what the exact checker rejects.
TEST(LpClosureTest, AgreesWithTheExactChecker) {
  ExactCheckOptions verdict_only;
  verdict_only.compute_epsilon = false;
  const ExactClosureChecker exact(verdict_only);
  std::mt19937_64 rng(41);
  int closing = 0, boundary = 0, total = 0;
  for (const std::string& name : BuiltinObjectNames()) {
    const ObjectModel object = MakeBuiltinObject(name);
    const FrictionCone cone(0.5, 3);
    for (int fingers : {3, 4}) {
      for (int trial = 0; trial < 1500; ++trial, ++total) {
        const WrenchMatrix w =
            test::GraspWrenches(object, test::RandomContacts(object, fingers, rng), cone);
        const ClosureVerdict lp = LpClosureTest(w);
        // Skipping the rank test never changes the verdict of a full-rank set.
        if (lp.rank == 6) {
          ASSERT_EQ(LpClosureTest(w, true).force_closure, lp.force_closure);
        }
        const bool fc = exact.Check(w).force_closure;
        closing += fc;
        if (lp.force_closure != fc) {
          ++boundary;
          ASSERT_LT(lp.margin, 1e-9) << name << " fingers " << fingers << " trial " << trial;
          ASSERT_FALSE(lp.force_closure) << "LP accepts what the exact checker rejects";
        }
      }
    }
  }
  // Boundary cases are sets the exact checker calls closing by a margin the input's rounding
  // decides (symmetric placements on the box and cylinder grids); the LP keeps them as "not
  // closing", which only keeps a first-contact set the paper would have redrawn.
  EXPECT_GT(closing, total / 10);
  EXPECT_LE(boundary, total / 50);
  RecordProperty("boundary", boundary);
}

}  // namespace
}  // namespace fcgrasp
