// Completion by shape primitives (Miller et al., ICRA 2003): a cylinder, a sphere and a box
// fitted to the view with PCL's sample consensus models, each with the unseen part of its surface
// sampled at the scan's spacing. The box is built from planes: its sides from the largest
// vertical plane (SACMODEL_PARALLEL_PLANE about the up direction), its extent from the seen
// points, its bottom on the table.
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/sample_consensus/sac_model_cylinder.h>
#include <pcl/sample_consensus/sac_model_parallel_plane.h>
#include <pcl/sample_consensus/sac_model_sphere.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "pcl_cloud.h"
#include "ransac_fit.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Points of the view the models are fitted to (a regular subsample).
constexpr int kFitPoints = 1000;
// Most points a primitive's surface is sampled with: a coarser grid beyond.
constexpr double kMaxSamples = 200000;
// A cylinder's axis within this of the up direction stands on the table.
constexpr double kUprightCos = 0.906;  // cos 25 deg

// Subsample of the view's columns that the models are fitted to.
std::vector<int> FitSubset(const ViewToComplete& v) {
  const Eigen::Index n = v.points.cols();
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / kFitPoints);
  std::vector<int> sub;
  for (Eigen::Index i = 0; i < n; i += stride) sub.push_back(static_cast<int>(i));
  return sub;
}

pcl::PointCloud<pcl::Normal>::Ptr ToNormals(const Eigen::Matrix3Xd& nrm,
                                             const std::vector<int>& idx) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  cloud->resize(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3f f = nrm.col(idx[k]).cast<float>();
    (*cloud)[k] = pcl::Normal(f.x(), f.y(), f.z());
  }
  return cloud;
}

// The error bound of the primitive's own normals: the median angle between the seen normals of
// the points the shape explains and the shape's normals there. A primitive's normals are exact
// on its surface, so what errs is its fit: a tilt delta of the fitted surface. Each seen normal
// errs by e around the truth, symmetric about it, and |delta + e| >= |delta| whenever e . delta
// >= 0, which has probability 1/2: the median of the angles is at least the tilt. The seen
// normals' own errors (and their bias at edges, which points towards the neighbouring face)
// only make it larger. The 90th percentile, taken before, measured the seen normals' error at
// the box's edges instead (31-43 degrees on every box, whose predicted points were then all
// excluded; their true error was 1-4 degrees).
double NormalBound(std::vector<double> angles) {
  if (angles.empty()) return 0.0;
  const size_t k = angles.size() / 2;
  std::nth_element(angles.begin(), angles.begin() + static_cast<long>(k), angles.end());
  return angles[k];
}

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The unseen part of sampled surface points: those that neither fall on the seen surface nor
// lie where the sensor saw empty space (whose share is the shape's free space), and nothing
// under the table. `edge` is each sample's distance to the nearest edge of the shape (a box's,
// a cylinder's rims), or empty: a sample within the depth tolerance of an edge may lie on
// either face of it, since the fitted faces are placed no better than that, and its normal is
// then either face's. It takes the angle between them as its bound (kEdgeBound: a right angle,
// past any friction cone), so that it is no contact: in `fcgrasp bench singleview` most of the
// cracker box's failing grasps had a predicted contact 0.1-1.2 mm from its true surface with a
// true normal 78-88 degrees off (the nearest true face the other one of an edge), each planned
// with a bound of 2-15 degrees.
constexpr double kEdgeBound = kPi / 2;

// Measured and not taken: judging and keeping only the samples turned away from the sensor
// (a convex primitive's side turned to it is what the view saw; judged, that side tests the
// faces' flatness: a YCB cracker box's big face bows by -4.5 to +5.2 mm, and the box put 13% and
// 32% of its points "in empty space" at azimuths 100 and 280, most on its seen sides). It made
// the box 1% and 4%, and `fcgrasp bench singleview` took the box on 13 of the cracker box's 16
// views instead of 5, but a sphere on 15 of the apple's instead of symmetry, whose predicted
// normals were then within their bound at 41% of the points instead of 96%; `fcgrasp bench
// hand` gave a hand grasp on 50 single views over seeds 1-3 instead of 53.
void KeepUnseen(const ViewToComplete& v, const Eigen::Matrix3Xd& samples,
                const Eigen::Matrix3Xd& normals, const std::vector<double>& edge,
                CompletedShape* shape) {
  std::vector<int> kept;
  shape->free_space = FreeSpaceShare(v, samples, &kept);
  shape->points.resize(3, kept.size());
  shape->normals.resize(3, kept.size());
  shape->point_error.clear();
  if (!edge.empty()) shape->point_error.resize(kept.size());
  for (size_t k = 0; k < kept.size(); ++k) {
    shape->points.col(k) = samples.col(kept[k]);
    shape->normals.col(k) = normals.col(kept[k]);
    if (!edge.empty()) {
      shape->point_error[k] =
          edge[static_cast<size_t>(kept[k])] <= v.tolerance ? kEdgeBound : shape->normal_error;
    }
  }
  shape->origin.assign(kept.size(), -1);
}

