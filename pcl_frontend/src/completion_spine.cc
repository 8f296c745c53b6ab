// Completion of a lying elongated object by its spine: a banana, a hammer's handle, a
// screwdriver lying on a table have a cross-section that is symmetric about the vertical plane
// through its top ridge, but no one plane of the whole object is (a banana curves; a hammer's
// head is not its handle's mirror image). The view's footprint on the support, along its main
// axis, is cut into slices; in each, the ridge is where the top band of the seen points peaks
// (Crest), and the spine is a cubic through the slices' ridges, fitted again without the
// slices off it (FitRidge). Each seen point of a slice on the cubic is mirrored about the
// vertical plane through the cubic at its place, across the cubic's direction there; with the
// horizontal mirror too, for the underside. The image is judged as the planes' are
// (KeepMirrorImage, KeepImages: the free space it falls in, its normals against the seen ones
// where it meets them); where the sensor contradicts it, the planes move across the spine to
// where it does not (LateralShift). In `fcgrasp bench singleview` it took the banana from 6 to
// 14 views of 16 with grasps (138 of 140 holding, against 36 of 47) and the hammer from 6 to 10
// (99 of 100); the move across took the banana to 16.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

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
// Fewest points of a slice's top band for its ridge; a slice with fewer has none.
constexpr int kMinRidgePoints = 3;
// Slices farther than this many of the residuals' robust scale from the ridge's cubic are left
// out, and the cubic fitted again without them, kTrimRounds times: a hammer's head, an L-shaped
// slab's arm, a rounded end leave the curve along the rest.
constexpr double kOutlierSigmas = 2.5;
constexpr int kTrimRounds = 4;
// Most the slices' ridges may lie off the cubic (rms), in depth tolerances: the YCB banana's
// are 3-4 mm off at a 2.7 mm tolerance, an L-shaped slab's 6.3 mm (completion_test).
constexpr double kRidgeTolerances = 2.0;
// Fewest slices with a ridge for its cubic.
constexpr int kMinRidgeSlices = 8;
// Standard errors of the ridge's slope in a mirrored normal's error.
constexpr double kNoiseSigmas = 3.0;
// The lateral search (LateralShift): points of the view that score each shift, and how much
// more free space than the least a shift may have and still be plausible (as the planes').
constexpr int kShiftPoints = 600;
constexpr double kPlausibleFree = 0.02;

// Where a slice's top band (w, h) peaks: the vertex of the parabola h(w) fitted to it, or, on
// a flat top (no downward curvature) or a vertex outside the band, the band's middle. Not the
// points' median: a camera beside the object samples the top's near half more densely than its
// far half, and on a bent tube of radius 18 mm the median lay 6 mm towards the camera.
double Crest(const std::vector<Eigen::Vector2d>& band) {
  double lo = band[0](0), hi = lo;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : band) {
    lo = std::min(lo, p(0));
    hi = std::max(hi, p(0));
    centre += p;
  }
  centre /= static_cast<double>(band.size());
  const double width = hi - lo;
  if (!(width > 0)) return lo;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const Eigen::Vector2d& p : band) {
    const double u = (p(0) - centre(0)) / width;  // conditioned
    const Eigen::Vector3d f(1.0, u, u * u);
    ata += f * f.transpose();
    atb += f * (p(1) - centre(1));
  }
  const Eigen::Vector3d c = ata.ldlt().solve(atb);
  const double middle = 0.5 * (lo + hi);
  if (!(c(2) < 0) || !c.allFinite()) return middle;
  const double vertex = centre(0) - width * c(1) / (2.0 * c(2));
  return vertex >= lo && vertex <= hi ? vertex : middle;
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
  std::vector<std::vector<Eigen::Vector2d>> across(static_cast<size_t>(slices));  // (w, h)
  for (size_t i = 0; i < s.size(); ++i) {
    if (h[i] >= top[at(i)] - band) across[at(i)].emplace_back(w[i], h[i]);
  }
  std::vector<double> ridge(static_cast<size_t>(slices), std::nan(""));
  for (int k = 0; k < slices; ++k) {
    if (static_cast<int>(across[k].size()) >= kMinRidgePoints) ridge[k] = Crest(across[k]);
  }
  return ridge;
}

