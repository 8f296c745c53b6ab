#include "fcgrasp/frontend/mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::frontend {
namespace {

using ::testing::HasSubstr;

struct Mesh {
  Eigen::Matrix3Xd points;
  std::vector<Eigen::Vector3i> triangles;
};

Eigen::Vector3i Flipped(const Eigen::Vector3i& t) { return Eigen::Vector3i(t(0), t(2), t(1)); }

// Unit normal of triangle t as wound.
Eigen::Vector3d FaceNormal(const Eigen::Matrix3Xd& p, const Eigen::Vector3i& t) {
  return (p.col(t(1)) - p.col(t(0))).cross(p.col(t(2)) - p.col(t(0))).normalized();
}

// Signed volume of a triangle set, about the origin.
double SignedVolume(const Eigen::Matrix3Xd& p, const std::vector<Eigen::Vector3i>& triangles) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    v += p.col(t(0)).dot(p.col(t(1)).cross(p.col(t(2)))) / 6.0;
  }
  return v;
}

// The cube [0, 1]^3 wound counter-clockwise from outside. Each face is split along the diagonal
// joining its two even corners (x + y + z even): those four corners are in two triangles of each
// of their faces and the others in one, so every corner's area-weighted normal is exactly along
// its diagonal (+-1, +-1, +-1) / sqrt(3).
Mesh UnitCube() {
  Mesh m;
  m.points.resize(3, 8);
  for (int i = 0; i < 8; ++i) m.points.col(i) = Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      // Corners of the face in counter-clockwise order seen from outside.
      std::array<int, 4> q;
      const std::array<std::array<int, 2>, 4> uv = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
      for (int k = 0; k < 4; ++k) {
        const int c = side == 1 ? k : 3 - k;
        q[k] = (side << axis) | (uv[c][0] << u) | (uv[c][1] << v);
      }
      const auto even = [](int i) { return ((i & 1) + ((i >> 1) & 1) + ((i >> 2) & 1)) % 2 == 0; };
      const int s = even(q[0]) ? 0 : 1;  // the diagonal q[s]-q[s+2] joins the even corners
      m.triangles.emplace_back(q[s], q[s + 1], q[(s + 2) % 4]);
      m.triangles.emplace_back(q[s], q[(s + 2) % 4], q[(s + 3) % 4]);
    }
  }
  return m;
}

// Octahedron with vertices at centre +- e_k, wound counter-clockwise from outside.
Mesh Octahedron(const Eigen::Vector3d& centre) {
  Mesh m;
  m.points.resize(3, 6);
  for (int k = 0; k < 3; ++k) {
    m.points.col(2 * k) = centre + Eigen::Vector3d::Unit(k);
    m.points.col(2 * k + 1) = centre - Eigen::Vector3d::Unit(k);
  }
  for (int sx : {0, 1}) {
    for (int sy : {0, 1}) {
      for (int sz : {0, 1}) {
        Eigen::Vector3i t(sx, 2 + sy, 4 + sz);
        // The octant's outward direction is (+-1, +-1, +-1); an odd number of minus signs
        // reverses the orientation of (x, y, z).
        if ((sx + sy + sz) % 2 == 1) t = Flipped(t);
        m.triangles.push_back(t);
      }
    }
  }
  return m;
}

// The upper half of a sphere of radius r about `centre` (an open mesh: the equator is its
// boundary), wound INWARD so that the orientation step has to turn it.
Mesh HemisphereCapInward(const Eigen::Vector3d& centre, double r, int rings, int slices) {
  Mesh m;
  m.points.resize(3, 1 + rings * slices);
  m.points.col(0) = centre + Eigen::Vector3d(0, 0, r);
  for (int i = 1; i <= rings; ++i) {
    const double polar = M_PI / 2 * i / rings;
    for (int j = 0; j < slices; ++j) {
      const double azimuth = 2 * M_PI * j / slices;
      m.points.col(1 + (i - 1) * slices + j) =
          centre + r * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                       std::sin(polar) * std::sin(azimuth), std::cos(polar));
    }
  }
  const auto at = [slices](int ring, int j) { return 1 + (ring - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) m.triangles.emplace_back(0, at(1, j + 1), at(1, j));
  for (int i = 1; i < rings; ++i) {
    for (int j = 0; j < slices; ++j) {
      m.triangles.emplace_back(at(i, j), at(i, j + 1), at(i + 1, j + 1));
      m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i + 1, j));
    }
  }
  // Check the construction: inward means the normals point towards the centre.
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d c = (m.points.col(t(0)) + m.points.col(t(1)) + m.points.col(t(2))) / 3;
    EXPECT_LT(FaceNormal(m.points, t).dot(c - centre), 0.0);
  }
  return m;
}

