#include "bench/depth_camera.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "bench/wall_thickness.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/frontend/mesh.h"

namespace fcgrasp::bench {
namespace {
constexpr double kPi = EIGEN_PI;
}  // namespace

Scene SceneFrom(const std::string& name, const Eigen::Matrix3Xd& vertices,
                const std::vector<Eigen::Vector3i>& triangles) {
  Scene s;
  s.name = name;
  frontend::MeshNormalsReport report;
  frontend::MeshVertexNormals(vertices, triangles, &report);
  s.vertices = vertices;
  const Eigen::Vector3d lo = s.vertices.rowwise().minCoeff(), hi = s.vertices.rowwise().maxCoeff();
  const Eigen::Vector3d shift(-(lo.x() + hi.x()) / 2, -(lo.y() + hi.y()) / 2, -lo.z());
  s.vertices.colwise() += shift;
  s.centre = Eigen::Vector3d(0, 0, (hi.z() - lo.z()) / 2);
  s.size = (hi - lo).norm();
  s.height = hi.z() - lo.z();
  s.triangles = report.oriented_triangles;
  s.face_normals.resize(3, static_cast<Eigen::Index>(s.triangles.size()));
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const Eigen::Vector3i& f = s.triangles[t];
    const Eigen::Vector3d a = s.vertices.col(f(0)), b = s.vertices.col(f(1)),
                          c = s.vertices.col(f(2));
    s.face_normals.col(static_cast<Eigen::Index>(t)) = (b - a).cross(c - a).normalized();
  }
  s.object = std::make_unique<MeshRayCaster>(s.vertices, s.triangles);
  {
    const frontend::SurfaceSamples samples = frontend::SampleSurface(s.vertices, s.triangles, 30000, 1);
    const std::vector<double> t = OtherSideDistance(samples.points, samples.normals, 2 * kThinWall);
    s.thin_share = static_cast<double>(std::count_if(t.begin(), t.end(),
                                                     [](double d) { return d < kThinWall; })) /
                   static_cast<double>(t.size());
  }
  Eigen::Matrix3Xd all(3, s.vertices.cols() + 4);
  all.leftCols(s.vertices.cols()) = s.vertices;
  const Eigen::Index t0 = s.vertices.cols();
  all.col(t0) << -kTableHalf, -kTableHalf, 0;
  all.col(t0 + 1) << kTableHalf, -kTableHalf, 0;
  all.col(t0 + 2) << kTableHalf, kTableHalf, 0;
  all.col(t0 + 3) << -kTableHalf, kTableHalf, 0;
  std::vector<Eigen::Vector3i> tris = s.triangles;
  const int v0 = static_cast<int>(t0);
  tris.emplace_back(v0, v0 + 1, v0 + 2);
  tris.emplace_back(v0, v0 + 2, v0 + 3);
  s.with_table = std::make_unique<MeshRayCaster>(all, tris);
  return s;
}

Scene LoadScene(const std::filesystem::path& path) {
  const frontend::Surface mesh = frontend::LoadSurface(path.string());
  return SceneFrom(path.stem().string(), mesh.points, mesh.triangles);
}


Camera LookAt(const Eigen::Vector3d& target, double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * kPi / 180, el = elevation_deg * kPi / 180;
  Camera c;
  c.origin = target + kDistance * Eigen::Vector3d(std::cos(el) * std::cos(az),
                                                  std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d z = (target - c.origin).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  c.axes.row(0) = x;
  c.axes.row(1) = z.cross(x);
  c.axes.row(2) = z;
  return c;
}

// The pixels [u0, u1] x [v0, v1] of the camera cast into `scene`, each hit with Gaussian depth
// noise along the viewing axis (a structured-light sensor's), appended to `pts`, and the hit
// without the noise to `hits` when given.
void Cast(const MeshRayCaster& scene, const Camera& cam, int u0, int u1, int v0, int v1,
          double noise, std::mt19937_64* gen, std::vector<Eigen::Vector3d>* pts,
          std::vector<Eigen::Vector3d>* hits) {
  std::normal_distribution<double> gauss(0.0, noise);
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector3d ray_c((u - (kWidth - 1) / 2.0) / kFocal,
                                  (v - (kHeight - 1) / 2.0) / kFocal, 1.0);
      const Eigen::Vector3d dir = (cam.axes.transpose() * ray_c).normalized();
      const std::optional<double> hit = scene.FirstHit(cam.origin, dir);
      if (!hit) continue;
      const double cos_axis = dir.dot(cam.axes.row(2).transpose());
      const double depth = *hit * cos_axis + (noise > 0 ? gauss(*gen) : 0.0);
      pts->push_back(cam.origin + dir * (depth / cos_axis));
      if (hits) hits->push_back(cam.origin + dir * *hit);
    }
  }
}

// The points as a view from the camera (its origin the viewpoint).
frontend::Surface ViewOf(const std::vector<Eigen::Vector3d>& pts, const Camera& cam) {
  frontend::Surface out;
  out.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (size_t k = 0; k < pts.size(); ++k) out.points.col(static_cast<Eigen::Index>(k)) = pts[k];
  out.viewpoint = cam.origin;
  out.viewpoint_is_default = false;
  return out;
}

// One depth image of the scene, as the points a driver publishes (world frame, sensor origin as
// the viewpoint). Only the pixels near the object are cast: the rest of a 640 x 480 image sees
// the table or nothing, and the pipeline keeps the object's cluster anyway. `hits`: per point,
// where its ray met the scene, without the noise.
frontend::Surface Render(const Scene& s, const Camera& cam, std::uint64_t seed,
                         std::vector<Eigen::Vector3d>* hits) {
  int u0 = kWidth, u1 = 0, v0 = kHeight, v1 = 0;
  const Eigen::Vector3d lo = s.vertices.rowwise().minCoeff(), hi = s.vertices.rowwise().maxCoeff();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                            (corner & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d c = cam.axes * (p - cam.origin);
    const int u = static_cast<int>(kFocal * c.x() / c.z() + (kWidth - 1) / 2.0);
    const int v = static_cast<int>(kFocal * c.y() / c.z() + (kHeight - 1) / 2.0);
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  const int mu = (u1 - u0) / 2 + 10, mv = (v1 - v0) / 2 + 10;
  u0 = std::max(0, u0 - mu), u1 = std::min(kWidth - 1, u1 + mu);
  v0 = std::max(0, v0 - mv), v1 = std::min(kHeight - 1, v1 + mv);
  std::mt19937_64 gen(seed);
  std::vector<Eigen::Vector3d> pts;
  Cast(*s.with_table, cam, u0, u1, v0, v1, kNoise, &gen, &pts, hits);
  return ViewOf(pts, cam);
}

}  // namespace fcgrasp::bench
