#include "pixel_neighbours.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace fcgrasp::frontend::internal {
namespace {

// How far (pixels) the fitted pinhole may place a sampled point from its own pixel.
constexpr double kPixelSlack = 0.5;
// The widest window searched, as a half-width in pixels (49 x 49 pixels).
constexpr int kMaxHalfWindow = 24;
// Most pixels sampled for the pinhole's fit.
constexpr int kFitSample = 4000;

// A squared distance and a member in one integer that sorts as the pair (distance, member): a
// non-negative float's bits order as its value. Sorting these took half the time of the pairs.
std::uint64_t Key(float d2, int j) {
  std::uint32_t bits;
  std::memcpy(&bits, &d2, sizeof bits);
  return (static_cast<std::uint64_t>(bits) << 32) | static_cast<std::uint32_t>(j);
}
float Distance(std::uint64_t key) {
  const auto bits = static_cast<std::uint32_t>(key >> 32);
  float d2;
  std::memcpy(&d2, &bits, sizeof d2);
  return d2;
}
int Member(std::uint64_t key) { return static_cast<int>(key & 0xffffffffu); }

// Least squares of y = a x + b; false when x does not vary.
bool FitLine(const std::vector<double>& x, const std::vector<double>& y, double* a, double* b) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double det = n * sxx - sx * sx;
  if (!(det > 1e-12 * n * n)) return false;
  *a = (n * sxy - sx * sy) / det;
  *b = (sy - *a * sx) / n;
  return std::isfinite(*a) && std::isfinite(*b);
}

}  // namespace

std::optional<PixelNeighbours> PixelNeighbours::Make(const Eigen::Matrix3Xd& p, int width,
                                                     int height, const std::vector<int>& members) {
  if (width <= 0 || height <= 1 || p.cols() != static_cast<Eigen::Index>(width) * height ||
      members.empty()) {
    return std::nullopt;
  }
  // The pinhole, from a sample of the pixels that hold a point in front of the origin.
  std::vector<int> finite;
  const int stride = std::max<int>(1, static_cast<int>(p.cols() / (4 * kFitSample)));
  for (Eigen::Index i = 0; i < p.cols(); i += stride) {
    if (p.col(i).allFinite() && p(2, i) > 0) finite.push_back(static_cast<int>(i));
  }
  if (finite.size() < 16) return std::nullopt;
  const size_t step = std::max<size_t>(1, finite.size() / kFitSample);
  std::vector<double> xz, u, yz, v;
  for (size_t k = 0; k < finite.size(); k += step) {
    const int i = finite[k];
    xz.push_back(p(0, i) / p(2, i));
    yz.push_back(p(1, i) / p(2, i));
    u.push_back(i % width);
    v.push_back(i / width);
  }
  PixelNeighbours out;
  out.slack_ = 1e-3;  // at least: the bound's own rounding
  double cx = 0, cy = 0;
  if (!FitLine(xz, u, &out.fx_, &cx) || !FitLine(yz, v, &out.fy_, &cy)) return std::nullopt;
  if (!(out.fx_ > 0 && out.fy_ > 0)) return std::nullopt;
  for (size_t k = 0; k < u.size(); ++k) {
    if (std::abs(out.fx_ * xz[k] + cx - u[k]) > kPixelSlack ||
        std::abs(out.fy_ * yz[k] + cy - v[k]) > kPixelSlack) {
      return std::nullopt;
    }
  }
  out.width_ = width;
  out.height_ = height;
  out.member_at_.assign(p.cols(), -1);
  out.pixel_.resize(members.size());
  out.points_.resize(members.size());
  for (size_t m = 0; m < members.size(); ++m) {
    const int i = members[m];
    // Every member is checked, not only the sample: one behind the camera, or off its pixel,
    // would break the bound.
    if (!(p(2, i) > 0)) return std::nullopt;
    const double off = std::max(std::abs(out.fx_ * p(0, i) / p(2, i) + cx - i % width),
                                std::abs(out.fy_ * p(1, i) / p(2, i) + cy - i / width));
    if (!(off <= kPixelSlack)) return std::nullopt;
    out.slack_ = std::max(out.slack_, off);
    if (m > 0 && i <= members[m - 1]) out.members_in_pixel_order_ = false;
    out.member_at_[static_cast<size_t>(i)] = static_cast<int>(m);
    out.pixel_[m] = i;
    out.points_[m] = p.col(i).cast<float>();
  }
  return out;
}

double PixelNeighbours::Reach(int m, double r) const {
  const Eigen::Vector3d q = points_[static_cast<size_t>(m)].cast<double>();
  if (!(q.z() - r > 0)) return -1.0;
  const double scale = r / (q.z() * (q.z() - r));
  const double du = fx_ * scale * std::hypot(q.x(), q.z());
  const double dv = fy_ * scale * std::hypot(q.y(), q.z());
  // Both pixels lie within slack_ of their projections (a driver's cloud: 1e-4 pixels).
  return std::max(du, dv) + 2 * slack_;
}