TEST(MeshVertexNormalsTest, CubeWithSomeFlippedTrianglesHasOutwardCornerNormals) {
  Mesh cube = UnitCube();
  ASSERT_EQ(cube.triangles.size(), 12u);
  ASSERT_GT(SignedVolume(cube.points, cube.triangles), 0.99);  // construction is outward
  for (int f : {1, 4, 7, 10, 11}) cube.triangles[f] = Flipped(cube.triangles[f]);
  MeshNormalsReport report;
  const Eigen::Matrix3Xd n = MeshVertexNormals(cube.points, cube.triangles, &report);
  ASSERT_EQ(n.cols(), 8);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d expected =
        (cube.points.col(i) - Eigen::Vector3d::Constant(0.5)).normalized();
    EXPECT_LT((n.col(i) - expected).norm(), 1e-12)
        << "corner " << i << ": " << n.col(i).transpose();
  }
  EXPECT_EQ(report.degenerate_faces, 0);
  EXPECT_EQ(report.flipped_faces, 5);
  EXPECT_EQ(report.components, 1);
  EXPECT_EQ(report.open_components, 0);
  EXPECT_EQ(report.inverted_components, 0);  // the lowest-index triangle was right
  EXPECT_EQ(report.nonmanifold_edges, 0);
  EXPECT_EQ(report.inconsistent_edges, 0);
  EXPECT_EQ(report.unreferenced_vertices, 0);
  ASSERT_EQ(report.oriented_triangles.size(), 12u);
  EXPECT_NEAR(SignedVolume(cube.points, report.oriented_triangles), 1.0, 1e-12);
}

TEST(MeshVertexNormalsTest, WhenTheFirstTriangleIsTheWrongOneTheComponentIsInverted) {
  Mesh cube = UnitCube();
  cube.triangles[0] = Flipped(cube.triangles[0]);
  MeshNormalsReport report;
  const Eigen::Matrix3Xd n = MeshVertexNormals(cube.points, cube.triangles, &report);
  for (int i = 0; i < 8; ++i) {
    EXPECT_GT(n.col(i).dot(cube.points.col(i) - Eigen::Vector3d::Constant(0.5)), 0.8);
  }
  EXPECT_EQ(report.flipped_faces, 1);
  EXPECT_EQ(report.inverted_components, 1);
  EXPECT_NEAR(SignedVolume(cube.points, report.oriented_triangles), 1.0, 1e-12);
}

TEST(MeshVertexNormalsTest, InsideOutClosedMeshIsTurned) {
  const Eigen::Vector3d centre(5, -3, 2);
  Mesh octa = Octahedron(centre);
  ASSERT_GT(SignedVolume(octa.points, octa.triangles), 0.0);
  for (Eigen::Vector3i& t : octa.triangles) t = Flipped(t);
  MeshNormalsReport report;
  const Eigen::Matrix3Xd n = MeshVertexNormals(octa.points, octa.triangles, &report);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT((n.col(i) - (octa.points.col(i) - centre)).norm(), 1e-12) << "vertex " << i;
  }
  EXPECT_EQ(report.inverted_components, 1);
  EXPECT_EQ(report.flipped_faces, 8);
  EXPECT_EQ(report.open_components, 0);
  EXPECT_NEAR(SignedVolume(octa.points, report.oriented_triangles), 4.0 / 3.0, 1e-12);
}

