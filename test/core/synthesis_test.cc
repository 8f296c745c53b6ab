#include "fcgrasp/synthesis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/lp_closure_test.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

using ::testing::HasSubstr;

// Every reported grasp, as the planner reported it (its own edge forces), positively spans R^6
// by the independent oracle, the LP and the exact checker, and every edge is inside the Coulomb
// cone.
void ExpectSound(const ObjectModel& object, const SynthesisOptions& o, const SynthesisResult& r) {
  // The fast test alone is sound: the confirming LP never had to overrule it.
  EXPECT_EQ(r.stats.rejected_by_confirmation, 0);
  for (const Grasp& g : r.grasps) {
    ASSERT_EQ(static_cast<int>(g.contacts.size()), o.fingers);
    ASSERT_EQ(g.edges.size(), g.contacts.size());
    WrenchMatrix w(6, o.fingers * o.cone_edges);
    int col = 0;
    for (int i = 0; i < o.fingers; ++i) {
      const int c = g.contacts[i];
      ASSERT_EQ(g.edges[i].cols(), o.cone_edges);
      const Eigen::Vector3d n = object.normals().col(c);
      for (int j = 0; j < g.edges[i].cols(); ++j) {
        const Eigen::Vector3d f = g.edges[i].col(j);
        const double normal = -f.dot(n);
        ASSERT_GT(normal, 0.0);
        ASSERT_LE((f + normal * n).norm(), o.mu * normal * (1 + 1e-12));
        w.col(col++) = object.WrenchAt(c, f);
      }
    }
    EXPECT_TRUE(test::PositivelySpans(w));
    EXPECT_TRUE(LpClosureTest(w).force_closure);
    EXPECT_TRUE(test::ExactlyForceClosure(w));
    EXPECT_GE(g.basis_quality, o.quality_threshold);
    EXPECT_GT(g.test_margin, 0.0);
    EXPECT_EQ(g.test, o.test);
  }
}

// The same grasps as the exact checker sees them (rational arithmetic where double cannot
// decide): force closure, with a positive epsilon.
void ExpectExactlyForceClosure(const ObjectModel& object, const SynthesisResult& r) {
  const ExactClosureChecker exact;
  for (const Grasp& g : r.grasps) {
    const ExactCheckResult e = exact.Check(GraspWrenches(object, g));
    EXPECT_TRUE(e.force_closure) << ToString(g.test) << " grasp " << g.contacts[0] << " "
                                 << g.contacts[1] << " " << g.contacts[2] << " " << g.contacts[3];
    EXPECT_GT(e.epsilon, 0.0);
  }
}

class SynthesisObjectsTest : public ::testing::TestWithParam<std::tuple<std::string, int, int>> {};

TEST_P(SynthesisObjectsTest, FindsDistinctSoundGrasps) {
  const auto [name, fingers, edges] = GetParam();
  const ObjectModel object = MakeBuiltinObject(name);
  SynthesisOptions o;
  o.fingers = fingers;
  o.cone_edges = edges;
  o.grasps = 10;
  o.seed = 42;
  const SynthesisResult r = PlanGrasps(object, o);
  ASSERT_EQ(r.grasps.size(), 10u) << Describe(r.stop_reason, o);
  EXPECT_EQ(r.stop_reason, StopReason::kFoundAll);
  std::set<std::vector<int>> sets;
  for (const Grasp& g : r.grasps) {
    std::vector<int> key = g.contacts;
    std::sort(key.begin(), key.end());
    EXPECT_EQ(std::adjacent_find(key.begin(), key.end()), key.end()) << "repeated contact";
    sets.insert(key);
  }
  EXPECT_EQ(sets.size(), 10u);
  ExpectSound(object, o, r);
  EXPECT_GE(r.stats.candidates_tested, 10);
}

// The complete cone tests in the planner, on every built-in object: sound by the exact checker,
// named in the grasps, reproducible from the seed.
class ConeModesTest
    : public ::testing::TestWithParam<std::tuple<std::string, ClosureTestKind, int, int>> {};

