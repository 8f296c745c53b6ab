#pragma once

// A hash grid of points in cubic cells `cell` wide: the points near a query are those of its cell
// and of the 26 around it, so every point within `cell` of it is among them. Header-only and
// PCL-free: the completion's mirror checks and the benches' wall thickness use it.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace fcgrasp::frontend {

/// The spacing that the columns of `points` would have spread evenly over the faces of their
/// bounding box: a first guess of a grid's cell for a surface's points (0 for fewer than one).
inline double BoxFaceSpacing(const Eigen::Matrix3Xd& points) {
  if (points.cols() == 0) return 0.0;
  double e[3];  // the box's extent per axis (scalar loops: GCC 12 misreads Eigen's reductions here)
  for (int a = 0; a < 3; ++a) {
    double lo = points(a, 0), hi = lo;
    for (Eigen::Index i = 1; i < points.cols(); ++i) {
      lo = std::min(lo, points(a, i));
      hi = std::max(hi, points(a, i));
    }
    e[a] = hi - lo;
  }
  const double area = 2 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);
  return std::sqrt(area / static_cast<double>(points.cols()));
}

/// The columns of a point matrix hashed into cubic cells `cell` wide (see the top of this
/// header): ForEachNear visits every point within `cell` of a query, and some further away,
/// which the caller tells apart by their distance.
class PointGrid {
 public:
  /// The columns of `points` in cells `cell` (> 0) wide.
  PointGrid(const Eigen::Matrix3Xd& points, double cell) : cell_(cell) {
    const auto n = static_cast<size_t>(points.cols());
    std::vector<std::uint64_t> keys(n);
    for (size_t j = 0; j < n; ++j) keys[j] = Key(points.col(static_cast<Eigen::Index>(j)), 0, 0, 0);
    // A table of at least twice as many slots as points, a power of two: open addressing with
    // linear probing finds a cell in one or two probes (a std::unordered_map's buckets took a
    // division and a pointer per probe, and a vector per cell).
    size_t slots = 16;
    while (slots < 2 * n) slots *= 2;
    mask_ = slots - 1;
    slot_key_.assign(slots, kEmpty);
    slot_cell_.assign(slots, 0);
    std::vector<int> cell_of(n);
    std::vector<int> count;
    for (size_t j = 0; j < n; ++j) {
      size_t s = Slot(keys[j]);
      while (slot_key_[s] != kEmpty && slot_key_[s] != keys[j]) s = (s + 1) & mask_;
      if (slot_key_[s] == kEmpty) {
        slot_key_[s] = keys[j];
        slot_cell_[s] = static_cast<int>(count.size());
        count.push_back(0);
      }
      cell_of[j] = slot_cell_[s];
      ++count[static_cast<size_t>(cell_of[j])];
    }
    // Each cell's points, in their order in the input.
    start_.assign(count.size() + 1, 0);
    for (size_t c = 0; c < count.size(); ++c) start_[c + 1] = start_[c] + count[c];
    std::vector<int> at(start_.begin(), start_.end() - 1);
    members_.resize(n);
    for (size_t j = 0; j < n; ++j) members_[static_cast<size_t>(at[static_cast<size_t>(cell_of[j])]++)] = static_cast<int>(j);
  }

  /// Calls f(j) for each point j in the 27 cells around `q`, cell by cell, each cell's points in
  /// their order in the input.
  template <class F>
  void ForEachNear(const Eigen::Vector3d& q, F&& f) const {
    // The query's cell once (three divisions, not three per cell around it): each key around it
    // is the same fields offset by -1, 0 or 1, exactly as Key(q, dx, dy, dz) forms them.
    const std::int64_t x = Cell(q.x()), y = Cell(q.y()), z = Cell(q.z());
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const int c = Find((Field(x, dx) << 42) | (Field(y, dy) << 21) | Field(z, dz));
          if (c < 0) continue;
          for (int m = start_[static_cast<size_t>(c)]; m < start_[static_cast<size_t>(c) + 1]; ++m) {
            f(members_[static_cast<size_t>(m)]);
          }
        }
      }
    }
  }

 private:
  // No cell has this key: its 21-bit fields would be all ones in the unused top bit too.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  // A coordinate's cell index; a far coordinate is clamped before the integer conversion (whose
  // overflow would be undefined) and wraps onto some cell, which only adds candidates.
  std::int64_t Cell(double x) const {
    return static_cast<std::int64_t>(std::clamp(std::floor(x / cell_), -1e15, 1e15));
  }
  // One axis's 21-bit field of the key of the cell `d` beside index `i`.
  static std::uint64_t Field(std::int64_t i, int d) {
    return static_cast<std::uint64_t>(i + d + (1 << 20)) & 0x1fffff;
  }
  std::uint64_t Key(const Eigen::Vector3d& q, int dx, int dy, int dz) const {
    return (Field(Cell(q.x()), dx) << 42) | (Field(Cell(q.y()), dy) << 21) | Field(Cell(q.z()), dz);
  }
  size_t Slot(std::uint64_t key) const {
    return static_cast<size_t>((key * 0x9e3779b97f4a7c15ull) >> 20) & mask_;
  }
  // The cell of `key`, or -1.
  int Find(std::uint64_t key) const {
    for (size_t s = Slot(key);; s = (s + 1) & mask_) {
      if (slot_key_[s] == key) return slot_cell_[s];
      if (slot_key_[s] == kEmpty) return -1;
    }
  }

  double cell_;
  size_t mask_ = 0;
  std::vector<std::uint64_t> slot_key_;
  std::vector<int> slot_cell_;
  std::vector<int> start_;    // per cell, its first member; one past the last at the end
  std::vector<int> members_;  // the points, cell by cell
};

}  // namespace fcgrasp::frontend
