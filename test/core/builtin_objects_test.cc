#include "fcgrasp/builtin_objects.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fcgrasp {
namespace {

TEST(BuiltinObjectsTest, SphereIsThePapers762Points) {
  const ObjectModel s = MakeSphere();
  ASSERT_EQ(s.size(), 762);
  for (int i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s.points().col(i).norm(), 0.05, 1e-15);
    EXPECT_TRUE(s.normals().col(i).isApprox(s.points().col(i) / 0.05, 1e-12));
  }
  EXPECT_LT(s.torque_reference().norm(), 1e-15);
  EXPECT_NEAR(s.torque_scale(), 0.05, 1e-15);
}

TEST(BuiltinObjectsTest, BoxAndCylinderHaveOutwardNormalsOnTheirSurface) {
  const ObjectModel box = MakeBox();
  EXPECT_EQ(box.size(), 2 * (20 * 12 + 12 * 8 + 8 * 20));
  const Eigen::Vector3d half(0.05, 0.03, 0.02);
  for (int i = 0; i < box.size(); ++i) {
    const Eigen::Vector3d p = box.points().col(i), n = box.normals().col(i);
    Eigen::Index axis;
    n.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(n.cwiseAbs().sum(), 1.0, 1e-15);
    EXPECT_NEAR(p(axis), n(axis) * half(axis), 1e-15);  // on the face the normal points out of
    EXPECT_TRUE((p.cwiseAbs().array() <= half.array() + 1e-15).all());
  }
  const ObjectModel cyl = MakeCylinder();
  for (int i = 0; i < cyl.size(); ++i) {
    const Eigen::Vector3d p = cyl.points().col(i), n = cyl.normals().col(i);
    if (std::abs(n.z()) > 0.5) {
      EXPECT_NEAR(p.z(), 0.06 * n.z(), 1e-15);
      EXPECT_LT(p.head<2>().norm(), 0.03);
    } else {
      EXPECT_NEAR(p.head<2>().norm(), 0.03, 1e-15);
      EXPECT_GT(p.head<2>().dot(n.head<2>()), 0.0);
    }
  }
}

TEST(BuiltinObjectsTest, NamesAndUnknownName) {
  for (const std::string& name : BuiltinObjectNames())
    EXPECT_GT(MakeBuiltinObject(name).size(), 700);
  try {
    MakeBuiltinObject("teapot");
    FAIL() << "no error for an unknown object";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("unknown built-in object 'teapot'"));
  }
}

}  // namespace
}  // namespace fcgrasp
