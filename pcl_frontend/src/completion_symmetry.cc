// Completion by mirror symmetry (Bohg et al., ICRA 2011, "Mind the gap"): most household objects
// standing on a table are symmetric about a plane that contains the up direction. Each such
// plane, by orientation and offset, mirrors the view; the visibility test scores it (a mirrored
// point where the sensor saw empty space counts against the plane), and the plane nearest the
// sensor among the plausible ones, which hides the most of its image behind the seen surface,
// is kept: further planes are just as consistent with what was seen, but invent more.
//
// An object lying on its side (a drill, a hammer, a banana) is rarely symmetric about a vertical
// plane, but is about the horizontal plane halfway up: the lower half, which a camera above
// never sees, is the upper half's mirror image. That plane is searched by offset between the
// support and the view's top, with the same score. In `fcgrasp bench singleview` it took the
// power drill from 1 to 16 views of 16 with grasps, the hammer from 5 to 13, the banana from
// 1 to 9 (CompleteView prefers a vertical plane on a tie). But 129 of the hammer's 130 grasps
// then had a contact that lay, on the true object, within the table clearance: the plane was
// the plateau's middle, above the true one (SearchOffsets), and the image's underside 5 mm
// inside the object.
//
// The horizontal image gives the underside but not the far side, which a grasp needs opposite
// the seen one, and a vertical plane along a lying object often mirrors the near side onto it
// (a hammer's handle, a banana): "two symmetries" is the view mirrored about both planes, each
// alone and one after the other, kept where the sensor does not contradict it. CompleteView
// takes it in place of the horizontal image when that one is best and the vertical image and
// the union both explain the view (the same free-space limit). Allowing a vertical image that
// fails the limit on its own (a hammer's head is not symmetric about its handle's plane: 17-25%
// of that image lies in seen-empty space) took the hammer to 11 views with grasps, but on an
// L-shaped slab (completion_test) it kept wrong hidden parts: 54% of their normals within
// their bounds. With the vertical image required, `fcgrasp bench singleview` gives the hammer
// 6 views with grasps (0 with the horizontal image alone at the plateau's lowest offset), 58
// of its 60 grasps holding.
//
// A lying elongated object that no one plane mirrors (a banana curves; a hammer's head is not
// its handle's image) is mirrored about its spine instead (completion_spine.cc), which
// CompleteView takes in place of any of these images when it explains the view.
//
// A plane is evidence only where the sensor can judge its image. An image outside the depth
// image, or over pixels with no depth, scores "no point in free space" for want of any test:
// in single views of everyday objects 27 of 37 symmetry completions had won so, their images
// 140 to 500 mm from the true surface. A plane whose image is judged at fewer than
// kMinJudged of its points, or that lies behind every seen point by more than kMaxGap of the
// view's footprint (an image detached from the view), is not a candidate.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <unordered_map>
#include <vector>

#include "fcgrasp/frontend/point_grid.h"
#include "parallel_for.h"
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
// Least share of a plane's mirrored points that the depth image judges (free, surface or
// hidden); the rest fall outside it or on pixels without depth.
constexpr double kMinJudged = 0.9;
// Farthest a plane may lie behind the view's deepest point, as a share of its footprint: a
// symmetric object's plane passes through it (a cylinder's axis lies at its silhouette's depth,
// a box's middle within its seen depth), so its image adjoins the view.
constexpr double kMaxGap = 0.25;
// Weight, per radian, of the median disagreement between the mirrored and the seen normals where
// the image meets the seen surface, in a vertical plane's cost; the offset within the plateau is
// the one of least cost. The free space alone left the planes of the singleview bench's oval
// bottles (mustard, bleach) 10 to 20 degrees off, their predicted normals 18-20 degrees off
// (median); with this term, 7-10 degrees, and the box, cylinder and sphere-like objects' grasps
// held at 97.2% against 91.3%. A weight of 0.5 chose worse planes on thin walls (the mug's
// grasps held at 55% against 71%).
constexpr double kAgreementWeight = 0.25;

