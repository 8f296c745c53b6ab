// The exact checker, qhull and the sufficient test agree as they must, over many random grasps:
// sufficient => exact, and exact == qhull wherever qhull reports no precision problem.
#include <gtest/gtest.h>

#include <random>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/classic_closure_test.h"
#include "fcgrasp/closure_test.h"
#include "fcgrasp/exact_checker.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

struct Case {
  std::string object;
  int edges;
  int grasps;
  std::uint64_t seed;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.object << " m=" << c.edges << " " << c.grasps << " grasps";
}

std::string Name(const ::testing::TestParamInfo<Case>& info) { return info.param.object; }

// The sanitizer build (FCGRASP_SANITIZE) runs a tenth of the grasps: the same code paths and
// the same soundness assertions for ASan and UBSan, in a tenth of the 20 minutes they took
// there; the normal build keeps the full statistics.
#ifdef FCGRASP_SANITIZED
constexpr int kShare = 10;
#else
constexpr int kShare = 1;
#endif

class AgreementTest : public ::testing::TestWithParam<Case> {};

TEST_P(AgreementTest, SufficientImpliesExactAndExactEqualsQhull) {
  Case c = GetParam();
  c.grasps /= kShare;
  const ObjectModel object = MakeBuiltinObject(c.object);
  const FrictionCone cone(0.5, c.edges);
  ExactCheckOptions verdict_only;
  verdict_only.compute_epsilon = false;
  const ExactClosureChecker exact(verdict_only);
  std::mt19937_64 rng(c.seed);
  int closing = 0, accepted = 0, precision = 0;
  for (int trial = 0; trial < c.grasps; ++trial) {
    const std::vector<int> contacts = test::RandomContacts(object, 4, rng);
    const WrenchMatrix w = test::GraspWrenches(object, contacts, cone);
    const bool fc = exact.Check(w).force_closure;
    closing += fc;
    const ClassicTestResult q = ClassicClosureTest(w);
    if (q.status == QhullStatus::kOk || q.status == QhullStatus::kFlat) {
      ASSERT_EQ(q.force_closure, fc) << "trial " << trial << " qhull " << q.message;
    } else {
      ++precision;
    }
    const WrenchBasis basis = FindBestBasis(w.leftCols(3 * c.edges), c.edges);
    if (basis.quality < kMinBasisQuality) continue;
    const int last = contacts.back();
    if (SufficientClosureTest(basis).Accepts(object.WrenchAt(last, -object.normals().col(last)))) {
      ++accepted;
      ASSERT_TRUE(fc) << "the sufficient test accepted a grasp the exact checker rejects, trial "
                      << trial;
    }
  }
  EXPECT_GT(closing, c.grasps / 10);
  EXPECT_GT(accepted, c.grasps / 500);
  // Boundary cases (origin on the hull: symmetric placements on the box and cylinder grids) are
  // where qhull cannot decide; they stay a small share (of the full sample: the first 300 of the
  // box at m = 8 hold 19).
  if (kShare == 1) {
    EXPECT_LT(precision, c.grasps / 20);
  }
  RecordProperty("closing", closing);
  RecordProperty("accepted", accepted);
  RecordProperty("qhull_precision_problems", precision);
}

// 100,000 grasps with m = 3 and 10,000 with m = 8, split so that CTest can run them in parallel.
INSTANTIATE_TEST_SUITE_P(M3, AgreementTest,
                         ::testing::Values(Case{"sphere", 3, 40000, 1}, Case{"box", 3, 30000, 2},
                                           Case{"cylinder", 3, 30000, 3}),
                         Name);
INSTANTIATE_TEST_SUITE_P(M8, AgreementTest,
                         ::testing::Values(Case{"sphere", 8, 4000, 4}, Case{"box", 8, 3000, 5},
                                           Case{"cylinder", 8, 3000, 6}),
                         Name);

}  // namespace
}  // namespace fcgrasp