TEST(MeshVertexNormalsTest, OpenHemisphereCapGetsOutwardNormals) {
  const Eigen::Vector3d centre(0.3, 0.1, -0.2);
  Mesh cap = HemisphereCapInward(centre, 0.05, 8, 24);
  // Scramble some windings as well.
  for (size_t f = 0; f < cap.triangles.size(); f += 3) cap.triangles[f] = Flipped(cap.triangles[f]);
  MeshNormalsReport report;
  const Eigen::Matrix3Xd n = MeshVertexNormals(cap.points, cap.triangles, &report);
  for (Eigen::Index i = 0; i < n.cols(); ++i) {
    const Eigen::Vector3d radial = (cap.points.col(i) - centre).normalized();
    EXPECT_GT(n.col(i).dot(radial), 0.95) << "vertex " << i;
  }
  EXPECT_EQ(report.components, 1);
  EXPECT_EQ(report.open_components, 1);
  EXPECT_EQ(report.inconsistent_edges, 0);
  for (const Eigen::Vector3i& t : report.oriented_triangles) {
    const Eigen::Vector3d c =
        (cap.points.col(t(0)) + cap.points.col(t(1)) + cap.points.col(t(2))) / 3;
    EXPECT_GT(FaceNormal(cap.points, t).dot(c - centre), 0.0);
  }
}

TEST(MeshVertexNormalsTest, EachComponentIsOrientedOnItsOwn) {
  // An outward cube and an inside-out octahedron far from it, in one mesh.
  const Mesh cube = UnitCube();
  const Eigen::Vector3d centre(10, 0, 0);
  const Mesh octa = Octahedron(centre);
  Mesh both;
  both.points.resize(3, 14);
  both.points << cube.points, octa.points;
  both.triangles = cube.triangles;
  for (const Eigen::Vector3i& t : octa.triangles) {
    both.triangles.push_back(Flipped(t) + Eigen::Vector3i::Constant(8));
  }
  MeshNormalsReport report;
  const Eigen::Matrix3Xd n = MeshVertexNormals(both.points, both.triangles, &report);
  EXPECT_EQ(report.components, 2);
  EXPECT_EQ(report.inverted_components, 1);
  EXPECT_EQ(report.flipped_faces, 8);
  for (int i = 0; i < 8; ++i) {
    EXPECT_GT(n.col(i).dot(both.points.col(i) - Eigen::Vector3d::Constant(0.5)), 0.8);
  }
  for (int i = 8; i < 14; ++i) EXPECT_GT(n.col(i).dot(both.points.col(i) - centre), 0.99);
}

TEST(MeshVertexNormalsTest, WindingDoesNotPropagateAcrossANonManifoldEdge) {
  // Three quads (two triangles each) hinged on the edge 0-1 along z; each must be a component
  // of its own, so the BFS never crossed the hinge.
  Mesh book;
  book.points.resize(3, 8);
  book.points.col(0) = Eigen::Vector3d(0, 0, 0);
  book.points.col(1) = Eigen::Vector3d(0, 0, 1);
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3;
    book.points.col(2 + 2 * k) = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    book.points.col(3 + 2 * k) = Eigen::Vector3d(std::cos(a), std::sin(a), 1);
    book.triangles.emplace_back(0, 2 + 2 * k, 3 + 2 * k);
    book.triangles.emplace_back(0, 3 + 2 * k, 1);
  }
  MeshNormalsReport report;
  MeshVertexNormals(book.points, book.triangles, &report);
  EXPECT_EQ(report.nonmanifold_edges, 1);
  EXPECT_EQ(report.components, 3);
  EXPECT_EQ(report.open_components, 3);
}