// Fewest mirrored points on the seen surface that check the image's normals (an image that meets
// it at fewer takes its plane's own error, its plane the nearest offset the free space allows:
// the YCB mustard bottle and bleach bottle seen from their narrow sides, whose images meet the
// seen surface at their silhouettes alone, 7-15 points, were refused; taken so, `fcgrasp bench
// singleview` gave them 16 views of 16 with grasps instead of 14, 312 of 320 holding; that error
// is at most 16 degrees, twice the fine search's span, and no normal checks it), and the
// quantile of their disagreement with the seen normals there taken as the mirrored normals'
// error: the median, as for a primitive's fit (a tilt the mirror gives every point shows at no less than
// half of them). The 90th percentile measured the asymmetric parts instead (a mug's handle
// mirrored onto its body: 59 degrees, every predicted point of the mug scan excluded), and in
// `fcgrasp bench singleview` held 86.7% of the grasps against 86.2% with the median.
constexpr int kMinOverlap = 20;
constexpr double kOverlapQuantile = 0.5;
// The most overlap pairs whose bounds are estimated for that quantile.
constexpr int kMaxOverlapPairs = 500;

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// The seen points in a hash grid of cells the depth tolerance wide: the nearest seen point to a
// mirrored one, on the same side of the surface.
class SeenGrid {
 public:
  explicit SeenGrid(const ViewToComplete& v)
      : v_(v), cell_(std::max(v.tolerance, 1e-12)), grid_(v.points, cell_) {}

  // The nearest seen point within the tolerance of `q` whose normal faces the same side as `n`,
  // or -1. A seen normal facing the other way is the other side of a thin wall, not this
  // surface: it checks nothing.
  int Nearest(const Eigen::Vector3d& q, const Eigen::Vector3d& n) const {
    int nearest = -1;
    double best = cell_ * cell_;
    grid_.ForEachNear(q, [&](int j) {
      if (n.dot(v_.normals.col(j)) <= 0) return;
      const double d2 = (v_.points.col(j) - q).squaredNorm();
      if (d2 <= best) {
        best = d2;
        nearest = j;
      }
    });
    return nearest;
  }

 private:
  const ViewToComplete& v_;
  double cell_;
  PointGrid grid_;
};

// Where the mirror image falls on the seen surface, its normals must be the seen ones: the
// angle between each such mirrored normal and the normal of the nearest seen point within the
// depth tolerance, less what the two seen normals' own bounds allow (EstimateNormalConfidence):
// what is left is the mirror's.
std::vector<double> OverlapAngles(const ViewToComplete& v, const SeenGrid& grid,
                                  const Eigen::Matrix3Xd& mirrored,
                                  const Eigen::Matrix3Xd& mirrored_normals,
                                  const std::vector<int>& overlap) {
  std::vector<double> angles;
  std::vector<std::pair<int, int>> pairs;  // (source, nearest seen point)
  for (int i : overlap) {
    const int nearest = grid.Nearest(mirrored.col(i), mirrored_normals.col(i));
    if (nearest < 0) continue;
    const double cosine =
        std::clamp(mirrored_normals.col(i).dot(v.normals.col(nearest)), -1.0, 1.0);
    angles.push_back(std::acos(cosine));
    pairs.emplace_back(i, nearest);
  }
  // Their median is all that is used: kMaxOverlapPairs of them, evenly spaced in the view's
  // order, give it within a few ranks (the horizontal mirror of the mug scan meets the seen
  // surface at 4,102 points, whose bounds took 100 of the scan's 560 ms).
  if (pairs.size() > static_cast<size_t>(kMaxOverlapPairs)) {
    std::vector<double> some_angles;
    std::vector<std::pair<int, int>> some_pairs;
    const double stride = static_cast<double>(pairs.size()) / kMaxOverlapPairs;
    for (int k = 0; k < kMaxOverlapPairs; ++k) {
      const size_t at = static_cast<size_t>(k * stride);
      some_angles.push_back(angles[at]);
      some_pairs.push_back(pairs[at]);
    }
    angles = std::move(some_angles);
    pairs = std::move(some_pairs);
  }
  std::vector<int> queries;
  std::unordered_map<int, int> row;
  for (const auto& [a, b] : pairs) {
    for (int j : {a, b}) {
      if (row.emplace(j, static_cast<int>(queries.size())).second) queries.push_back(j);
    }
  }
  const NormalConfidence c =
      EstimateNormalConfidence(v.points, v.normals, queries, v.neighbours, v.radius, v.noise,
                               v.threads, v.neighbourhoods, v.view.sensor());
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double allowed = c.error(row[pairs[k].first]) + c.error(row[pairs[k].second]);
    angles[k] = std::max(0.0, angles[k] - allowed);
  }
  return angles;
}

