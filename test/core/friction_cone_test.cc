#include "fcgrasp/friction_cone.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace fcgrasp {
namespace {

using ::testing::HasSubstr;

class FrictionConeTest : public ::testing::TestWithParam<std::tuple<double, int>> {};

TEST_P(FrictionConeTest, EdgesLieOnTheCoulombConeAndAverageToTheNormalForce) {
  const auto [mu, m] = GetParam();
  const FrictionCone cone(mu, m);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Matrix3Xd e = cone.Edges(n);
    ASSERT_EQ(e.cols(), m);
    for (int j = 0; j < m; ++j) {
      const double normal = -e.col(j).dot(n);  // pushes along -n
      const double tangential = (e.col(j) + normal * n).norm();
      EXPECT_NEAR(normal, 1.0, 1e-12);
      // Inscribed: every edge is on the boundary of the true cone, never outside it.
      EXPECT_NEAR(tangential / normal, mu, 1e-12);
    }
    // Evenly spaced edges sum to m times the normal force: the nth finger's normal force is a
    // positive combination of its edges.
    EXPECT_TRUE((e.rowwise().sum() / m).isApprox(-n, 1e-12));
    // Edges are pairwise distinct directions.
    for (int j = 1; j < m; ++j) EXPECT_GT((e.col(j) - e.col(0)).norm(), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(MuAndEdges, FrictionConeTest,
                         ::testing::Combine(::testing::Values(0.1, 0.5, 1.0, 2.5),
                                            ::testing::Values(3, 4, 8, 16)));

TEST(TangentBasisTest, IsOrthonormalAndRightHanded) {
  for (const Eigen::Vector3d& n :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0),
        Eigen::Vector3d(1, 1, 1).normalized(), Eigen::Vector3d(1e-9, 1, 0).normalized()}) {
    Eigen::Vector3d t1, t2;
    TangentBasis(n, &t1, &t2);
    EXPECT_NEAR(t1.norm(), 1.0, 1e-14);
    EXPECT_NEAR(t2.norm(), 1.0, 1e-14);
    EXPECT_NEAR(t1.dot(n), 0.0, 1e-14);
    EXPECT_NEAR(t2.dot(n), 0.0, 1e-14);
    EXPECT_NEAR(t1.dot(t2), 0.0, 1e-14);
    EXPECT_TRUE(t1.cross(t2).isApprox(n, 1e-14));
  }
}

std::string ErrorOf(double mu, int m) {
  try {
    FrictionCone cone(mu, m);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(FrictionConeTest, RejectsBadParametersNamingTheValue) {
  EXPECT_THAT(ErrorOf(0.0, 3), HasSubstr("mu must be finite and > 0, got 0"));
  EXPECT_THAT(ErrorOf(-0.5, 3), HasSubstr("got -0.5"));
  EXPECT_THAT(ErrorOf(std::nan(""), 3), HasSubstr("got nan"));
  EXPECT_THAT(ErrorOf(INFINITY, 3), HasSubstr("got inf"));
  EXPECT_THAT(ErrorOf(0.5, 2), HasSubstr("at least 3 edges, got 2"));
  EXPECT_THAT(ErrorOf(1e200, 3), HasSubstr("mu must be <= 1000"));
  EXPECT_THAT(ErrorOf(1e200, 3), HasSubstr("got 1e+200"));
  EXPECT_EQ(ErrorOf(1000.0, 3), "");
  EXPECT_THAT(ErrorOf(0.5, 129), HasSubstr("at most 128 edges"));
  EXPECT_THAT(ErrorOf(0.5, 129), HasSubstr("got 129"));
  EXPECT_EQ(ErrorOf(0.5, 128), "");
  EXPECT_EQ(ErrorOf(0.5, 3), "");
}

}  // namespace
}  // namespace fcgrasp
