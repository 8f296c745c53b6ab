// Downsampling that keeps real points: one per voxel of a grid whose size is searched for.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "stages.h"

namespace fcgrasp::frontend::internal {

// One real point per occupied voxel (the one nearest the voxel's centre), with the voxel size
// searched for so that about `target` points remain. Returns column indices of `pts`.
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
  // The search only counts voxels: an open-addressing set of the keys (linear probing, 63-bit
  // keys, so all ones marks an empty slot), where sorting them took 4 times as long on 10,000
  // points.
  size_t slots = 1;
  while (slots < 2 * static_cast<size_t>(n)) slots <<= 1;
  std::vector<std::uint64_t> set(slots);
  auto count_occupied = [&](double leaf) {
    std::fill(set.begin(), set.end(), ~std::uint64_t{0});
    int count = 0;
    for (int i = 0; i < n; ++i) {
      const std::uint64_t k = key_of(i, leaf);
      size_t h = static_cast<size_t>((k * 0x9E3779B97F4A7C15ull) >> 20) & (slots - 1);
      while (set[h] != ~std::uint64_t{0} && set[h] != k) h = (h + 1) & (slots - 1);
      if (set[h] != k) {
        set[h] = k;
        ++count;
      }
    }
    return count;
  };
  auto occupied = [&](double leaf) {
    for (int i = 0; i < n; ++i) keys[i] = {key_of(i, leaf), i};
    std::sort(keys.begin(), keys.end());
  };
  // A surface of extent `diag` holds about (diag / leaf)^2 voxels: bracket around that guess,
  // then bisect on a log scale for the largest count not above the target.
  double small = diag / std::sqrt(static_cast<double>(target)) / 16.0;
  double large = small * 256.0;
  small = std::max(small, diag / 2.0e6);
  double best = large;
  for (int it = 0; it < 30; ++it) {
    const double mid = std::sqrt(small * large);
    const int count = count_occupied(mid);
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

}  // namespace fcgrasp::frontend::internal