struct PlaneScore {
  double free = 1.0;    // share of the mirrored points in free space
  double hidden = 0.0;  // share behind the seen surface
  double judged = 0.0;  // share the depth image judges at all
};

// The subsample mirrored about the planes d.q = t of one orientation d: a point's image
// q = p - 2 (d.p - t) d moves along d as t grows, so its place in the image's frame and its
// height are each a start plus t times a step, computed once for all the offsets tried.
struct MirrorLine {
  MirrorLine(const ViewToComplete& v, const std::vector<Eigen::Vector3d>& pts,
             const Eigen::Vector3d& d)
      : camera_step(2.0 * v.view.DirectionToCamera(d)), height_step(2.0 * v.support.up.dot(d)) {
    camera.resize(pts.size());
    height.resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d q0 = pts[i] - 2.0 * d.dot(pts[i]) * d;  // the image about d.q = 0
      camera[i] = v.view.ToCamera(q0);
      height[i] = v.support.Height(q0);
    }
  }
  std::vector<Eigen::Vector3d> camera;
  std::vector<double> height;
  Eigen::Vector3d camera_step;
  double height_step;
};

PlaneScore Score(const ViewToComplete& v, const MirrorLine& line, double t) {
  int free = 0, hidden = 0, unknown = 0;
  const size_t n = line.camera.size();
  for (size_t i = 0; i < n; ++i) {
    // Under the table is solid: a point there is judged (and wrong).
    if (v.support.table && line.height[i] + t * line.height_step < -v.tolerance) {
      ++free;
      continue;
    }
    switch (v.view.ClassifyInCamera(line.camera[i] + t * line.camera_step, v.tolerance)) {
      case SensorView::Seen::kFree:
        ++free;
        break;
      case SensorView::Seen::kHidden:
        ++hidden;
        break;
      case SensorView::Seen::kUnknown:
        ++unknown;
        break;
      default:
        break;
    }
  }
  const double count = static_cast<double>(n);
  return {free / count, hidden / count, 1.0 - unknown / count};
}

// The points of the view that score each plane (a regular subsample), their normals, and the
// seen points to compare mirrored normals with.
struct Subsample {
  explicit Subsample(const ViewToComplete& v) : grid(v) {
    const Eigen::Index n = v.points.cols();
    const Eigen::Index stride = std::max<Eigen::Index>(1, n / kScoringPoints);
    for (Eigen::Index i = 0; i < n; i += stride) {
      points.push_back(v.points.col(i));
      normals.push_back(v.normals.col(i));
    }
  }
  std::vector<Eigen::Vector3d> points, normals;
  SeenGrid grid;
};

// The median angle between the subsample's mirrored normals and the seen normals where the
// image meets the seen surface (NaN, unchecked, where it meets it at fewer than kMinOverlap): a
// plane that the free space cannot tell from the true one (a bottle's plane turned by 30
// degrees still hides its image behind the seen surface) turns the normals where its image
// lands on what was seen.
double MedianDisagreement(const Subsample& sub, const ViewToComplete& v, const Eigen::Vector3d& d,
                          double t) {
  // The cosines, whose order is the angles' reversed: the median angle is the acos of the
  // cosine at the mirrored rank, one acos instead of one per point.
  thread_local std::vector<double> cosines;
  cosines.clear();
  for (size_t i = 0; i < sub.points.size(); ++i) {
    const Eigen::Vector3d q = sub.points[i] - 2.0 * (d.dot(sub.points[i]) - t) * d;
    const Eigen::Vector3d n = sub.normals[i] - 2.0 * d.dot(sub.normals[i]) * d;
    const int j = sub.grid.Nearest(q, n);
    if (j >= 0) cosines.push_back(std::clamp(n.dot(v.normals.col(j)), -1.0, 1.0));
  }
  if (static_cast<int>(cosines.size()) < kMinOverlap) return std::nan("");  // unchecked
  // Quantile(angles, 0.5) takes rank k of the angles ascending: rank size - 1 - k of these.
  const size_t k = std::min(cosines.size() - 1, cosines.size() / 2);
  const size_t rank = cosines.size() - 1 - k;
  std::nth_element(cosines.begin(), cosines.begin() + static_cast<long>(rank), cosines.end());
  return std::acos(cosines[rank]);
}