void PixelNeighbours::Gather(int m, int w, std::vector<std::uint64_t>* found) const {
  found->clear();
  const int pixel = pixel_[static_cast<size_t>(m)];
  const int u0 = pixel % width_, v0 = pixel / width_;
  const Eigen::Vector3f& q = points_[static_cast<size_t>(m)];
  for (int v = std::max(0, v0 - w); v <= std::min(height_ - 1, v0 + w); ++v) {
    const int* row = member_at_.data() + static_cast<size_t>(v) * width_;
    for (int u = std::max(0, u0 - w); u <= std::min(width_ - 1, u0 + w); ++u) {
      const int j = row[u];
      if (j < 0) continue;
      const Eigen::Vector3f& o = points_[static_cast<size_t>(j)];
      // PCL's (FLANN's) squared distance, in the same order.
      const float dx = q.x() - o.x(), dy = q.y() - o.y(), dz = q.z() - o.z();
      found->push_back(Key(dx * dx + dy * dy + dz * dz, j));
    }
  }
}

void SortByMember(std::vector<int>* out, std::vector<float>* d2) {
  thread_local std::vector<std::pair<int, float>> pairs;
  pairs.clear();
  for (size_t c = 0; c < out->size(); ++c) pairs.emplace_back((*out)[c], (*d2)[c]);
  std::sort(pairs.begin(), pairs.end());
  for (size_t c = 0; c < pairs.size(); ++c) {
    (*out)[c] = pairs[c].first;
    (*d2)[c] = pairs[c].second;
  }
}

bool PixelNeighbours::Nearest(int m, int k, std::vector<int>* out, std::vector<float>* d2) const {
  if (k <= 0) return false;
  thread_local std::vector<std::uint64_t> found, keys;
  // The window starts as wide as this thread's last one: neighbouring points need about the
  // same, and a window too narrow costs a second gathering.
  thread_local int last = 0;
  int w = std::max({2, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(k)))) / 2 + 1,
                    last});
  double reach = 0;
  std::uint64_t kth = 0;
  while (true) {
    Gather(m, w, &found);
    if (static_cast<int>(found.size()) >= k) {
      // The k-th key (linear, on a copy: `found` keeps the members' order).
      keys = found;
      std::nth_element(keys.begin(), keys.begin() + (k - 1), keys.end());
      kth = keys[static_cast<size_t>(k - 1)];
      // The k-th distance, a little over, for the single precision.
      const double r = std::sqrt(static_cast<double>(Distance(kth))) * (1 + 1e-5) + 1e-12;
      reach = Reach(m, r);
      // Negative: the ball reaches the camera's plane; past the widest window (or not a number):
      // the grid cannot say.
      if (!(reach >= 0 && reach <= kMaxHalfWindow)) return false;
      if (reach <= w) break;
      w = static_cast<int>(std::ceil(reach));  // a wider window: its k-th can only be nearer
    } else {
      if (w >= kMaxHalfWindow) return false;
      w = std::min(kMaxHalfWindow, 2 * w);
    }
  }
  last = static_cast<int>(std::ceil(reach));
  // The keys up to the k-th are the k nearest (a key holds its member, so no two are equal).
  out->clear();
  d2->clear();
  for (const std::uint64_t f : found) {
    if (f > kth) continue;
    out->push_back(Member(f));
    d2->push_back(Distance(f));
  }
  InMemberOrder(out, d2);
  return true;
}

bool PixelNeighbours::Within(int m, double radius, std::vector<int>* out,
                             std::vector<float>* d2) const {
  const double reach = Reach(m, radius * (1 + 1e-5));
  if (!(reach >= 0 && reach <= kMaxHalfWindow)) return false;
  thread_local std::vector<std::uint64_t> found;
  Gather(m, static_cast<int>(std::ceil(reach)), &found);
  const float r2 = static_cast<float>(radius * radius);
  out->clear();
  d2->clear();
  for (const std::uint64_t f : found) {
    if (Distance(f) > r2) continue;
    out->push_back(Member(f));
    d2->push_back(Distance(f));
  }
  InMemberOrder(out, d2);
  return true;
}

void PixelNeighbours::InMemberOrder(std::vector<int>* out, std::vector<float>* d2) const {
  // A window's members come row by row, in their pixels' order: the members' own order when
  // they were given in pixel order, as the pipeline gives them.
  if (members_in_pixel_order_) return;
  SortByMember(out, d2);
}

}  // namespace fcgrasp::frontend::internal
