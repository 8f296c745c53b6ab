#include "fcgrasp/filtered_checker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/friction_cone.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

// Random n-contact sets (distinct points) of a built-in object with m-edge cones.
std::vector<WrenchMatrix> RandomSets(const std::string& object, int n, int m, int count,
                                     std::uint64_t seed) {
  const ObjectModel model = MakeBuiltinObject(object);
  const FrictionCone cone(0.5, m);
  std::mt19937_64 rng(seed);
  std::vector<WrenchMatrix> sets;
  for (int s = 0; s < count; ++s) {
    sets.push_back(test::GraspWrenches(model, test::RandomContacts(model, n, rng), cone));
  }
  return sets;
}

struct AgreementCase {
  const char* object;
  int fingers;
  int edges;
  double min_filtered_share;  // the speed claim rests on it
  int count;                  // sets (a tenth under the sanitizers)
};

class FilteredAgreementTest : public ::testing::TestWithParam<AgreementCase> {};

// The filtered verdict is the exact one on every set; epsilon agrees to round-off. The box and
// cylinder put many contacts on one flat face (equal normals: coplanar wrenches), the sphere
// none. The sets come from random contacts, 5% to 97% of which close; epsilon within 1e-10
// relative (sliver facets, which the exact checker recomputes in rationals, reach 2e-11).
TEST_P(FilteredAgreementTest, VerdictEqualsTheExactCheckersAndEpsilonToRoundOff) {
  const AgreementCase& c = GetParam();
#ifdef FCGRASP_SANITIZED
  const int count = c.count / 10;
#else
  const int count = c.count;
#endif
  const std::vector<WrenchMatrix> sets = RandomSets(c.object, c.fingers, c.edges, count, 11);
  const FilteredClosureChecker filtered;
  const ExactClosureChecker exact;
  FilteredCheckStats stats;
  int closing = 0;
  for (size_t s = 0; s < sets.size(); ++s) {
    const ExactCheckResult f = filtered.Check(sets[s], &stats);
    const ExactCheckResult e = exact.Check(sets[s]);
    ASSERT_EQ(f.force_closure, e.force_closure) << c.object << " set " << s;
    EXPECT_EQ(f.rank, e.rank) << "set " << s;
    EXPECT_NEAR(f.epsilon, e.epsilon, 1e-10 * e.epsilon + 1e-15) << "set " << s;
    closing += e.force_closure;
  }
  EXPECT_EQ(stats.filtered + stats.exact, count);
  EXPECT_GE(stats.filtered, c.min_filtered_share * count);
  EXPECT_GT(closing, 0.05 * count);
  EXPECT_LT(closing, 0.97 * count);
}

INSTANTIATE_TEST_SUITE_P(Objects, FilteredAgreementTest,
                         ::testing::Values(AgreementCase{"sphere", 4, 3, 0.99, 2000},
                                           AgreementCase{"box", 4, 3, 0.9, 1500},
                                           AgreementCase{"cylinder", 4, 3, 0.9, 1500},
                                           AgreementCase{"sphere", 5, 4, 0.95, 400},
                                           AgreementCase{"cylinder", 4, 6, 0.8, 200}),
                         [](const auto& test_info) {
                           return std::string(test_info.param.object) + "_n" +
                                  std::to_string(test_info.param.fingers) + "_m" +
                                  std::to_string(test_info.param.edges);
                         });

// Hand-derived: the cross-polytope conv(+-s e_k) has 64 facets at distance s / sqrt(6), and
// every one of its points lies on 32 of them (a non-simplicial polar).
TEST(FilteredClosureCheckerTest, CrossPolytope) {
  FilteredCheckStats stats;
  const ExactCheckResult r = FilteredClosureChecker().Check(test::CrossPolytope(0.5), &stats);
  EXPECT_TRUE(r.force_closure);
  EXPECT_NEAR(r.epsilon, 0.5 / std::sqrt(6.0), 1e-15);
  EXPECT_EQ(r.rank, 6);
  EXPECT_EQ(stats.filtered + stats.exact, 1);
}

// The origin on a facet (every wrench has a non-negative last coordinate) is the boundary: not
// force closure, which the filter cannot certify, so the exact checker says it.
TEST(FilteredClosureCheckerTest, OriginOnTheBoundaryGoesExact) {
  WrenchMatrix w(6, 12);
  w.setZero();
  for (int i = 0; i < 5; ++i) {
    w(i, 2 * i) = 1;
    w(i, 2 * i + 1) = -1;
  }
  w(5, 10) = 1;
  w(5, 11) = 1;
  w(0, 11) = 0.5;
  FilteredCheckStats stats;
  const ExactCheckResult r = FilteredClosureChecker().Check(w, &stats);
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_EQ(stats.exact, 1);
  EXPECT_EQ(r.force_closure, ExactClosureChecker().Check(w).force_closure);
}

// Input the filter does not take gives exactly the exact checker's result, reason included.
TEST(FilteredClosureCheckerTest, DegenerateInputIsTheExactCheckersResult) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  const auto random = [&](int k) {
    WrenchMatrix w(6, k);
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < 6; ++i) w(i, j) = normal(rng);
    return w;
  };
  WrenchMatrix rank5 = random(12);
  rank5.row(5).setZero();
  WrenchMatrix duplicated = random(12);
  duplicated.col(7) = duplicated.col(2);
  WrenchMatrix with_nan = random(12);
  with_nan(3, 4) = std::nan("");
  WrenchMatrix with_zero = random(12);
  with_zero.col(0).setZero();
  for (const WrenchMatrix& w : {random(6), rank5, duplicated, with_nan, with_zero, random(80)}) {
    const ExactCheckResult f = FilteredClosureChecker().Check(w);
    const ExactCheckResult e = ExactClosureChecker().Check(w);
    EXPECT_EQ(f.force_closure, e.force_closure);
    EXPECT_EQ(f.rank, e.rank);
    EXPECT_NEAR(f.epsilon, e.epsilon, 1e-12 * e.epsilon);
    EXPECT_EQ(f.degeneracy, e.degeneracy);
  }
}

// The options mean what they mean for the exact checker: no epsilon, or the LP margin (which
// only the exact checker computes).
TEST(FilteredClosureCheckerTest, Options) {
  const WrenchMatrix w = test::CrossPolytope(1.0);
  ExactCheckOptions verdict_only;
  verdict_only.compute_epsilon = false;
  const ExactCheckResult v = FilteredClosureChecker(verdict_only).Check(w);
  EXPECT_TRUE(v.force_closure);
  EXPECT_EQ(v.epsilon, 0.0);
  ExactCheckOptions lp;
  lp.compute_lp_margin = true;
  FilteredCheckStats stats;
  const ExactCheckResult l = FilteredClosureChecker(lp).Check(w, &stats);
  EXPECT_NEAR(l.lp_margin, 1.0 / 12.0, 1e-15);
  EXPECT_EQ(stats.exact, 1);
}

}  // namespace
}  // namespace fcgrasp
