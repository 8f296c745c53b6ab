#include "fcgrasp/object_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fcgrasp {
namespace {

using ::testing::HasSubstr;

Eigen::Matrix3Xd Square() {
  Eigen::Matrix3Xd p(3, 4);
  p << 0, 1, 1, 0,  //
      0, 0, 1, 1,   //
      0, 0, 0, 0;
  return p;
}

Eigen::Matrix3Xd Up(int n) {
  Eigen::Matrix3Xd m = Eigen::Matrix3Xd::Zero(3, n);
  m.row(2).setConstant(2.0);
  return m;
}

std::string ErrorOf(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& n,
                    const ObjectModelOptions& o = {}) {
  try {
    ObjectModel model(p, n, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectModelTest, NormalisesNormalsAndComputesCentroidAndScale) {
  const ObjectModel model(Square(), Up(4));
  EXPECT_EQ(model.size(), 4);
  EXPECT_TRUE(model.normals().col(2).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(model.torque_reference().isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_NEAR(model.torque_scale(), std::sqrt(0.5), 1e-15);
}

TEST(ObjectModelTest, OverridesTorqueReferenceAndScale) {
  const ObjectModel model(Square(), Up(4), {Eigen::Vector3d(1, 2, 3), 7.0, {}});
  EXPECT_TRUE(model.torque_reference().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(model.torque_scale(), 7.0);
  // w = (f; (p - c) x f / rho)
  const Wrench w = model.WrenchAt(1, Eigen::Vector3d(0, 0, -1));
  const Eigen::Vector3d torque =
      (Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 2, 3)).cross(Eigen::Vector3d(0, 0, -1)) / 7.0;
  EXPECT_TRUE(w.tail<3>().isApprox(torque));
}

TEST(ObjectModelTest, RejectsBadInputNamingTheValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix3Xd p = Square();
  p(1, 2) = nan;
  EXPECT_THAT(ErrorOf(p, Up(4)), HasSubstr("point 2 has a non-finite coordinate (1, nan, 0)"));

  Eigen::Matrix3Xd n = Up(4);
  n.col(3).setZero();
  EXPECT_THAT(ErrorOf(Square(), n), HasSubstr("normal 3 has zero length (0, 0, 0)"));
  n(0, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ErrorOf(Square(), n), HasSubstr("normal 3 has a non-finite component (inf"));

  EXPECT_THAT(ErrorOf(Square(), Up(3)), HasSubstr("4 points but 3 normals"));
  EXPECT_THAT(ErrorOf(Eigen::Matrix3Xd(3, 0), Eigen::Matrix3Xd(3, 0)), HasSubstr("no points"));
  EXPECT_THAT(ErrorOf(Eigen::Matrix3Xd::Ones(3, 4), Up(4)), HasSubstr("all 4 points coincide"));
  EXPECT_THAT(ErrorOf(1e308 * Square(), Up(4)),
              HasSubstr("coordinates are too large for double precision"));
  // Tiny but distinct coordinates are fine: the scale is computed without overflow or underflow.
  EXPECT_EQ(ErrorOf(1e-300 * Square(), Up(4)), "");
  EXPECT_EQ(ErrorOf(1e300 * Square(), Up(4)), "");
  EXPECT_THAT(ErrorOf(Square(), Up(4), {std::nullopt, -2.0, {}}),
              HasSubstr("torque scale must be finite and > 0, got -2"));
  EXPECT_THAT(ErrorOf(Square(), Up(4), {Eigen::Vector3d(nan, 0, 0), std::nullopt, {}}),
              HasSubstr("torque reference (nan, 0, 0) is not finite"));
}

}  // namespace
}  // namespace fcgrasp
