// PCA normals of the neighbours (PCL's NormalEstimationOMP, on o.threads cores, 0 for all), then oriented.
#include <pcl/memory.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {

namespace {

int Threads(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace

// Normal estimation (PCA of the neighbours, PCL, OpenMP) and orientation. Points whose normal
// cannot be estimated (too few neighbours) are dropped from idx.
void EstimateNormals(const Eigen::Matrix3Xd& p, const PipelineOptions& o,
                     const std::optional<Eigen::Vector3d>& sensor, std::vector<int>* idx,
                     Eigen::Matrix3Xd* normals, Eigen::VectorXd* curvature) {
  Cloud::Ptr cloud = ToCloud(p, *idx);
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(Threads(o.threads));
  ne.setInputCloud(cloud);
  ne.setSearchMethod(tree);
  if (o.normal_radius > 0) {
    ne.setRadiusSearch(o.normal_radius);
  } else {
    ne.setKSearch(std::min<int>(o.normal_neighbours, static_cast<int>(cloud->size())));
  }
  if (sensor) {
    ne.setViewPoint(static_cast<float>(sensor->x()), static_cast<float>(sensor->y()),
                    static_cast<float>(sensor->z()));
  }
  pcl::PointCloud<pcl::Normal> out;
  ne.compute(out);
  const int n = static_cast<int>(cloud->size());
  Eigen::Matrix3Xd nrm(3, n);
  Eigen::VectorXd curv(n);
  for (int i = 0; i < n; ++i) {
    nrm.col(i) = out[i].getNormalVector3fMap().cast<double>();
    curv(i) = out[i].curvature;
  }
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
  *idx = std::move(kept);
}

}  // namespace fcgrasp::frontend::internal
