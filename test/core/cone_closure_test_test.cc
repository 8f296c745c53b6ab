#include "fcgrasp/cone_closure_test.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/classic_closure_test.h"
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

// The facets of cone(W) by brute force: every hyperplane through 5 generators that leaves all
// generators on one side (a facet of a full-dimensional cone is spanned by 5 of them).
std::vector<Wrench> BruteForceFacets(const WrenchMatrix& w) {
  std::vector<Wrench> facets;
  const int k = static_cast<int>(w.cols());
  const double scale = w.colwise().norm().maxCoeff();
  for (unsigned mask = 0; mask < (1u << k); ++mask) {
    if (__builtin_popcount(mask) != 5) continue;
    Eigen::Matrix<double, 5, 6> a;
    int row = 0;
    for (int j = 0; j < k; ++j)
      if (mask >> j & 1u) a.row(row++) = w.col(j).transpose();
    const Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(a);
    if (lu.rank() < 5) continue;
    Wrench h = lu.kernel().col(0).normalized();
    const Eigen::RowVectorXd side = h.transpose() * w;
    if (side.minCoeff() < -1e-9 * scale) h = -h;
    if ((h.transpose() * w).minCoeff() < -1e-9 * scale) continue;
    bool repeated = false;
    // The same facet from two 5-subsets agrees to round-off; distinct facets of the box's
    // nearly flat ridges can be 3e-10 apart.
    for (const Wrench& f : facets) repeated = repeated || f.dot(h) > 1.0 - 1e-13;
    if (!repeated) facets.push_back(h);
  }
  return facets;
}

