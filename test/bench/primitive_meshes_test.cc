// The held-out objects of `fcgrasp bench singleview` are closed, outward-wound meshes of the
// shapes they are named after, resting on the table (z = 0): a wrong winding or an open seam
// would cast wrong depth images and judge grasps against wrong normals.
#include "bench/primitive_meshes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <utility>

namespace fcgrasp::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Signed volume (divergence theorem): positive for an outward winding.
double Volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : m.triangles) {
    v += m.vertices.col(t(0)).dot(m.vertices.col(t(1)).cross(m.vertices.col(t(2)))) / 6.0;
  }
  return v;
}

// Every directed edge appears once and its reverse once: closed and consistently wound.
bool ClosedAndConsistent(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t(k), t((k + 1) % 3)}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto back = directed.find({edge.second, edge.first});
    if (back == directed.end() || back->second != 1) return false;
  }
  return true;
}

TEST(PrimitiveMeshes, AreClosedOutwardAndOfTheirShapesVolume) {
  const double r = 0.0335, h = 0.102;
  const std::map<std::string, double> volume = {
      {"soup_can", kPi * r * r * h},
      {"soup_can_lying", kPi * r * r * h},
      {"foam_brick", 0.05 * 0.075 * 0.05},
      {"rubiks_cube", 0.057 * 0.057 * 0.057},
      {"tennis_ball", 4.0 / 3.0 * kPi * 0.033 * 0.033 * 0.033},
      {"pitcher_body", kPi * 0.07 * 0.07 * 0.2},
      {"box_lying_flat", 0.16 * 0.06 * 0.04}};
  const std::vector<TriangleMesh> objects = HeldOutObjects();
  ASSERT_EQ(objects.size(), volume.size());
  for (const TriangleMesh& m : objects) {
    SCOPED_TRACE(m.name);
    ASSERT_EQ(volume.count(m.name), 1u);
    EXPECT_TRUE(ClosedAndConsistent(m));
    // Polygonal: a 96-gon holds 99.93% of its circle, a 48-ring sphere 99.7%.
    EXPECT_NEAR(Volume(m), volume.at(m.name), 0.005 * volume.at(m.name));
    EXPECT_NEAR(m.vertices.row(2).minCoeff(), 0.0, 1e-12) << "rests on the table";
  }
}

TEST(PrimitiveMeshes, ALyingCylinderLiesAlongX) {
  const TriangleMesh m = CylinderMesh("c", 0.02, 0.1, true);
  EXPECT_NEAR(m.vertices.row(0).maxCoeff() - m.vertices.row(0).minCoeff(), 0.1, 1e-12);
  EXPECT_NEAR(m.vertices.row(2).maxCoeff(), 0.04, 1e-9);
}

}  // namespace
}  // namespace fcgrasp::bench
