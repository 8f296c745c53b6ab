#pragma once

// Ray casting and closest points on a triangle mesh, with CGAL's AABB tree (the only file of the
// project that includes it).

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

namespace fcgrasp::bench {

/// A triangle mesh in an AABB tree (CGAL::AABB_tree over Simple_cartesian<double> triangles).
class MeshRayCaster {
 public:
  /// The triangles (vertex indices into `vertices`); degenerate ones are skipped.
  MeshRayCaster(const Eigen::Matrix3Xd& vertices, const std::vector<Eigen::Vector3i>& triangles);
  ~MeshRayCaster();
  MeshRayCaster(const MeshRayCaster&) = delete;
  MeshRayCaster& operator=(const MeshRayCaster&) = delete;

  /// Distance from `origin` along the unit `direction` to the first triangle hit, if any, and
  /// that triangle's index (into the constructor's triangles) when `triangle` is given.
  std::optional<double> FirstHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                 int* triangle = nullptr) const;

  /// The surface point nearest `q`, and the index (into the constructor's triangles) of its
  /// triangle.
  Eigen::Vector3d Closest(const Eigen::Vector3d& q, int* triangle) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace fcgrasp::bench
