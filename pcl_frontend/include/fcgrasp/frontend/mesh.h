#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::frontend {

/// Smallest triangle area that counts as a face, relative to the squared diagonal of the
/// bounding box of the vertices the triangles use. 1e-12 diag^2 is a triangle whose height is
/// about 1e-12 of the object's size: only exactly collinear or coincident corners (and float
/// round-off of them) fall below it; any real sliver is far above.
inline constexpr double kMinFaceAreaRelative = 1e-12;

/// What MeshVertexNormals (and SampleSurface) did, for the user's summary, and the triangles
/// they used.
struct MeshNormalsReport {
  int degenerate_faces = 0;       ///< repeated-vertex, zero-area or non-finite triangles dropped
  int flipped_faces = 0;          ///< kept triangles whose final winding differs from the input's
  int components = 0;             ///< components of the kept triangles joined by manifold edges
  int inverted_components = 0;    ///< components turned over to face outward (see below)
  int open_components = 0;        ///< components with a boundary, non-manifold or twisted edge
  int nonmanifold_edges = 0;      ///< edges shared by more than two kept triangles
  int inconsistent_edges = 0;     ///< manifold edges left with clashing windings (Moebius-like)
  int unreferenced_vertices = 0;  ///< vertices that no kept triangle uses (given no normal)
  int cancelled_normals = 0;      ///< used vertices whose incident face normals sum to ~0
  /// The kept triangles with their final winding (counter-clockwise seen from outside), in
  /// input order; `kept_faces[k]` is the index in the input of `oriented_triangles[k]`.
  std::vector<Eigen::Vector3i> oriented_triangles;
  /// Index in the input triangles of each kept triangle, in the order of oriented_triangles.
  std::vector<int> kept_faces;
};

/// Outward unit normals at the vertices of a triangle mesh.
///
/// 1. Degenerate triangles are dropped: a repeated vertex index, a non-finite corner, or an area
///    below kMinFaceAreaRelative * diag^2 (diag: bounding-box diagonal of the used vertices).
/// 2. Windings are made consistent breadth-first over edges shared by exactly two triangles,
///    starting from the lowest-index triangle of each component; an edge shared by three or
///    more triangles (non-manifold) does not propagate, so it separates components.
/// 3. Each component is turned outward: a closed one (every edge shared by two triangles with
///    opposite directions) when its signed volume, sum of det(a - c, b - c, d - c) / 6 over its
///    triangles (a, b, d) with c its area-weighted centroid, is negative; an open one (or a closed
///    one of zero volume) when sum over its triangles of area * n . (centroid of the triangle -
///    centroid of the whole mesh) is negative.
/// 4. The normal of a vertex is the area-weighted sum of the unit normals of its kept triangles,
///    normalised.
/// Returns a 3 x points.cols() matrix; vertices used by no kept triangle, or whose incident
/// normals cancel, get a zero column (the caller drops them). The result depends only on the
/// input (no randomness, no hash order). Throws std::invalid_argument naming the triangle and
/// the value on a vertex index out of range.
Eigen::Matrix3Xd MeshVertexNormals(const Eigen::Matrix3Xd& points,
                                   const std::vector<Eigen::Vector3i>& triangles,
                                   MeshNormalsReport* report = nullptr);

/// Points sampled uniformly by area on a triangle mesh (the triangles are dropped, made
/// consistent and turned outward first, exactly as in MeshVertexNormals), with the unit outward
/// normal of the triangle each point came from.
struct SurfaceSamples {
  Eigen::Matrix3Xd points;   ///< the sampled positions, one per column
  Eigen::Matrix3Xd normals;  ///< unit, outward: the normal of the sampled face
  std::vector<int> faces;    ///< index into the input triangles of each sample's face
};
/// A face is chosen with probability proportional to its area (binary search in the cumulative
/// areas), then a point uniformly inside it (barycentric (1 - s, s (1 - v), s v), s = sqrt(u)).
/// The same input, count and seed give the same samples on every platform (the generator is
/// fully specified). Throws std::invalid_argument on count <= 0, on a mesh with no usable
/// (non-degenerate) triangle and on a vertex index out of range, naming the value.
SurfaceSamples SampleSurface(const Eigen::Matrix3Xd& points,
                             const std::vector<Eigen::Vector3i>& triangles, int count,
                             std::uint64_t seed, MeshNormalsReport* report = nullptr);

}  // namespace fcgrasp::frontend
