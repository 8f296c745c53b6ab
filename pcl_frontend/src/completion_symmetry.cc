// Completion by mirror symmetry (Bohg et al., ICRA 2011, "Mind the gap"): most household objects
// standing on a table are symmetric about a plane that contains the up direction. Each such
// plane, by orientation and offset, mirrors the view; the visibility test scores it (a mirrored
// point where the sensor saw empty space counts against the plane), and the plane nearest the
// sensor among the plausible ones, which hides the most of its image behind the seen surface,
// is kept: further planes are just as consistent with what was seen, but invent more.
#include <algorithm>
#include <cmath>
#include <limits>

#include "stages.h"

namespace fcgrasp::frontend::internal {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Points of the view that score each plane (a regular subsample).
constexpr int kScoringPoints = 600;
// Orientations tried: 180 degrees in steps of 5.
constexpr int kOrientations = 36;
// Offsets tried per orientation, at most (at least the spacing apart).
constexpr int kOffsets = 80;
// A plane counts as plausible when its free-space share is within this of the best offset of
// its orientation: the nearest such offset is taken.
constexpr double kPlausible = 0.02;
// Weight of the share of mirrored points that are not hidden behind the seen surface: a plane
// across the view (left-right) mirrors the view onto itself and adds nothing hidden.
constexpr double kVisibleWeight = 0.5;

struct PlaneScore {
  double free = 1.0;    // share of the mirrored points in free space
  double hidden = 0.0;  // share behind the seen surface
};

PlaneScore Score(const ViewToComplete& v, const std::vector<Eigen::Vector3d>& pts,
                 const std::vector<double>& along, const Eigen::Vector3d& d, double t) {
  int free = 0, hidden = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d q = pts[i] - 2.0 * (along[i] - t) * d;
    switch (v.view.Classify(q, v.tolerance)) {
      case SensorView::Seen::kFree:
        ++free;
        break;
      case SensorView::Seen::kHidden:
        ++hidden;
        break;
      default:
        break;
    }
  }
  const double n = static_cast<double>(pts.size());
  return {free / n, hidden / n};
}

}  // namespace