// The ridge as a smooth curve w(s): a cubic fitted by least squares to the slices' ridges,
// with the fit's covariance for the slope's standard error.
struct RidgeCurve {
  double centre = 0.0, half = 1.0;  // s maps to u = (s - centre) / half in [-1, 1]
  Eigen::Vector4d c = Eigen::Vector4d::Zero();
  Eigen::Matrix4d cov = Eigen::Matrix4d::Zero();
  double rms = 0.0;      // the slices' ridges about it
  std::vector<char> on;  // per slice: its ridge lies on the curve (not left out of the fit)
  // w at s, its slope dw/ds and that slope's standard error.
  double At(double s, double* slope, double* slope_error) const {
    const double u = std::clamp((s - centre) / half, -1.0, 1.0);
    const Eigen::Vector4d f(1.0, u, u * u, u * u * u);
    const Eigen::Vector4d df = Eigen::Vector4d(0.0, 1.0, 2 * u, 3 * u * u) / half;
    *slope = c.dot(df);
    *slope_error = std::sqrt(std::max(0.0, df.dot(cov * df)));
    return c.dot(f);
  }
};

// Least squares on `rows` (features, ridge) whose `keep` is set; nullopt when too few.
std::optional<RidgeCurve> FitCubic(const std::vector<std::pair<Eigen::Vector4d, double>>& rows,
                                   const std::vector<char>& keep, RidgeCurve curve) {
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  int count = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    if (!keep[r]) continue;
    ata += rows[r].first * rows[r].first.transpose();
    atb += rows[r].first * rows[r].second;
    ++count;
  }
  if (count < kMinRidgeSlices) return std::nullopt;
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(ata);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  curve.c = ldlt.solve(atb);
  double rss = 0.0;
  for (size_t r = 0; r < rows.size(); ++r) {
    if (keep[r]) rss += std::pow(rows[r].second - rows[r].first.dot(curve.c), 2);
  }
  const double variance = rss / (count - 4);
  curve.rms = std::sqrt(variance);
  curve.cov = variance * ldlt.solve(Eigen::Matrix4d::Identity());
  if (!curve.c.allFinite() || !curve.cov.allFinite()) return std::nullopt;
  return curve;
}

// The cubic through the slices' ridges, fitted again without the slices more than
// kOutlierSigmas of its rms off it (an end's rounded cap, a slice whose top band is a stray
// point's).
std::optional<RidgeCurve> FitRidge(const std::vector<double>& raw, double s0, double slice,
                                   double length) {
  RidgeCurve curve;
  curve.centre = s0 + 0.5 * length;
  curve.half = std::max(0.5 * length, 1e-9);
  std::vector<std::pair<Eigen::Vector4d, double>> rows;
  std::vector<size_t> slice_of;
  for (size_t k = 0; k < raw.size(); ++k) {
    if (!std::isfinite(raw[k])) continue;
    const double u = (s0 + (k + 0.5) * slice - curve.centre) / curve.half;
    rows.emplace_back(Eigen::Vector4d(1.0, u, u * u, u * u * u), raw[k]);
    slice_of.push_back(k);
  }
  std::vector<char> keep(rows.size(), 1);
  std::optional<RidgeCurve> fit = FitCubic(rows, keep, curve);
  for (int round = 0; fit && round < kTrimRounds; ++round) {
    // The residuals' scale from their median (1.4826 MAD), which the slices off the curve do
    // not inflate as they do the rms.
    std::vector<double> residual(rows.size());
    for (size_t r = 0; r < rows.size(); ++r) {
      residual[r] = std::abs(rows[r].second - rows[r].first.dot(fit->c));
    }
    const double scale = 1.4826 * Median(residual);
    for (size_t r = 0; r < rows.size(); ++r) keep[r] = residual[r] <= kOutlierSigmas * scale;
    fit = FitCubic(rows, keep, curve);
  }
  if (!fit) return std::nullopt;
  fit->on.assign(raw.size(), 0);
  for (size_t r = 0; r < rows.size(); ++r) fit->on[slice_of[r]] = keep[r];
  return fit;
}

