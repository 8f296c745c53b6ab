#include "fcgrasp/frontend/mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "format.h"
#include "random.h"

namespace fcgrasp::frontend {
namespace {

using internal::ThrowInvalid;

// One use of an undirected edge by a triangle: the edge's key (its two vertices, smaller first),
// the triangle and whether the triangle's winding runs from the smaller vertex to the larger.
struct EdgeUse {
  std::uint64_t key;
  int face;
  bool forward;
  bool operator<(const EdgeUse& o) const { return key != o.key ? key < o.key : face < o.face; }
};

// A neighbour across a manifold edge; `same_direction` when both triangles run the edge the
// same way in their input windings, i.e. one of them must be flipped for consistency.
struct Neighbour {
  int face;
  bool same_direction;
};

// The kept triangles after steps 1 to 3 of MeshVertexNormals.
struct OrientedMesh {
  std::vector<Eigen::Vector3i> triangles;     // final winding
  std::vector<int> input_index;               // index of each in the input
  std::vector<Eigen::Vector3d> area_vectors;  // (b - a) x (c - a) / 2 of the final winding
};

void CheckIndices(const Eigen::Matrix3Xd& points, const std::vector<Eigen::Vector3i>& triangles) {
  const Eigen::Index n = points.cols();
  for (size_t f = 0; f < triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = triangles[f](k);
      if (v < 0 || v >= n) {
        ThrowInvalid("triangle ", f, " has vertex index ", v, ", out of range [0, ", n, ") of the ",
                     n, " points");
      }
    }
  }
}

Eigen::Vector3d AreaVector(const Eigen::Matrix3Xd& p, const Eigen::Vector3i& t) {
  return 0.5 * (p.col(t(1)) - p.col(t(0))).cross(p.col(t(2)) - p.col(t(0)));
}

// Summed in index order, so that both windings of a triangle give the same bits: a component's
// orientation criteria are then exactly negated when its windings are, and the result does not
// depend on the input's windings.
Eigen::Vector3d Centroid(const Eigen::Matrix3Xd& p, const Eigen::Vector3i& t) {
  std::array<int, 3> v = {t(0), t(1), t(2)};
  std::sort(v.begin(), v.end());
  return (p.col(v[0]) + p.col(v[1]) + p.col(v[2])) / 3.0;
}

// Step 1: bounding box of the finite used vertices, then the degenerate triangles. Returns the
// kept triangles in their input winding, with their input indices (and no area vectors yet).
OrientedMesh DropDegenerateTriangles(const Eigen::Matrix3Xd& points,
                                     const std::vector<Eigen::Vector3i>& triangles,
                                     MeshNormalsReport& report) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  for (const Eigen::Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto p = points.col(t(k));
      if (p.allFinite()) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
  }
  const double diag = (hi - lo).allFinite() ? (hi - lo).norm() : 0.0;
  const double min_area = kMinFaceAreaRelative * diag * diag;

  OrientedMesh mesh;
  for (size_t f = 0; f < triangles.size(); ++f) {
    const Eigen::Vector3i& t = triangles[f];
    const double area = AreaVector(points, t).norm();
    const bool repeated = t(0) == t(1) || t(1) == t(2) || t(0) == t(2);
    // Written so that a NaN area is dropped too.
    if (repeated || !(area >= min_area && area > 0.0)) {
      ++report.degenerate_faces;
      continue;
    }
    mesh.triangles.push_back(t);
    mesh.input_index.push_back(static_cast<int>(f));
  }
  return mesh;
}

// An edge shared by exactly two triangles, `same_direction` as in Neighbour.
struct ManifoldEdge {
  int f, g;
  bool same_direction;
};

// The triangles' adjacency across manifold edges.
struct Adjacency {
  std::vector<std::vector<Neighbour>> neighbours;
  std::vector<char> open_edge;  // the triangle has a boundary or non-manifold edge
  std::vector<ManifoldEdge> manifold;
};

// Step 2: manifold adjacency from the sorted edge uses (sorting makes it deterministic).
Adjacency FindManifoldAdjacency(const std::vector<Eigen::Vector3i>& triangles,
                                MeshNormalsReport& report) {
  const int faces = static_cast<int>(triangles.size());
  std::vector<EdgeUse> uses;
  uses.reserve(3 * faces);
  for (int f = 0; f < faces; ++f) {
    const Eigen::Vector3i& t = triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t(k), b = t((k + 1) % 3);
      const auto lo_v = static_cast<std::uint64_t>(std::min(a, b));
      const auto hi_v = static_cast<std::uint64_t>(std::max(a, b));
      uses.push_back({lo_v << 32 | hi_v, f, a < b});
    }
  }
  std::sort(uses.begin(), uses.end());
  Adjacency adjacency;
  std::vector<std::vector<Neighbour>>& neighbours = adjacency.neighbours;
  std::vector<char>& open_edge = adjacency.open_edge;
  neighbours.resize(faces);
  open_edge.assign(faces, 0);
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i == 2) {
      const EdgeUse &u = uses[i], &w = uses[i + 1];
      const bool same = u.forward == w.forward;
      neighbours[u.face].push_back({w.face, same});
      neighbours[w.face].push_back({u.face, same});
      adjacency.manifold.push_back({u.face, w.face, same});
    } else {
      if (j - i > 2) ++report.nonmanifold_edges;
      for (size_t k = i; k < j; ++k) open_edge[uses[k].face] = 1;
    }
    i = j;
  }
  return adjacency;
}

