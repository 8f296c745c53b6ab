#pragma once

// Where a finger closing on a planned contact touches the true object: how the single-view bench
// moves a predicted contact to the true surface before it judges the grasp.

#include <Eigen/Core>
#include <optional>

#include "bench/mesh_ray_caster.h"

namespace fcgrasp::bench {

/// Where a finger closing on the planned contact `p` along its inward normal -`n` (unit) first
/// touches the mesh, starting `approach` outside `p`, and the index of the triangle it touches.
/// Not the nearest surface point: on a wall thinner than a completion's error the nearest face
/// is often the wall's inside, which no finger coming from outside can touch. Nothing when the
/// finger meets no triangle within `approach` past `p` (it closes on air), or when the first one
/// faces away from it (`face_normals`, outward: it started inside the object).
std::optional<Eigen::Vector3d> TouchAlongNormal(const MeshRayCaster& mesh,
                                                const Eigen::Matrix3Xd& face_normals,
                                                const Eigen::Vector3d& p,
                                                const Eigen::Vector3d& n, double approach,
                                                int* triangle);

}  // namespace fcgrasp::bench