TEST(MeshVertexNormalsTest, MoebiusStripIsReportedAsInconsistent) {
  // No winding of a Moebius strip is consistent: some manifold edge must keep clashing.
  constexpr int kQuads = 12;
  Mesh strip;
  strip.points.resize(3, 2 * kQuads);
  for (int i = 0; i < kQuads; ++i) {
    const double u = 2 * M_PI * i / kQuads;
    for (int side = 0; side < 2; ++side) {
      const double w = side ? -0.3 : 0.3;
      strip.points.col(2 * i + side) =
          Eigen::Vector3d((1 + w * std::cos(u / 2)) * std::cos(u),
                          (1 + w * std::cos(u / 2)) * std::sin(u), w * std::sin(u / 2));
    }
  }
  for (int i = 0; i < kQuads; ++i) {
    const int top = 2 * i, bottom = 2 * i + 1;
    // After a full turn the top edge comes back as the bottom one.
    const int next_top = i + 1 < kQuads ? top + 2 : 1, next_bottom = i + 1 < kQuads ? top + 3 : 0;
    strip.triangles.emplace_back(top, bottom, next_bottom);
    strip.triangles.emplace_back(top, next_bottom, next_top);
  }
  MeshNormalsReport report;
  MeshVertexNormals(strip.points, strip.triangles, &report);
  EXPECT_EQ(report.components, 1);
  EXPECT_EQ(report.nonmanifold_edges, 0);
  EXPECT_GE(report.inconsistent_edges, 1);
  EXPECT_EQ(report.open_components, 1);
}

TEST(MeshVertexNormalsTest, DegenerateTrianglesAreDroppedAndCounted) {
  Mesh cube = UnitCube();
  cube.points.conservativeResize(3, 11);
  cube.points.col(8) = Eigen::Vector3d(2, 2, 2);
  cube.points.col(9) = Eigen::Vector3d(3, 3, 3);
  cube.points.col(10) = Eigen::Vector3d(4, 4, 4);
  cube.triangles.emplace_back(0, 0, 5);   // repeated vertex
  cube.triangles.emplace_back(8, 9, 10);  // collinear: zero area
  MeshNormalsReport report;
  const Eigen::Matrix3Xd n = MeshVertexNormals(cube.points, cube.triangles, &report);
  EXPECT_EQ(report.degenerate_faces, 2);
  EXPECT_EQ(report.unreferenced_vertices, 3);
  EXPECT_EQ(report.components, 1);
  EXPECT_EQ(report.kept_faces.size(), 12u);
  for (int i = 0; i < 8; ++i) {
    EXPECT_LT(
        (n.col(i) - (cube.points.col(i) - Eigen::Vector3d::Constant(0.5)).normalized()).norm(),
        1e-12);
  }
  for (int i = 8; i < 11; ++i) EXPECT_EQ(n.col(i), Eigen::Vector3d::Zero());
}

TEST(MeshVertexNormalsTest, IndexOutOfRangeThrowsNamingIt) {
  Mesh cube = UnitCube();
  cube.triangles[3](1) = 8;
  try {
    MeshVertexNormals(cube.points, cube.triangles);
    FAIL() << "no error for index 8 of 8 points";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("triangle 3 has vertex index 8"));
  }
  cube.triangles[3](1) = -1;
  EXPECT_THROW(MeshVertexNormals(cube.points, cube.triangles), std::invalid_argument);
  EXPECT_THROW(SampleSurface(cube.points, cube.triangles, 10, 1), std::invalid_argument);
}

TEST(SampleSurfaceTest, UnitCubeIsSampledUniformlyWithOutwardFaceNormals) {
  Mesh cube = UnitCube();
  for (int f : {0, 3, 8}) cube.triangles[f] = Flipped(cube.triangles[f]);
  constexpr int kCount = 6000;
  const SurfaceSamples s = SampleSurface(cube.points, cube.triangles, kCount, 7);
  ASSERT_EQ(s.points.cols(), kCount);
  ASSERT_EQ(s.normals.cols(), kCount);
  ASSERT_EQ(s.faces.size(), static_cast<size_t>(kCount));
  std::array<int, 6> per_face{};
  for (int i = 0; i < kCount; ++i) {
    const Eigen::Vector3d p = s.points.col(i), n = s.normals.col(i);
    ASSERT_GE(s.faces[i], 0);
    ASSERT_LT(s.faces[i], 12);
    // Triangles 2k and 2k + 1 make cube face k (axis k / 2, side k % 2).
    const int face = s.faces[i] / 2, axis = face / 2, side = face % 2;
    ++per_face[face];
    EXPECT_NEAR(p(axis), side, 1e-15);
    EXPECT_TRUE((p.array() >= -1e-15).all() && (p.array() <= 1.0 + 1e-15).all());
    EXPECT_LT((n - (side ? 1.0 : -1.0) * Eigen::Vector3d::Unit(axis)).norm(), 1e-15)
        << "sample " << i << " normal " << n.transpose();
  }
  // Binomial(6000, 1/6): mean 1000, sigma 28.9.
  const double sigma = std::sqrt(kCount * (1.0 / 6) * (5.0 / 6));
  for (int face = 0; face < 6; ++face) EXPECT_NEAR(per_face[face], 1000, 5 * sigma) << face;
}

