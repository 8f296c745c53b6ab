#include "fcgrasp/closure_test.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <random>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/lp_closure_test.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

WrenchBasis BasisOf(const Matrix6d& b) {
  WrenchBasis basis;
  basis.vectors = b;
  basis.quality = HypertetrahedronQuality(b);
  return basis;
}

// Prop. 7 / prop. 2 on constructed bases where the answer is known.
TEST(SufficientClosureTest, AcceptsExactlyStrictlyNegativeCoordinates) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  Matrix6d b;
  for (int i = 0; i < 36; ++i) b(i) = g(rng);
  const SufficientClosureTest test(BasisOf(b));
  Wrench beta;
  beta << -1, -2, -0.5, -3, -1, -0.25;
  EXPECT_TRUE(test.Accepts(b * beta));
  EXPECT_TRUE(test.Test(b * beta).force_closure);
  EXPECT_NEAR(test.Test(b * beta).margin, 0.25 / 3.0, 1e-9);
  // A zero coordinate is the boundary (origin on a facet): not force closure.
  beta(2) = 0.0;
  EXPECT_FALSE(test.Accepts(b * beta));
  // Below the relative margin: rejected even though the sign is right.
  beta(2) = -1e-9;
  EXPECT_FALSE(test.Accepts(b * beta));
  beta(2) = 0.5;
  EXPECT_FALSE(test.Accepts(b * beta));
  EXPECT_LT(test.Test(b * beta).margin, 0.0);
  EXPECT_FALSE(test.Accepts(-b * Wrench::Constant(-1.0)));
  // The identity basis: gamma = -(1,..,1) positively completes e_1..e_6.
  const SufficientClosureTest identity(BasisOf(Matrix6d::Identity()));
  EXPECT_TRUE(identity.Accepts(-Wrench::Ones()));
  EXPECT_FALSE(identity.Accepts(Wrench::Ones()));
}

TEST(SufficientClosureTest, ConfirmsAgreesWithAcceptsAwayFromTheMargin) {
  const ObjectModel sphere = MakeSphere();
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(12);
  int accepted = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::vector<int> c = test::RandomContacts(sphere, 3, rng);
    const WrenchBasis basis = FindBestBasis(test::GraspWrenches(sphere, c, cone), 3);
    if (basis.quality < kMinBasisQuality) continue;
    const SufficientClosureTest t(basis);
    for (int k = 0; k < sphere.size(); k += 7) {
      const Wrench gamma = sphere.WrenchAt(k, -sphere.normals().col(k));
      const SufficientTestResult r = t.Test(gamma);
      if (std::abs(r.margin) < 1e-3) continue;  // near the margin either may decide
      ASSERT_EQ(t.Confirms(gamma), r.force_closure);
      accepted += r.force_closure;
    }
  }
  EXPECT_GT(accepted, 100);
}

TEST(SufficientClosureTest, RefusesSingularBasis) {
  Matrix6d b = Matrix6d::Identity();
  b.col(5) = b.col(4);
  EXPECT_THROW(SufficientClosureTest test(BasisOf(b)), std::invalid_argument);
}

struct Outcome {
  bool sufficient;
  bool complete;
  bool unique_best;  // the best basis is not tied with another one
};

Outcome Evaluate(const ObjectModel& object, const std::vector<int>& contacts,
                 const FrictionCone& cone) {
  const std::vector<int> first(contacts.begin(), contacts.end() - 1);
  const int m = cone.edges();
  const WrenchMatrix w = test::GraspWrenches(object, first, cone);
  const WrenchBasis basis = FindBestBasis(w, m);
  Outcome out{false, LpClosureTest(test::GraspWrenches(object, contacts, cone)).force_closure,
              basis.quality - basis.runner_up_quality > 1e-9 * basis.quality};
  if (basis.quality >= kMinBasisQuality) {
    const int last = contacts.back();
    out.sufficient =
        SufficientClosureTest(basis).Accepts(object.WrenchAt(last, -object.normals().col(last)));
  }
  return out;
}