CompletedShape FitCylinder(const ViewToComplete& v, const std::vector<int>& sub, double extent) {
  CompletedShape out;
  out.name = "cylinder";
  auto model = pcl::make_shared<pcl::SampleConsensusModelCylinder<pcl::PointXYZ, pcl::Normal>>(
      ToCloud(v.points, sub));
  model->setInputNormals(ToNormals(v.normals, sub));
  model->setNormalDistanceWeight(0.1);
  model->setRadiusLimits(2.0 * v.spacing, extent);
  const std::optional<RansacFit> fit = FitModel(model, v.tolerance, 400);
  if (!fit || fit->coefficients.size() != 7 || fit->inliers.size() < 10) {
    out.failure = "no cylinder found";
    return out;
  }
  const Eigen::VectorXf& c = fit->coefficients;
  const Eigen::Vector3d p0(c[0], c[1], c[2]);
  Eigen::Vector3d axis(c[3], c[4], c[5]);
  const double r = c[6];
  if (!(axis.norm() > 0) || !(r > 0) || !p0.allFinite()) {
    out.failure = "no cylinder found";
    return out;
  }
  axis.normalize();
  // Stand it on the table (axis up), or keep the seen extent along the axis.
  const bool upright = v.support.table && std::abs(axis.dot(v.support.up)) > kUprightCos;
  if (upright && axis.dot(v.support.up) < 0) axis = -axis;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::vector<double> angles;
  int explained = 0;
  for (int i : sub) {
    const Eigen::Vector3d q = v.points.col(i) - p0;
    const double s = axis.dot(q);
    const Eigen::Vector3d radial = q - s * axis;
    if (std::abs(radial.norm() - r) > v.tolerance) continue;
    ++explained;
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    angles.push_back(Angle(v.normals.col(i), radial.normalized()));
  }
  out.fit = static_cast<double>(explained) / static_cast<double>(sub.size());
  if (upright) lo = -v.support.Height(p0) / v.support.up.dot(axis);
  if (!(hi - lo > 2.0 * v.spacing)) {
    out.failure = "the cylinder has no length";
    return out;
  }
  out.normal_error = NormalBound(std::move(angles));
  const Eigen::Vector3d x = axis.unitOrthogonal(), y = axis.cross(x);
  double h = v.spacing;
  const double area = 2 * kPi * r * (hi - lo) + 2 * kPi * r * r;
  if (area / (h * h) > kMaxSamples) h = std::sqrt(area / kMaxSamples);
  const int around = std::max(8, static_cast<int>(std::ceil(2 * kPi * r / h)));
  const int rows = std::max(2, static_cast<int>(std::ceil((hi - lo) / h)));
  std::vector<Eigen::Vector3d> pts, nrm;
  std::vector<double> edge;  // to the nearer rim
  for (int j = 0; j <= rows; ++j) {
    const double s = lo + (hi - lo) * j / rows;
    for (int a = 0; a < around; ++a) {
      const double phi = 2 * kPi * a / around;
      const Eigen::Vector3d radial = std::cos(phi) * x + std::sin(phi) * y;
      pts.push_back(p0 + s * axis + r * radial);
      nrm.push_back(radial);
      edge.push_back(std::min(s - lo, hi - s));
    }
  }
  // Caps: both ends, but the one on the table.
  for (int end = 0; end < 2; ++end) {
    if (upright && end == 0) continue;
    const double s = end == 0 ? lo : hi;
    const Eigen::Vector3d n = end == 0 ? -axis : axis;
    for (double rr = h; rr < r; rr += h) {
      const int count = std::max(6, static_cast<int>(std::ceil(2 * kPi * rr / h)));
      for (int a = 0; a < count; ++a) {
        const double phi = 2 * kPi * a / count;
        pts.push_back(p0 + s * axis + rr * (std::cos(phi) * x + std::sin(phi) * y));
        nrm.push_back(n);
        edge.push_back(r - rr);
      }
    }
    pts.push_back(p0 + s * axis);
    nrm.push_back(n);
    edge.push_back(r);
  }
  Eigen::Matrix3Xd samples(3, pts.size()), normals(3, pts.size());
  for (size_t k = 0; k < pts.size(); ++k) {
    samples.col(k) = pts[k];
    normals.col(k) = nrm[k];
  }
  KeepUnseen(v, samples, normals, edge, &out);
  return out;
}

