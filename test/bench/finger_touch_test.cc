// How the single-view bench moves a predicted contact to the true surface: where a finger
// closing along the planned normal first touches the object.
#include "bench/finger_touch.h"

#include <gtest/gtest.h>

#include <vector>

namespace fcgrasp::bench {
namespace {

// A wall 2 mm thick: its outer face at z = 0.002 (normal +z) and its inner face at z = 0
// (normal -z, towards the cavity below), both 10 cm squares.
struct Wall {
  Eigen::Matrix3Xd vertices{3, 8};
  std::vector<Eigen::Vector3i> triangles;
  Eigen::Matrix3Xd face_normals{3, 4};
  Wall() {
    vertices << -0.05, 0.05, 0.05, -0.05, -0.05, 0.05, 0.05, -0.05,  //
        -0.05, -0.05, 0.05, 0.05, -0.05, -0.05, 0.05, 0.05,          //
        0.002, 0.002, 0.002, 0.002, 0.0, 0.0, 0.0, 0.0;
    triangles = {{0, 1, 2}, {0, 2, 3}, {4, 6, 5}, {4, 7, 6}};
    face_normals << 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, -1, -1;
  }
};

TEST(FingerTouch, AContactOnAWallsInsideIsTouchedOnItsOutside) {
  const Wall wall;
  const MeshRayCaster mesh(wall.vertices, wall.triangles);
  // A predicted contact 0.1 mm above the inner face, its normal outward: the nearest face is the
  // inner one (the wrong side), the finger coming from above touches the outer one.
  const Eigen::Vector3d p(0.01, 0.02, 0.0001), n(0, 0, 1);
  int nearest = -1;
  mesh.Closest(p, &nearest);
  EXPECT_GE(nearest, 2);  // an inner-face triangle
  int touched = -1;
  const std::optional<Eigen::Vector3d> q = TouchAlongNormal(mesh, wall.face_normals, p, n, 0.02, &touched);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->z(), 0.002, 1e-9);
  EXPECT_NEAR(q->x(), 0.01, 1e-9);
  EXPECT_LT(touched, 2);  // an outer-face triangle
}

TEST(FingerTouch, AContactFloatingAboveTheWallIsTouchedWhereTheFingerStops) {
  const Wall wall;
  const MeshRayCaster mesh(wall.vertices, wall.triangles);
  // 15 mm outside: the finger closes 15 mm further before it touches.
  const std::optional<Eigen::Vector3d> q = TouchAlongNormal(
      mesh, wall.face_normals, Eigen::Vector3d(0, 0, 0.017), Eigen::Vector3d(0, 0, 1), 0.02, nullptr);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->z(), 0.002, 1e-9);
}

TEST(FingerTouch, NothingWhenTheFingerClosesOnAirOrStartsInside) {
  const Wall wall;
  const MeshRayCaster mesh(wall.vertices, wall.triangles);
  int touched = -7;
  // Beside the wall: nothing to touch.
  EXPECT_FALSE(TouchAlongNormal(mesh, wall.face_normals, Eigen::Vector3d(0.2, 0, 0.002),
                                Eigen::Vector3d(0, 0, 1), 0.02, &touched));
  // 3 cm above the wall, more than the approach past the contact: the finger stops short.
  EXPECT_FALSE(TouchAlongNormal(mesh, wall.face_normals, Eigen::Vector3d(0, 0, 0.05),
                                Eigen::Vector3d(0, 0, 1), 0.02, &touched));
  // A contact 19 mm under the wall with its normal up: the finger starts inside the wall, and
  // the first face it meets, the inner one, faces away from it.
  EXPECT_FALSE(TouchAlongNormal(mesh, wall.face_normals, Eigen::Vector3d(0, 0, -0.019),
                                Eigen::Vector3d(0, 0, 1), 0.02, &touched));
  // The same contact with a shorter approach: the finger starts in the cavity under the wall and
  // touches nothing in front of it.
  EXPECT_FALSE(TouchAlongNormal(mesh, wall.face_normals, Eigen::Vector3d(0, 0, -0.019),
                                Eigen::Vector3d(0, 0, 1), 0.01, &touched));
  EXPECT_EQ(touched, -7);
}

}  // namespace
}  // namespace fcgrasp::bench