TEST_P(ConeModesTest, FindsExactlySoundGrasps) {
  const auto [name, test, fingers, edges] = GetParam();
  const ObjectModel object = MakeBuiltinObject(name);
  SynthesisOptions o;
  o.test = test;
  o.fingers = fingers;
  o.cone_edges = edges;
  o.grasps = 8;
  o.seed = 5;
  const SynthesisResult r = PlanGrasps(object, o);
  ASSERT_EQ(r.grasps.size(), 8u) << Describe(r.stop_reason, o);
  ExpectSound(object, o, r);
  if (fingers * edges <= 32) ExpectExactlyForceClosure(object, r);
  const SynthesisResult again = PlanGrasps(object, o);
  ASSERT_EQ(again.grasps.size(), r.grasps.size());
  for (size_t i = 0; i < r.grasps.size(); ++i) {
    EXPECT_EQ(again.grasps[i].contacts, r.grasps[i].contacts);
  }
}

INSTANTIATE_TEST_SUITE_P(
    ObjectsTests, ConeModesTest,
    ::testing::Combine(::testing::Values("sphere", "box", "cylinder"),
                       ::testing::Values(ClosureTestKind::kCone, ClosureTestKind::kConeFull),
                       ::testing::Values(4, 6), ::testing::Values(3, 8)));

// A complete test finds completions the paper's test misses, so it needs fewer candidates per
// grasp: the normal-force cone test fewer than the basis test, the whole cone fewer still.
TEST(SynthesisTest, ConeTestsNeedFewerCandidatesPerGrasp) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.grasps = 200;
  o.alpha = 0.0;
  std::map<ClosureTestKind, double> per_grasp;
  for (ClosureTestKind test :
       {ClosureTestKind::kBasis, ClosureTestKind::kCone, ClosureTestKind::kConeFull}) {
    o.test = test;
    const SynthesisResult r = PlanGrasps(sphere, o);
    ASSERT_EQ(r.grasps.size(), 200u);
    ExpectSound(sphere, o, r);
    per_grasp[test] = static_cast<double>(r.stats.candidates_tested) / r.grasps.size();
  }
  EXPECT_LT(per_grasp[ClosureTestKind::kCone], 0.5 * per_grasp[ClosureTestKind::kBasis]);
  EXPECT_LT(per_grasp[ClosureTestKind::kConeFull], per_grasp[ClosureTestKind::kCone]);
  RecordProperty("basis", std::to_string(per_grasp[ClosureTestKind::kBasis]));
  RecordProperty("cone", std::to_string(per_grasp[ClosureTestKind::kCone]));
  RecordProperty("cone_full", std::to_string(per_grasp[ClosureTestKind::kConeFull]));
}

// deepest_completion keeps, for the same first contacts, the accepted candidate of largest
// margin: grasp k comes from the same stream in both modes and shares its first n-1 contacts.
TEST(SynthesisTest, DeepestCompletionKeepsTheLargestMargin) {
  const ObjectModel sphere = MakeSphere();
  for (ClosureTestKind test : {ClosureTestKind::kBasis, ClosureTestKind::kCone,
                               ClosureTestKind::kConeFull, ClosureTestKind::kClassic}) {
    SynthesisOptions o;
    o.test = test;
    o.alpha = 0.0;  // always scan
    o.grasps = test == ClosureTestKind::kClassic ? 4 : 30;
    const SynthesisResult first = PlanGrasps(sphere, o);
    o.deepest_completion = true;
    const SynthesisResult deep = PlanGrasps(sphere, o);
    ASSERT_EQ(first.grasps.size(), deep.grasps.size()) << ToString(test);
    ExpectSound(sphere, o, deep);
    int deeper = 0;
    for (size_t i = 0; i < first.grasps.size(); ++i) {
      const Grasp& a = first.grasps[i];
      const Grasp& b = deep.grasps[i];
      ASSERT_TRUE(std::equal(a.contacts.begin(), a.contacts.end() - 1, b.contacts.begin()))
          << ToString(test) << " grasp " << i;
      EXPECT_GE(b.test_margin, a.test_margin) << ToString(test) << " grasp " << i;
      deeper += b.test_margin > a.test_margin;
    }
    EXPECT_GT(deeper, 0) << ToString(test);
  }
}

TEST(SynthesisTest, TestNamesRoundTrip) {
  for (ClosureTestKind k : {ClosureTestKind::kBasis, ClosureTestKind::kCone,
                            ClosureTestKind::kConeFull, ClosureTestKind::kClassic}) {
    ClosureTestKind parsed = ClosureTestKind::kBasis;
    ASSERT_TRUE(ParseClosureTestKind(ToString(k), &parsed));
    EXPECT_EQ(parsed, k);
  }
  ClosureTestKind unchanged = ClosureTestKind::kCone;
  EXPECT_FALSE(ParseClosureTestKind("cone_full", &unchanged));
  EXPECT_EQ(unchanged, ClosureTestKind::kCone);
  EXPECT_STREQ(ClosureTestNames(), "basis, cone, cone-full, classic");
}