// The connected components over manifold edges, and the flips that make their windings
// consistent.
struct ConsistentWindings {
  std::vector<char> flip;
  std::vector<int> component;  // of each triangle
  int components = 0;
};

// Step 2 (continued): each component's windings made consistent by a breadth-first search from
// its first triangle.
ConsistentWindings MakeWindingsConsistent(const std::vector<std::vector<Neighbour>>& neighbours) {
  const int faces = static_cast<int>(neighbours.size());
  std::vector<char> flip(faces, 0);
  std::vector<int> component(faces, -1);
  std::vector<int> queue;
  queue.reserve(faces);
  int components = 0;
  for (int seed = 0; seed < faces; ++seed) {
    if (component[seed] >= 0) continue;
    component[seed] = components;
    queue.assign(1, seed);
    for (size_t head = 0; head < queue.size(); ++head) {
      const int f = queue[head];
      for (const Neighbour& nb : neighbours[f]) {
        if (component[nb.face] >= 0) continue;
        component[nb.face] = components;
        // Consistent windings run a shared edge in opposite directions.
        flip[nb.face] = static_cast<char>(flip[f] ^ nb.same_direction);
        queue.push_back(nb.face);
      }
    }
    ++components;
  }
  return {std::move(flip), std::move(component), components};
}

// Step 2 (continued): which components are closed, i.e. have no boundary or non-manifold edge
// and no manifold edge left inconsistent by the flips (such edges are counted).
std::vector<char> FindClosedComponents(const Adjacency& adjacency,
                                       const ConsistentWindings& windings,
                                       MeshNormalsReport& report) {
  const std::vector<char>& flip = windings.flip;
  const std::vector<int>& component = windings.component;
  const int faces = static_cast<int>(component.size());
  std::vector<char> closed(windings.components, 1);
  for (int f = 0; f < faces; ++f) {
    if (adjacency.open_edge[f]) closed[component[f]] = 0;
  }
  for (const ManifoldEdge& e : adjacency.manifold) {
    if ((flip[e.f] ^ flip[e.g]) != static_cast<char>(e.same_direction)) {
      ++report.inconsistent_edges;
      closed[component[e.f]] = 0;
    }
  }
  return closed;
}

// Step 3: one orientation per component. Applies the flips and the components' inversions to
// `mesh`'s windings and sets its area vectors.
void OrientComponents(const Eigen::Matrix3Xd& points, const ConsistentWindings& windings,
                      const std::vector<char>& closed, OrientedMesh* mesh,
                      MeshNormalsReport& report) {
  const std::vector<char>& flip = windings.flip;
  const std::vector<int>& component = windings.component;
  const int components = windings.components;
  const int faces = static_cast<int>(mesh->triangles.size());
  mesh->area_vectors.resize(faces);
  std::vector<double> comp_area(components, 0.0);
  std::vector<Eigen::Vector3d> comp_centroid(components, Eigen::Vector3d::Zero());
  double total_area = 0.0;
  Eigen::Vector3d mesh_centroid = Eigen::Vector3d::Zero();
  for (int f = 0; f < faces; ++f) {
    if (flip[f]) std::swap(mesh->triangles[f](1), mesh->triangles[f](2));
    mesh->area_vectors[f] = AreaVector(points, mesh->triangles[f]);
    const double area = mesh->area_vectors[f].norm();
    const Eigen::Vector3d c = Centroid(points, mesh->triangles[f]);
    comp_area[component[f]] += area;
    comp_centroid[component[f]] += area * c;
    total_area += area;
    mesh_centroid += area * c;
  }
  if (faces > 0) mesh_centroid /= total_area;
  std::vector<double> volume(components, 0.0), alignment(components, 0.0);
  for (int k = 0; k < components; ++k) comp_centroid[k] /= comp_area[k];
  for (int f = 0; f < faces; ++f) {
    const int k = component[f];
    const Eigen::Vector3i& t = mesh->triangles[f];
    const Eigen::Vector3d& c = comp_centroid[k];
    // Divergence theorem: the tetrahedra (c, a, b, d) of a closed surface sum to its volume.
    volume[k] +=
        (points.col(t(0)) - c).dot((points.col(t(1)) - c).cross(points.col(t(2)) - c)) / 6.0;
    alignment[k] += mesh->area_vectors[f].dot(Centroid(points, t) - mesh_centroid);
  }
  std::vector<char> invert(components, 0);
  for (int k = 0; k < components; ++k) {
    if (!closed[k]) ++report.open_components;
    const double sign = closed[k] && volume[k] != 0.0 ? volume[k] : alignment[k];
    invert[k] = sign < 0.0;
    report.inverted_components += invert[k];
  }
  for (int f = 0; f < faces; ++f) {
    if (invert[component[f]]) {
      std::swap(mesh->triangles[f](1), mesh->triangles[f](2));
      mesh->area_vectors[f] = -mesh->area_vectors[f];
    }
    report.flipped_faces += flip[f] != invert[component[f]];
  }
}