CompletedShape FitSphere(const ViewToComplete& v, const std::vector<int>& sub, double extent) {
  CompletedShape out;
  out.name = "sphere";
  auto model = pcl::make_shared<pcl::SampleConsensusModelSphere<pcl::PointXYZ>>(
      ToCloud(v.points, sub));
  model->setRadiusLimits(2.0 * v.spacing, extent);
  const std::optional<RansacFit> fit = FitModel(model, v.tolerance, 400);
  if (!fit || fit->coefficients.size() != 4 || fit->inliers.size() < 10) {
    out.failure = "no sphere found";
    return out;
  }
  const Eigen::VectorXf& c = fit->coefficients;
  const Eigen::Vector3d centre(c[0], c[1], c[2]);
  const double r = c[3];
  if (!(r > 0) || !centre.allFinite()) {
    out.failure = "no sphere found";
    return out;
  }
  std::vector<double> angles;
  int explained = 0;
  for (int i : sub) {
    const Eigen::Vector3d q = v.points.col(i) - centre;
    if (std::abs(q.norm() - r) > v.tolerance) continue;
    ++explained;
    angles.push_back(Angle(v.normals.col(i), q.normalized()));
  }
  out.fit = static_cast<double>(explained) / static_cast<double>(sub.size());
  out.normal_error = NormalBound(std::move(angles));
  // A Fibonacci lattice at about the spacing.
  const double area = 4 * kPi * r * r;
  const int count =
      static_cast<int>(std::min(kMaxSamples, std::ceil(area / (v.spacing * v.spacing))));
  Eigen::Matrix3Xd samples(3, count), normals(3, count);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / count;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d u(rho * std::cos(golden * k), rho * std::sin(golden * k), z);
    normals.col(k) = u;
    samples.col(k) = centre + r * u;
  }
  KeepUnseen(v, samples, normals, {}, &out);
  return out;
}

// The largest plane of `cloud` whose normal is within `eps` of perpendicular to `axis`
// (PCL's SACMODEL_PARALLEL_PLANE: the plane is parallel to the axis); its unit normal, or zero.
Eigen::Vector3d PlaneAlong(const Cloud::Ptr& cloud, const Eigen::Vector3d& axis, double eps,
                           double tolerance, int min_inliers, pcl::PointIndices* inliers) {
  auto model = pcl::make_shared<pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ>>(cloud);
  model->setAxis(axis.cast<float>());
  model->setEpsAngle(eps);
  const std::optional<RansacFit> fit = FitModel(model, tolerance, 300);
  inliers->indices.clear();
  if (fit) inliers->indices.assign(fit->inliers.begin(), fit->inliers.end());
  if (!fit || fit->coefficients.size() != 4 ||
      static_cast<int>(inliers->indices.size()) < min_inliers) {
    return Eigen::Vector3d::Zero();
  }
  const Eigen::VectorXf& c = fit->coefficients;
  const Eigen::Vector3d n(c[0], c[1], c[2]);
  return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
}

constexpr double kDegree = kPi / 180.0;

// A side: the largest plane along the up direction, its unit normal in *a1 and its inliers
// (indices into `sub`) in *first; false when there is none. A table's up is exact, so the side
// is made exactly vertical; a given --up is a user's estimate, and the side keeps its own tilt.
bool FitSideFace(const ViewToComplete& v, const std::vector<int>& sub, int min_inliers,
                 Eigen::Vector3d* a1, pcl::PointIndices* first) {
  const Eigen::Vector3d& up = v.support.up;
  const Cloud::Ptr cloud = ToCloud(v.points, sub);
  *a1 = PlaneAlong(cloud, up, 15 * kDegree, v.tolerance, min_inliers, first);
  if (v.support.table) *a1 -= up * up.dot(*a1);
  if (!(a1->norm() > 1e-6)) return false;
  a1->normalize();
  return true;
}