// A plane: unit normal d, offset t (the plane d.q = t), and the cost of the search that chose it.
struct Choice {
  double cost = std::numeric_limits<double>::infinity();
  Eigen::Vector3d d = Eigen::Vector3d::UnitX();
  double t = 0.0;
};

// The planes d.q = t for t from `t0` in `step`s up to min(t1, limit), scored on the subsample:
// the plateau of least free space around its minimum brackets the plane. Seen from above, a plane
// too far back mirrors points above the object's silhouette, where the sensor saw the table behind
// it, and a plane too near mirrors them in front of the seen surface: the plateau brackets the true
// plane. Its cost adds the share of mirrored points that are not hidden: a plane across the view
// mirrors the view onto itself and adds nothing hidden. Offsets past `limit` (detached images) and
// planes whose image the depth image cannot judge break the plateau. Returns the cost at d
// (infinite when nothing is judged), and keeps the cheaper plane in `best`.
double SearchOffsets(const ViewToComplete& v, const Subsample& sample, const Eigen::Vector3d& d,
                     double t0, double t1, double limit, double step, bool by_normals,
                     Choice* best) {
  const MirrorLine line(v, sample.points, d);
  std::vector<double> free;
  std::vector<PlaneScore> scores;
  for (double t = t0; t <= std::min(t1, limit); t += step) {
    scores.push_back(Score(v, line, t));
    free.push_back(scores.back().judged >= kMinJudged ? scores.back().free
                                                      : std::numeric_limits<double>::infinity());
  }
  if (scores.empty()) return std::numeric_limits<double>::infinity();
  const size_t argmin =
      static_cast<size_t>(std::min_element(free.begin(), free.end()) - free.begin());
  if (!std::isfinite(free[argmin])) return std::numeric_limits<double>::infinity();
  const double level = free[argmin] + kPlausible;
  size_t a = argmin, b = argmin;
  while (a > 0 && free[a - 1] <= level) --a;
  while (b + 1 < free.size() && free[b + 1] <= level) ++b;
  // Within the plateau, the offset whose image's normals agree best with the seen ones where it
  // meets them (`by_normals`): the free space brackets the plane, the normals place it (an image
  // shifted by a few mm along a bottle's narrow end turns its normals there by tens of
  // degrees). Otherwise (the horizontal planes) over a table, the plateau's lowest offset: a
  // plane too low puts its image under the table, which counts as free space, while one too
  // high puts it inside the object, hidden like the true one, so the plateau starts at the true
  // plane and its middle lies above it. The middle put the predicted undersides of the drill,
  // the banana and the hammer in `fcgrasp bench singleview` 5 mm inside the true surface
  // (median), where the nearest true normal is 30-40 degrees from the mirrored one. Without a
  // table (--up) nothing bounds the plateau from below, and its middle stays.
  size_t first = a, last = b;
  if (!by_normals) first = last = v.support.table ? a : (a + b) / 2;
  double cost = std::numeric_limits<double>::infinity(), t = t0;
  bool checked = !by_normals;
  for (size_t k = first; k <= last; ++k) {
    const double tk = t0 + step * static_cast<double>(k);
    const double disagreement = by_normals ? MedianDisagreement(sample, v, d, tk) : 0.0;
    checked = checked || std::isfinite(disagreement);
    const double ck = free[k] + kVisibleWeight * (1.0 - scores[k].hidden) +
                      kAgreementWeight * (std::isfinite(disagreement) ? disagreement : kPi);
    if (ck < cost) {
      cost = ck;
      t = tk;
    }
  }
  // An image that meets the seen surface nowhere its normals could be checked (an oval
  // bottle seen from its narrow side hides the whole image behind the seen surface): the
  // plateau's nearest offset, the thinnest object the view allows. The orientation's cost stays
  // its plateau's least: the orientation is judged by its best offset, the image placed at the
  // nearest. (The search counts the overlap on the scoring subsample, KeepImage on the whole
  // view: a plane unchecked here may be checked there, and then takes the larger error.)
  if (!checked) t = t0 + step * static_cast<double>(first);
  if (cost < best->cost) {
    best->cost = cost;
    best->d = d;
    best->t = t;
  }
  return cost;
}

