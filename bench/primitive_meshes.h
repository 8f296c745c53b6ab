// Closed triangle meshes of analytic shapes, for the benches' held-out objects: shapes the
// bench's figures were never tuned on, made at run time (no data set needed).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fcgrasp::bench {

struct TriangleMesh {
  std::string name;
  Eigen::Matrix3Xd vertices;
  std::vector<Eigen::Vector3i> triangles;  // outward winding
};

/// A cylinder of `radius` and `height` standing on z = 0 (its axis along z), or lying on its
/// side (its axis along x, touching z = 0), with both caps; `segments` around, `rings` along.
TriangleMesh CylinderMesh(const std::string& name, double radius, double height, bool lying,
                          int segments = 96, int rings = 32);
/// An axis-aligned box of `size` with a corner at the origin, each face a grid of `cells` x
/// `cells` squares.
TriangleMesh BoxMesh(const std::string& name, const Eigen::Vector3d& size, int cells = 24);
/// A UV sphere of `radius` resting on z = 0.
TriangleMesh SphereMesh(const std::string& name, double radius, int rings = 48);

/// The held-out set: everyday objects as their primitives (a soup can standing and lying, a
/// foam brick, a Rubik's cube, a tennis ball, a pitcher's body, a box lying flat).
std::vector<TriangleMesh> HeldOutObjects();

}  // namespace fcgrasp::bench