// How far the spine's planes move across it, from the crests, when the sensor contradicts the
// crests' image (more than kMaxFreeSpace of a subsample's image in seen-empty space): the
// free-space share is computed for shifts of up to `reach` either way, in `step`s, and of the
// shifts within kPlausibleFree of the least, the one nearest the crests is taken. The crests
// place the spine and the free space corrects them where the sensor says they are off: two of
// the YCB banana's views from 55 degrees up were refused at 19-21% and pass at 5%, the spine
// 2.1 and 2.8 mm over. Moving it also where the crests' image passed put the analytic tubes'
// predicted surface further off (0.67 to 1.05 mm, median), so it stays there.
double LateralShift(const ViewToComplete& v, const Eigen::Matrix3Xd& across,
                    const Eigen::VectorXd& offset, const std::vector<char>& on_curve,
                    double reach, double step) {
  std::vector<Eigen::Index> sample;
  const Eigen::Index n = v.points.cols();
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / kShiftPoints);
  for (Eigen::Index i = 0; i < n; i += stride) {
    if (on_curve[static_cast<size_t>(i)]) sample.push_back(i);
  }
  if (sample.empty() || !(step > 0)) return 0.0;
  const int steps = static_cast<int>(std::floor(reach / step));
  std::vector<double> free;
  Eigen::Matrix3Xd image(3, static_cast<Eigen::Index>(sample.size()));
  std::vector<int> kept;
  for (int k = -steps; k <= steps; ++k) {
    const double delta = k * step;
    for (size_t j = 0; j < sample.size(); ++j) {
      const Eigen::Index i = sample[j];
      const Eigen::Vector3d m = across.col(i);
      const double side = m.dot(v.points.col(i)) - offset(i) - delta;
      image.col(static_cast<Eigen::Index>(j)) = v.points.col(i) - 2.0 * side * m;
    }
    const double share = FreeSpaceShare(v, image, &kept, nullptr);
    free.push_back(share == 0 && kept.empty() ? 1.0 : share);  // 1: nothing judged
  }
  // The crests' own image, where the sensor does not contradict it, stays.
  if (free[static_cast<size_t>(steps)] <= kMaxFreeSpace) return 0.0;
  const double least = *std::min_element(free.begin(), free.end());
  double best = 0.0;
  bool found = false;
  for (int k = -steps; k <= steps; ++k) {
    if (free[static_cast<size_t>(k + steps)] > least + kPlausibleFree) continue;
    if (!found || std::abs(k * step) < std::abs(best)) best = k * step;
    found = true;
  }
  return best;
}

// The footprint on the support and its main axis.
struct Footprint {
  Eigen::Vector3d e1, e2;    // the support's horizontal axes
  Eigen::Vector2d mean;      // of the points' coordinates on them
  Eigen::Matrix2Xd centred;  // the points' coordinates about the mean
  Eigen::Vector2d l;         // the coordinates' covariance's eigenvalues, ascending
  Eigen::Vector2d a, b;      // the main axis and the direction across it
};

// The view's footprint on the support and its main axis; nullopt when it has none to follow.
std::optional<Footprint> MainAxis(const ViewToComplete& v) {
  const Eigen::Index n = v.points.cols();
  const Eigen::Vector3d& up = v.support.up;
  Footprint f;
  f.e1 = up.unitOrthogonal();
  f.e2 = up.cross(f.e1);
  Eigen::Matrix2Xd x(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    x.col(i) << f.e1.dot(v.points.col(i)), f.e2.dot(v.points.col(i));
  }
  f.mean = x.rowwise().mean();
  f.centred = x.colwise() - f.mean;
  const Eigen::Matrix2Xd& centred = f.centred;
  const Eigen::Matrix2d cov = centred * centred.transpose() / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  f.l = eig.eigenvalues().cwiseMax(0.0);  // ascending
  if (!(f.l(1) > kMinElongation * kMinElongation * f.l(0))) return std::nullopt;
  f.a = eig.eigenvectors().col(1);
  f.b = eig.eigenvectors().col(0);
  return f;
}

// Each point's place: s along the main axis, w across it (both on the footprint) and h its
// height above the support.
struct AxisCoordinates {
  std::vector<double> s, w, h;
};