// A second face, perpendicular to the first (another side, or the top), among the rest: its unit
// normal, and its inliers in *second (indices into *rest, the columns of `sub` not in `first`;
// empty when none was fitted). With one face seen, the up direction decides.
Eigen::Vector3d FitSecondFace(const ViewToComplete& v, const std::vector<int>& sub,
                              const Eigen::Vector3d& a1, const pcl::PointIndices& first,
                              int min_inliers, std::vector<int>* rest, pcl::PointIndices* second) {
  std::vector<char> used(sub.size(), 0);
  for (int i : first.indices) used[static_cast<size_t>(i)] = 1;
  for (size_t k = 0; k < sub.size(); ++k) {
    if (!used[k]) rest->push_back(sub[k]);
  }
  Eigen::Vector3d a2 = Eigen::Vector3d::Zero();
  if (static_cast<int>(rest->size()) >= min_inliers) {
    a2 = PlaneAlong(ToCloud(v.points, *rest), a1, 10 * kDegree, v.tolerance, min_inliers, second);
  }
  a2 -= a1 * a1.dot(a2);
  if (!(a2.norm() > 1e-6)) a2 = v.support.up.cross(a1);  // one face seen: the up direction decides
  a2.normalize();
  return a2;
}

// The box's axes (rows) from its two faces' normals. The axis nearest the up direction is the
// height (*vertical), pointing up.
Eigen::Matrix3d BoxAxes(const Eigen::Vector3d& a1, const Eigen::Vector3d& a2,
                        const Eigen::Vector3d& up, int* vertical) {
  Eigen::Matrix3d axes;  // rows: the box's axes
  axes.row(0) = a1;
  axes.row(1) = a2;
  axes.row(2) = a1.cross(a2);
  *vertical = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(axes.row(k).dot(up)) > std::abs(axes.row(*vertical).dot(up))) *vertical = k;
  }
  if (axes.row(*vertical).dot(up) < 0) axes.row(*vertical) *= -1.0;
  return axes;
}

// The extent along each axis: the 0.2th to 99.8th percentile of the seen points, so that the
// stray points the outlier filter leaves do not inflate the box (a hidden side lies at a seen
// face's far edge, a few hundred points); a side that is a fitted face is that face's plane
// (SnapToFace).
void PercentileExtent(const ViewToComplete& v, const Eigen::Matrix3d& axes, Eigen::Vector3d* lo,
                      Eigen::Vector3d* hi) {
  std::vector<double> coordinate(static_cast<size_t>(v.points.cols()));
  for (int k = 0; k < 3; ++k) {
    for (Eigen::Index i = 0; i < v.points.cols(); ++i) {
      coordinate[static_cast<size_t>(i)] = axes.row(k).dot(v.points.col(i));
    }
    const size_t n = coordinate.size();
    const size_t a = n / 500, b = n - 1 - n / 500;
    std::nth_element(coordinate.begin(), coordinate.begin() + static_cast<long>(a),
                     coordinate.end());
    (*lo)(k) = coordinate[a];
    std::nth_element(coordinate.begin(), coordinate.begin() + static_cast<long>(b),
                     coordinate.end());
    (*hi)(k) = coordinate[b];
  }
}

// A fitted face's plane: the mean coordinate along `axis` of its inliers (indices into
// `columns`), on the nearer side of the extent; nothing when it has none.
void SnapToFace(const ViewToComplete& v, const Eigen::Matrix3d& axes, const pcl::PointIndices& face,
                const std::vector<int>& columns, int axis, Eigen::Vector3d* lo,
                Eigen::Vector3d* hi) {
  if (face.indices.empty()) return;
  double sum = 0.0;
  for (int i : face.indices) {
    sum += axes.row(axis).dot(v.points.col(columns[static_cast<size_t>(i)]));
  }
  const double at = sum / static_cast<double>(face.indices.size());
  (std::abs(at - (*lo)(axis)) < std::abs(at - (*hi)(axis)) ? (*lo)(axis) : (*hi)(axis)) = at;
}

// How well the box explains the view (out->fit) and its normals' error bound
// (out->normal_error), from the fitted points within the tolerance of its surface.
void ScoreBoxFit(const ViewToComplete& v, const std::vector<int>& sub, const Eigen::Matrix3d& axes,
                 const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, CompletedShape* out) {
  std::vector<double> angles;
  int explained = 0;
  for (int i : sub) {
    const Eigen::Vector3d b = axes * v.points.col(i);
    // Distance to the box's surface and the face it is nearest.
    int nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      for (int side = 0; side < 2; ++side) {
        const double dist = std::abs(b(k) - (side ? hi(k) : lo(k)));
        if (dist < best) {
          best = dist;
          nearest = 2 * k + side;
        }
      }
    }
    if (best > v.tolerance) continue;
    ++explained;
    const Eigen::Vector3d n = (nearest % 2 ? 1.0 : -1.0) * axes.row(nearest / 2).transpose();
    angles.push_back(Angle(v.normals.col(i), n));
  }
  out->fit = static_cast<double>(explained) / static_cast<double>(sub.size());
  out->normal_error = NormalBound(std::move(angles));
}

