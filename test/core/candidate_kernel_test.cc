#include "fcgrasp/candidate_kernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/closure_test.h"
#include "fcgrasp/cone_closure_test.h"
#include "fcgrasp/lp_closure_test.h"
#include "fcgrasp/synthesis.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

// Restores the best target when a test ends, whatever it capped.
class CandidateKernelTest : public ::testing::Test {
 protected:
  void TearDown() override { CapSimdTarget(SimdTarget::kAvx512); }
};

// The scalar rule's distance from its acceptance boundary, relative: where the kernels may
// decide the other way (fused multiply-adds round differently).
double SufficientBoundary(const Matrix6d& inverse, const Wrench& g) {
  const Wrench beta = inverse * g;
  const double scale = beta.cwiseAbs().maxCoeff();
  return std::abs(beta.maxCoeff() + kSufficientTestMarginRelative * scale) / scale;
}

double ConeBoundary(const WrenchMatrix& facets, const Wrench& g) {
  double closest = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < facets.cols(); ++f)
    closest = std::min(closest, std::abs(facets.col(f).dot(g) + kConeAcceptMargin));
  return closest;
}

TEST_F(CandidateKernelTest, TargetsAreNamedAndParsed) {
  const std::vector<SimdTarget> targets = SupportedSimdTargets();
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(targets.front(), SimdTarget::kScalar);
  for (SimdTarget t : targets) {
    SimdTarget parsed = SimdTarget::kScalar;
    ASSERT_TRUE(ParseSimdTarget(ToString(t), &parsed));
    EXPECT_EQ(parsed, t);
    CapSimdTarget(t);
    EXPECT_EQ(ActiveSimdTarget(), t);
  }
  SimdTarget parsed;
  EXPECT_FALSE(ParseSimdTarget("avx1024", &parsed));
  // A cap above what the CPU runs gives the best it runs.
  CapSimdTarget(SimdTarget::kAvx512);
  EXPECT_EQ(ActiveSimdTarget(), targets.back());
}

// Every target decides every candidate of every set as the scalar tests do, except within 1e-12
// of the boundary; gathered blocks and contiguous ranges alike. Sphere and box (whose flat faces
// put many candidates on facets), 150 first-contact sets each.
TEST_F(CandidateKernelTest, EveryTargetDecidesAsTheScalarTests) {
  const ObjectModel objects[] = {MakeSphere(), MakeBox()};
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(5);
  for (const ObjectModel& object : objects) {
    const CandidateWrenches& c = object.candidate_wrenches();
    ASSERT_EQ(c.size(), object.size());
    std::vector<int> order(object.size());
    for (int i = 0; i < object.size(); ++i) order[i] = i;
    long accepted = 0, cone_accepted = 0, near = 0, decisions = 0;
    for (int set = 0; set < 150; ++set) {
      const std::vector<int> first = test::RandomContacts(object, 3, rng);
      const WrenchMatrix w = test::GraspWrenches(object, first, cone);
      const WrenchBasis basis = FindBestBasis(w, 3);
      if (basis.quality < kMinBasisQuality) continue;
      const SufficientClosureTest sufficient(basis);
      const ConeClosureTest facets(w, basis.columns);
      const bool cone_usable = !facets.closes_nothing() && !facets.overflowed();
      std::shuffle(order.begin(), order.end(), rng);
      for (SimdTarget t : SupportedSimdTargets()) {
        CapSimdTarget(t);
        for (int first_index = 0; first_index < object.size(); first_index += kCandidateBlock) {
          const int count = std::min(kCandidateBlock, object.size() - first_index);
          const std::uint64_t range =
              SufficientAcceptsRange(sufficient.inverse(), c, first_index, count);
          const std::uint64_t block =
              SufficientAcceptsBlock(sufficient.inverse(), c, order.data() + first_index, count);
          const std::uint64_t cone_block =
              cone_usable
                  ? ConeAcceptsBlock(facets.facet_normals(), c, order.data() + first_index, count)
                  : 0;
          const std::uint64_t cone_range =
              cone_usable ? ConeAcceptsRange(facets.facet_normals(), c, first_index, count) : 0;
          for (int k = 0; k < count; ++k) {
            const Wrench in_range = c.col(first_index + k);
            const Wrench in_block = c.col(order[first_index + k]);
            ++decisions;
            const bool want_range = sufficient.Accepts(in_range);
            const bool want_block = sufficient.Accepts(in_block);
            accepted += want_block;
            if (((range >> k) & 1u) != want_range) {
              ++near;
              EXPECT_LT(SufficientBoundary(sufficient.inverse(), in_range), 1e-12)
                  << ToString(t) << " candidate " << first_index + k;
            }
            if (((block >> k) & 1u) != want_block) {
              ++near;
              EXPECT_LT(SufficientBoundary(sufficient.inverse(), in_block), 1e-12)
                  << ToString(t) << " candidate " << order[first_index + k];
            }
            if (!cone_usable) continue;
            const bool cone_want_block = facets.Accepts(in_block);
            cone_accepted += cone_want_block;
            if (((cone_block >> k) & 1u) != cone_want_block) {
              ++near;
              EXPECT_LT(ConeBoundary(facets.facet_normals(), in_block), 1e-12) << ToString(t);
            }
            if (((cone_range >> k) & 1u) != facets.Accepts(in_range)) {
              ++near;
              EXPECT_LT(ConeBoundary(facets.facet_normals(), in_range), 1e-12) << ToString(t);
            }
          }
        }
      }
    }
    // The comparison saw acceptances, and boundary disagreements stay rare.
    EXPECT_GT(accepted, 1000);
    EXPECT_GT(cone_accepted, accepted);
    EXPECT_LT(near, decisions / 10000 + 1);
  }
}