AxisCoordinates AlongAxis(const ViewToComplete& v, const Footprint& f) {
  const Eigen::Index n = v.points.cols();
  AxisCoordinates c;
  c.s.resize(static_cast<size_t>(n));
  c.w.resize(static_cast<size_t>(n));
  c.h.resize(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    c.s[i] = f.a.dot(f.centred.col(i));
    c.w[i] = f.b.dot(f.centred.col(i));
    c.h[i] = v.support.Height(v.points.col(i));
  }
  return c;
}

// Point i's plane is across_i . x = offset_i (across_i is horizontal, so its offset on the
// footprint is its offset in space), with its error.
struct SpinePlanes {
  Eigen::Matrix3Xd across;
  Eigen::VectorXd offset, error;
  // q mirrored about point i's plane; a direction (a normal) turns about it without the offset.
  Eigen::Vector3d Reflect(Eigen::Index i, const Eigen::Vector3d& q, bool direction) const {
    const Eigen::Vector3d m = across.col(i);
    const double side = direction ? m.dot(q) : m.dot(q) - offset(i);
    return Eigen::Vector3d(q - 2.0 * side * m);
  }
};

// Each point's plane: vertical, through the ridge at its place along the axis, across the
// ridge's direction there; its error twice the direction's (three standard errors of the
// slope). A point's horizontal image lies above or below it: it takes the same plane.
SpinePlanes PointPlanes(const ViewToComplete& v, const Footprint& f, const std::vector<double>& s,
                        const RidgeCurve& curve) {
  const Eigen::Index n = v.points.cols();
  SpinePlanes planes;
  planes.across.resize(3, n);
  planes.offset.resize(n);
  planes.error.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double slope = 0.0, slope_error = 0.0;
    const double r = curve.At(s[i], &slope, &slope_error);
    planes.error(i) = 2.0 * std::atan(kNoiseSigmas * slope_error);
    const Eigen::Vector2d m = (f.b - slope * f.a).normalized();
    planes.across.col(i) = m(0) * f.e1 + m(1) * f.e2;
    planes.offset(i) = m.dot(f.mean + s[i] * f.a + r * f.b);
  }
  return planes;
}

// Only the slices on the curve are mirrored: the points of the others (a hammer's head) are
// their own images, on the seen surface, which add nothing. Per point: its slice is on it.
std::vector<char> OnCurve(const std::vector<double>& s, double s0, double slice, int slices,
                          const RidgeCurve& curve) {
  std::vector<char> on_curve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    const int k = std::clamp(static_cast<int>((s[i] - s0) / slice), 0, slices - 1);
    on_curve[i] = curve.on[static_cast<size_t>(k)];
  }
  return on_curve;
}

// The view's image about the spine's planes: the points on the curve mirrored, the others as
// they are.
struct MirroredView {
  Eigen::Matrix3Xd points, normals;
};

MirroredView MirrorOnCurve(const ViewToComplete& v, const SpinePlanes& planes,
                           const std::vector<char>& on_curve) {
  const Eigen::Index n = v.points.cols();
  MirroredView mirrored;
  mirrored.points.resize(3, n);
  mirrored.normals.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool on = on_curve[static_cast<size_t>(i)];
    mirrored.points.col(i) = on ? planes.Reflect(i, v.points.col(i), false) : v.points.col(i);
    mirrored.normals.col(i) = on ? planes.Reflect(i, v.normals.col(i), true) : v.normals.col(i);
  }
  return mirrored;
}