INSTANTIATE_TEST_SUITE_P(ObjectsFingersEdges, SynthesisObjectsTest,
                         ::testing::Combine(::testing::Values("sphere", "box", "cylinder"),
                                            ::testing::Values(4, 5, 6), ::testing::Values(3, 8)));

TEST(SynthesisTest, SameSeedSameGraspsOtherSeedOtherGrasps) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.grasps = 5;
  o.seed = 7;
  const SynthesisResult a = PlanGrasps(sphere, o);
  const SynthesisResult b = PlanGrasps(sphere, o);
  ASSERT_EQ(a.grasps.size(), 5u);
  ASSERT_EQ(b.grasps.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(a.grasps[i].contacts, b.grasps[i].contacts);
    EXPECT_EQ(a.grasps[i].basis_quality, b.grasps[i].basis_quality);
  }
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.candidates_tested, b.stats.candidates_tested);
  ExpectSound(sphere, o, a);
  o.seed = 8;
  const SynthesisResult c = PlanGrasps(sphere, o);
  ASSERT_EQ(c.grasps.size(), 5u);
  ExpectSound(sphere, o, c);
  EXPECT_NE(a.grasps[0].contacts, c.grasps[0].contacts);
}

TEST(SynthesisTest, SameGraspsWhateverTheThreadCount) {
  const ObjectModel box = MakeBox();
  SynthesisOptions o;
  o.grasps = 40;
  o.seed = 11;
  const SynthesisResult one = PlanGrasps(box, o);
  ASSERT_EQ(one.grasps.size(), 40u);
  ExpectSound(box, o, one);
  for (int threads : {2, 3, 0}) {
    o.threads = threads;
    const SynthesisResult many = PlanGrasps(box, o);
    ASSERT_EQ(many.grasps.size(), 40u);
    for (size_t i = 0; i < 40; ++i) {
      EXPECT_EQ(many.grasps[i].contacts, one.grasps[i].contacts) << threads << " threads";
    }
    EXPECT_EQ(many.stats.iterations, one.stats.iterations);
    EXPECT_EQ(many.stats.candidates_tested, one.stats.candidates_tested);
  }
  for (const Grasp& g : one.grasps) EXPECT_GT(g.search_ms, 0.0);
  o.threads = -1;
  EXPECT_THROW(PlanGrasps(box, o), std::invalid_argument);
}

// More grasps asked than the 26-point sphere has: the streams run in several chunks, most of
// their grasps repeat earlier ones, and the search ends when its streams run out. With two
// threads each chunk is merged while the next runs, sized before the merge knows how many
// repeated: the grasps, the counts and the stop are still one thread's.
TEST(SynthesisTest, SameGraspsWhateverTheThreadCountWhenMostRepeat) {
  const ObjectModel small = MakeSphere(0.05, 4, 6);
  SynthesisOptions o;
  o.grasps = 1500;  // 6064 streams at most: two chunks
  o.seed = 3;
  o.time_limit_s = 100;
  const SynthesisResult one = PlanGrasps(small, o);
  ASSERT_GT(one.grasps.size(), 100u);
  ASSERT_LT(one.grasps.size(), 1500u);
  EXPECT_EQ(one.stop_reason, StopReason::kIterationLimit);
  o.threads = 2;
  const SynthesisResult two = PlanGrasps(small, o);
  ASSERT_EQ(two.grasps.size(), one.grasps.size());
  for (size_t i = 0; i < one.grasps.size(); ++i) {
    EXPECT_EQ(two.grasps[i].contacts, one.grasps[i].contacts) << i;
  }
  EXPECT_EQ(two.stop_reason, one.stop_reason);
  EXPECT_EQ(two.stats.iterations, one.stats.iterations);
  EXPECT_EQ(two.stats.candidates_tested, one.stats.candidates_tested);
}

TEST(SynthesisTest, ManyFingersAndNoTimeLimit) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.fingers = 12;
  o.grasps = 2;
  o.mu = 0.1;  // with more friction 11 first contacts nearly always close already
  o.time_limit_s = INFINITY;
  const SynthesisResult r = PlanGrasps(sphere, o);
  ASSERT_EQ(r.grasps.size(), 2u) << Describe(r.stop_reason, o);
  ExpectSound(sphere, o, r);
}

