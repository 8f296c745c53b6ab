#include "fcgrasp/force_half_space.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Points of `object` whose outward normal is within `angle` (radians) of `axis`.
std::vector<int> Cap(const ObjectModel& object, const Eigen::Vector3d& axis, double angle) {
  std::vector<int> region;
  for (int i = 0; i < object.size(); ++i) {
    if (object.normals().col(i).dot(axis) >= std::cos(angle)) region.push_back(i);
  }
  return region;
}

// The certificate, checked directly: every edge force of every region point has a positive
// component along d.
::testing::AssertionResult Certifies(const ObjectModel& object, double mu, int m,
                                     const std::vector<int>& region, const Eigen::Vector3d& d) {
  const FrictionCone cone(mu, m);
  for (int i : region) {
    const Eigen::Matrix3Xd e = cone.Edges(object.normals().col(i));
    for (int j = 0; j < m; ++j) {
      if (!(e.col(j).dot(d) > 0.0)) {
        return ::testing::AssertionFailure() << "point " << i << " edge " << j << " has f.d = "
                                             << e.col(j).dot(d);
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(OneSidedForces, WholeSphereIsNotOneSided) {
  const ObjectModel sphere = MakeSphere();
  const OneSidedForcesResult r = OneSidedForces(sphere, 0.5, 3);
  EXPECT_FALSE(r.one_sided);
  EXPECT_EQ(r.direction, Eigen::Vector3d::Zero());
}

TEST(OneSidedForces, OneBoxFaceIsOneSidedAlongTheInwardNormal) {
  const ObjectModel box = MakeBox();
  const std::vector<int> face = Cap(box, Eigen::Vector3d::UnitZ(), 0.01);
  ASSERT_GT(face.size(), 10u);
  const double mu = 0.5;
  const OneSidedForcesResult r = OneSidedForces(box, mu, 4, face);
  ASSERT_TRUE(r.one_sided);
  EXPECT_TRUE(Certifies(box, mu, 4, face, r.direction));
  // The best direction is straight into the face; every edge makes atan(mu) with it.
  EXPECT_NEAR(r.direction.dot(-Eigen::Vector3d::UnitZ()), 1.0, 1e-9);
  EXPECT_NEAR(r.margin, 1.0 / std::sqrt(1.0 + mu * mu), 1e-9);
  // A flat face: the true circular cones are in the half-space as well.
  EXPECT_TRUE(r.coulomb_one_sided);
}

TEST(OneSidedForces, TwoOppositeFacesAreNot) {
  const ObjectModel box = MakeBox();
  std::vector<int> region = Cap(box, Eigen::Vector3d::UnitZ(), 0.01);
  const std::vector<int> bottom = Cap(box, -Eigen::Vector3d::UnitZ(), 0.01);
  region.insert(region.end(), bottom.begin(), bottom.end());
  EXPECT_FALSE(OneSidedForces(box, 0.5, 3, region).one_sided);
}

// A spherical cap of half-angle theta: the cones (half-angle atan(mu)) are one-sided exactly when
// theta + atan(mu) < 90 degrees (the inscribed pyramid is slightly narrower). Away from that
// boundary by 3 degrees either way, the answer must be right, and every yes is certified.
class CapTest : public ::testing::TestWithParam<double> {};

TEST_P(CapTest, AgreesWithTheAnalyticBoundary) {
  const ObjectModel sphere = MakeSphere(0.05, 60, 90);
  const double mu = GetParam();
  const double cone = std::atan(mu);
  for (const Eigen::Vector3d& axis :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 2, -0.5).normalized()}) {
    for (double degrees = 5; degrees <= 120; degrees += 5) {
      const double theta = degrees * kPi / 180;
      const std::vector<int> region = Cap(sphere, axis, theta);
      if (region.empty()) continue;
      const OneSidedForcesResult r = OneSidedForces(sphere, mu, 3, region);
      SCOPED_TRACE(::testing::Message() << "mu " << mu << " cap " << degrees << " deg, "
                                        << region.size() << " points");
      if (r.one_sided) {
        EXPECT_TRUE(Certifies(sphere, mu, 3, region, r.direction));
        // The true cones of a cap are one-sided (about its axis) exactly when its widest
        // normal plus atan(mu) stays under 90 degrees: never claimed beyond.
        double widest = 0.0;
        for (int i : region) {
          widest = std::max(widest, std::acos(std::min(1.0, sphere.normals().col(i).dot(axis))));
        }
        if (widest + cone > kPi / 2 + 1e-6) {
          EXPECT_FALSE(r.coulomb_one_sided) << "widest normal " << widest * 180 / kPi << " deg";
        }
        if (theta + cone < kPi / 2 - 3 * kPi / 180) {
          EXPECT_TRUE(r.coulomb_one_sided);
        }
      }
      if (theta + cone < kPi / 2 - 3 * kPi / 180) {
        EXPECT_TRUE(r.one_sided);
      }
      // Regions that reach past the boundary by 3 degrees + the grid's spacing are not.
      if (theta + cone > kPi / 2 + 6 * kPi / 180) {
        EXPECT_FALSE(r.one_sided);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Mu, CapTest, ::testing::Values(0.1, 0.5, 1.0, 3.0));

TEST(OneSidedForces, RejectsBadInput) {
  const ObjectModel sphere = MakeSphere();
  EXPECT_THROW(OneSidedForces(sphere, 0.0, 3), std::invalid_argument);
  EXPECT_THROW(OneSidedForces(sphere, 0.5, 2), std::invalid_argument);
  try {
    OneSidedForces(sphere, 0.5, 3, {0, 5000});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("5000"));
  }
}

TEST(OneSidedForces, PlannerStopsAtOnceOnOneSidedRegion) {
  const ObjectModel box = MakeBox();
  SynthesisOptions o;
  o.region = Cap(box, Eigen::Vector3d::UnitZ(), 0.01);
  o.max_iterations = 20000;
  const SynthesisResult r = PlanGrasps(box, o);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.stop_reason, StopReason::kOneSidedForces);
  EXPECT_TRUE(r.one_sided.one_sided);
  EXPECT_EQ(r.stats.iterations, 0);
  EXPECT_THAT(Describe(r.stop_reason, o), ::testing::HasSubstr("half-space"));
  // Without the check the loop searches in vain until its limit.
  o.check_one_sided = false;
  const SynthesisResult searched = PlanGrasps(box, o);
  EXPECT_TRUE(searched.grasps.empty());
  EXPECT_EQ(searched.stop_reason, StopReason::kIterationLimit);
}

}  // namespace
}  // namespace fcgrasp