TEST(SampleSurfaceTest, PointsAreUniformInsideATriangle) {
  // Without the square root the mean would be (1/4, 1/4) instead of the centroid (1/3, 1/3).
  Eigen::Matrix3Xd p(3, 3);
  p << 0, 1, 0,  //
      0, 0, 1,   //
      0, 0, 0;
  constexpr int kCount = 20000;
  const SurfaceSamples s = SampleSurface(p, {Eigen::Vector3i(0, 1, 2)}, kCount, 3);
  const Eigen::Vector3d mean = s.points.rowwise().mean();
  const double sigma = std::sqrt(1.0 / 18 / kCount);  // Var(x) = 1/18 in this triangle
  EXPECT_NEAR(mean.x(), 1.0 / 3, 5 * sigma);
  EXPECT_NEAR(mean.y(), 1.0 / 3, 5 * sigma);
  int in_lower_left = 0;  // the sub-triangle x + y < 1/2 has a quarter of the area
  for (int i = 0; i < kCount; ++i) {
    const Eigen::Vector3d q = s.points.col(i);
    ASSERT_TRUE(q.x() >= 0 && q.y() >= 0 && q.x() + q.y() <= 1 + 1e-15 && q.z() == 0);
    in_lower_left += q.x() + q.y() < 0.5;
  }
  EXPECT_NEAR(in_lower_left, kCount / 4.0, 5 * std::sqrt(kCount * 0.25 * 0.75));
  // A lone open triangle has no inside to face away from: check only that its normal is unit
  // and perpendicular to it.
  EXPECT_NEAR(std::abs(s.normals.col(0).z()), 1.0, 1e-15);
}

TEST(SampleSurfaceTest, SameSeedSameSamplesOtherSeedOtherSamples) {
  const Mesh cube = UnitCube();
  const SurfaceSamples a = SampleSurface(cube.points, cube.triangles, 500, 42);
  const SurfaceSamples b = SampleSurface(cube.points, cube.triangles, 500, 42);
  const SurfaceSamples c = SampleSurface(cube.points, cube.triangles, 500, 43);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.faces, b.faces);
  int same = 0;
  for (int i = 0; i < 500; ++i) same += a.points.col(i) == c.points.col(i);
  EXPECT_EQ(same, 0);
}

TEST(SampleSurfaceTest, BadArgumentsThrowNamingTheValue) {
  const Mesh cube = UnitCube();
  try {
    SampleSurface(cube.points, cube.triangles, 0, 1);
    FAIL() << "no error for count 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("got 0"));
  }
  EXPECT_THROW(SampleSurface(cube.points, cube.triangles, -5, 1), std::invalid_argument);
  try {
    SampleSurface(cube.points, {Eigen::Vector3i(0, 0, 1), Eigen::Vector3i(1, 2, 2)}, 10, 1);
    FAIL() << "no error for a mesh of degenerate triangles";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("no usable triangle: 2 triangles, 2 of them degenerate"));
  }
  EXPECT_THROW(SampleSurface(cube.points, {}, 10, 1), std::invalid_argument);
}

Mesh ReadMesh(const std::string& path) {
  Surface surface = LoadSurface(path);
  return Mesh{std::move(surface.points), std::move(surface.triangles)};
}

class YcbMeshTest : public ::testing::TestWithParam<const char*> {};