TEST(SynthesisTest, ThresholdRaisesTheBasisQuality) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.grasps = 20;
  o.quality_threshold = 0.2;
  const SynthesisResult r = PlanGrasps(sphere, o);
  ASSERT_EQ(r.grasps.size(), 20u);
  for (const Grasp& g : r.grasps) EXPECT_GE(g.basis_quality, 0.2);
  EXPECT_GT(r.stats.rejected_quality, 0);
  ExpectSound(sphere, o, r);
}

TEST(SynthesisTest, AlphaExtremesBothWork) {
  const ObjectModel sphere = MakeSphere();
  for (double alpha : {0.0, 1.0}) {
    SynthesisOptions o;
    o.alpha = alpha;
    o.grasps = 5;
    const SynthesisResult r = PlanGrasps(sphere, o);
    ASSERT_EQ(r.grasps.size(), 5u) << "alpha " << alpha;
    if (alpha == 1.0) {
      // One candidate per first-contact set.
      EXPECT_LE(r.stats.candidates_tested, r.stats.iterations);
    }
    ExpectSound(sphere, o, r);
  }
}

TEST(SynthesisTest, RespectsRegionAndMinimumDistance) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.grasps = 10;
  for (int i = 0; i < sphere.size(); i += 2) o.region.push_back(i);
  o.min_contact_distance = 0.03;  // on a sphere of radius 0.05
  const SynthesisResult r = PlanGrasps(sphere, o);
  ASSERT_EQ(r.grasps.size(), 10u);
  for (const Grasp& g : r.grasps) {
    for (size_t a = 0; a < g.contacts.size(); ++a) {
      EXPECT_EQ(g.contacts[a] % 2, 0) << "contact outside the region";
      for (size_t b = a + 1; b < g.contacts.size(); ++b) {
        EXPECT_GE((sphere.points().col(g.contacts[a]) - sphere.points().col(g.contacts[b])).norm(),
                  0.03);
      }
    }
  }
  EXPECT_GT(r.stats.rejected_spacing, 0);
  ExpectSound(sphere, o, r);
}

TEST(SynthesisTest, RejectsFirstContactsThatAlreadyClose) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.fingers = 5;  // four first contacts close often with mu = 1
  o.mu = 1.0;
  o.grasps = 20;
  const SynthesisResult checked = PlanGrasps(sphere, o);
  ASSERT_EQ(checked.grasps.size(), 20u);
  ExpectSound(sphere, o, checked);
  EXPECT_GT(checked.stats.rejected_closing, 0);
  const FrictionCone cone(o.mu, o.cone_edges);
  for (const Grasp& g : checked.grasps) {
    const std::vector<int> first(g.contacts.begin(), g.contacts.end() - 1);
    EXPECT_FALSE(LpClosureTest(test::GraspWrenches(sphere, first, cone)).force_closure);
  }
  o.reject_closing_first_contacts = false;
  const SynthesisResult unchecked = PlanGrasps(sphere, o);
  EXPECT_EQ(unchecked.stats.rejected_closing, 0);
  ASSERT_EQ(unchecked.grasps.size(), 20u);
  ExpectSound(sphere, o, unchecked);
}

TEST(SynthesisTest, NoneFoundIsAResultNamingTheLimit) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.quality_threshold = 0.999;  // no three contacts of the sphere reach it
  o.max_iterations = 500;
  SynthesisResult r = PlanGrasps(sphere, o);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.stop_reason, StopReason::kIterationLimit);
  EXPECT_EQ(r.stats.iterations, 500);
  EXPECT_THAT(Describe(r.stop_reason, o), HasSubstr("iteration limit reached (500"));
  o.max_iterations = 1L << 40;
  o.time_limit_s = 0.05;
  r = PlanGrasps(sphere, o);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.stop_reason, StopReason::kTimeLimit);
  EXPECT_THAT(Describe(r.stop_reason, o), HasSubstr("time limit reached (0.05 s)"));
}

