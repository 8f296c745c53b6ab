#pragma once

// A YCB mesh standing on a table and a simulated depth camera around it: the single views of
// `fcgrasp bench singleview` and `fcgrasp bench hand` (ray cast with CGAL's AABB tree,
// mesh_ray_caster.h).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/mesh_ray_caster.h"
#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::bench {

// The camera: a Kinect-like 640 x 480 pinhole (focal 525 px), 1 mm of depth noise.
inline constexpr int kWidth = 640, kHeight = 480;
inline constexpr double kFocal = 525.0;
inline constexpr double kNoise = 0.001;
// Distance from the camera to the object's centre, metres.
inline constexpr double kDistance = 0.7;
// Half the side of the square table the object stands on.
inline constexpr double kTableHalf = 0.6;
// A wall thinner than three noise widths: its two sides are one sheet to the sensor.
inline constexpr double kThinWall = 3 * kNoise;

// One YCB mesh standing on the table (its frame's z is up in a resting pose for all ten: their
// bounding boxes are tallest along z for the standing ones, flattest for the lying ones), moved
// so that it stands at the origin; the table is two triangles at z = 0.
struct Scene {
  std::string name;
  Eigen::Matrix3Xd vertices;
  std::vector<Eigen::Vector3i> triangles;  // outward winding (MeshVertexNormals)
  Eigen::Matrix3Xd face_normals;           // outward, per triangle
  Eigen::Vector3d centre;
  double size = 0.0;
  double height = 0.0;      // above the table
  double thin_share = 0.0;  // share of its surface whose other side is within kThinWall
  std::unique_ptr<MeshRayCaster> object;      // the object alone: closest points
  std::unique_ptr<MeshRayCaster> with_table;  // the object on its table: ray casting
};

/// The scene of a mesh (any winding: it is oriented outward).
Scene SceneFrom(const std::string& name, const Eigen::Matrix3Xd& vertices,
                const std::vector<Eigen::Vector3i>& triangles);
/// The scene of a mesh file.
Scene LoadScene(const std::filesystem::path& path);

// The camera's frame: origin, and rows x (image right), y (image down), z (viewing axis).
struct Camera {
  Eigen::Vector3d origin;
  Eigen::Matrix3d axes;
};

/// A camera kDistance from `target`, at these angles (degrees; azimuth about z from x,
/// elevation above the table), looking at it.
Camera LookAt(const Eigen::Vector3d& target, double azimuth_deg, double elevation_deg);

/// The pixels [u0, u1] x [v0, v1] of the camera cast into `scene`, each hit with Gaussian depth
/// noise along the viewing axis (a structured-light sensor's), appended to `pts`, and the hit
/// without the noise to `hits` when given.
void Cast(const MeshRayCaster& scene, const Camera& cam, int u0, int u1, int v0, int v1,
          double noise, std::mt19937_64* gen, std::vector<Eigen::Vector3d>* pts,
          std::vector<Eigen::Vector3d>* hits = nullptr);

/// The points as a view from the camera (its origin the viewpoint).
frontend::Surface ViewOf(const std::vector<Eigen::Vector3d>& pts, const Camera& cam);

/// One depth image of the scene, as the points a driver publishes (world frame, sensor origin
/// as the viewpoint). Only the pixels near the object are cast: the rest of a 640 x 480 image
/// sees the table or nothing, and the pipeline keeps the object's cluster anyway. `hits`: per
/// point, where its ray met the scene, without the noise.
frontend::Surface Render(const Scene& s, const Camera& cam, std::uint64_t seed,
                         std::vector<Eigen::Vector3d>* hits);

}  // namespace fcgrasp::bench