// Soundness: the sufficient test never accepts a grasp that a complete test rejects.
class SoundnessTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SoundnessTest, SufficientNeverAcceptsWhatCompleteTestsReject) {
  const ObjectModel object = MakeBuiltinObject(GetParam());
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(2024);
  int accepted = 0, closing = 0;
  constexpr int kGrasps = 10000;
  for (int trial = 0; trial < kGrasps; ++trial) {
    const std::vector<int> contacts = test::RandomContacts(object, 4, rng);
    const Outcome o = Evaluate(object, contacts, cone);
    closing += o.complete;
    if (!o.sufficient) continue;
    ++accepted;
    ASSERT_TRUE(o.complete) << "LP rejects an accepted grasp, trial " << trial;
    ASSERT_TRUE(test::PositivelySpans(test::GraspWrenches(object, contacts, cone)))
        << "trial " << trial;
  }
  // Not vacuous: the test accepts a real share of the random grasps, and misses some.
  EXPECT_GT(accepted, kGrasps / 400);
  EXPECT_GT(closing, accepted);
  RecordProperty("accepted", accepted);
  RecordProperty("closing", closing);
}

INSTANTIATE_TEST_SUITE_P(Objects, SoundnessTest, ::testing::Values("sphere", "box", "cylinder"));

// Rigid motion of the object, its normals and the very same edge forces: every verdict holds.
TEST(InvarianceTest, VerdictsAreInvariantUnderRigidMotion) {
  const ObjectModel object = MakeSphere();
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(77);
  int accepted = 0, closing = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const std::vector<int> contacts = test::RandomContacts(object, 4, rng);
    const Eigen::Matrix3d r = test::RandomRotation(rng);
    const Eigen::Vector3d t(0.3, -2.0, 5.0);
    WrenchMatrix w0(6, 12), w1(6, 12);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = object.points().col(contacts[i]);
      const Eigen::Matrix3Xd e = cone.Edges(object.normals().col(contacts[i]));
      w0.middleCols(3 * i, 3) =
          PrimitiveWrenches(p, e, object.torque_reference(), object.torque_scale());
      w1.middleCols(3 * i, 3) = PrimitiveWrenches(
          r * p + t, r * e, r * object.torque_reference() + t, object.torque_scale());
    }
    const bool fc0 = LpClosureTest(w0).force_closure;
    ASSERT_EQ(fc0, LpClosureTest(w1).force_closure) << "trial " << trial;
    closing += fc0;
    const WrenchBasis b0 = FindBestBasis(w0.leftCols(9), 3);
    const WrenchBasis b1 = FindBestBasis(w1.leftCols(9), 3);
    ASSERT_NEAR(b0.quality, b1.quality, 1e-9);
    if (b0.quality < kMinBasisQuality) continue;
    const Eigen::Vector3d n = object.normals().col(contacts[3]);
    const Eigen::Vector3d p = object.points().col(contacts[3]);
    const bool s0 = SufficientClosureTest(b0).Accepts(
        PrimitiveWrench(p, -n, object.torque_reference(), object.torque_scale()));
    const bool s1 = SufficientClosureTest(b1).Accepts(PrimitiveWrench(
        r * p + t, -(r * n), r * object.torque_reference() + t, object.torque_scale()));
    ASSERT_EQ(s0, s1) << "trial " << trial;
    accepted += s0;
  }
  EXPECT_GT(accepted, 5);
  EXPECT_GT(closing, accepted);
}