// A caller's answer that began before the search (a front end's cloud, a file read) spends its
// time limit from there: spent already, the search stops before its first draw; with time left,
// the same seed gives the same grasps as a search whose limit counts from its own start.
TEST(SynthesisTest, TheTimeLimitCountsFromWhenTheAnswerBegan) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.grasps = 5;
  o.time_limit_s = 2.0;
  const SynthesisResult own = PlanGrasps(sphere, o);
  ASSERT_EQ(own.grasps.size(), 5u);
  o.answer_started = std::chrono::steady_clock::now() - std::chrono::seconds(3);
  const SynthesisResult spent = PlanGrasps(sphere, o);
  EXPECT_TRUE(spent.grasps.empty());
  EXPECT_EQ(spent.stop_reason, StopReason::kTimeLimit);
  EXPECT_EQ(spent.stats.iterations, 0);
  o.time_limit_s = 3600.0;
  const SynthesisResult left = PlanGrasps(sphere, o);
  ASSERT_EQ(left.grasps.size(), own.grasps.size());
  for (size_t g = 0; g < own.grasps.size(); ++g) {
    EXPECT_EQ(left.grasps[g].contacts, own.grasps[g].contacts);
  }
}

TEST(SynthesisTest, FourContactsOnOneFaceNeverClose) {
  // Only the top face of the box is allowed: no grasp exists, and none may be reported. The
  // necessary check would stop at once; switched off, the loop itself must stay sound.
  const ObjectModel box = MakeBox();
  SynthesisOptions o;
  for (int i = 0; i < box.size(); ++i)
    if (box.normals()(2, i) > 0.5) o.region.push_back(i);
  o.max_iterations = 20000;
  o.check_one_sided = false;
  const SynthesisResult r = PlanGrasps(box, o);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_GT(r.stats.candidates_tested, 10000);
  o.check_one_sided = true;
  EXPECT_EQ(PlanGrasps(box, o).stop_reason, StopReason::kOneSidedForces);
}

std::string ErrorOf(const ObjectModel& object, const SynthesisOptions& o) {
  try {
    PlanGrasps(object, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SynthesisTest, RejectsBadOptionsNamingTheValue) {
  const ObjectModel sphere = MakeSphere();
  auto with = [](auto change) {
    SynthesisOptions o;
    change(o);
    return o;
  };
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.fingers = 3; })),
              HasSubstr("fingers must be >= 4, got 3"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.fingers = 33; })),
              HasSubstr("fingers must be <= 32, got 33"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.mu = 0.0; })), HasSubstr("mu must be"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.mu = -1.0; })), HasSubstr("got -1"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.cone_edges = 2; })), HasSubstr("got 2"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.alpha = 1.5; })),
              HasSubstr("alpha must be in [0, 1], got 1.5"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.quality_threshold = 1.0; })),
              HasSubstr("got 1"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.nbpoints = 0; })), HasSubstr("got 0"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.grasps = 0; })), HasSubstr("got 0"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.min_contact_distance = std::nan(""); })),
              HasSubstr("got nan"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.time_limit_s = 0; })), HasSubstr("got 0"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) { o.max_iterations = 0; })), HasSubstr("got 0"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) {
                        o.region = {1, 2, 9999};
                      })),
              HasSubstr("region index 9999 is outside the object's 762 points"));
  EXPECT_THAT(ErrorOf(sphere, with([](auto& o) {
                        o.region = {1, 2, 2, 3};
                      })),
              HasSubstr("region has 3 distinct points, fewer than the 4 fingers"));
  const ObjectModel tiny = test::TetrahedronContactsOnSphere();
  EXPECT_THAT(ErrorOf(tiny, with([](auto& o) { o.fingers = 5; })),
              HasSubstr("object has 4 points, fewer than the 5 fingers"));
}

TEST(SynthesisTest, CollinearAndCoplanarObjectsGiveNoGraspAndNoCrash) {
  // All points on one line: every first-contact set is aligned.
  Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Zero(3, 50), n = Eigen::Matrix3Xd::Zero(3, 50);
  for (int i = 0; i < 50; ++i) {
    p(0, i) = 0.01 * i;
    n(1, i) = (i % 2) ? 1.0 : -1.0;
  }
  SynthesisOptions o;
  o.max_iterations = 2000;
  // The union of their wrenches cannot close: refused before any set is drawn.
  SynthesisResult r = PlanGrasps(ObjectModel(p, n), o);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.stop_reason, StopReason::kNoClosingSet);
  EXPECT_EQ(r.stats.iterations, 0);
  // Without the necessary checks, the loop itself rejects every set as aligned.
  o.check_one_sided = false;
  r = PlanGrasps(ObjectModel(p, n), o);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.stats.rejected_aligned, 2000);
  o.check_one_sided = true;
  // Coplanar contacts (a flat ring with normals in its plane): whatever the planner reports
  // must be sound.
  Eigen::Matrix3Xd q(3, 60), m(3, 60);
  for (int i = 0; i < 60; ++i) {
    const double a = 2 * M_PI * i / 60;
    q.col(i) << std::cos(a), std::sin(a), 0.0;
    m.col(i) = q.col(i);
  }
  const ObjectModel ring(q, m);
  o.max_iterations = 5000;
  o.grasps = 3;
  r = PlanGrasps(ring, o);
  ExpectSound(ring, o, r);
}


