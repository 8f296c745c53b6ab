// Completion of a lying elongated object by its spine: a banana, a hammer's handle, a
// screwdriver lying on a table have a cross-section that is symmetric about the vertical plane
// through its top ridge, but no one plane of the whole object is (a banana curves; a hammer's
// head is not its handle's mirror image). The view's footprint on the support, along its main
// axis, is cut into slices; in each, the ridge is where the seen points are highest (the median
// across the axis of those within two depth tolerances of the slice's top, which a camera
// above sees on both sides of the ridge), smoothed along the axis. Each seen point is mirrored
// about the vertical plane through the ridge at its slice, across the ridge's direction there.
// The image is judged as the planes' are (KeepMirrorImage: the free space it falls in, its
// normals against the seen ones where it meets them).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "stages.h"

namespace fcgrasp::frontend::internal {

namespace {

// The footprint's length over its width (square root of the 2D covariance's eigenvalues' ratio)
// below which the object has no main axis to follow.
constexpr double kMinElongation = 2.0;
// A lying object's height is below this share of its footprint's length; a taller one stands,
// and its planes' images (a bottle's vertical symmetry) are what its shape gives.
constexpr double kMaxStanding = 0.5;
// Slices along the main axis: at most this many, and no thinner than kSliceSpacings spacings.
constexpr int kMaxSlices = 80;
constexpr double kSliceSpacings = 3.0;
// Fewest points of a slice's top band for its ridge; other slices take their neighbours'.
constexpr int kMinRidgePoints = 3;
// Slices either side over which the ridge is averaged.
constexpr int kSmoothing = 2;

double MedianOf(std::vector<double>* v) {
  const size_t k = v->size() / 2;
  std::nth_element(v->begin(), v->begin() + static_cast<long>(k), v->end());
  return (*v)[k];
}

// The ridge per slice: NaN where the slice has too few points at its top.
std::vector<double> RawRidge(const std::vector<double>& s, const std::vector<double>& w,
                             const std::vector<double>& h, double s0, double slice, int slices,
                             double band) {
  std::vector<double> top(static_cast<size_t>(slices), -std::numeric_limits<double>::infinity());
  const auto at = [&](size_t i) {
    return std::clamp(static_cast<int>((s[i] - s0) / slice), 0, slices - 1);
  };
  for (size_t i = 0; i < s.size(); ++i) top[at(i)] = std::max(top[at(i)], h[i]);
  std::vector<std::vector<double>> across(static_cast<size_t>(slices));
  for (size_t i = 0; i < s.size(); ++i) {
    if (h[i] >= top[at(i)] - band) across[at(i)].push_back(w[i]);
  }
  std::vector<double> ridge(static_cast<size_t>(slices), std::nan(""));
  for (int k = 0; k < slices; ++k) {
    if (static_cast<int>(across[k].size()) >= kMinRidgePoints) ridge[k] = MedianOf(&across[k]);
  }
  return ridge;
}

// Slices without a ridge take the nearest slice's that has one; then a moving average.
std::vector<double> SmoothRidge(std::vector<double> ridge) {
  const int n = static_cast<int>(ridge.size());
  std::vector<double> filled = ridge;
  for (int k = 0; k < n; ++k) {
    if (std::isfinite(ridge[k])) continue;
    for (int d = 1; d < n; ++d) {
      if (k - d >= 0 && std::isfinite(ridge[k - d])) {
        filled[k] = ridge[k - d];
        break;
      }
      if (k + d < n && std::isfinite(ridge[k + d])) {
        filled[k] = ridge[k + d];
        break;
      }
    }
  }
  std::vector<double> smooth(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    double sum = 0.0;
    int count = 0;
    for (int d = -kSmoothing; d <= kSmoothing; ++d) {
      if (k + d < 0 || k + d >= n) continue;
      sum += filled[k + d];
      ++count;
    }
    smooth[k] = sum / count;
  }
  return smooth;
}

}  // namespace

CompletedShape MirrorAboutSpine(const ViewToComplete& v,
                                const std::optional<MirrorPlane>& horizontal) {
  CompletedShape out;
  out.name = "spine symmetry";
  const Eigen::Index n = v.points.cols();
  const Eigen::Vector3d& up = v.support.up;
  const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  // The footprint on the support and its main axis.
  Eigen::Matrix2Xd x(2, n);
  for (Eigen::Index i = 0; i < n; ++i) x.col(i) << e1.dot(v.points.col(i)), e2.dot(v.points.col(i));
  const Eigen::Vector2d mean = x.rowwise().mean();
  const Eigen::Matrix2Xd centred = x.colwise() - mean;
  const Eigen::Matrix2d cov = centred * centred.transpose() / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d l = eig.eigenvalues().cwiseMax(0.0);  // ascending
  if (!(l(1) > kMinElongation * kMinElongation * l(0))) {
    out.failure = "its footprint has no main axis to follow";
    return out;
  }
  const Eigen::Vector2d a = eig.eigenvectors().col(1), b = eig.eigenvectors().col(0);
  std::vector<double> s(static_cast<size_t>(n)), w(static_cast<size_t>(n)), h(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    s[i] = a.dot(centred.col(i));
    w[i] = b.dot(centred.col(i));
    h[i] = v.support.Height(v.points.col(i));
  }
  const double s0 = *std::min_element(s.begin(), s.end());
  const double length = *std::max_element(s.begin(), s.end()) - s0;
  const double height = *std::max_element(h.begin(), h.end());
  if (!(height < kMaxStanding * length)) {
    out.failure = "it stands taller than half its length";
    return out;
  }
  const double slice = std::max(kSliceSpacings * v.spacing, length / kMaxSlices);
  const int slices = std::max(1, static_cast<int>(std::ceil(length / slice)));
  const std::vector<double> raw = RawRidge(s, w, h, s0, slice, slices, 2.0 * v.tolerance);
  const std::vector<double> ridge = SmoothRidge(raw);
  // The ridge's uncertainty turns a mirrored normal by twice the error of its direction: the
  // median deviation of the slices' own ridges from the smoothed one, over the smoothing span.
  std::vector<double> deviation;
  for (int k = 0; k < slices; ++k) {
    if (std::isfinite(raw[k])) deviation.push_back(std::abs(raw[k] - ridge[k]));
  }
  if (deviation.empty()) {
    out.failure = "no ridge found";
    return out;
  }
  const double plane_error =
      2.0 * std::atan(MedianOf(&deviation) / ((2 * kSmoothing + 1) * slice));
  // Each point's plane: vertical, through the ridge at its place along the axis (linear
  // between the slices' centres), across the ridge's direction there. A point's horizontal
  // image lies above or below it, in the same slice: it takes the same plane.
  Eigen::Matrix3Xd across(3, n);
  Eigen::VectorXd offset(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double f = std::clamp((s[i] - s0) / slice - 0.5, 0.0, slices - 1.0);
    const int k = std::min(static_cast<int>(f), slices - 1);
    const int k1 = std::min(k + 1, slices - 1);
    const double r = ridge[k] + (f - k) * (ridge[k1] - ridge[k]);
    const int lo = std::max(0, k - 1), hi = std::min(slices - 1, k + 1);
    const double slope = hi > lo ? (ridge[hi] - ridge[lo]) / ((hi - lo) * slice) : 0.0;
    const Eigen::Vector2d m = (b - slope * a).normalized();
    across.col(i) = m(0) * e1 + m(1) * e2;
    offset(i) = m.dot(mean + s[i] * a + r * b);
  }
  // Point i's plane is across_i . x = offset_i (across_i is horizontal, so its offset on the
  // footprint is its offset in space); a direction (a normal) turns about it without the offset.
  const auto reflect = [&](Eigen::Index i, const Eigen::Vector3d& q, bool direction) {
    const Eigen::Vector3d m = across.col(i);
    const double side = direction ? m.dot(q) : m.dot(q) - offset(i);
    return Eigen::Vector3d(q - 2.0 * side * m);
  };
  Eigen::Matrix3Xd mirrored(3, n), mirrored_normals(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    mirrored.col(i) = reflect(i, v.points.col(i), false);
    mirrored_normals.col(i) = reflect(i, v.normals.col(i), true);
  }
  CompletedShape alone = KeepMirrorImage(v, mirrored, mirrored_normals, plane_error, out);
  if (!alone.failure.empty() || !horizontal) return alone;
  if (alone.free_space > kMaxFreeSpace) {
    alone.failure = "its spine image puts " + std::to_string(static_cast<int>(std::lround(100 * alone.free_space))) +
                    "% of its points where the sensor saw empty space";
    return alone;
  }
  // With the horizontal plane: each image alone and one after the other, kept where the sensor
  // does not contradict it; each image's points take its mirror's error, the composition's both.
  const Eigen::Vector3d& d = horizontal->d;
  Eigen::Matrix3Xd images(3, 3 * n), image_normals(3, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d ph = v.points.col(i) - 2.0 * (d.dot(v.points.col(i)) - horizontal->t) * d;
    const Eigen::Vector3d mh = v.normals.col(i) - 2.0 * d.dot(v.normals.col(i)) * d;
    images.col(i) = mirrored.col(i);
    image_normals.col(i) = mirrored_normals.col(i);
    images.col(n + i) = ph;
    image_normals.col(n + i) = mh;
    images.col(2 * n + i) = reflect(i, ph, false);
    image_normals.col(2 * n + i) = reflect(i, mh, true);
  }
  std::vector<int> kept;
  out.free_space = FreeSpaceShare(v, images, &kept, nullptr);
  const double errors[3] = {alone.normal_error, horizontal->error,
                            alone.normal_error + horizontal->error};
  out.normal_error = errors[2];
  out.points.resize(3, static_cast<Eigen::Index>(kept.size()));
  out.normals.resize(3, static_cast<Eigen::Index>(kept.size()));
  out.origin.resize(kept.size());
  out.point_error.resize(kept.size());
  for (size_t k = 0; k < kept.size(); ++k) {
    out.points.col(static_cast<Eigen::Index>(k)) = images.col(kept[k]);
    out.normals.col(static_cast<Eigen::Index>(k)) = image_normals.col(kept[k]);
    out.origin[k] = static_cast<int>(kept[k] % n);
    out.point_error[k] = errors[kept[k] / n];
  }
  out.fit = 1.0;
  return out;
}

}  // namespace fcgrasp::frontend::internal