// The whole view mirrored about the plane; its points that fall on the seen surface (or in free
// space) are not new. `plane_error` is what the plane's own uncertainty turns a mirrored normal
// by; the image's disagreement with the seen normals where it meets them raises it.
// The view's image `mirrored` (with its normals) kept as a completion: its points that fall on
// the seen surface (or in free space) are not new. `plane_error` is what the mirror's own
// uncertainty turns a mirrored normal by; the image's disagreement with the seen normals where
// it meets them raises it.
CompletedShape KeepImage(const ViewToComplete& v, const SeenGrid& grid,
                         const Eigen::Matrix3Xd& mirrored, const Eigen::Matrix3Xd& mirrored_normals,
                         double plane_error, CompletedShape out) {
  std::vector<int> kept, overlap;
  out.free_space = FreeSpaceShare(v, mirrored, &kept, &overlap);
  const std::vector<double> disagreement =
      OverlapAngles(v, grid, mirrored, mirrored_normals, overlap);
  const bool checked = static_cast<int>(disagreement.size()) >= kMinOverlap;
  out.normal_error = checked ? std::max(plane_error, Quantile(disagreement, kOverlapQuantile))
                             : plane_error;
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

// The whole view mirrored about the plane (KeepImage).
CompletedShape MirrorAbout(const ViewToComplete& v, const SeenGrid& grid, const Choice& plane,
                           double plane_error, CompletedShape out) {
  const Eigen::Index n = v.points.cols();
  const Eigen::Vector3d& d = plane.d;
  Eigen::Matrix3Xd mirrored(3, n), mirrored_normals(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    mirrored.col(i) = v.points.col(i) - 2.0 * (d.dot(v.points.col(i)) - plane.t) * d;
    mirrored_normals.col(i) = v.normals.col(i) - 2.0 * d.dot(v.normals.col(i)) * d;
  }
  return KeepImage(v, grid, mirrored, mirrored_normals, plane_error, std::move(out));
}

// The vertical planes: orientations every 5 degrees, then every degree around the best. Sets
// `error` to what the plane's uncertainty turns a mirrored normal by.
Choice SearchVerticalPlanes(const ViewToComplete& v, const Subsample& sample, double* error) {
  const std::vector<Eigen::Vector3d>& sub = sample.points;
  const Eigen::Vector3d centre = v.points.rowwise().mean();
  const Eigen::Vector3d& up = v.support.up;
  // Horizontal axes: e1 along the horizontal viewing direction (any, when looking straight down).
  Eigen::Vector3d look = centre - v.view.sensor();
  look -= up * up.dot(look);
  if (look.norm() < 1e-6) look = up.unitOrthogonal();
  const Eigen::Vector3d e1 = look.normalized();
  const Eigen::Vector3d e2 = up.cross(e1);
  const auto direction = [&](double theta) -> Eigen::Vector3d {
    return std::cos(theta) * e1 + std::sin(theta) * e2;
  };
  auto range = [&](const Eigen::Vector3d& d, double* lo, double* hi) {
    *lo = std::numeric_limits<double>::infinity();
    *hi = -*lo;
    for (const Eigen::Vector3d& q : sub) {
      *lo = std::min(*lo, d.dot(q));
      *hi = std::max(*hi, d.dot(q));
    }
  };
  // The seen footprint's size: the furthest an offset can go behind the view.
  double lo1, hi1, lo2, hi2;
  range(e1, &lo1, &hi1);
  range(e2, &lo2, &hi2);
  const double span = std::max(hi1 - lo1, hi2 - lo2);

  // Coarse: every 5 degrees, offsets from the view's front to a footprint behind its back.
  // Each orientation is searched on its own (the threads split them), then the cheapest is
  // taken in the orientations' order, as one loop over them would.
  std::vector<Choice> each(kOrientations);
  std::vector<double> steps(kOrientations);
  ParallelFor(
      kOrientations, v.threads,
      [&](int begin, int end) {
        for (int k = begin; k < end; ++k) {
          const double theta = -kPi / 2 + kPi * k / kOrientations;
          double lo, hi;
          range(direction(theta), &lo, &hi);
          steps[k] = std::max(v.spacing, (hi + span - lo) / kOffsets);
          SearchOffsets(v, sample, direction(theta), lo, hi + span, hi + kMaxGap * span,
                        steps[k], true, &each[k]);
        }
      },
      1);
  Choice coarse;
  double coarse_theta = 0.0, coarse_step = 0.0;
  for (int k = 0; k < kOrientations; ++k) {
    if (each[k].cost < coarse.cost) {
      coarse = each[k];
      coarse_theta = -kPi / 2 + kPi * k / kOrientations;
      coarse_step = steps[k];
    }
  }
  if (!std::isfinite(coarse.cost)) return coarse;
  // Fine: 1 degree and an eighth of the coarse step around the coarse choice, each plane through
  // the coarse plane's point nearest the view's centre. The orientations whose cost stays
  // within kPlausible of the best are the plane's uncertainty: a mirrored normal turns by twice
  // the plane's tilt.
  const Eigen::Vector3d anchor = centre - (coarse.d.dot(centre) - coarse.t) * coarse.d;
  constexpr int kFine = 9;  // -4 .. 4 degrees
  std::vector<Choice> near(kFine);
  std::vector<std::pair<double, double>> tried(kFine);  // (theta, cost)
  ParallelFor(
      kFine, v.threads,
      [&](int begin, int end) {
        for (int k = begin; k < end; ++k) {
          const double theta = coarse_theta + (k - kFine / 2) * kPi / 180;
          double lo, hi;
          range(direction(theta), &lo, &hi);
          const double t = direction(theta).dot(anchor);
          tried[k] = {theta, SearchOffsets(v, sample, direction(theta), t - 3 * coarse_step,
                                           t + 3 * coarse_step, hi + kMaxGap * span,
                                           coarse_step / 8, true, &near[k])};
        }
      },
      1);
  Choice fine;
  for (const Choice& c : near) {
    if (c.cost < fine.cost) fine = c;
  }
  const Choice chosen = std::isfinite(fine.cost) ? fine : coarse;
  const double best_theta = std::atan2(chosen.d.dot(e2), chosen.d.dot(e1));
  double tilt = 0.5 * kPi / 180;  // half the fine step, at least
  for (const auto& [theta, cost] : tried) {
    if (cost <= chosen.cost + kPlausible) tilt = std::max(tilt, std::abs(theta - best_theta));
  }
  *error = 2.0 * tilt;
  return chosen;
}

// The horizontal planes, from the support to the view's top.
Choice SearchHorizontalPlanes(const ViewToComplete& v, const Subsample& sample) {
  const std::vector<Eigen::Vector3d>& sub = sample.points;
  const Eigen::Vector3d& d = v.support.up;
  // Offsets from the support (height 0) to the view's top: a plane above the top mirrors
  // nothing under it.
  double top = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& q : sub) top = std::max(top, v.support.Height(q));
  Choice chosen;
  if (!(top > 2.0 * v.tolerance)) return chosen;  // too flat to mirror
  const double t0 = -v.support.offset;            // height 0 in d.q
  const double step = std::max(v.spacing / 4, top / kOffsets);
  SearchOffsets(v, sample, d, t0, t0 + top, t0 + top, step, false, &chosen);
  return chosen;
}