// The model with a per-point normal error bound and orientation confidence: every third point
// an error of 2i mod 20 degrees, every seventh a low confidence.
ObjectModel WithUncertainNormals(const ObjectModel& base, int* beyond_friction, int* unsure) {
  NormalUncertainty mo;
  mo.error = Eigen::VectorXd::Zero(base.size());
  mo.orientation_confidence = Eigen::VectorXd::Ones(base.size());
  *beyond_friction = *unsure = 0;
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  for (int i = 0; i < base.size(); ++i) {
    if (i % 7 == 0) {
      mo.orientation_confidence(i) = 0.6;
      ++*unsure;
      continue;
    }
    if (i % 3 == 0) mo.error(i) = (2 * i % 20) * kDeg;
    if (i % 11 == 0) {
      mo.error(i) = 30 * kDeg;  // beyond atan(0.5) = 26.6 deg
      ++*beyond_friction;
    }
  }
  return ObjectModel(base.points(), base.normals(), {}, mo);
}

// Each contact plans with its own narrowed cone: every planned edge force stays inside the
// Coulomb cone of mu around ANY normal within that contact's bound, so the grasp's forces are
// admissible whatever the true normals are within their bounds; the uncertain points are never
// contacts, and the summary counts them.
TEST(SynthesisRobustCones, EachContactIsNarrowedByItsOwnBound) {
  int beyond = 0, unsure = 0;
  const ObjectModel object = WithUncertainNormals(MakeSphere(), &beyond, &unsure);
  SynthesisOptions o;
  o.grasps = 30;
  o.normal_margin = 1.0 * 3.14159265358979323846 / 180.0;
  const SynthesisResult r = PlanGrasps(object, o);
  ASSERT_EQ(r.grasps.size(), 30u);
  EXPECT_EQ(r.stats.excluded_normal_error, beyond);
  EXPECT_EQ(r.stats.excluded_orientation, unsure);
  ExpectExactlyForceClosure(object, r);
  std::mt19937_64 gen(3);
  std::normal_distribution<double> gauss;
  for (const Grasp& g : r.grasps) {
    for (size_t c = 0; c < g.contacts.size(); ++c) {
      const int i = g.contacts[c];
      ASSERT_NE(i % 7, 0) << "point " << i << " has an unsure orientation";
      ASSERT_LT(object.normal_error()(i), std::atan(o.mu));
      const double bound = object.normal_error()(i) + o.normal_margin;
      const Eigen::Vector3d n = object.normals().col(i);
      for (int sample = 0; sample < 20; ++sample) {
        // A true normal at the bound, in a random direction.
        Eigen::Vector3d axis(gauss(gen), gauss(gen), gauss(gen));
        axis = (axis - axis.dot(n) * n).normalized();
        const Eigen::Vector3d truth = Eigen::AngleAxisd(bound, axis) * n;
        for (Eigen::Index j = 0; j < g.edges[c].cols(); ++j) {
          const Eigen::Vector3d f = g.edges[c].col(j);
          const double angle = std::acos(std::clamp(-f.normalized().dot(truth), -1.0, 1.0));
          EXPECT_LE(angle, std::atan(o.mu) + 1e-9) << "contact " << i << " edge " << j;
        }
      }
    }
  }
}