// The planner gives the same grasps at every target, and each is exact force closure.
TEST_F(CandidateKernelTest, PlannerGivesTheSameGraspsAtEveryTarget) {
  const ObjectModel objects[] = {MakeSphere(), MakeCylinder()};
  for (const ObjectModel& object : objects) {
    for (ClosureTestKind test : {ClosureTestKind::kBasis, ClosureTestKind::kCone}) {
      SynthesisOptions o;
      o.grasps = 60;
      o.test = test;
      o.seed = 9;
      CapSimdTarget(SimdTarget::kScalar);
      const SynthesisResult reference = PlanGrasps(object, o);
      ASSERT_EQ(reference.grasps.size(), 60u);
      for (SimdTarget t : SupportedSimdTargets()) {
        CapSimdTarget(t);
        const SynthesisResult r = PlanGrasps(object, o);
        ASSERT_EQ(r.grasps.size(), reference.grasps.size()) << ToString(t);
        for (size_t g = 0; g < r.grasps.size(); ++g) {
          EXPECT_EQ(r.grasps[g].contacts, reference.grasps[g].contacts)
              << ToString(t) << " grasp " << g;
        }
        EXPECT_EQ(r.stats.candidates_tested, reference.stats.candidates_tested) << ToString(t);
        if (t == SupportedSimdTargets().back()) {
          for (const Grasp& g : r.grasps) {
            EXPECT_TRUE(test::ExactlyForceClosure(GraspWrenches(object, g)));
          }
        }
      }
    }
  }
}

// cone-full's filter: with the planner's threshold, a candidate the kernel filters out is one
// that the whole-cone test rejects (m = 3 and 8, sphere and cylinder, 100 sets each).
TEST_F(CandidateKernelTest, TheWholeConeFilterOnlyDropsRejectedCandidates) {
  const ObjectModel objects[] = {MakeSphere(), MakeCylinder()};
  std::mt19937_64 rng(21);
  for (const ObjectModel& object : objects) {
    for (int m : {3, 8}) {
      const double mu = 0.5;
      const FrictionCone cone(mu, m);
      // The planner's threshold (synthesis.cc): mu sqrt(1 + |p - c|^2 / rho^2) / |w(-n)|.
      double threshold = 0.0;
      for (int i = 0; i < object.size(); ++i) {
        const double lever =
            (object.points().col(i) - object.torque_reference()).norm() / object.torque_scale();
        threshold = std::max(threshold, mu * std::sqrt(1.0 + lever * lever) /
                                            object.WrenchAt(i, -object.normals().col(i)).norm());
      }
      threshold = threshold * (1.0 + 1e-9) + 1e-12;
      long dropped = 0, kept = 0;
      for (int set = 0; set < 100; ++set) {
        const std::vector<int> first = test::RandomContacts(object, 3, rng);
        const WrenchMatrix w = test::GraspWrenches(object, first, cone);
        const WrenchBasis basis = FindBestBasis(w, m);
        if (basis.quality < kMinBasisQuality) continue;
        const ConeClosureTest facets(w, basis.columns);
        if (facets.closes_nothing() || facets.overflowed() || facets.already_closes()) continue;
        for (int first_index = 0; first_index + kCandidateBlock <= object.size();
             first_index += 4 * kCandidateBlock) {
          const std::uint64_t bits = ConeAcceptsRange(
              facets.facet_normals(), object.candidate_wrenches(), first_index, kCandidateBlock,
              threshold);
          for (int k = 0; k < kCandidateBlock; ++k) {
            const int c = first_index + k;
            if (bits >> k & 1u) {
              ++kept;
              continue;
            }
            ++dropped;
            const Eigen::Matrix3Xd edges = cone.Edges(object.normals().col(c));
            WrenchMatrix e(6, m);
            for (int j = 0; j < m; ++j) e.col(j) = object.WrenchAt(c, edges.col(j));
            EXPECT_FALSE(facets.TestCone(e).force_closure) << "m " << m << " candidate " << c;
          }
        }
      }
      // The filter does drop candidates, and keeps others.
      EXPECT_GT(dropped, 20) << "m " << m;
      EXPECT_GT(kept, 100) << "m " << m;
    }
  }
}

