#include "bench/mesh_ray_caster.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>

namespace fcgrasp::bench {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

K::Point_3 P(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

struct MeshRayCaster::Tree {
  std::vector<Triangle> triangles;
  std::vector<int> index;  // constructor's triangle index of each kept triangle
  fcgrasp::bench::Tree tree;
};

MeshRayCaster::MeshRayCaster(const Eigen::Matrix3Xd& vertices,
                             const std::vector<Eigen::Vector3i>& triangles)
    : tree_(std::make_unique<Tree>()) {
  for (size_t t = 0; t < triangles.size(); ++t) {
    const Eigen::Vector3i& f = triangles[t];
    const Triangle tri(P(vertices.col(f(0))), P(vertices.col(f(1))), P(vertices.col(f(2))));
    if (tri.is_degenerate()) continue;
    tree_->triangles.push_back(tri);
    tree_->index.push_back(static_cast<int>(t));
  }
  tree_->tree.insert(tree_->triangles.cbegin(), tree_->triangles.cend());
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
}

MeshRayCaster::~MeshRayCaster() = default;

std::optional<double> MeshRayCaster::FirstHit(const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& direction,
                                              int* triangle) const {
  const K::Ray_3 ray(P(origin), K::Vector_3(direction.x(), direction.y(), direction.z()));
  const auto hit = tree_->tree.first_intersection(ray);
  if (!hit) return std::nullopt;
  if (triangle) {
    *triangle = tree_->index[static_cast<size_t>(hit->second - tree_->triangles.cbegin())];
  }
  if (const K::Point_3* p = boost::get<K::Point_3>(&hit->first)) {
    return std::sqrt(CGAL::squared_distance(*p, ray.source()));
  }
  // A ray along a triangle's plane meets it in a segment: its nearer end.
  if (const K::Segment_3* s = boost::get<K::Segment_3>(&hit->first)) {
    return std::sqrt(std::min(CGAL::squared_distance(s->source(), ray.source()),
                              CGAL::squared_distance(s->target(), ray.source())));
  }
  return std::nullopt;
}

Eigen::Vector3d MeshRayCaster::Closest(const Eigen::Vector3d& q, int* triangle) const {
  const auto pp = tree_->tree.closest_point_and_primitive(P(q));
  if (triangle) {
    *triangle = tree_->index[static_cast<size_t>(pp.second - tree_->triangles.cbegin())];
  }
  return {pp.first.x(), pp.first.y(), pp.first.z()};
}

}  // namespace fcgrasp::bench