// The wrenches of all the contacts together decide the few-contact case at once: a pinch on the
// top and bottom centres of a box resists no torque about the vertical axis (no lever arm
// across it), though its forces point both ways (not one-sided).
TEST(SynthesisTest, ContactsThatCannotCloseTogetherStopAtOnce) {
  Eigen::Matrix3Xd p(3, 8), n(3, 8);
  for (int i = 0; i < 4; ++i) {
    const double dz = 0.001 * i;
    p.col(i) << 0, 0, 0.05 + dz;
    n.col(i) << 0, 0, 1;
    p.col(4 + i) << 0, 0, -0.05 - dz;
    n.col(4 + i) << 0, 0, -1;
  }
  const ObjectModel pinch(p, n);
  SynthesisOptions o;
  o.time_limit_s = 30;
  const SynthesisResult r = PlanGrasps(pinch, o);
  EXPECT_EQ(r.stop_reason, StopReason::kNoClosingSet);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.stats.iterations, 0);
  EXPECT_LT(r.stats.elapsed_ms, 1000.0);
  EXPECT_THAT(Describe(r.stop_reason, o), HasSubstr("not force closure together"));
  // The exact checker agrees about the union.
  const FrictionCone cone(o.mu, o.cone_edges);
  WrenchMatrix all(6, 8 * o.cone_edges);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Matrix3Xd e = cone.Edges(n.col(i));
    for (int j = 0; j < o.cone_edges; ++j) all.col(i * o.cone_edges + j) = pinch.WrenchAt(i, e.col(j));
  }
  EXPECT_FALSE(ExactClosureChecker().Check(all).force_closure);
}

// The union check never refuses contacts that can close: on random small regions of the
// sphere, a region it refuses is one whose union the exact checker rejects too, and a region it
// passes is searched.
TEST(SynthesisTest, TheUnionCheckRefusesOnlyWhatTheExactCheckerRejects) {
  const ObjectModel sphere = MakeSphere();
  std::mt19937_64 gen(7);
  std::uniform_int_distribution<int> pick(0, sphere.size() - 1);
  const FrictionCone cone(0.5, 3);
  int refused = 0, searched = 0;
  for (int trial = 0; trial < 40; ++trial) {
    SynthesisOptions o;
    o.max_iterations = 50;
    o.seed = static_cast<std::uint64_t>(trial);
    const int count = 5 + trial % 20;
    std::set<int> region;
    // Half the trials draw from one cap (often not closing), half from the whole sphere.
    while (static_cast<int>(region.size()) < count) {
      const int i = pick(gen);
      if (trial % 2 == 0 && sphere.normals()(2, i) < 0.3) continue;
      region.insert(i);
    }
    o.region.assign(region.begin(), region.end());
    const SynthesisResult r = PlanGrasps(sphere, o);
    if (r.stop_reason == StopReason::kOneSidedForces) continue;
    WrenchMatrix all(6, count * 3);
    int col = 0;
    for (int i : o.region) {
      const Eigen::Matrix3Xd e = cone.Edges(sphere.normals().col(i));
      for (int j = 0; j < 3; ++j) all.col(col++) = sphere.WrenchAt(i, e.col(j));
    }
    const bool closes = ExactClosureChecker().Check(all).force_closure;
    if (r.stop_reason == StopReason::kNoClosingSet) {
      ++refused;
      EXPECT_FALSE(closes) << "trial " << trial;
    } else {
      ++searched;
      if (!r.grasps.empty()) {
        EXPECT_TRUE(closes);
      }
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(searched, 0);
}

// With every point excluded, the call says so at once instead of searching until a limit.
TEST(SynthesisRobustCones, TooFewContactsStopAtOnce) {
  const ObjectModel base = MakeBox();
  NormalUncertainty mo;
  mo.orientation_confidence = Eigen::VectorXd::Constant(base.size(), 0.5);
  mo.orientation_confidence.head(3).setOnes();
  const ObjectModel unsure(base.points(), base.normals(), {}, mo);
  SynthesisOptions o;
  o.time_limit_s = 30;
  const SynthesisResult r = PlanGrasps(unsure, o);
  EXPECT_EQ(r.stop_reason, StopReason::kTooFewContacts);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.stats.excluded_orientation, base.size() - 3);
  EXPECT_EQ(r.stats.iterations, 0);
  EXPECT_THAT(Describe(r.stop_reason, o), HasSubstr("uncertain normals"));

  NormalUncertainty wide;
  wide.error = Eigen::VectorXd::Constant(base.size(), std::atan(0.5));
  const SynthesisResult w = PlanGrasps(ObjectModel(base.points(), base.normals(), {}, wide), o);
  EXPECT_EQ(w.stop_reason, StopReason::kTooFewContacts);
  EXPECT_EQ(w.stats.excluded_normal_error, base.size());
}

TEST(SynthesisRobustCones, RejectsBadBoundsAndMargins) {
  const ObjectModel box = MakeBox();
  NormalUncertainty mo;
  mo.error = Eigen::VectorXd::Zero(box.size());
  mo.error(5) = -0.1;
  EXPECT_THROW(ObjectModel(box.points(), box.normals(), {}, mo), std::invalid_argument);
  mo.error = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(ObjectModel(box.points(), box.normals(), {}, mo), std::invalid_argument);
  NormalUncertainty mc;
  mc.orientation_confidence = Eigen::VectorXd::Constant(box.size(), 1.5);
  EXPECT_THROW(ObjectModel(box.points(), box.normals(), {}, mc), std::invalid_argument);
  SynthesisOptions o;
  o.normal_margin = std::atan(o.mu);
  EXPECT_THROW(PlanGrasps(box, o), std::invalid_argument);
  o.normal_margin = 0;
  o.min_orientation_confidence = -1;
  EXPECT_THROW(PlanGrasps(box, o), std::invalid_argument);
}

// Without bounds (every normal exact) the planner gives the grasps it gave before there were
// bounds: the cones are the user's mu bit for bit.
TEST(SynthesisRobustCones, ExactNormalsKeepTheUsersCone) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.grasps = 5;
  const SynthesisResult r = PlanGrasps(sphere, o);
  const FrictionCone cone(o.mu, o.cone_edges);
  for (const Grasp& g : r.grasps) {
    for (size_t c = 0; c < g.contacts.size(); ++c) {
      EXPECT_EQ(g.edges[c], cone.Edges(sphere.normals().col(g.contacts[c])));
    }
  }
  EXPECT_EQ(r.stats.excluded_normal_error + r.stats.excluded_orientation, 0);
}

}  // namespace
}  // namespace fcgrasp