TEST(InvarianceTest, VerdictsAreInvariantUnderPermutationOfContacts) {
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(78);
  int accepted = 0, ties = 0, trials = 0;
  for (const std::string& name : BuiltinObjectNames()) {
    const ObjectModel object = MakeBuiltinObject(name);
    for (int trial = 0; trial < 2000; ++trial, ++trials) {
      std::vector<int> contacts = test::RandomContacts(object, 4, rng);
      const Outcome o = Evaluate(object, contacts, cone);
      accepted += o.sufficient;
      // Any order of all four contacts: same complete verdict.
      std::vector<int> all = contacts;
      std::shuffle(all.begin(), all.end(), rng);
      ASSERT_EQ(LpClosureTest(test::GraspWrenches(object, all, cone)).force_closure, o.complete);
      // Any order of the first three: the same bases are scored, so the same verdict, unless two
      // bases tie for best (symmetric placements, as on the box): then either may be used.
      std::vector<int> first3 = contacts;
      std::shuffle(first3.begin(), first3.begin() + 3, rng);
      const Outcome p = Evaluate(object, first3, cone);
      ASSERT_EQ(p.unique_best, o.unique_best) << name << " trial " << trial;
      if (!o.unique_best) {
        ++ties;
        continue;
      }
      ASSERT_EQ(p.sufficient, o.sufficient) << name << " trial " << trial;
    }
  }
  EXPECT_GT(accepted, 30);
  EXPECT_LT(ties, trials / 2);
}

// Certify decides whether the first contacts already close from B^-1 alone; every verdict it
// gives must be the complete LP's, and with `complete` (3 contacts, m = 3) it must leave almost
// nothing to the LP.
TEST(SufficientClosureTest, CertifyAgreesWithTheCompleteLp) {
  const ObjectModel sphere = MakeSphere();
  const ObjectModel box = MakeBox();
  struct Case {
    const ObjectModel* object;
    int contacts, m;
    double mu;
  };
  const Case cases[] = {{&sphere, 3, 3, 0.5}, {&box, 3, 3, 0.3}, {&sphere, 4, 3, 0.5},
                        {&sphere, 3, 4, 0.8}};
  std::mt19937_64 rng(31);
  for (const Case& k : cases) {
    const FrictionCone cone(k.mu, k.m);
    int decided[3] = {0, 0, 0}, simple_decided = 0, sets = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      const std::vector<int> c = test::RandomContacts(*k.object, k.contacts, rng);
      const WrenchMatrix w = test::GraspWrenches(*k.object, c, cone);
      const WrenchBasis basis = FindBestBasis(w, k.m);
      if (basis.quality < kMinBasisQuality) continue;
      ++sets;
      const SufficientClosureTest t(basis);
      const bool closes = LpClosureTest(w).force_closure;
      const BasisCertificate simple = t.Certify(w, basis.columns);
      const BasisCertificate full = t.Certify(w, basis.columns, true);
      if (simple != BasisCertificate::kUnknown) {
        ++simple_decided;
        EXPECT_EQ(full, simple) << "trial " << trial;
      }
      ++decided[static_cast<int>(full)];
      if (full == BasisCertificate::kCloses) {
        EXPECT_TRUE(closes) << "trial " << trial;
      } else if (full == BasisCertificate::kDoesNotClose) {
        EXPECT_FALSE(closes) << "trial " << trial;
      }
    }
    ASSERT_GT(sets, 1000);
    // Both verdicts occur, and the simple certificates alone decide some sets.
    EXPECT_GT(decided[static_cast<int>(BasisCertificate::kCloses)], 0);
    EXPECT_GT(decided[static_cast<int>(BasisCertificate::kDoesNotClose)], 0);
    EXPECT_GT(simple_decided, 0);
    // 3 columns outside the basis (3 contacts x 3 edges): complete but for boundary cases,
    // which the box's flat faces make common (contacts on one face: the origin on a facet).
    if (k.contacts * k.m == 9) {
      EXPECT_LT(decided[static_cast<int>(BasisCertificate::kUnknown)],
                sets / (k.object == &sphere ? 100 : 20))
          << k.contacts << " contacts, m " << k.m << ", " << sets << " sets";
    }
  }
}

}  // namespace
}  // namespace fcgrasp
