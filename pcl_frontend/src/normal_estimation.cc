// PCA normals of the neighbours, oriented; the neighbourhoods kept for the bounds.
//
// Each point's normal is PCL's (pcl::computePointNormal on its k nearest or its radius
// neighbours, flipped towards the viewpoint as NormalEstimation does), computed here rather than
// through pcl::NormalEstimationOMP for one reason: the neighbourhoods it searches are the ones
// the normals' bounds (EstimateNormalConfidence) and the completion's mirror checks search
// again on the same points. Kept, they are searched once.
#include <pcl/memory.h>
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include "parallel_for.h"
#include "pixel_neighbours.h"
#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {

namespace {

// PCL's normal of one neighbourhood, flipped towards `viewpoint`; NaN when it has none.
void NormalOf(const Cloud& cloud, int i, const pcl::Indices& nb, const Eigen::Vector3f& viewpoint,
              Eigen::Vector3d* normal, double* curvature) {
  Eigen::Vector4f plane;
  float c = 0.0f;
  if (nb.empty() || !pcl::computePointNormal(cloud, nb, plane, c)) {
    normal->setConstant(std::numeric_limits<double>::quiet_NaN());
    *curvature = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  pcl::flipNormalTowardsViewpoint(cloud[i], viewpoint.x(), viewpoint.y(), viewpoint.z(), plane[0],
                                  plane[1], plane[2]);
  *normal = plane.head<3>().cast<double>();
  *curvature = c;
}

}  // namespace

// Normal estimation (PCA of the neighbours, on o.threads cores) and orientation. Points whose
// normal cannot be estimated (too few neighbours) are dropped from idx.
void EstimateNormals(const Eigen::Matrix3Xd& p, const PipelineOptions& o,
                     const std::optional<Eigen::Vector3d>& sensor, std::vector<int>* idx,
                     Eigen::Matrix3Xd* normals, Eigen::VectorXd* curvature,
                     Neighbourhoods* neighbourhoods, int width, int height,
                     int* pixel_searches) {
  const Cloud::Ptr cloud = ToCloud(p, *idx);
  const std::optional<PixelNeighbours> pixels = PixelNeighbours::Make(p, width, height, *idx);
  // The k-d tree answers what the pixel grid cannot; without a grid, every search.
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  std::once_flag built;
  const auto tree_ready = [&] { std::call_once(built, [&] { tree.setInputCloud(cloud); }); };
  std::atomic<int> from_pixels{0};
  const int n = static_cast<int>(cloud->size());
  const int k = std::min<int>(o.normal_neighbours, n);
  const bool radius = o.normal_radius > 0;
  // PCL's NormalEstimation flips towards its viewpoint, the origin unless one is set.
  const Eigen::Vector3f viewpoint =
      sensor ? sensor->cast<float>() : Eigen::Vector3f(Eigen::Vector3f::Zero());
  Eigen::Matrix3Xd nrm(3, n);
  Eigen::VectorXd curv(n);
  // k nearest: k slots per point, filled in place; a radius: each point's own list, joined after.
  Neighbourhoods kept_nb;
  kept_nb.count.assign(static_cast<size_t>(n), 0);
  if (!radius) kept_nb.index.resize(static_cast<size_t>(n) * static_cast<size_t>(k));
  std::vector<pcl::Indices> lists(radius ? static_cast<size_t>(n) : 0);
  ParallelFor(n, o.threads, [&](int begin, int end) {
    pcl::Indices nb;
    std::vector<float> d2;
    int found_in_pixels = 0;
    for (int i = begin; i < end; ++i) {
      const bool in_pixels = pixels && (radius ? pixels->Within(i, o.normal_radius, &nb, &d2)
                                               : pixels->Nearest(i, k, &nb, &d2));
      found_in_pixels += in_pixels ? 1 : 0;
      if (!in_pixels) tree_ready();
      if (radius) {
        if (!in_pixels) {
          tree.radiusSearch((*cloud)[i], o.normal_radius, nb, d2);
          SortByMember(&nb, &d2);
        }
        lists[static_cast<size_t>(i)] = nb;
      } else {
        if (!in_pixels) {
          tree.nearestKSearch((*cloud)[i], k, nb, d2);
          SortByMember(&nb, &d2);
        }
        std::copy(nb.begin(), nb.end(),
                  kept_nb.index.begin() + static_cast<long>(i) * static_cast<long>(k));
      }
      kept_nb.count[static_cast<size_t>(i)] = static_cast<int>(nb.size());
      Eigen::Vector3d normal;
      double c = 0.0;
      NormalOf(*cloud, i, nb, viewpoint, &normal, &c);
      nrm.col(i) = normal;
      curv(i) = c;
    }
    from_pixels += found_in_pixels;
  });
  if (pixel_searches) *pixel_searches = from_pixels;
  if (!sensor) {
    Eigen::Matrix3Xd sub(3, n);
    for (int i = 0; i < n; ++i) sub.col(i) = p.col((*idx)[i]);
    internal::OrientOutward(sub, o.normal_neighbours, &nrm);
  }
  std::vector<int> kept;
  std::vector<int> rows;
  for (int i = 0; i < n; ++i) {
    if (nrm.col(i).allFinite() && nrm.col(i).norm() > 0.5) {
      kept.push_back((*idx)[i]);
      rows.push_back(i);
    }
  }
  normals->resize(3, static_cast<Eigen::Index>(rows.size()));
  curvature->resize(static_cast<Eigen::Index>(rows.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    normals->col(r) = nrm.col(rows[r]).normalized();
    (*curvature)(r) = std::isfinite(curv(rows[r])) ? curv(rows[r]) : 1.0;
  }
  // The neighbourhoods index the searched points: they stand for the kept ones only when every
  // point was kept.
  if (neighbourhoods) {
    *neighbourhoods = Neighbourhoods();
    if (static_cast<int>(rows.size()) == n) {
      kept_nb.k = k;
      kept_nb.radius = radius ? o.normal_radius : 0.0;
      kept_nb.offset.resize(static_cast<size_t>(n));
      long at = 0;
      for (int i = 0; i < n; ++i) {
        kept_nb.offset[static_cast<size_t>(i)] = radius ? at : static_cast<long>(i) * k;
        if (radius) {
          const pcl::Indices& nb = lists[static_cast<size_t>(i)];
          kept_nb.index.insert(kept_nb.index.end(), nb.begin(), nb.end());
          at += static_cast<long>(nb.size());
        }
      }
      *neighbourhoods = std::move(kept_nb);
    }
  }
  *idx = std::move(kept);
}

}  // namespace fcgrasp::frontend::internal