// The double description finds exactly the brute-force facets: on contact wrenches of the
// sphere and the box (degenerate: many generators on one hyperplane) and on random generators,
// some of whose cones contain lines.
TEST(ConeClosureTest, FacetsMatchBruteForce) {
  std::mt19937_64 rng(8);
  const FrictionCone cone(0.5, 3);
  std::normal_distribution<double> normal(0.0, 1.0);
  int compared = 0, with_lines = 0;
  for (int trial = 0; trial < 600; ++trial) {
    WrenchMatrix w;
    if (trial < 400) {
      const ObjectModel object = MakeBuiltinObject(trial % 2 ? "box" : "sphere");
      w = test::GraspWrenches(object, test::RandomContacts(object, 3, rng), cone);
    } else {
      w.resize(6, 7 + trial % 6);
      for (int j = 0; j < w.cols(); ++j)
        for (int i = 0; i < 6; ++i) w(i, j) = normal(rng) + (i == 0 ? 0.5 : 0.0);
    }
    const ConeClosureTest test(w);
    if (test.closes_nothing()) continue;
    ASSERT_FALSE(test.overflowed());
    const std::vector<Wrench> expected = BruteForceFacets(w);
    ASSERT_EQ(test.facets(), static_cast<int>(expected.size()))
        << "trial " << trial << " min side " << (test.facet_normals().transpose() * w).minCoeff();
    for (const Wrench& h : expected) {
      double best = -1.0;
      for (int f = 0; f < test.facets(); ++f) best = std::max(best, h.dot(test.facet_normals().col(f)));
      EXPECT_GT(best, 1.0 - 1e-12) << "trial " << trial << ": a facet is missing";
    }
    with_lines += !expected.empty() && static_cast<int>(expected.size()) < 6;
    ++compared;
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(with_lines, 0);  // cones with fewer than 6 facets contain a line
}

// Accepts (the planner's hot path, with its facet reordering) gives TestForce's verdict.
TEST(ConeClosureTest, AcceptsAgreesWithTestForce) {
  const ObjectModel sphere = MakeSphere();
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(4);
  long accepted = 0;
  for (int set = 0; set < 50; ++set) {
    const WrenchMatrix w = test::GraspWrenches(sphere, test::RandomContacts(sphere, 3, rng), cone);
    const ConeClosureTest test(w);
    for (int c = 0; c < sphere.size(); ++c) {
      const Wrench gamma = sphere.WrenchAt(c, -sphere.normals().col(c)).normalized();
      ASSERT_EQ(test.Accepts(gamma), test.TestForce(gamma).force_closure) << set << " " << c;
      accepted += test.Accepts(gamma);
    }
  }
  EXPECT_GT(accepted, 1000);
  // NaN, infinite and zero wrenches complete nothing, also when the first contacts close.
  const WrenchMatrix w = test::GraspWrenches(sphere, test::RandomContacts(sphere, 3, rng), cone);
  for (const ConeClosureTest& t : {ConeClosureTest(w), ConeClosureTest(test::CrossPolytope())}) {
    Wrench bad = Wrench::Constant(std::nan(""));
    EXPECT_FALSE(t.Accepts(bad));
    EXPECT_FALSE(t.TestForce(bad).force_closure);
    bad = Wrench::Zero();
    bad(2) = INFINITY;
    EXPECT_FALSE(t.Accepts(bad));
    EXPECT_FALSE(t.Accepts(Wrench::Zero()));
    EXPECT_FALSE(t.TestForce(Wrench::Zero()).force_closure);
    EXPECT_FALSE(t.TestCone(WrenchMatrix::Constant(6, 3, std::nan(""))).force_closure);
  }
}

// Whole-cone completions against the classic method (qhull) on random first-contact sets:
// cone-full accepts every completion qhull finds with a clear epsilon, and nothing qhull rejects.
class ConeVersusQhullTest : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(ConeVersusQhullTest, CompleteAgainstQhull) {
  const auto [name, edges] = GetParam();
  const ObjectModel object = MakeBuiltinObject(name);
  const FrictionCone cone(0.5, edges);
  std::mt19937_64 rng(17);
  long classic = 0, both = 0, clear_missed = 0, false_positives = 0, candidates = 0, games = 0,
       fallbacks = 0;
  const int set_count = edges == 3 ? 60 : 20;  // qhull on 20 wrenches is slow
  for (int sets = 0; sets < set_count;) {
    const std::vector<int> first = test::RandomContacts(object, 3, rng);
    const WrenchMatrix w = test::GraspWrenches(object, first, cone);
    if (LpClosureTest(w).force_closure) continue;
    // The planner's constructor: facets from its best basis.
    const ConeClosureTest test(w, FindBestBasis(w, edges).columns);
    if (test.closes_nothing()) continue;
    ++sets;
    WrenchMatrix all(6, 4 * edges);
    all.leftCols(3 * edges) = w;
    for (int trial = 0; trial < 60; ++trial) {
      const int c = std::uniform_int_distribution<int>(0, object.size() - 1)(rng);
      all.rightCols(edges) = test::GraspWrenches(object, {c}, cone);
      const ClassicTestResult q = ClassicClosureTest(all);
      if (q.status != QhullStatus::kOk && q.status != QhullStatus::kFlat) continue;
      ++candidates;
      const bool ours = test.TestCone(all.rightCols(edges)).force_closure;
      classic += q.force_closure;
      both += q.force_closure && ours;
      clear_missed += q.force_closure && q.epsilon > 1e-6 && !ours;
      false_positives += ours && !q.force_closure;
    }
    games += test.games();
    fallbacks += test.lp_fallbacks();
  }
  EXPECT_EQ(false_positives, 0);
  EXPECT_EQ(clear_missed, 0);
  // The game LP decided the undecided candidates itself, with no fallback to the complete LP.
  EXPECT_GT(games, 0);
  EXPECT_EQ(fallbacks, 0);
  ASSERT_GT(classic, 100);
  EXPECT_GE(static_cast<double>(both), 0.99 * classic);
  RecordProperty("candidates", static_cast<int>(candidates));
  RecordProperty("classic", static_cast<int>(classic));
  RecordProperty("cone_full", static_cast<int>(both));
}

INSTANTIATE_TEST_SUITE_P(ObjectsEdges, ConeVersusQhullTest,
                         ::testing::Combine(::testing::Values("sphere", "box", "cylinder"),
                                            ::testing::Values(3, 5)));

// Against the exact checker: the cone test is sound (never accepts a non-closing completion)
// and complete for its force set (rejects only boundary cases); it accepts whatever the paper's
// basis test accepts.
class ConeAgreementTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ConeAgreementTest, SoundCompleteAndAboveTheBasisTest) {
  const ObjectModel object = MakeBuiltinObject(GetParam());
  const FrictionCone cone(0.5, 3);
  ExactCheckOptions verdict_only;
  verdict_only.compute_epsilon = false;
  const ExactClosureChecker exact(verdict_only), with_epsilon;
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
        // Rejected but force closure: only boundary cases, whose exact epsilon is ~0 (the box
        // has completions by 5e-18).
        ++boundary;
        ASSERT_LT(with_epsilon.Check(with_force).epsilon, 1e-9) << "a clear completion was missed";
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
        ASSERT_LT(with_epsilon.Check(with_cone).epsilon, 1e-9)
            << "a clear cone completion was missed (" << GetParam() << " first " << first[0]
            << " " << first[1] << " " << first[2] << " candidate " << c << ")";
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