namespace fcgrasp {
namespace {

// Each finger from its own points (a hand's fingers each reach their own part of the object):
// contact k of every grasp lies in finger_regions[k], the grasps stay sound, a finger with no
// usable point means no grasp, and malformed lists are refused naming the problem.
TEST(SynthesisTest, EachFingerTakesItsOwnPoints) {
  const ObjectModel sphere = MakeSphere();
  SynthesisOptions o;
  o.grasps = 10;
  o.finger_regions.resize(4);
  const double r = 0.05;
  for (int i = 0; i < sphere.size(); ++i) {
    const Eigen::Vector3d p = sphere.points().col(i);
    if (p.x() > 0.4 * r) o.finger_regions[0].push_back(i);
    if (p.x() < -0.4 * r) o.finger_regions[1].push_back(i);
    if (p.y() > 0.4 * r) o.finger_regions[2].push_back(i);
    if (p.y() < -0.4 * r) o.finger_regions[3].push_back(i);
  }
  const SynthesisResult r1 = PlanGrasps(sphere, o);
  ASSERT_EQ(r1.grasps.size(), 10u);
  ExpectSound(sphere, o, r1);
  for (const Grasp& g : r1.grasps) {
    for (int k = 0; k < 4; ++k) {
      const auto& own = o.finger_regions[static_cast<size_t>(k)];
      EXPECT_NE(std::find(own.begin(), own.end(), g.contacts[static_cast<size_t>(k)]), own.end())
          << "contact " << k;
    }
  }
  // The same seed, the same grasps.
  const SynthesisResult r2 = PlanGrasps(sphere, o);
  ASSERT_EQ(r2.grasps.size(), r1.grasps.size());
  for (size_t g = 0; g < r1.grasps.size(); ++g)
    EXPECT_EQ(r1.grasps[g].contacts, r2.grasps[g].contacts);
  // A finger whose points are all outside `region` has none to take.
  SynthesisOptions none = o;
  none.region = o.finger_regions[0];  // x > 0.4 r: none of finger 1's x < -0.4 r
  const SynthesisResult empty = PlanGrasps(sphere, none);
  EXPECT_EQ(empty.stop_reason, StopReason::kTooFewContacts);
  EXPECT_THAT(Describe(empty.stop_reason, none), HasSubstr("a finger has none of its own points"));
  SynthesisOptions three = o;
  three.finger_regions.pop_back();
  EXPECT_THAT([&] { PlanGrasps(sphere, three); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                                      HasSubstr("one list per finger (4), got 3")));
  SynthesisOptions outside = o;
  outside.finger_regions[1].push_back(sphere.size());
  EXPECT_THAT([&] { PlanGrasps(sphere, outside); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("finger region index 762 is outside")));
}

}  // namespace
}  // namespace fcgrasp