// The view mirrored about `plane`, or why not (an infinite cost: nothing the sensor judges).
CompletedShape Mirror(const ViewToComplete& v, const Subsample& sample, const Choice& plane,
                      double plane_error, const char* name) {
  CompletedShape out;
  out.name = name;
  if (!std::isfinite(plane.cost)) {
    out.failure = "its mirror images fall where the sensor cannot judge them";
    return out;
  }
  return MirrorAbout(v, sample.grid, plane, plane_error, std::move(out));
}

// The view mirrored about both planes, each alone and one after the other (a half-turn about
// the line where they meet): an object lying on its side, symmetric about its horizontal
// mid-plane and about a vertical plane along it. The horizontal image alone gives the
// underside but never the far side, which a grasp needs opposite the seen one. Each image's
// points take their plane's error; the half-turn's, both.
CompletedShape MirrorAboutBoth(const ViewToComplete& v, const Choice& vertical,
                               const CompletedShape& vertical_image, const Choice& horizontal,
                               const CompletedShape& horizontal_image) {
  CompletedShape out;
  out.name = "two symmetries";
  const Eigen::Index n = v.points.cols();
  const auto reflect = [](const Choice& c, const Eigen::Vector3d& x, double offset) {
    return Eigen::Vector3d(x - 2.0 * (c.d.dot(x) - offset) * c.d);
  };
  Eigen::Matrix3Xd images(3, 3 * n), image_normals(3, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = v.points.col(i), m = v.normals.col(i);
    const Eigen::Vector3d ph = reflect(horizontal, p, horizontal.t);
    const Eigen::Vector3d mh = reflect(horizontal, m, 0.0);
    images.col(i) = reflect(vertical, p, vertical.t);
    image_normals.col(i) = reflect(vertical, m, 0.0);
    images.col(n + i) = ph;
    image_normals.col(n + i) = mh;
    images.col(2 * n + i) = reflect(vertical, ph, vertical.t);
    image_normals.col(2 * n + i) = reflect(vertical, mh, 0.0);
  }
  const double errors[3] = {vertical_image.normal_error, horizontal_image.normal_error,
                            vertical_image.normal_error + horizontal_image.normal_error};
  out.normal_error = errors[2];
  return KeepImages(v, images, image_normals, [&](int, int image) { return errors[image]; },
                    std::move(out));
}

}  // namespace