// cone-full at m = 8 decides a set's first candidates by the complete LP before it enumerates
// facets, and filters the rest through the kernel: the same grasps at every target, each exact
// force closure with its first contacts not closing already.
TEST_F(CandidateKernelTest, ConeFullAtEightEdgesGivesTheSameExactGraspsAtEveryTarget) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.grasps = 40;
  o.test = ClosureTestKind::kConeFull;
  o.cone_edges = 8;
  o.alpha = 0.0;
  o.seed = 4;
  CapSimdTarget(SimdTarget::kScalar);
  const SynthesisResult reference = PlanGrasps(sphere, o);
  ASSERT_EQ(reference.grasps.size(), 40u);
  for (const Grasp& g : reference.grasps) {
    const WrenchMatrix w = GraspWrenches(sphere, g);
    EXPECT_TRUE(test::ExactlyForceClosure(w));
    EXPECT_FALSE(LpClosureTest(w.leftCols(3 * 8)).force_closure);
  }
  for (SimdTarget t : SupportedSimdTargets()) {
    CapSimdTarget(t);
    const SynthesisResult r = PlanGrasps(sphere, o);
    ASSERT_EQ(r.grasps.size(), reference.grasps.size()) << ToString(t);
    for (size_t g = 0; g < r.grasps.size(); ++g) {
      EXPECT_EQ(r.grasps[g].contacts, reference.grasps[g].contacts) << ToString(t);
    }
  }
}

TEST_F(CandidateKernelTest, RejectsBadBlocks) {
  const ObjectModel sphere = MakeSphere();
  const CandidateWrenches& c = sphere.candidate_wrenches();
  const Matrix6d inverse = Matrix6d::Identity();
  std::vector<int> index(kCandidateBlock + 1, 0);
  EXPECT_THROW(SufficientAcceptsBlock(inverse, c, index.data(), kCandidateBlock + 1),
               std::invalid_argument);
  EXPECT_THROW(SufficientAcceptsRange(inverse, c, c.size() - 2, 3), std::invalid_argument);
  EXPECT_THROW(ConeAcceptsRange(WrenchMatrix(6, 0), c, -1, 1), std::invalid_argument);
  EXPECT_EQ(SufficientAcceptsBlock(inverse, c, index.data(), 0), 0u);
  // -(1, .., 1) positively completes the identity basis; +(1, .., 1) does not.
  WrenchMatrix w(6, 2);
  w.col(0) = -Wrench::Ones();
  w.col(1) = Wrench::Ones();
  const CandidateWrenches two(w);
  for (SimdTarget t : SupportedSimdTargets()) {
    CapSimdTarget(t);
    EXPECT_EQ(SufficientAcceptsRange(inverse, two, 0, 2), 1u) << ToString(t);
    // No facets: every candidate passes.
    EXPECT_EQ(ConeAcceptsRange(WrenchMatrix(6, 0), two, 0, 2), 3u) << ToString(t);
  }
}

}  // namespace
}  // namespace fcgrasp