CompletedShape CompleteBySymmetry(const ViewToComplete& v) {
  CompletedShape out;
  out.name = "symmetry";
  const Eigen::Index n = v.points.cols();
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / kScoringPoints);
  std::vector<Eigen::Vector3d> sub;
  for (Eigen::Index i = 0; i < n; i += stride) sub.push_back(v.points.col(i));
  const Eigen::Vector3d centre = v.points.rowwise().mean();
  const Eigen::Vector3d& up = v.support.up;
  // Horizontal axes: e1 along the horizontal viewing direction (any, when looking straight down).
  Eigen::Vector3d look = centre - v.view.sensor();
  look -= up * up.dot(look);
  if (look.norm() < 1e-6) look = up.unitOrthogonal();
  const Eigen::Vector3d e1 = look.normalized();
  const Eigen::Vector3d e2 = up.cross(e1);
  // The seen footprint's size: the furthest an offset can go behind the view.
  double lo1 = std::numeric_limits<double>::infinity(), hi1 = -lo1, lo2 = lo1, hi2 = -lo1;
  for (const Eigen::Vector3d& q : sub) {
    lo1 = std::min(lo1, e1.dot(q));
    hi1 = std::max(hi1, e1.dot(q));
    lo2 = std::min(lo2, e2.dot(q));
    hi2 = std::max(hi2, e2.dot(q));
  }
  const double span = std::max(hi1 - lo1, hi2 - lo2);

  // Per orientation, the offsets t from `t0` in `step`s up to `t1`: the best offset is the middle
  // of the plateau of least free space around its minimum. Seen from above, a plane too far
  // back mirrors points above the object's silhouette, where the sensor saw the table behind
  // it, and a plane too near mirrors them in front of the seen surface: the plateau brackets
  // the true plane. Its cost adds the share of mirrored points that are not hidden: a plane
  // across the view mirrors the view onto itself and adds nothing hidden.
  std::vector<double> along(sub.size());
  struct Choice {
    double cost = std::numeric_limits<double>::infinity();
    Eigen::Vector3d d;
    double t = 0.0;
  };
  auto search = [&](double theta, double t0, double t1, double step, Choice* best) {
    const Eigen::Vector3d d = std::cos(theta) * e1 + std::sin(theta) * e2;
    for (size_t i = 0; i < sub.size(); ++i) along[i] = d.dot(sub[i]);
    std::vector<PlaneScore> scores;
    for (double t = t0; t <= t1; t += step) scores.push_back(Score(v, sub, along, d, t));
    if (scores.empty()) return;
    size_t argmin = 0;
    for (size_t j = 1; j < scores.size(); ++j) {
      if (scores[j].free < scores[argmin].free) argmin = j;
    }
    const double level = scores[argmin].free + kPlausible;
    size_t a = argmin, b = argmin;
    while (a > 0 && scores[a - 1].free <= level) --a;
    while (b + 1 < scores.size() && scores[b + 1].free <= level) ++b;
    const size_t mid = (a + b) / 2;
    const double cost = scores[mid].free + kVisibleWeight * (1.0 - scores[mid].hidden);
    if (cost < best->cost) {
      best->cost = cost;
      best->d = d;
      best->t = t0 + step * static_cast<double>(mid);
    }
  };
  auto range = [&](double theta, double* lo, double* hi) {
    const Eigen::Vector3d d = std::cos(theta) * e1 + std::sin(theta) * e2;
    *lo = std::numeric_limits<double>::infinity();
    *hi = -*lo;
    for (const Eigen::Vector3d& q : sub) {
      *lo = std::min(*lo, d.dot(q));
      *hi = std::max(*hi, d.dot(q));
    }
  };
  // Coarse: every 5 degrees, offsets from the view's front to a footprint behind its back.
  Choice coarse;
  double coarse_theta = 0.0, coarse_step = 0.0;
  for (int k = 0; k < kOrientations; ++k) {
    const double theta = -kPi / 2 + kPi * k / kOrientations;
    double lo, hi;
    range(theta, &lo, &hi);
    const double step = std::max(v.spacing, (hi + span - lo) / kOffsets);
    const double before = coarse.cost;
    search(theta, lo, hi + span, step, &coarse);
    if (coarse.cost < before) {
      coarse_theta = theta;
      coarse_step = step;
    }
  }
  // Fine: 1 degree and an eighth of the coarse step around the coarse choice, each plane through
  // the coarse plane's point nearest the view's centre.
  const Eigen::Vector3d anchor = centre - (coarse.d.dot(centre) - coarse.t) * coarse.d;
  Choice fine;
  for (int k = -4; k <= 4; ++k) {
    const double theta = coarse_theta + k * kPi / 180;
    const double t = (std::cos(theta) * e1 + std::sin(theta) * e2).dot(anchor);
    search(theta, t - 3 * coarse_step, t + 3 * coarse_step, coarse_step / 8, &fine);
  }
  const Choice& chosen = std::isfinite(fine.cost) ? fine : coarse;
  const Eigen::Vector3d best_d = chosen.d;
  const double best_t = chosen.t;

  // The whole view mirrored about the best plane; its points that fall on the seen surface
  // (or in free space) are not new.
  Eigen::Matrix3Xd mirrored(3, n), mirrored_normals(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    mirrored.col(i) = v.points.col(i) - 2.0 * (best_d.dot(v.points.col(i)) - best_t) * best_d;
    mirrored_normals.col(i) = v.normals.col(i) - 2.0 * best_d.dot(v.normals.col(i)) * best_d;
  }
  std::vector<int> kept;
  out.free_space = FreeSpaceShare(v, mirrored, &kept);
  out.points.resize(3, kept.size());
  out.normals.resize(3, kept.size());
  out.origin.resize(kept.size());
  for (size_t k = 0; k < kept.size(); ++k) {
    out.points.col(k) = mirrored.col(kept[k]);
    out.normals.col(k) = mirrored_normals.col(kept[k]);
    out.origin[k] = kept[k];
  }
  out.fit = 1.0;  // a mirror image explains every seen point (itself)
  return out;
}

}  // namespace fcgrasp::frontend::internal
