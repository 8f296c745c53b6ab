// The object's surface without the sensor's noise, for a hand's collision checks: each point
// moved along its neighbourhood's normal onto the plane fitted through its kSmoothingNeighbours
// nearest points (moving least squares of degree 1, as PCL's MovingLeastSquares projects with
// polynomial order 1), the plane pcl::computePointNormal fits, as the normal estimation's.
//
// A hand placed on a sensor's cloud meets its noise: a tip sphere that touches the surface has
// the points the noise lifted above it inside, and a distal link that stands a few millimetres
// off it has some in its box. On the hand bench's single views (1 mm of depth noise), every
// placement but one collided so (1 of 24 views with a hand grasp); against the points moved onto
// their planes, 7 of 24. PCL's own MovingLeastSquares lives in libpcl_surface, which needs
// libpcl_search and libpcl_octree as well, libraries the pipeline plugin does not load today
// (pcl_frontend/CMakeLists.txt: such libraries cost 80-120 ms of symbol relocations at every
// start); the degree-1 projection is a few lines over the k-d tree the stages already use. On a curved
// surface the plane through the neighbours' centroid lies inside the surface by about
// rho^2 / (4 R) (neighbourhood radius rho, curvature radius R): 0.1 mm on the YCB apple's views,
// 0.5 mm on a 1 cm handle.
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <algorithm>
#include <vector>

#include "parallel_for.h"
#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {

Eigen::Matrix3Xd SmoothSurface(const Eigen::Matrix3Xd& points, int threads) {
  const int n = static_cast<int>(points.cols());
  Eigen::Matrix3Xd out = points;
  const int k = std::min(kSmoothingNeighbours, n);
  if (k < 3) return out;
  const Cloud::Ptr cloud = ToCloud(points);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  ParallelFor(n, threads, [&](int begin, int end) {
    pcl::Indices nb;
    std::vector<float> d2;
    for (int i = begin; i < end; ++i) {
      if (tree.nearestKSearch((*cloud)[i], k, nb, d2) < 3) continue;
      // The neighbours' plane as the normal estimation fits it (n . x + d = 0); a neighbourhood
      // that is no surface (a line, a point) has none to move onto.
      Eigen::Vector4f plane;
      float curvature = 0.0f;
      if (!pcl::computePointNormal(*cloud, nb, plane, curvature) || !plane.allFinite()) continue;
      const Eigen::Vector3d normal = plane.head<3>().cast<double>();
      out.col(i) -= (normal.dot(points.col(i)) + plane(3)) * normal;
    }
  });
  return out;
}

}  // namespace fcgrasp::frontend::internal