std::vector<CompletedShape> CompleteByMirrors(const ViewToComplete& v) {
  const Subsample sample(v);
  double vertical_error = 0.0;
  const Choice vertical = SearchVerticalPlanes(v, sample, &vertical_error);
  // The horizontal plane is the support's own orientation: a mirrored normal turns only by the
  // support's error, taken as the vertical search's finest step.
  const Choice horizontal = SearchHorizontalPlanes(v, sample);
  std::vector<CompletedShape> out;
  out.push_back(Mirror(v, sample, vertical, vertical_error, "symmetry"));
  out.push_back(Mirror(v, sample, horizontal, kPi / 180, "horizontal symmetry"));
  if (out[0].failure.empty() && out[1].failure.empty()) {
    out.push_back(MirrorAboutBoth(v, vertical, out[0], horizontal, out[1]));
  }
  // The spine's image, with the horizontal one where the sensor does not contradict that (its
  // free space is measured before its normals are checked where it meets the seen surface:
  // seen from high above, a lying object's horizontal image meets it at its silhouette alone,
  // too few points to check, and then takes its plane's own error, the support's).
  std::optional<MirrorPlane> lying;
  if (out[1].free_space <= kMaxFreeSpace) {
    lying = MirrorPlane{horizontal.d, horizontal.t,
                        out[1].failure.empty() ? out[1].normal_error : kPi / 180};
  }
  out.push_back(MirrorAboutSpine(v, lying));
  return out;
}

CompletedShape KeepImages(const ViewToComplete& v, const Eigen::Matrix3Xd& images,
                          const Eigen::Matrix3Xd& image_normals,
                          const std::function<double(int, int)>& error, CompletedShape out) {
  const Eigen::Index n = images.cols() / 3;
  std::vector<int> kept;
  out.free_space = FreeSpaceShare(v, images, &kept, nullptr);
  out.points.resize(3, static_cast<Eigen::Index>(kept.size()));
  out.normals.resize(3, static_cast<Eigen::Index>(kept.size()));
  out.origin.resize(kept.size());
  out.point_error.resize(kept.size());
  for (size_t k = 0; k < kept.size(); ++k) {
    out.points.col(static_cast<Eigen::Index>(k)) = images.col(kept[k]);
    out.normals.col(static_cast<Eigen::Index>(k)) = image_normals.col(kept[k]);
    out.origin[k] = static_cast<int>(kept[k] % n);
    out.point_error[k] = error(out.origin[k], static_cast<int>(kept[k] / n));
  }
  out.fit = 1.0;  // the images explain every seen point (themselves)
  return out;
}

CompletedShape KeepMirrorImage(const ViewToComplete& v, const Eigen::Matrix3Xd& mirrored,
                               const Eigen::Matrix3Xd& mirrored_normals, double plane_error,
                               CompletedShape out) {
  const SeenGrid grid(v);
  return KeepImage(v, grid, mirrored, mirrored_normals, plane_error, std::move(out));
}

}  // namespace fcgrasp::frontend::internal
