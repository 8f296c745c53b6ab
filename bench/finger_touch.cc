#include "bench/finger_touch.h"

namespace fcgrasp::bench {

std::optional<Eigen::Vector3d> TouchAlongNormal(const MeshRayCaster& mesh,
                                                const Eigen::Matrix3Xd& face_normals,
                                                const Eigen::Vector3d& p,
                                                const Eigen::Vector3d& n, double approach,
                                                int* triangle) {
  const Eigen::Vector3d start = p + approach * n;
  int hit_triangle = -1;
  const std::optional<double> hit = mesh.FirstHit(start, -n, &hit_triangle);
  if (!hit || *hit > 2 * approach || hit_triangle < 0) return std::nullopt;
  if (face_normals.col(hit_triangle).dot(n) <= 0.0) return std::nullopt;  // a back face
  if (triangle) *triangle = hit_triangle;
  return Eigen::Vector3d(start - *hit * n);
}

}  // namespace fcgrasp::bench