OrientedMesh OrientMesh(const Eigen::Matrix3Xd& points,
                        const std::vector<Eigen::Vector3i>& triangles, MeshNormalsReport& report) {
  CheckIndices(points, triangles);
  report = MeshNormalsReport{};
  OrientedMesh mesh = DropDegenerateTriangles(points, triangles, report);
  const Adjacency adjacency = FindManifoldAdjacency(mesh.triangles, report);
  const ConsistentWindings windings = MakeWindingsConsistent(adjacency.neighbours);
  report.components = windings.components;
  const std::vector<char> closed = FindClosedComponents(adjacency, windings, report);
  OrientComponents(points, windings, closed, &mesh, report);
  report.oriented_triangles = mesh.triangles;
  report.kept_faces = mesh.input_index;
  return mesh;
}

}  // namespace

Eigen::Matrix3Xd MeshVertexNormals(const Eigen::Matrix3Xd& points,
                                   const std::vector<Eigen::Vector3i>& triangles,
                                   MeshNormalsReport* report) {
  MeshNormalsReport local;
  MeshNormalsReport& r = report ? *report : local;
  const OrientedMesh mesh = OrientMesh(points, triangles, r);

  // Area-weighted unit normals: the area vector is area * unit normal already.
  Eigen::Matrix3Xd normals = Eigen::Matrix3Xd::Zero(3, points.cols());
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(points.cols());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const double area = mesh.area_vectors[f].norm();
    for (int k = 0; k < 3; ++k) {
      normals.col(mesh.triangles[f](k)) += mesh.area_vectors[f];
      weight(mesh.triangles[f](k)) += area;
    }
  }
  for (Eigen::Index v = 0; v < points.cols(); ++v) {
    if (weight(v) == 0.0) {
      ++r.unreferenced_vertices;
      continue;
    }
    const double norm = normals.col(v).norm();
    // Opposite faces on one vertex (a sheet folded back) leave no direction.
    if (!(norm > kMinFaceAreaRelative * weight(v))) {
      ++r.cancelled_normals;
      normals.col(v).setZero();
      continue;
    }
    normals.col(v) /= norm;
  }
  return normals;
}

SurfaceSamples SampleSurface(const Eigen::Matrix3Xd& points,
                             const std::vector<Eigen::Vector3i>& triangles, int count,
                             std::uint64_t seed, MeshNormalsReport* report) {
  if (count <= 0) ThrowInvalid("sample count must be > 0, got ", count);
  MeshNormalsReport local;
  MeshNormalsReport& r = report ? *report : local;
  const OrientedMesh mesh = OrientMesh(points, triangles, r);
  if (mesh.triangles.empty()) {
    ThrowInvalid("cannot sample a mesh with no usable triangle: ", triangles.size(), " triangles, ",
                 r.degenerate_faces, " of them degenerate");
  }

  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0.0;
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    total += mesh.area_vectors[f].norm();
    cumulative[f] = total;
  }

  SurfaceSamples s;
  s.points.resize(3, count);
  s.normals.resize(3, count);
  s.faces.resize(count);
  internal::Rng rng(seed);
  for (int i = 0; i < count; ++i) {
    const double u = rng.UniformOpen() * total;
    const size_t f = std::min<size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin(),
        cumulative.size() - 1);
    const Eigen::Vector3i& t = mesh.triangles[f];
    // Uniform in the triangle (Osada, Funkhouser, Chazelle & Dobkin, "Shape distributions",
    // 2002): sqrt(r1) undoes the crowding towards the first corner that r1 alone would give.
    const double s1 = std::sqrt(rng.UniformOpen());
    const double r2 = rng.UniformOpen();
    s.points.col(i) = (1.0 - s1) * points.col(t(0)) + s1 * (1.0 - r2) * points.col(t(1)) +
                      s1 * r2 * points.col(t(2));
    s.normals.col(i) = mesh.area_vectors[f].normalized();
    s.faces[i] = mesh.input_index[f];
  }
  return s;
}

}  // namespace fcgrasp::frontend
