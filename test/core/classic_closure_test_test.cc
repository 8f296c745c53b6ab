#include "fcgrasp/classic_closure_test.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/synthesis.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

TEST(ClassicClosureTest, KnownAnswers) {
  const ClassicTestResult r = ClassicClosureTest(test::CrossPolytope());
  EXPECT_EQ(r.status, QhullStatus::kOk);
  EXPECT_TRUE(r.force_closure);
  EXPECT_NEAR(r.epsilon, 1.0 / std::sqrt(6.0), 1e-12);
  const FrictionCone cone(0.5, 3);
  EXPECT_TRUE(ClassicClosureTest(
                  test::GraspWrenches(test::TetrahedronContactsOnSphere(), {0, 1, 2, 3}, cone))
                  .force_closure);
  WrenchMatrix half = test::CrossPolytope();
  half.row(0) = half.row(0).cwiseAbs() + Eigen::RowVectorXd::Constant(12, 0.5);
  const ClassicTestResult h = ClassicClosureTest(half);
  EXPECT_EQ(h.status, QhullStatus::kOk);
  EXPECT_FALSE(h.force_closure);
  EXPECT_EQ(h.epsilon, 0.0);
}

TEST(ClassicClosureTest, QhullErrorsBecomeResults) {
  const ClassicTestResult few = ClassicClosureTest(test::CrossPolytope().leftCols(6));
  EXPECT_EQ(few.status, QhullStatus::kFlat);
  EXPECT_FALSE(few.force_closure);
  WrenchMatrix flat = test::CrossPolytope();
  flat.row(3).setZero();
  const ClassicTestResult f = ClassicClosureTest(flat);
  EXPECT_EQ(f.status, QhullStatus::kFlat) << f.message;
  EXPECT_EQ(f.qhull_code, 6154) << f.message;
  EXPECT_FALSE(f.force_closure);
  WrenchMatrix nan = test::CrossPolytope();
  nan(0, 0) = std::nan("");
  EXPECT_FALSE(ClassicClosureTest(nan).force_closure);
  EXPECT_FALSE(ClassicClosureTest(WrenchMatrix(6, 0)).force_closure);
  WrenchMatrix many(6, kMaxHullWrenches + 1);
  for (Eigen::Index j = 0; j < many.cols(); ++j) many.col(j) = test::CrossPolytope().col(j % 12);
  const ClassicTestResult m = ClassicClosureTest(many);
  EXPECT_EQ(m.status, QhullStatus::kError);
  EXPECT_THAT(m.message, ::testing::HasSubstr("129 wrenches, more than the 128"));
}

TEST(ClassicClosureTest, SynthesisLimitsTheHullSizeAndHonoursTheTimeLimit) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.test = ClosureTestKind::kClassic;
  o.cone_edges = 64;
  EXPECT_THROW(PlanGrasps(sphere, o), std::invalid_argument);
  // 4 x 32 = 128 wrenches per hull (about 0.2 s each): the time limit still stops the scan.
  o.cone_edges = 32;
  o.grasps = 1000;
  o.alpha = 0.0;
  o.time_limit_s = 0.3;
  const SynthesisResult r = PlanGrasps(sphere, o);
  EXPECT_EQ(r.stop_reason, StopReason::kTimeLimit);
  EXPECT_LT(r.stats.elapsed_ms, 2000.0);
}

// libqhull_r keeps no global state: hulls on two threads at once give the single-thread answers.
TEST(ClassicClosureTest, ThreadSafe) {
  const ObjectModel sphere = MakeSphere();
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(8);
  std::vector<WrenchMatrix> sets;
  for (int i = 0; i < 200; ++i)
    sets.push_back(test::GraspWrenches(sphere, test::RandomContacts(sphere, 4, rng), cone));
  std::vector<double> serial;
  for (const auto& w : sets) serial.push_back(ClassicClosureTest(w).epsilon);
  std::vector<double> a(sets.size()), b(sets.size());
  std::thread t1([&] {
    for (size_t i = 0; i < sets.size(); ++i) a[i] = ClassicClosureTest(sets[i]).epsilon;
  });
  std::thread t2([&] {
    for (size_t i = sets.size(); i-- > 0;) b[i] = ClassicClosureTest(sets[i]).epsilon;
  });
  t1.join();
  t2.join();
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
}

TEST(ClassicClosureTest, ClassicSynthesisFindsExactlyConfirmedGrasps) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.test = ClosureTestKind::kClassic;
  o.grasps = 10;
  const SynthesisResult r = PlanGrasps(sphere, o);
  ASSERT_EQ(r.grasps.size(), 10u);
  EXPECT_EQ(r.stats.rejected_by_confirmation, 0);
  for (const Grasp& g : r.grasps) {
    EXPECT_EQ(g.test, ClosureTestKind::kClassic);
    EXPECT_STREQ(ToString(g.test), "classic");
    EXPECT_GT(g.test_margin, 0.0);  // qhull's epsilon
    EXPECT_TRUE(test::PositivelySpans(GraspWrenches(sphere, g)));
    EXPECT_TRUE(test::ExactlyForceClosure(GraspWrenches(sphere, g)));
  }
}

}  // namespace
}  // namespace fcgrasp
