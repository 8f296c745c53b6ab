// The point-cloud pipeline: the one translation unit of the front end that includes PCL.
#include "fcgrasp/frontend/cloud_pipeline.h"

#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "fcgrasp/frontend/mesh.h"

namespace fcgrasp::frontend {
namespace {

using Clock = std::chrono::steady_clock;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

template <typename... Args>
[[noreturn]] void Fail(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  throw std::invalid_argument(s.str());
}

void Step(const PipelineOptions& o, const char* name) {
  if (o.on_step) o.on_step(name);
}

// Bounding box of the given columns.
void Box(const Eigen::Matrix3Xd& p, const std::vector<int>& idx, Eigen::Vector3d* lo,
         Eigen::Vector3d* hi) {
  lo->setConstant(std::numeric_limits<double>::infinity());
  hi->setConstant(-std::numeric_limits<double>::infinity());
  for (int i : idx) {
    *lo = lo->cwiseMin(p.col(i));
    *hi = hi->cwiseMax(p.col(i));
  }
}

double Diagonal(const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  Eigen::Vector3d lo, hi;
  Box(p, idx, &lo, &hi);
  return (hi - lo).norm();
}

// A normal that normalises to a unit vector: longer than `min_norm` and finite in length. norm()
// overflows for components above 1e154 (its normalisation is then 0) and underflows below 1e-154.
bool UsableNormal(const Eigen::Vector3d& v, double min_norm) {
  const double norm = v.stableNorm();
  return std::isfinite(norm) && norm > min_norm;
}

// A grid cell index, clamped to the 31 bits the keys hold: a far outlier over a tiny spacing
// would otherwise overflow the conversion (undefined behaviour), and shares the edge cell instead.
std::int64_t Cell(double x) {
  constexpr double kLimit = (1 << 30) - 1;
  return static_cast<std::int64_t>(std::clamp(std::floor(x), -kLimit, kLimit));
}

Cloud::Ptr ToCloud(const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  Cloud::Ptr cloud(new Cloud);
  cloud->resize(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3d& q = p.col(idx[k]);
    (*cloud)[k] = pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                static_cast<float>(q.z()));
  }
  return cloud;
}

// Median distance from a point to its nearest neighbour, over a regular subsample of at most
// 2,000 points: the scan's resolution, which a cluster tolerance should be a few times of.
double MedianSpacing(const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  if (idx.size() < 2) return 0.0;
  Cloud::Ptr cloud = ToCloud(p, idx);
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  const size_t stride = std::max<size_t>(1, idx.size() / 2000);
  std::vector<double> d;
  pcl::Indices nb;
  std::vector<float> d2;
  for (size_t k = 0; k < idx.size(); k += stride) {
    if (tree.nearestKSearch((*cloud)[k], 2, nb, d2) == 2) d.push_back(std::sqrt(d2[1]));
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

int Threads(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Removes the largest plane (RANSAC on a subsample, then every point within `distance` of it)
// and the points on its far side from the sensor; returns how many points went.
int RemovePlane(const Eigen::Matrix3Xd& p, const std::optional<Eigen::Vector3d>& sensor,
                double distance, std::vector<int>* idx) {
  // RANSAC's cost is iterations x points: a regular subsample of at most 50,000 points finds the
  // same plane, and PCL's deterministic generator makes it reproducible.
  constexpr size_t kSample = 50000;
  std::vector<int> sample;
  const size_t stride = std::max<size_t>(1, idx->size() / kSample);
  for (size_t k = 0; k < idx->size(); k += stride) sample.push_back((*idx)[k]);
  Cloud::Ptr cloud = ToCloud(p, sample);
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(500);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  if (inliers.indices.size() < 3 || coefficients.values.size() != 4) {
    Fail("no plane found to remove (RANSAC distance ", distance, ")");
  }
  Eigen::Vector3d n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double d = coefficients.values[3];
  const double scale = n.norm();
  n /= scale;
  d /= scale;
  // The objects are on the sensor's side; without a sensor, on the side with more points.
  double side = 0.0;
  if (sensor) {
    side = n.dot(*sensor) + d >= 0 ? 1.0 : -1.0;
  } else {
    long above = 0;
    for (int i : *idx) above += (n.dot(p.col(i)) + d > distance) ? 1 : 0;
    long below = 0;
    for (int i : *idx) below += (n.dot(p.col(i)) + d < -distance) ? 1 : 0;
    side = above >= below ? 1.0 : -1.0;
  }
  std::vector<int> kept;
  for (int i : *idx) {
    if (side * (n.dot(p.col(i)) + d) > distance) kept.push_back(i);
  }
  const int removed = static_cast<int>(idx->size() - kept.size());
  *idx = std::move(kept);
  return removed;
}

// Euclidean clustering; keeps one cluster. Returns the number of clusters found.
int KeepCluster(const Eigen::Matrix3Xd& p, const PipelineOptions& o, double tolerance,
                std::vector<int>* idx) {
  Cloud::Ptr cloud = ToCloud(p, *idx);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(std::max(1, o.min_cluster_points));
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.extract(clusters);
  if (clusters.empty()) {
    Fail("clustering found no cluster of at least ", o.min_cluster_points, " points among ",
         idx->size(), " (tolerance ", tolerance, "): raise --cluster-tolerance");
  }
  size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < clusters.size(); ++c) {
    double score = 0.0;
    if (o.cluster == ClusterChoice::kLargest) {
      score = static_cast<double>(clusters[c].indices.size());
    } else {
      double nearest = std::numeric_limits<double>::infinity();
      for (int k : clusters[c].indices) {
        nearest = std::min(nearest, (p.col((*idx)[k]) - o.cluster_near).squaredNorm());
      }
      score = -nearest;
    }
    if (score > best_score) {
      best_score = score;
      best = c;
    }
  }
  std::vector<int> kept;
  kept.reserve(clusters[best].indices.size());
  for (int k : clusters[best].indices) kept.push_back((*idx)[k]);
  std::sort(kept.begin(), kept.end());
  *idx = std::move(kept);
  return static_cast<int>(clusters.size());
}

int RemoveOutliers(const Eigen::Matrix3Xd& p, const PipelineOptions& o, std::vector<int>* idx) {
  if (static_cast<int>(idx->size()) <= o.outlier_neighbours) return 0;
  Cloud::Ptr cloud = ToCloud(p, *idx);
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(cloud);
  sor.setMeanK(o.outlier_neighbours);
  sor.setStddevMulThresh(o.outlier_stddev);
  pcl::Indices inliers;
  sor.filter(inliers);
  std::vector<int> kept;
  kept.reserve(inliers.size());
  for (auto k : inliers) kept.push_back((*idx)[k]);
  const int removed = static_cast<int>(idx->size() - kept.size());
  *idx = std::move(kept);
  return removed;
}

// Outward orientation of a complete object's normals, in two stages.
// 1. Visibility votes: the points are looked at from kViews directions spread over the sphere
//    (orthographic views). In each view a point is visible when it is within one cell of the
//    front-most point of its image cell; a visible point's outward normal must face the viewer,
//    so it collects the vote n . v. This orients thin walls and cavities (the inside of a mug is
//    seen through its opening, the inner sheet of a bowl from above, the outer from below),
//    where propagation over neighbours flips whole sheets.
// 2. Points no view saw (or with tied votes) get their sign by propagation from the voted ones
//    along a maximum spanning tree of the k-nearest-neighbour graph weighted by |n_i . n_j|
//    (Hoppe et al. 1992).
void OrientOutward(const Cloud::Ptr& cloud, pcl::search::KdTree<pcl::PointXYZ>& tree,
                   int local_neighbours, Eigen::Matrix3Xd* normals) {
  const int n = static_cast<int>(cloud->size());
  if (n == 0) return;
  constexpr int kGraph = 10;
  const int k = std::min(kGraph + 1, n);
  std::vector<std::vector<int>> adj(n);
  pcl::Indices nb;
  std::vector<float> d2;
  std::vector<double> spacing;
  for (int i = 0; i < n; ++i) {
    tree.nearestKSearch((*cloud)[i], k, nb, d2);
    for (size_t m = 0; m < nb.size(); ++m) {
      const int j = static_cast<int>(nb[m]);
      if (j == i) continue;
      adj[i].push_back(j);
      adj[j].push_back(i);
    }
    if (d2.size() > 1) spacing.push_back(std::sqrt(d2[1]));
  }
  // Image cells of a few point spacings leave no holes in a projected surface (a hole would let
  // the sheet behind vote); the depth tolerance of one spacing keeps a sheet behind a thin wall
  // out of the vote.
  double gap = 1.0;
  if (!spacing.empty()) {
    std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
    gap = spacing[spacing.size() / 2];
  }
  double cell = 6.0 * gap;
  Eigen::Matrix3Xd pts(3, n);
  for (int i = 0; i < n; ++i) pts.col(i) = (*cloud)[i].getVector3fMap().cast<double>();
  if (!(cell > 0)) {
    gap = std::max(1e-12, (pts.rowwise().maxCoeff() - pts.rowwise().minCoeff()).norm() * 1e-3);
    cell = 6.0 * gap;
  }

  // Stage 1: votes from kViews orthographic views (a Fibonacci lattice of directions).
  constexpr int kViews = 64;
  constexpr double kPiLocal = 3.14159265358979323846;
  // Views that see a surface at a grazing angle say little about its side.
  constexpr double kMinFacing = 0.2;
  std::vector<double> vote(n, 0.0);
  std::vector<double> against(n, 0.0);  // the smaller side's votes, for ambiguity
  std::vector<std::pair<std::uint64_t, int>> keys(n);
  std::vector<double> depth(n);
  const Eigen::Vector3d lo = pts.rowwise().minCoeff();
  for (int v = 0; v < kViews; ++v) {
    const double z = 1.0 - 2.0 * (v + 0.5) / kViews;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = kPiLocal * (3.0 - std::sqrt(5.0)) * v;
    const Eigen::Vector3d view(r * std::cos(phi), r * std::sin(phi), z);
    Eigen::Vector3d a = view.unitOrthogonal();
    Eigen::Vector3d b = view.cross(a);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d q = pts.col(i) - lo;
      const auto u = Cell(q.dot(a) / cell) + (1 << 30);
      const auto w = Cell(q.dot(b) / cell) + (1 << 30);
      keys[i] = {(static_cast<std::uint64_t>(u) << 32) ^ static_cast<std::uint64_t>(w), i};
      depth[i] = q.dot(view);
    }
    std::sort(keys.begin(), keys.end());
    for (int s = 0; s < n;) {
      int e = s;
      double front = -std::numeric_limits<double>::infinity();
      while (e < n && keys[e].first == keys[s].first) front = std::max(front, depth[keys[e++].second]);
      for (int t = s; t < e; ++t) {
        const int i = keys[t].second;
        if (depth[i] < front - 3.0 * gap) continue;
        const double facing = normals->col(i).dot(view);
        if (facing >= kMinFacing) {
          vote[i] += facing;
        } else if (facing <= -kMinFacing) {
          against[i] += facing;
        }
      }
      s = e;
    }
  }
  // Seen from both sides: a wall thinner than the depth tolerance. Its neighbourhood then holds
  // both of the wall's sheets, and a point's own sheet is the side of the neighbourhood's
  // centroid it lies on: its outward normal points away from that centroid.
  std::vector<char> done(n, 0);
  const int kl = std::min(std::max(local_neighbours, 3), n);
  for (int i = 0; i < n; ++i) {
    // No normal (too few neighbours for PCA): dropped later, kept out of the propagation.
    if (!normals->col(i).allFinite()) {
      normals->col(i).setZero();
      done[i] = 1;
      continue;
    }
    const double pos = vote[i], neg = -against[i];
    if (std::min(pos, neg) > 0.3 * std::max(pos, neg)) {
      tree.nearestKSearch((*cloud)[i], kl, nb, d2);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (auto j : nb) c += pts.col(j);
      c /= static_cast<double>(nb.size());
      const double offset = normals->col(i).dot(pts.col(i) - c);
      if (std::abs(offset) > 0.25 * gap) {
        if (offset < 0) normals->col(i) *= -1.0;
        done[i] = 1;
      }
      continue;
    }
    if (pos + against[i] < 0) normals->col(i) *= -1.0;
    if (std::abs(pos + against[i]) >= 0.5) done[i] = 1;
  }

  // Stage 2: propagation from the voted points (Prim's algorithm, largest |n_i . n_j| first). A
  // component nobody voted in is seeded at its point farthest from its centroid, whose outward
  // normal points away from the centroid.
  using Edge = std::pair<double, std::pair<int, int>>;
  std::priority_queue<Edge> heap;
  auto push = [&](int i) {
    for (int j : adj[i]) {
      if (!done[j]) heap.push({std::abs(normals->col(i).dot(normals->col(j))), {i, j}});
    }
  };
  auto grow = [&] {
    while (!heap.empty()) {
      const auto [from, to] = heap.top().second;
      heap.pop();
      if (done[to]) continue;
      if (normals->col(from).dot(normals->col(to)) < 0) normals->col(to) *= -1.0;
      done[to] = 1;
      push(to);
    }
  };
  for (int i = 0; i < n; ++i) {
    if (done[i]) push(i);
  }
  grow();
  std::vector<int> component;
  for (int start = 0; start < n; ++start) {
    if (done[start]) continue;
    component.clear();
    component.push_back(start);
    done[start] = 2;
    for (size_t h = 0; h < component.size(); ++h) {
      for (int j : adj[component[h]]) {
        if (!done[j]) {
          done[j] = 2;
          component.push_back(j);
        }
      }
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i : component) centroid += pts.col(i);
    centroid /= static_cast<double>(component.size());
    int seed = component[0];
    double far = -1.0;
    for (int i : component) {
      const double d = (pts.col(i) - centroid).squaredNorm();
      if (d > far) {
        far = d;
        seed = i;
      }
    }
    for (int i : component) done[i] = 0;
    if (normals->col(seed).dot(pts.col(seed) - centroid) < 0) normals->col(seed) *= -1.0;
    done[seed] = 1;
    push(seed);
    grow();
  }
}

// Normal estimation (PCA of the neighbours, PCL, OpenMP) and orientation. Points whose normal
// cannot be estimated (too few neighbours) are dropped from idx.
void EstimateNormals(const Eigen::Matrix3Xd& p, const PipelineOptions& o,
                     const std::optional<Eigen::Vector3d>& sensor, std::vector<int>* idx,
                     Eigen::Matrix3Xd* normals, Eigen::VectorXd* curvature) {
  Cloud::Ptr cloud = ToCloud(p, *idx);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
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
  if (!sensor) OrientOutward(cloud, *tree, o.normal_neighbours, &nrm);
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

// One real point per occupied voxel (the one nearest the voxel's centre), with the voxel size
// searched for so that about `target` points remain. Returns positions into `rows`.
std::vector<int> Downsample(const Eigen::Matrix3Xd& pts, int target, double* leaf_out) {
  const int n = static_cast<int>(pts.cols());
  *leaf_out = 0.0;
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  if (target <= 0 || n <= target) return all;
  const Eigen::Vector3d lo = pts.rowwise().minCoeff();
  const double diag = (pts.rowwise().maxCoeff() - lo).norm();
  if (!(diag > 0)) return {0};  // all region points coincide: one is as good as all
  std::vector<std::pair<std::uint64_t, int>> keys(n);
  auto key_of = [&](int i, double leaf) {
    const Eigen::Vector3d q = (pts.col(i) - lo) / leaf;
    const auto c = [](double v) {
      return static_cast<std::uint64_t>(std::min(v, 2097151.0)) & 0x1fffff;
    };
    return (c(q.x()) << 42) | (c(q.y()) << 21) | c(q.z());
  };
  auto occupied = [&](double leaf) {
    for (int i = 0; i < n; ++i) keys[i] = {key_of(i, leaf), i};
    std::sort(keys.begin(), keys.end());
    int count = 0;
    for (int i = 0; i < n; ++i) count += (i == 0 || keys[i].first != keys[i - 1].first) ? 1 : 0;
    return count;
  };
  // A surface of extent `diag` holds about (diag / leaf)^2 voxels: bracket around that guess,
  // then bisect on a log scale for the largest count not above the target.
  double small = diag / std::sqrt(static_cast<double>(target)) / 16.0;
  double large = small * 256.0;
  small = std::max(small, diag / 2.0e6);
  double best = large;
  for (int it = 0; it < 30; ++it) {
    const double mid = std::sqrt(small * large);
    const int count = occupied(mid);
    if (count > target) {
      small = mid;
    } else {
      large = mid;
      best = mid;
      if (count >= target * 0.97) break;
    }
  }
  occupied(best);
  std::vector<int> chosen;
  for (int a = 0; a < n;) {
    int b = a;
    double best_d = std::numeric_limits<double>::infinity();
    int pick = keys[a].second;
    while (b < n && keys[b].first == keys[a].first) {
      const int i = keys[b].second;
      const Eigen::Vector3d q = (pts.col(i) - lo) / best;
      const Eigen::Vector3d centre = q.array().floor() + 0.5;
      const double d = (q - centre).squaredNorm();
      if (d < best_d || (d == best_d && i < pick)) {
        best_d = d;
        pick = i;
      }
      ++b;
    }
    chosen.push_back(pick);
    a = b;
  }
  std::sort(chosen.begin(), chosen.end());
  *leaf_out = best;
  return chosen;
}

// Crop, curvature filter, downsampling and the torque reference: the common tail of both entry
// points. `object` holds the full-resolution object with its normals.
PreparedObject Finish(const Eigen::Matrix3Xd& pts, const Eigen::Matrix3Xd& nrm,
                      const Eigen::VectorXd& curv, const std::vector<int>& source,
                      const PipelineOptions& o, PipelineReport report, Clock::time_point t0) {
  PreparedObject out;
  const int n = static_cast<int>(pts.cols());
  report.object_points = n;
  if (n == 0) Fail("no points with a valid normal are left");
  out.torque_reference = pts.rowwise().mean();
  out.torque_scale = (pts.colwise() - out.torque_reference).colwise().norm().maxCoeff();
  if (!(out.torque_scale > 0)) Fail("all ", n, " points coincide: an object needs extent");

  Step(o, "cropping the grasp region");
  std::vector<char> wanted;
  if (!o.crop_indices.empty()) {
    int largest = 0;
    for (int s : source) largest = std::max(largest, s);
    wanted.assign(static_cast<size_t>(largest) + 1, 0);
    for (int i : o.crop_indices) {
      if (i < 0) Fail("crop index ", i, " is negative");
      if (i <= largest) wanted[i] = 1;
    }
  }
  std::vector<int> region;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& q = pts.col(i);
    if (o.crop_box && ((q.array() < o.crop_box->first.array()).any() ||
                       (q.array() > o.crop_box->second.array()).any())) {
      continue;
    }
    if (o.crop_sphere && (q - o.crop_sphere->first).norm() > o.crop_sphere->second) continue;
    if (!wanted.empty() && (source[i] < 0 || !wanted[source[i]])) continue;
    region.push_back(i);
  }
  if (region.empty()) {
    // Indices past the input are ignored (a list may outlive a cropped file); name one when they
    // emptied the region.
    for (int i : o.crop_indices) {
      if (i >= report.input_points) {
        Fail("the grasp region holds 0 of the object's ", n, " points: crop index ", i,
             " is outside the input's ", report.input_points, " points");
      }
    }
    Fail("the grasp region holds 0 of the object's ", n, " points: check the crop");
  }
  if (o.flat_fraction < 1.0) {
    // Keep the flattest fraction: the smallest surface variations, ties by index.
    const size_t keep = std::max<size_t>(
        1, static_cast<size_t>(std::ceil(o.flat_fraction * static_cast<double>(region.size()))));
    std::stable_sort(region.begin(), region.end(),
                     [&](int a, int b) { return curv(a) < curv(b); });
    region.resize(keep);
    std::sort(region.begin(), region.end());
  }
  report.region_points = static_cast<int>(region.size());
  Eigen::Matrix3Xd rp(3, region.size());
  for (size_t k = 0; k < region.size(); ++k) rp.col(k) = pts.col(region[k]);

  Step(o, "downsampling");
  const std::vector<int> picked = Downsample(rp, o.target_points, &report.downsample_leaf);
  out.points.resize(3, picked.size());
  out.normals.resize(3, picked.size());
  out.curvature.resize(picked.size());
  out.source_index.resize(picked.size());
  for (size_t k = 0; k < picked.size(); ++k) {
    const int i = region[picked[k]];
    out.points.col(k) = pts.col(i);
    out.normals.col(k) = nrm.col(i);
    out.curvature(k) = curv(i);
    out.source_index[k] = source[i];
  }
  report.output_points = static_cast<int>(picked.size());
  report.total_ms = MsSince(t0);
  out.report = report;
  return out;
}

void Validate(const PipelineOptions& o) {
  if (o.normal_neighbours < 3) Fail("normal neighbours must be >= 3, got ", o.normal_neighbours);
  if (!(o.normal_radius >= 0)) Fail("normal radius must be >= 0, got ", o.normal_radius);
  if (o.threads < 0) Fail("threads must be >= 0, got ", o.threads);
  if (o.outlier_neighbours < 1) Fail("outlier neighbours must be >= 1, got ", o.outlier_neighbours);
  if (!(o.outlier_stddev > 0)) Fail("outlier stddev must be > 0, got ", o.outlier_stddev);
  if (!std::isfinite(o.plane_distance)) Fail("plane distance must be finite");
  if (!std::isfinite(o.cluster_tolerance)) Fail("cluster tolerance must be finite");
  if (!o.cluster_near.allFinite()) Fail("the cluster point must be finite");
  if (o.min_cluster_points < 1) Fail("min cluster points must be >= 1, got ", o.min_cluster_points);
  if (o.mesh_samples < 0) Fail("mesh samples must be >= 0, got ", o.mesh_samples);
  if (o.target_points < 0) Fail("target points must be >= 0, got ", o.target_points);
  if (!(o.flat_fraction > 0 && o.flat_fraction <= 1)) {
    Fail("flat fraction must be in (0, 1], got ", o.flat_fraction);
  }
  if (o.crop_sphere && !(o.crop_sphere->second > 0 && o.crop_sphere->first.allFinite())) {
    Fail("crop sphere radius must be > 0, got ", o.crop_sphere->second);
  }
  if (o.crop_box && !((o.crop_box->first.array() <= o.crop_box->second.array()).all())) {
    Fail("crop box minimum must not exceed its maximum");
  }
  if (o.viewpoint && !o.viewpoint->allFinite()) Fail("viewpoint must be finite");
}

// Single view or complete object (DESIGN.md conventions).
std::optional<Eigen::Vector3d> SensorFor(const Surface& s, const PipelineOptions& o,
                                         const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  if (o.orientation == NormalOrientation::kOutward) return std::nullopt;
  std::optional<Eigen::Vector3d> v = o.viewpoint ? o.viewpoint : s.viewpoint;
  if (o.orientation == NormalOrientation::kViewpoint) {
    if (!v) Fail("orientation towards the sensor needs a viewpoint: the input has none");
    return v;
  }
  if (!v) return std::nullopt;
  if (o.viewpoint || !s.viewpoint_is_default) return v;
  // PCL's default origin counts as a sensor only when it lies outside the points' box.
  Eigen::Vector3d lo, hi;
  Box(p, idx, &lo, &hi);
  const bool inside = (v->array() >= lo.array()).all() && (v->array() <= hi.array()).all();
  return inside ? std::nullopt : v;
}

}  // namespace

PreparedObject PrepareObject(const Surface& surface, const PipelineOptions& o) {
  const auto t0 = Clock::now();
  Validate(o);
  PipelineReport report;
  const Eigen::Matrix3Xd& p = surface.points;
  const int n = static_cast<int>(p.cols());
  report.input_points = n;
  if (n == 0) Fail("the input holds no points");
  const bool has_normals = surface.normals.cols() > 0;
  if (has_normals && surface.normals.cols() != n) {
    Fail("the input has ", surface.normals.cols(), " normals for ", n, " points");
  }
  NormalSource source = o.normals;
  if (source == NormalSource::kAuto) {
    // A mesh's faces give normals whose outward orientation we establish ourselves; a file's
    // stored normals may point either way (VTK's, say), so they come second.
    source = !surface.triangles.empty()
                 ? NormalSource::kFaces
                 : (has_normals ? NormalSource::kFile : NormalSource::kEstimate);
  }
  if (source == NormalSource::kFile && !has_normals) {
    Fail("the input has no normals (estimate them, or use a mesh's faces)");
  }
  if (source == NormalSource::kFaces && surface.triangles.empty()) {
    Fail("the input has no faces to take normals from");
  }

  Step(o, "removing invalid points");
  std::vector<int> idx;
  idx.reserve(n);
  for (int i = 0; i < n; ++i) {
    if (p.col(i).allFinite()) idx.push_back(i);
  }
  report.finite_points = static_cast<int>(idx.size());
  if (idx.empty()) Fail("all ", n, " points are NaN or infinite");
  // PCL works in single precision: a larger coordinate would become Inf (PCL's k-d tree then
  // aborts), and squared distances, summed in float for the normals' covariances, must stay
  // finite.
  for (int i : idx) {
    const double largest = p.col(i).cwiseAbs().maxCoeff();
    if (largest > kMaxCoordinate) {
      Fail("point ", i, " has a coordinate of magnitude ", largest, ", more than the ",
           kMaxCoordinate, " the front end takes (PCL works in single precision)");
    }
  }
  const double diag = Diagonal(p, idx);

  Eigen::Matrix3Xd nrm;
  Eigen::VectorXd curv;
  if (source == NormalSource::kFaces && o.mesh_samples > 0) {
    Step(o, "sampling the mesh surface");
    const auto tn = Clock::now();
    SurfaceSamples s = SampleSurface(p, surface.triangles, o.mesh_samples, o.seed);
    report.normals = "samples";
    report.normals_ms = MsSince(tn);
    std::vector<int> src(s.points.cols(), -1);
    return Finish(s.points, s.normals, Eigen::VectorXd::Zero(s.points.cols()), src, o, report, t0);
  }
  if (source == NormalSource::kFaces) {
    Step(o, "computing normals from the faces");
    const auto tn = Clock::now();
    const Eigen::Matrix3Xd vn = MeshVertexNormals(p, surface.triangles);
    std::vector<int> kept;
    for (int i : idx) {
      if (vn.col(i).allFinite() && UsableNormal(vn.col(i), 0.0)) kept.push_back(i);
    }
    idx = std::move(kept);
    nrm.resize(3, idx.size());
    for (size_t k = 0; k < idx.size(); ++k) nrm.col(k) = vn.col(idx[k]).stableNormalized();
    curv = Eigen::VectorXd::Zero(idx.size());
    report.normals = "faces";
    report.normals_ms = MsSince(tn);
  } else if (source == NormalSource::kFile) {
    std::vector<int> kept;
    for (int i : idx) {
      const Eigen::Vector3d v = surface.normals.col(i);
      if (v.allFinite() && UsableNormal(v, 1e-12)) kept.push_back(i);
    }
    idx = std::move(kept);
    nrm.resize(3, idx.size());
    for (size_t k = 0; k < idx.size(); ++k) {
      nrm.col(k) = surface.normals.col(idx[k]).stableNormalized();
    }
    curv = Eigen::VectorXd::Zero(idx.size());
    report.normals = "file";
  } else {
    const std::optional<Eigen::Vector3d> sensor = SensorFor(surface, o, p, idx);
    if (o.remove_plane) {
      Step(o, "removing the table plane");
      const double distance = o.plane_distance > 0 ? o.plane_distance : 0.004 * diag;
      report.plane_inliers = RemovePlane(p, sensor, distance, &idx);
      if (idx.empty()) Fail("nothing is left once the plane is removed (distance ", distance, ")");
    }
    if (o.cluster != ClusterChoice::kNone) {
      Step(o, "clustering");
      const double tolerance =
          o.cluster_tolerance > 0 ? o.cluster_tolerance : 4.0 * MedianSpacing(p, idx);
      if (!(tolerance > 0)) Fail("cannot cluster ", idx.size(), " coincident points");
      report.clusters = KeepCluster(p, o, tolerance, &idx);
    }
    const auto tn = Clock::now();
    if (o.remove_outliers) {
      Step(o, "removing outliers");
      report.outliers = RemoveOutliers(p, o, &idx);
    }
    if (static_cast<int>(idx.size()) < 3) {
      Fail("only ", idx.size(), " points are left to estimate normals from");
    }
    Step(o, "estimating normals");
    EstimateNormals(p, o, sensor, &idx, &nrm, &curv);
    report.normals_ms = MsSince(tn);
    report.single_view = sensor.has_value();
    std::ostringstream what;
    what << "estimated (";
    if (o.normal_radius > 0) {
      what << "radius " << o.normal_radius;
    } else {
      what << "k = " << o.normal_neighbours;
    }
    what << (sensor ? ", towards the sensor" : ", outward") << ")";
    report.normals = what.str();
  }
  Eigen::Matrix3Xd pts(3, idx.size());
  for (size_t k = 0; k < idx.size(); ++k) pts.col(k) = p.col(idx[k]);
  return Finish(pts, nrm, curv, idx, o, report, t0);
}

PreparedObject PrepareViews(const std::vector<Surface>& views, const PipelineOptions& o) {
  if (views.empty()) Fail("no views to merge");
  if (views.size() == 1) return PrepareObject(views[0], o);
  const auto t0 = Clock::now();
  // Each view alone: its normals towards its own sensor, no downsampling or crop yet.
  PipelineOptions per_view = o;
  per_view.orientation = NormalOrientation::kViewpoint;
  per_view.crop_box.reset();
  per_view.crop_sphere.reset();
  per_view.crop_indices.clear();
  per_view.flat_fraction = 1.0;
  per_view.target_points = 0;
  std::vector<PreparedObject> parts;
  PipelineReport report;
  Eigen::Index total = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    try {
      PipelineOptions vo = per_view;
      if (views[v].normals.cols() > 0 && o.normals != NormalSource::kEstimate) {
        vo.orientation = NormalOrientation::kAuto;
      }
      parts.push_back(PrepareObject(views[v], vo));
    } catch (const std::invalid_argument& e) {
      Fail("view ", v + 1, ": ", e.what());
    }
    const PipelineReport& r = parts.back().report;
    report.input_points += r.input_points;
    report.finite_points += r.finite_points;
    report.plane_inliers += r.plane_inliers;
    report.clusters += r.clusters;
    report.outliers += r.outliers;
    report.normals_ms += r.normals_ms;
    total += parts.back().points.cols();
  }
  report.normals = parts[0].report.normals + ", " + std::to_string(views.size()) + " views merged";
  report.single_view = false;
  Eigen::Matrix3Xd pts(3, total), nrm(3, total);
  Eigen::VectorXd curv(total);
  std::vector<int> source;
  Eigen::Index col = 0;
  int offset = 0;
  for (size_t v = 0; v < parts.size(); ++v) {
    const Eigen::Index c = parts[v].points.cols();
    pts.middleCols(col, c) = parts[v].points;
    nrm.middleCols(col, c) = parts[v].normals;
    curv.segment(col, c) = parts[v].curvature;
    for (int s : parts[v].source_index) source.push_back(s < 0 ? -1 : s + offset);
    col += c;
    offset += static_cast<int>(views[v].points.cols());
  }
  return Finish(pts, nrm, curv, source, o, report, t0);
}

}  // namespace fcgrasp::frontend