// With the horizontal plane: each image alone and one after the other, kept where the sensor
// does not contradict it; each image's points take its mirror's error (the spine's at least
// `spine_error`), the composition's both.
CompletedShape KeepWithHorizontal(const ViewToComplete& v, const MirrorPlane& horizontal,
                                  const SpinePlanes& planes, const std::vector<char>& on_curve,
                                  const MirroredView& mirrored, double spine_error,
                                  CompletedShape out) {
  const Eigen::Index n = v.points.cols();
  const Eigen::Vector3d& d = horizontal.d;
  Eigen::Matrix3Xd images(3, 3 * n), image_normals(3, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d ph = v.points.col(i) - 2.0 * (d.dot(v.points.col(i)) - horizontal.t) * d;
    const Eigen::Vector3d mh = v.normals.col(i) - 2.0 * d.dot(v.normals.col(i)) * d;
    images.col(i) = mirrored.points.col(i);
    image_normals.col(i) = mirrored.normals.col(i);
    images.col(n + i) = ph;
    image_normals.col(n + i) = mh;
    const bool on = on_curve[static_cast<size_t>(i)];
    images.col(2 * n + i) = on ? planes.Reflect(i, ph, false) : v.points.col(i);
    image_normals.col(2 * n + i) = on ? planes.Reflect(i, mh, true) : v.normals.col(i);
  }
  out.normal_error = spine_error + horizontal.error;
  return KeepImages(
      v, images, image_normals,
      [&](int i, int image) {
        const double spine = std::max(spine_error, planes.error(i));
        return image == 0 ? spine : image == 1 ? horizontal.error : spine + horizontal.error;
      },
      std::move(out));
}

}  // namespace

CompletedShape MirrorAboutSpine(const ViewToComplete& v,
                                const std::optional<MirrorPlane>& horizontal) {
  CompletedShape out;
  out.name = "spine symmetry";
  const Eigen::Index n = v.points.cols();
  const std::optional<Footprint> footprint = MainAxis(v);
  if (!footprint) {
    out.failure = "its footprint has no main axis to follow";
    return out;
  }
  const AxisCoordinates c = AlongAxis(v, *footprint);
  const std::vector<double>& s = c.s;
  const double s0 = *std::min_element(s.begin(), s.end());
  const double length = *std::max_element(s.begin(), s.end()) - s0;
  const double height = *std::max_element(c.h.begin(), c.h.end());
  if (!(height < kMaxStanding * length)) {
    out.failure = "it stands taller than half its length";
    return out;
  }
  const double slice = std::max(kSliceSpacings * v.spacing, length / kMaxSlices);
  const int slices = std::max(1, static_cast<int>(std::ceil(length / slice)));
  const std::vector<double> raw = RawRidge(s, c.w, c.h, s0, slice, slices, 4.0 * v.tolerance);
  const std::optional<RidgeCurve> curve = FitRidge(raw, s0, slice, length);
  if (!curve) {
    out.failure = "no ridge found";
    return out;
  }
  // A ridge that jumps (an L-shaped slab's corner, a hammer's head, two parts side by side) is
  // no one smooth spine.
  if (curve->rms > kRidgeTolerances * v.tolerance) {
    out.failure = "its ridge is no smooth curve (" +
                  std::to_string(static_cast<int>(std::lround(1000 * curve->rms))) +
                  " mm rms off a cubic)";
    return out;
  }
  SpinePlanes planes = PointPlanes(v, *footprint, s, *curve);
  const double plane_error =
      Median(std::vector<double>(planes.error.data(), planes.error.data() + n));
  const std::vector<char> on_curve = OnCurve(s, s0, slice, slices, *curve);
  // The crests place the planes; the free space moves them across, at most by the footprint's
  // standard deviation across its axis.
  planes.offset.array() += LateralShift(v, planes.across, planes.offset, on_curve,
                                        std::sqrt(footprint->l(0)), 0.5 * v.spacing);
  const MirroredView mirrored = MirrorOnCurve(v, planes, on_curve);
  CompletedShape alone = KeepMirrorImage(v, mirrored.points, mirrored.normals, plane_error, out);
  alone.point_error.resize(alone.origin.size());
  for (size_t k = 0; k < alone.origin.size(); ++k) {
    alone.point_error[k] = std::max(alone.normal_error, planes.error(alone.origin[k]));
  }
  if (!alone.failure.empty() || !horizontal) return alone;
  if (alone.free_space > kMaxFreeSpace) {
    alone.failure = "its spine image puts " +
                    std::to_string(static_cast<int>(std::lround(100 * alone.free_space))) +
                    "% of its points where the sensor saw empty space";
    return alone;
  }
  return KeepWithHorizontal(v, *horizontal, planes, on_curve, mirrored, alone.normal_error,
                            std::move(out));
}

}  // namespace fcgrasp::frontend::internal
