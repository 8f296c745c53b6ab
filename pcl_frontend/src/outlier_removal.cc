// Statistical outlier removal before normals are estimated: PCL's StatisticalOutlierRemoval,
// with its neighbours found through a hash grid.
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <vector>

#include "fcgrasp/frontend/point_grid.h"
#include "parallel_for.h"
#include "pixel_neighbours.h"
#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {
namespace {

// The mean distance from each point to its k nearest others. The k nearest are looked for in
// the 27 grid cells around the point; they are exact when the k-th of them lies within a
// cell's width (every point that near is among the candidates). Where it does not, PCL's k-d
// tree answers instead (486 of the 15,619 points of the mug scan's object). There PCL's filter
// took 70 ms, in its k-d tree searches, and this takes about 40, with the same 688 outliers.
// `only`: those points alone (the others' figures are left as they are in `mean`).
void MeanNeighbourDistances(const Eigen::Matrix3Xd& q, int k, int threads,
                            std::vector<double>* mean, const std::vector<char>* only = nullptr) {
  const int n = static_cast<int>(q.cols());
  // Cells sized so that the 27 around a point hold about 6 (k + 1) points of a surface: first
  // three spacings of the points spread on their box's faces, then scaled by how many a sample
  // of points finds (a surface's count grows with the cell's area).
  const double extent = (q.rowwise().maxCoeff() - q.rowwise().minCoeff()).norm();
  double cell = std::max(3.0 * BoxFaceSpacing(q), 1e-12 * std::max(1.0, extent));
  {
    const PointGrid coarse(q, cell);
    long found = 0;
    const int stride = std::max(1, n / 200);
    int sampled = 0;
    for (int i = 0; i < n; i += stride, ++sampled) {
      coarse.ForEachNear(q.col(i), [&](int) { ++found; });
    }
    const double average = static_cast<double>(found) / sampled;
    cell *= std::clamp(std::sqrt(6.0 * (k + 1) / std::max(1.0, average)), 0.25, 4.0);
  }
  const PointGrid grid(q, cell);
  // Built when first needed, by whichever thread needs it first.
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  Cloud::Ptr cloud;
  std::once_flag built;
  mean->resize(static_cast<size_t>(n));
  // Each point's figure is its own: the points are split between the threads.
  ParallelFor(n, threads, [&](int begin, int end) {
  std::vector<double> d2;
  pcl::Indices nb;
  std::vector<float> f2;
  for (int i = begin; i < end; ++i) {
    if (only && !(*only)[static_cast<size_t>(i)]) continue;
    d2.clear();
    grid.ForEachNear(q.col(i), [&](int j) {
      if (j != i) d2.push_back((q.col(j) - q.col(i)).squaredNorm());
    });
    if (static_cast<int>(d2.size()) >= k) {
      std::nth_element(d2.begin(), d2.begin() + (k - 1), d2.end());
      if (d2[k - 1] <= cell * cell) {
        double sum = 0;
        for (int m = 0; m < k; ++m) sum += std::sqrt(d2[m]);
        (*mean)[static_cast<size_t>(i)] = sum / k;
        continue;
      }
    }
    std::call_once(built, [&] {
      cloud = ToCloud(q);
      tree.setInputCloud(cloud);
    });
    tree.nearestKSearch((*cloud)[i], k + 1, nb, f2);
    double sum = 0;
    for (size_t m = 1; m < f2.size(); ++m) sum += std::sqrt(static_cast<double>(f2[m]));
    (*mean)[static_cast<size_t>(i)] = f2.size() > 1 ? sum / static_cast<double>(f2.size() - 1) : 0.0;
  }
  });

}

// The same through an organised cloud's pixel grid (PixelNeighbours: the exact k nearest, about
// half the candidates of the grid's cells), the distances in double as above; false when `p`
// is not an organised cloud in its sensor's frame. A point the grid cannot answer asks the
// other search.
bool MeanNeighbourDistancesInPixels(const Eigen::Matrix3Xd& p, const std::vector<int>& idx,
                                    const Eigen::Matrix3Xd& q, int k, int width, int height,
                                    int threads, std::vector<double>* mean) {
  const std::optional<PixelNeighbours> pixels = PixelNeighbours::Make(p, width, height, idx);
  if (!pixels) return false;
  const int n = static_cast<int>(q.cols());
  mean->assign(static_cast<size_t>(n), 0.0);
  std::vector<char> missed(static_cast<size_t>(n), 0);  // points the grid cannot answer
  ParallelFor(n, threads, [&](int begin, int end) {
    std::vector<int> nb;
    std::vector<float> d2;
    for (int i = begin; i < end; ++i) {
      if (!pixels->Nearest(i, k + 1, &nb, &d2)) {
        missed[static_cast<size_t>(i)] = 1;
        continue;
      }
      double sum = 0;
      int c = 0;
      for (const int j : nb) {
        if (j == i || c == k) continue;
        sum += (q.col(j) - q.col(i)).norm();
        ++c;
      }
      (*mean)[static_cast<size_t>(i)] = c > 0 ? sum / c : 0.0;
    }
  });
  // Those alone through the cell grid and the tree.
  if (std::find(missed.begin(), missed.end(), 1) != missed.end()) {
    MeanNeighbourDistances(q, k, threads, mean, &missed);
  }
  return true;
}

}  // namespace

// PCL's rule: a point is an outlier when its mean distance to its k nearest neighbours exceeds
// the mean of those distances by more than `outlier_stddev` of their standard deviations.
int RemoveOutliers(const Eigen::Matrix3Xd& p, const PipelineOptions& o, std::vector<int>* idx,
                   int width, int height) {
  const int n = static_cast<int>(idx->size());
  const int k = o.outlier_neighbours;
  if (n <= k) return 0;
  Eigen::Matrix3Xd q(3, n);
  for (int i = 0; i < n; ++i) q.col(i) = p.col((*idx)[i]);
  std::vector<double> mean;
  if (!MeanNeighbourDistancesInPixels(p, *idx, q, k, width, height, o.threads, &mean)) {
    MeanNeighbourDistances(q, k, o.threads, &mean);
  }
  double sum = 0, sum2 = 0;
  for (double m : mean) {
    sum += m;
    sum2 += m * m;
  }
  const double average = sum / n;
  const double stddev = std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1)));
  const double threshold = average + o.outlier_stddev * stddev;
  std::vector<int> kept;
  kept.reserve(idx->size());
  for (int i = 0; i < n; ++i) {
    if (mean[i] <= threshold) kept.push_back((*idx)[i]);
  }
  const int removed = n - static_cast<int>(kept.size());
  *idx = std::move(kept);
  return removed;
}

}  // namespace fcgrasp::frontend::internal