TEST_P(YcbMeshTest, SampledNormalsPointOutward) {
  const std::filesystem::path dir = std::filesystem::path(FCGRASP_SHARED_DATA_DIR) / "ycb";
  if (!std::filesystem::is_directory(dir)) {
    GTEST_SKIP() << "no YCB meshes: " << dir << " is absent";
  }
  const std::string name = GetParam();
  const Mesh m = ReadMesh((dir / (name + ".ply")).string());
  ASSERT_GT(m.triangles.size(), 1000u);
  MeshNormalsReport report;
  const SurfaceSamples s = SampleSurface(m.points, m.triangles, 20000, 1, &report);
  const Eigen::Vector3d centroid = m.points.rowwise().mean();
  int outward = 0;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    outward += (s.points.col(i) - centroid).dot(s.normals.col(i)) > 0.0;
  }
  const double rate = static_cast<double>(outward) / s.points.cols();
  const double volume = SignedVolume(m.points, report.oriented_triangles);
  std::cout << name << ": " << 100 * rate << "% of samples face away from the centroid, signed "
            << "volume " << volume << ", " << report.components << " components ("
            << report.open_components << " open, " << report.inverted_components << " inverted), "
            << report.nonmanifold_edges << " non-manifold edges, " << report.flipped_faces
            << " flipped faces\n";
  if (name != "025_mug") {
    EXPECT_GE(rate, 0.95);
  }
  EXPECT_GT(volume, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Ycb, YcbMeshTest,
                         ::testing::Values("003_cracker_box", "013_apple", "025_mug"));

// Each triangle rotated so that its smallest index comes first (same winding), then sorted.
std::vector<std::array<int, 3>> CanonicalTriangles(const std::vector<Eigen::Vector3i>& triangles) {
  std::vector<std::array<int, 3>> out;
  for (const Eigen::Vector3i& t : triangles) {
    Eigen::Index k;
    t.minCoeff(&k);
    out.push_back({t(k), t((k + 1) % 3), t((k + 2) % 3)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

class YcbWindingTest : public ::testing::TestWithParam<const char*> {};

// The YCB meshes come wound outward. Scrambling or reversing their windings must give back the
// same oriented triangles (as a set: a zero-thickness fin of two coincident opposite triangles
// has both windings either way), with positive volume.
TEST_P(YcbWindingTest, OrientationDoesNotDependOnTheInputWindings) {
  const std::filesystem::path dir = std::filesystem::path(FCGRASP_SHARED_DATA_DIR) / "ycb";
  if (!std::filesystem::is_directory(dir)) {
    GTEST_SKIP() << "no YCB meshes: " << dir << " is absent";
  }
  const std::string name = GetParam();
  Mesh m = ReadMesh((dir / (name + ".ply")).string());
  ASSERT_GT(m.triangles.size(), 1000u);
  const double input_volume = SignedVolume(m.points, m.triangles);
  MeshNormalsReport clean;
  const Eigen::Matrix3Xd normals = MeshVertexNormals(m.points, m.triangles, &clean);
  const auto expected = CanonicalTriangles(clean.oriented_triangles);
  EXPECT_NEAR(SignedVolume(m.points, clean.oriented_triangles), input_volume,
              1e-9 * std::abs(input_volume));
  EXPECT_GT(input_volume, 0.0);
  EXPECT_EQ(clean.inconsistent_edges, 0);
  EXPECT_LE(clean.flipped_faces, 6) << "only fins and duplicates may be flipped";

  for (const bool everything : {false, true}) {
    Mesh scrambled = m;
    for (size_t f = 0; f < scrambled.triangles.size(); ++f) {
      if (everything || f % 3 == 1) scrambled.triangles[f] = Flipped(scrambled.triangles[f]);
    }
    MeshNormalsReport report;
    const Eigen::Matrix3Xd n = MeshVertexNormals(scrambled.points, scrambled.triangles, &report);
    EXPECT_EQ(CanonicalTriangles(report.oriented_triangles), expected)
        << (everything ? "inside-out" : "scrambled");
    EXPECT_EQ(report.components, clean.components);
    EXPECT_LT((n - normals).cwiseAbs().maxCoeff(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Ycb, YcbWindingTest,
                         ::testing::Values("003_cracker_box", "006_mustard_bottle", "011_banana",
                                           "013_apple", "021_bleach_cleanser", "024_bowl",
                                           "025_mug", "031_spoon", "035_power_drill",
                                           "048_hammer"));

}  // namespace
}  // namespace fcgrasp::frontend
