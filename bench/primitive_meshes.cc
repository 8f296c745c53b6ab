#include "bench/primitive_meshes.h"

#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace fcgrasp::bench {
namespace {

constexpr double kPi = EIGEN_PI;

// Vertices are gathered, then moved into the mesh at once; a vertex met again (a box's edge,
// shared by two faces) is the same vertex, so the mesh is closed.
struct Builder {
  std::vector<Eigen::Vector3d> points;
  std::map<std::array<long long, 3>, int> index;
  TriangleMesh mesh;
  int Point(const Eigen::Vector3d& p) {
    const std::array<long long, 3> key = {std::llround(p.x() * 1e9), std::llround(p.y() * 1e9),
                                          std::llround(p.z() * 1e9)};
    const auto [it, added] = index.emplace(key, static_cast<int>(points.size()));
    if (added) points.push_back(p);
    return it->second;
  }
  TriangleMesh Done() {
    mesh.vertices.resize(3, static_cast<Eigen::Index>(points.size()));
    for (size_t k = 0; k < points.size(); ++k)
      mesh.vertices.col(static_cast<Eigen::Index>(k)) = points[k];
    return std::move(mesh);
  }
};

}  // namespace

TriangleMesh CylinderMesh(const std::string& name, double radius, double height, bool lying,
                          int segments, int rings) {
  Builder b;
  b.mesh.name = name;
  // Along the axis a (z standing), around it in the (u, v) plane.
  auto at = [&](double r, double angle, double h) -> Eigen::Vector3d {
    const Eigen::Vector3d local(r * std::cos(angle), r * std::sin(angle), h);
    return lying ? Eigen::Vector3d(local.z() - height / 2, local.x(), local.y() + radius) : local;
  };
  std::vector<std::vector<int>> side(static_cast<size_t>(rings + 1));
  for (int k = 0; k <= rings; ++k) {
    for (int s = 0; s < segments; ++s) {
      side[static_cast<size_t>(k)].push_back(
          b.Point(at(radius, 2 * kPi * s / segments, height * k / rings)));
    }
  }
  for (int k = 0; k < rings; ++k) {
    for (int s = 0; s < segments; ++s) {
      const int t = (s + 1) % segments;
      const int p = side[k][s], q = side[k][t], r = side[k + 1][s], w = side[k + 1][t];
      b.mesh.triangles.emplace_back(p, q, w);
      b.mesh.triangles.emplace_back(p, w, r);
    }
  }
  // Each cap: concentric rings down to the centre, wound to face away from the body.
  constexpr int kCapRings = 12;
  for (const bool top : {false, true}) {
    const double h = top ? height : 0.0;
    std::vector<std::vector<int>> ring(kCapRings + 1);
    ring[kCapRings] = side[top ? static_cast<size_t>(rings) : 0];
    for (int q = 1; q < kCapRings; ++q) {
      for (int s = 0; s < segments; ++s) {
        ring[q].push_back(b.Point(at(radius * q / kCapRings, 2 * kPi * s / segments, h)));
      }
    }
    const int centre = b.Point(at(0.0, 0.0, h));
    auto face = [&](int x, int y, int z) {
      if (top)
        b.mesh.triangles.emplace_back(x, y, z);
      else
        b.mesh.triangles.emplace_back(x, z, y);
    };
    for (int s = 0; s < segments; ++s) face(centre, ring[1][s], ring[1][(s + 1) % segments]);
    for (int q = 1; q < kCapRings; ++q) {
      for (int s = 0; s < segments; ++s) {
        const int t = (s + 1) % segments;
        face(ring[q][s], ring[q + 1][s], ring[q + 1][t]);
        face(ring[q][s], ring[q + 1][t], ring[q][t]);
      }
    }
  }
  return b.Done();
}

TriangleMesh BoxMesh(const std::string& name, const Eigen::Vector3d& size, int cells) {
  Builder b;
  b.mesh.name = name;
  // One face: origin o, edges u and w, u x w outward.
  auto face = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
    std::vector<int> grid;
    for (int i = 0; i <= cells; ++i) {
      for (int j = 0; j <= cells; ++j) grid.push_back(b.Point(o + u * i / cells + w * j / cells));
    }
    for (int i = 0; i < cells; ++i) {
      for (int j = 0; j < cells; ++j) {
        const int p = grid[i * (cells + 1) + j], q = grid[(i + 1) * (cells + 1) + j];
        const int r = grid[i * (cells + 1) + j + 1], s = grid[(i + 1) * (cells + 1) + j + 1];
        b.mesh.triangles.emplace_back(p, q, s);
        b.mesh.triangles.emplace_back(p, s, r);
      }
    }
  };
  const Eigen::Vector3d x(size.x(), 0, 0), y(0, size.y(), 0), z(0, 0, size.z()),
      o = Eigen::Vector3d::Zero();
  face(o, y, x);      // bottom, -z
  face(o + z, x, y);  // top, +z
  face(o, x, z);      // -y
  face(o + y, z, x);  // +y
  face(o, z, y);      // -x
  face(o + x, y, z);  // +x
  return b.Done();
}

TriangleMesh SphereMesh(const std::string& name, double radius, int rings) {
  Builder b;
  b.mesh.name = name;
  const int around = 2 * rings;
  const int south = b.Point(Eigen::Vector3d(0, 0, 0));
  std::vector<std::vector<int>> ring(static_cast<size_t>(rings));
  for (int i = 1; i < rings; ++i) {
    const double theta = kPi * i / rings;  // from the bottom
    for (int j = 0; j < around; ++j) {
      const double phi = 2 * kPi * j / around;
      ring[i].push_back(b.Point(Eigen::Vector3d(radius * std::sin(theta) * std::cos(phi),
                                                radius * std::sin(theta) * std::sin(phi),
                                                radius - radius * std::cos(theta))));
    }
  }
  const int north = b.Point(Eigen::Vector3d(0, 0, 2 * radius));
  for (int j = 0; j < around; ++j) {
    const int t = (j + 1) % around;
    b.mesh.triangles.emplace_back(south, ring[1][t], ring[1][j]);
    b.mesh.triangles.emplace_back(north, ring[rings - 1][j], ring[rings - 1][t]);
    for (int i = 1; i + 1 < rings; ++i) {
      b.mesh.triangles.emplace_back(ring[i][j], ring[i][t], ring[i + 1][t]);
      b.mesh.triangles.emplace_back(ring[i][j], ring[i + 1][t], ring[i + 1][j]);
    }
  }
  return b.Done();
}

std::vector<TriangleMesh> HeldOutObjects() {
  return {CylinderMesh("soup_can", 0.0335, 0.102, false),
          CylinderMesh("soup_can_lying", 0.0335, 0.102, true),
          BoxMesh("foam_brick", Eigen::Vector3d(0.05, 0.075, 0.05)),
          BoxMesh("rubiks_cube", Eigen::Vector3d(0.057, 0.057, 0.057)),
          SphereMesh("tennis_ball", 0.033),
          CylinderMesh("pitcher_body", 0.07, 0.2, false),
          BoxMesh("box_lying_flat", Eigen::Vector3d(0.16, 0.06, 0.04))};
}

}  // namespace fcgrasp::bench