// Points sampled on the box's surface, their outward normals and each one's distance to its
// face's nearest edge.
struct BoxSamples {
  Eigen::Matrix3Xd points, normals;
  std::vector<double> edge;
};

// The box's faces sampled at the scan's spacing (a coarser grid past kMaxSamples), but the
// bottom on the table.
BoxSamples SampleBoxSurface(const ViewToComplete& v, const Eigen::Matrix3d& axes, int vertical,
                            const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                            const Eigen::Vector3d& size) {
  double h = v.spacing;
  const double area = 2 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z());
  if (area / (h * h) > kMaxSamples) h = std::sqrt(area / kMaxSamples);
  std::vector<Eigen::Vector3d> pts, nrm;
  BoxSamples out;
  std::vector<double>& edge = out.edge;  // to the face's nearest edge
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const int na = std::max(1, static_cast<int>(std::ceil(size(a) / h)));
    const int nb = std::max(1, static_cast<int>(std::ceil(size(b) / h)));
    for (int side = 0; side < 2; ++side) {
      if (k == vertical && side == 0 && v.support.table) continue;  // the bottom, on the table
      for (int i = 0; i <= na; ++i) {
        for (int j = 0; j <= nb; ++j) {
          Eigen::Vector3d box;
          box(k) = side ? hi(k) : lo(k);
          box(a) = lo(a) + size(a) * i / na;
          box(b) = lo(b) + size(b) * j / nb;
          pts.push_back(axes.transpose() * box);
          nrm.push_back((side ? 1.0 : -1.0) * axes.row(k).transpose());
          edge.push_back(
              std::min({box(a) - lo(a), hi(a) - box(a), box(b) - lo(b), hi(b) - box(b)}));
        }
      }
    }
  }
  out.points.resize(3, pts.size());
  out.normals.resize(3, pts.size());
  for (size_t k = 0; k < pts.size(); ++k) {
    out.points.col(k) = pts[k];
    out.normals.col(k) = nrm[k];
  }
  return out;
}

CompletedShape FitBox(const ViewToComplete& v, const std::vector<int>& sub) {
  CompletedShape out;
  out.name = "box";
  const Eigen::Vector3d& up = v.support.up;
  const int min_inliers = std::max(10, static_cast<int>(sub.size() / 10));
  Eigen::Vector3d a1;
  pcl::PointIndices first;
  if (!FitSideFace(v, sub, min_inliers, &a1, &first)) {
    out.failure = "no side face found";
    return out;
  }
  std::vector<int> rest;
  pcl::PointIndices second;
  const Eigen::Vector3d a2 = FitSecondFace(v, sub, a1, first, min_inliers, &rest, &second);
  int vertical = 0;
  const Eigen::Matrix3d axes = BoxAxes(a1, a2, up, &vertical);
  Eigen::Vector3d lo, hi;
  PercentileExtent(v, axes, &lo, &hi);
  SnapToFace(v, axes, first, sub, 0, &lo, &hi);
  if (!second.indices.empty()) SnapToFace(v, axes, second, rest, 1, &lo, &hi);
  // Down to the table (height up . x + offset = 0), along the vertical axis.
  if (v.support.table) {
    const Eigen::Vector3d a = axes.row(vertical).transpose();
    lo(vertical) = -v.support.offset / up.dot(a);
  }
  const Eigen::Vector3d size = hi - lo;
  if (!((size.array() > 2.0 * v.spacing).all())) {
    out.failure = "the box has no depth";
    return out;
  }
  ScoreBoxFit(v, sub, axes, lo, hi, &out);
  const BoxSamples samples = SampleBoxSurface(v, axes, vertical, lo, hi, size);
  KeepUnseen(v, samples.points, samples.normals, samples.edge, &out);
  return out;
}

}  // namespace

QuietPcl::QuietPcl() : before_(pcl::console::getVerbosityLevel()) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
}

QuietPcl::~QuietPcl() {
  pcl::console::setVerbosityLevel(static_cast<pcl::console::VERBOSITY_LEVEL>(before_));
}

std::vector<CompletedShape> CompleteByPrimitives(const ViewToComplete& v) {
  const std::vector<int> sub = FitSubset(v);
  Eigen::Vector3d lo = v.points.rowwise().minCoeff(), hi = v.points.rowwise().maxCoeff();
  const double extent = (hi - lo).norm();
  std::vector<CompletedShape> out;
  out.push_back(FitCylinder(v, sub, extent));
  out.push_back(FitSphere(v, sub, extent));
  out.push_back(FitBox(v, sub));
  return out;
}

}  // namespace fcgrasp::frontend::internal
