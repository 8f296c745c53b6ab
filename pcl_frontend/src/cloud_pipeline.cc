// The point-cloud pipeline: its stages in order (each in a file of its own, stages.h), the grasp
// region and the torque reference. No PCL here: the stages that search neighbours include it.
#include "fcgrasp/frontend/cloud_pipeline.h"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fcgrasp/frontend/mesh.h"
#include "stages.h"

namespace fcgrasp::frontend {
namespace {

using Clock = std::chrono::steady_clock;
using internal::Fail;

// A table extends past the object it carries: at least kMinTableBeyond of its inliers lie
// further than kTableMargin of the object's footprint diagonal outside the footprint's box.
constexpr double kMinTableBeyond = 0.1;
constexpr double kTableMargin = 0.1;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Each step's wall time, in order, for PipelineReport::stages. Begin closes the step before and
// announces the new one (PipelineOptions::on_step).
class StageClock {
 public:
  explicit StageClock(const PipelineOptions& o) : options_(o) {}
  void Begin(const char* key, const char* label) {
    Close();
    stages_.push_back({key, 0.0});
    start_ = Clock::now();
    open_ = true;
    if (options_.on_step) options_.on_step(label);
  }
  // The steps so far, the last one closed.
  std::vector<PipelineReport::StageTime> Stages() {
    Close();
    return stages_;
  }

 private:
  void Close() {
    if (open_) stages_.back().ms = MsSince(start_);
    open_ = false;
  }
  const PipelineOptions& options_;
  std::vector<PipelineReport::StageTime> stages_;
  Clock::time_point start_;
  bool open_ = false;
};

// Adds each of `add`'s step times to the step of that name in `to` (merged views: each view's
// steps, summed).
void AddStages(const std::vector<PipelineReport::StageTime>& add,
               std::vector<PipelineReport::StageTime>* to) {
  for (const PipelineReport::StageTime& a : add) {
    auto it = std::find_if(to->begin(), to->end(),
                           [&](const PipelineReport::StageTime& t) { return t.name == a.name; });
    if (it == to->end()) {
      to->push_back(a);
    } else {
      it->ms += a.ms;
    }
  }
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

// Where the object's normals came from, for their confidence.
struct NormalEvidence {
  bool estimated = false;            // PCA normals: bounds from their neighbourhoods
  std::vector<char> file_disagrees;  // a file's normals that the front end would flip
  NormalUncertainty given;           // already known for every column (merged views)
  // A completed view: the first `seen` columns are the sensor's, the rest predicted; each
  // predicted column takes the confidence of the seen column it mirrors (origin >= 0) plus
  // its `predicted_error` (the mirror planes' uncertainty), or its `predicted_error` alone (a
  // primitive's fit) with full orientation confidence.
  Eigen::Index seen = -1;  // -1: every column is seen
  std::vector<int> origin;
  std::vector<double> predicted_error;  // per predicted column
  std::optional<Eigen::Vector4d> table;  // a removed table: heights n . x + d above it
  internal::Neighbourhoods neighbourhoods;  // the normal estimation's, of the seen columns
  std::optional<Eigen::Vector3d> sensor;    // a single view's origin: its noise along the rays
};

// The hand's obstacle, when the options keep it: the object's points, smoothed when they are a
// sensor's cloud.
void KeepObjectPoints(const Eigen::Matrix3Xd& pts, const PipelineOptions& o,
                      const NormalEvidence& evidence, StageClock& stages, PreparedObject* out) {
  if (o.keep_object_points && evidence.estimated) {
    // A sensor's cloud: the hand meets the surface, not its noise (surface_smoothing.cc).
    stages.Begin("smoothing", "smoothing the hand's obstacle");
    out->object_points = internal::SmoothSurface(pts, o.threads);
  } else if (o.keep_object_points) {
    out->object_points = pts;
  }
}

// The crop indices as a mask over the source indices: empty when there are none.
std::vector<char> WantedSources(const std::vector<int>& source, const PipelineOptions& o) {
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
  return wanted;
}

// The columns of `pts` in the grasp region: inside the crop box, sphere and indices, and clear of
// the table (counted in report->table_clearance_excluded when not).
std::vector<int> SelectRegion(const Eigen::Matrix3Xd& pts, const std::vector<int>& source,
                              const std::vector<char>& wanted, const PipelineOptions& o,
                              const NormalEvidence& evidence, PipelineReport* report) {
  const int n = static_cast<int>(pts.cols());
  std::vector<int> region;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& q = pts.col(i);
    if (o.crop_box && ((q.array() < o.crop_box->first.array()).any() ||
                       (q.array() > o.crop_box->second.array()).any())) {
      continue;
    }
    if (o.crop_sphere && (q - o.crop_sphere->first).norm() > o.crop_sphere->second) continue;
    if (!wanted.empty() && (source[i] < 0 || !wanted[source[i]])) continue;
    if (evidence.table && o.table_clearance > 0 &&
        evidence.table->head<3>().dot(q) + (*evidence.table)(3) < o.table_clearance) {
      ++report->table_clearance_excluded;
      continue;
    }
    region.push_back(i);
  }
  return region;
}

// Fails on an empty grasp region of the object's `n` points, saying why. Indices past the input
// are ignored (a list may outlive a cropped file); name one when they emptied the region.
[[noreturn]] void FailEmptyRegion(const PipelineOptions& o, const PipelineReport& report, int n) {
  for (int i : o.crop_indices) {
    if (i >= report.input_points) {
      Fail("the grasp region holds 0 of the object's ", n, " points: crop index ", i,
           " is outside the input's ", report.input_points, " points");
    }
  }
  if (report.table_clearance_excluded > 0) {
    Fail("the grasp region holds 0 of the object's ", n, " points: ",
         report.table_clearance_excluded, " lie within the table clearance ", o.table_clearance,
         " of the table");
  }
  Fail("the grasp region holds 0 of the object's ", n, " points: check the crop");
}

// Keep the flattest fraction: the smallest surface variations, ties by index.
void KeepFlattest(const Eigen::VectorXd& curv, double flat_fraction, std::vector<int>* region) {
  const size_t keep = std::max<size_t>(
      1, static_cast<size_t>(std::ceil(flat_fraction * static_cast<double>(region->size()))));
  std::stable_sort(region->begin(), region->end(), [&](int a, int b) { return curv(a) < curv(b); });
  region->resize(keep);
  std::sort(region->begin(), region->end());
}

// The downsampled points: `picked` of the `region` columns, the first `seen` columns observed.
void TakePicked(const Eigen::Matrix3Xd& pts, const Eigen::Matrix3Xd& nrm,
                const Eigen::VectorXd& curv, const std::vector<int>& source,
                const std::vector<int>& region, const std::vector<int>& picked, Eigen::Index seen,
                PreparedObject* out) {
  out->points.resize(3, picked.size());
  out->normals.resize(3, picked.size());
  out->curvature.resize(picked.size());
  out->source_index.resize(picked.size());
  out->observed.assign(picked.size(), true);
  for (size_t k = 0; k < picked.size(); ++k) {
    const int i = region[picked[k]];
    out->points.col(k) = pts.col(i);
    out->normals.col(k) = nrm.col(i);
    out->curvature(k) = curv(i);
    out->source_index[k] = source[i];
    out->observed[k] = i < seen;
  }
}

// The estimated normals' confidence, on the seen points alone: a predicted point takes the
// confidence of the one it mirrors. Sets *noise to the noise used.
void EstimateConfidence(const Eigen::Matrix3Xd& pts, const Eigen::Matrix3Xd& nrm,
                        const std::vector<int>& region, const std::vector<int>& picked,
                        Eigen::Index seen, const PipelineOptions& o, const NormalEvidence& evidence,
                        PreparedObject* out, double* noise) {
  std::vector<int> queries;
  std::vector<int> query_of(picked.size(), -1);
  for (size_t k = 0; k < picked.size(); ++k) {
    const int i = region[picked[k]];
    const int q = i < seen ? i : evidence.origin[i - seen];
    if (q < 0) continue;
    query_of[k] = static_cast<int>(queries.size());
    queries.push_back(q);
  }
  const internal::NormalConfidence c =
      seen == pts.cols()
          ? internal::EstimateNormalConfidence(pts, nrm, queries, o.normal_neighbours,
                                               o.normal_radius, o.noise, o.threads,
                                               &evidence.neighbourhoods, evidence.sensor)
          : internal::EstimateNormalConfidence(
                pts.leftCols(seen), nrm.leftCols(seen), queries, o.normal_neighbours,
                o.normal_radius, o.noise, o.threads, &evidence.neighbourhoods, evidence.sensor);
  for (size_t k = 0; k < picked.size(); ++k) {
    const int i = region[picked[k]];
    const double added = out->observed[k] ? 0.0 : evidence.predicted_error[i - seen];
    if (query_of[k] < 0) {
      out->uncertainty.error(k) = added;
      continue;
    }
    out->uncertainty.error(k) = c.error(query_of[k]) + added;
    out->uncertainty.orientation_confidence(k) = c.orientation(query_of[k]);
  }
  *noise = c.noise;
}

// The picked points' normal uncertainty: given (merged views), estimated, or from a file's
// normals that disagree with the front end's; a predicted point's error grows by the options'.
void SetUncertainty(const Eigen::Matrix3Xd& pts, const Eigen::Matrix3Xd& nrm,
                    const std::vector<int>& region, const std::vector<int>& picked,
                    Eigen::Index seen, const PipelineOptions& o, const NormalEvidence& evidence,
                    StageClock& stages, PreparedObject* out, PipelineReport* report) {
  out->uncertainty.error = Eigen::VectorXd::Zero(picked.size());
  out->uncertainty.orientation_confidence = Eigen::VectorXd::Ones(picked.size());
  if (evidence.given.error.size() == pts.cols()) {
    for (size_t k = 0; k < picked.size(); ++k) {
      out->uncertainty.error(k) = evidence.given.error(region[picked[k]]);
      out->uncertainty.orientation_confidence(k) =
          evidence.given.orientation_confidence(region[picked[k]]);
    }
  } else if (o.normal_confidence && evidence.estimated) {
    stages.Begin("confidence", "estimating the normals' confidence");
    EstimateConfidence(pts, nrm, region, picked, seen, o, evidence, out, &report->noise);
  } else if (o.normal_confidence && !evidence.file_disagrees.empty()) {
    // A file's normal that the front end would orient the other way: either may be wrong.
    for (size_t k = 0; k < picked.size(); ++k) {
      if (evidence.file_disagrees[region[picked[k]]]) {
        out->uncertainty.orientation_confidence(k) = 0.5;
      }
    }
  }
  for (size_t k = 0; k < picked.size(); ++k) {
    if (!out->observed[k]) out->uncertainty.error(k) += o.predicted_normal_error;
  }
}

// Crop, curvature filter, downsampling, the normals' confidence and the torque reference: the
// common tail of both entry points. `pts` and `nrm` hold the full-resolution object.
PreparedObject Finish(const Eigen::Matrix3Xd& pts, const Eigen::Matrix3Xd& nrm,
                      const Eigen::VectorXd& curv, const std::vector<int>& source,
                      const PipelineOptions& o, PipelineReport report, Clock::time_point t0,
                      StageClock& stages, const NormalEvidence& evidence = {}) {
  PreparedObject out;
  const int n = static_cast<int>(pts.cols());
  report.object_points = n;
  if (n == 0) Fail("no points with a valid normal are left");
  KeepObjectPoints(pts, o, evidence, stages, &out);
  out.torque_reference = pts.rowwise().mean();
  out.torque_scale = (pts.colwise() - out.torque_reference).colwise().norm().maxCoeff();
  if (!(out.torque_scale > 0)) Fail("all ", n, " points coincide: an object needs extent");

  stages.Begin("crop", "cropping the grasp region");
  const std::vector<char> wanted = WantedSources(source, o);
  std::vector<int> region = SelectRegion(pts, source, wanted, o, evidence, &report);
  if (region.empty()) FailEmptyRegion(o, report, n);
  if (o.flat_fraction < 1.0) KeepFlattest(curv, o.flat_fraction, &region);
  report.region_points = static_cast<int>(region.size());
  Eigen::Matrix3Xd rp(3, region.size());
  for (size_t k = 0; k < region.size(); ++k) rp.col(k) = pts.col(region[k]);

  stages.Begin("downsampling", "downsampling");
  const std::vector<int> picked =
      internal::Downsample(rp, o.target_points, &report.downsample_leaf);
  const Eigen::Index seen = evidence.seen < 0 ? pts.cols() : evidence.seen;
  TakePicked(pts, nrm, curv, source, region, picked, seen, &out);
  report.output_points = static_cast<int>(picked.size());
  SetUncertainty(pts, nrm, region, picked, seen, o, evidence, stages, &out, &report);
  AddStages(stages.Stages(), &report.stages);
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
  if (!std::isfinite(o.noise)) Fail("noise must be finite, got ", o.noise);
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
  if (o.up && !(o.up->allFinite() && o.up->norm() > 0)) {
    Fail("the up direction must be finite and non-zero, got (", o.up->x(), ", ", o.up->y(), ", ",
         o.up->z(), ")");
  }
  if (!(std::isfinite(o.predicted_normal_error) && o.predicted_normal_error >= 0)) {
    Fail("predicted normal error must be finite and >= 0 radians, got ", o.predicted_normal_error);
  }
  if (!(std::isfinite(o.table_clearance) && o.table_clearance >= 0)) {
    Fail("table clearance must be finite and >= 0, got ", o.table_clearance);
  }
}

const char* SourceName(NormalSource s) {
  switch (s) {
    case NormalSource::kFile:
      return "the file";
    case NormalSource::kFaces:
      return "the mesh's faces";
    default:
      return "estimation";
  }
}

// The view completed (PipelineOptions::complete): the predicted points appended to `pts`, `nrm`,
// `curv` and `source` (as -1), and what the confidence needs in `evidence`.
void Complete(const Eigen::Matrix3Xd& p, const std::vector<int>& finite,
              const Eigen::Vector3d& sensor, const PipelineOptions& o, Eigen::Matrix3Xd* pts,
              Eigen::Matrix3Xd* nrm, Eigen::VectorXd* curv, std::vector<int>* source,
              NormalEvidence* evidence, PipelineReport* report) {
  const auto tc = Clock::now();
  const Eigen::Index seen = pts->cols();
  const internal::CompletedShape shape = internal::CompleteSeenView(
      p, finite, sensor, evidence->table, *pts, *nrm, *curv, o, &report->completion_candidates,
      &evidence->neighbourhoods);
  const Eigen::Index added = shape.points.cols();
  pts->conservativeResize(3, seen + added);
  nrm->conservativeResize(3, seen + added);
  curv->conservativeResize(seen + added);
  pts->rightCols(added) = shape.points;
  nrm->rightCols(added) = shape.normals;
  curv->tail(added).setZero();
  source->resize(seen + added, -1);
  evidence->seen = seen;
  evidence->origin = shape.origin;
  if (!shape.point_error.empty() && shape.point_error.size() != static_cast<size_t>(added)) {
    throw std::logic_error("internal error: the " + shape.name + " completion has " +
                           std::to_string(shape.point_error.size()) + " point bounds for " +
                           std::to_string(added) + " points");
  }
  evidence->predicted_error = shape.point_error;
  evidence->predicted_error.resize(static_cast<size_t>(added), shape.normal_error);
  report->completion = shape.name;
  report->predicted_points = static_cast<int>(added);
  report->completion_free_space = shape.free_space;
  report->completion_ms = MsSince(tc);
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

// A removed plane that is a face of the object itself (a scan with no table): its inliers lie
// within the object's own outline, where a table extends past it on every side. Fails naming
// the share, rather than planning on what the plane left.
void RefuseFaceAsTable(const Eigen::Matrix3Xd& p, const std::vector<int>& finite,
                       const std::vector<int>& object, const Eigen::Vector4d& plane,
                       double distance) {
  const Eigen::Vector3d n = plane.head<3>();
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  if (object.empty()) return;
  // The outline's box from the 5th to the 95th percentile along each axis: clutter left on the
  // table beside the object (no clustering) must not make the object as wide as the table.
  Eigen::Vector2d lo, hi;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d e = axis == 0 ? e1 : e2;
    std::vector<double> along;
    along.reserve(object.size());
    for (int i : object) along.push_back(e.dot(p.col(i)));
    const size_t a = along.size() / 20, b = along.size() - 1 - along.size() / 20;
    std::nth_element(along.begin(), along.begin() + static_cast<long>(a), along.end());
    lo(axis) = along[a];
    std::nth_element(along.begin(), along.begin() + static_cast<long>(b), along.end());
    hi(axis) = along[b];
  }
  const double margin = kTableMargin * (hi - lo).norm();
  long inliers = 0, beyond = 0;
  for (int i : finite) {
    if (std::abs(n.dot(p.col(i)) + plane(3)) > distance) continue;
    ++inliers;
    const Eigen::Vector2d q(e1.dot(p.col(i)), e2.dot(p.col(i)));
    beyond += ((q.array() < lo.array() - margin) || (q.array() > hi.array() + margin)).any();
  }
  if (inliers > 0 && beyond < kMinTableBeyond * static_cast<double>(inliers)) {
    Fail("the removed plane is not under the object: ", inliers - beyond, " of its ", inliers,
         " points lie within the object's own outline (a face of the object, not a table); plan "
         "without --remove-plane");
  }
}

// The completion PipelineOptions::complete resolves to on estimated normals, and why.
Completion ChooseCompletion(const PipelineOptions& o, bool single_view, std::string* reason) {
  const std::string support = o.remove_plane ? "over a removed table" : "with --up";
  if (o.complete == Completion::kNone) {
    *reason = "completion off";
    return o.complete;
  }
  if (o.complete != Completion::kDefault) {
    *reason = "a single view " + support + ", completion asked for";
    return o.complete;
  }
  if (!single_view) {
    *reason = "a complete object (no sensor origin outside its points): not completed";
    return Completion::kNone;
  }
  if (!o.remove_plane && !o.up) {
    *reason = "a single view with no support: not completed (--remove-plane, a table under it, "
              "or --up X,Y,Z completes its unseen side)";
    return Completion::kNone;
  }
  *reason = "a single view " + support + ": completed by default (--complete none turns it off)";
  return Completion::kAuto;
}

// An object that stands lower than twice the table clearance leaves a finger nothing to hold
// above the clearance: refused with its height (PipelineOptions::table_clearance).
void RefuseFlat(const Eigen::Matrix3Xd& p, const std::vector<int>& idx,
                const Eigen::Vector4d& table, double clearance) {
  if (!(clearance > 0) || idx.empty()) return;
  double height = -std::numeric_limits<double>::infinity();
  for (int i : idx) height = std::max(height, table.head<3>().dot(p.col(i)) + table(3));
  if (height < 2.0 * clearance) {
    std::ostringstream why;
    why << "the object stands " << height << " above the table, less than twice the table "
        << "clearance " << clearance << ": too flat to grasp (a finger cannot reach under it; "
        << "--table-clearance sets the clearance)";
    throw UngraspableObject(why.str());
  }
}

// The normals' source for `surface` under `o` (kAuto resolved), after the checks of what it
// needs: one line naming the problem otherwise.
NormalSource ChooseNormalSource(const Surface& surface, const PipelineOptions& o) {
  const int n = static_cast<int>(surface.points.cols());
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
  const bool asked = o.complete != Completion::kNone && o.complete != Completion::kDefault;
  if (asked && source != NormalSource::kEstimate) {
    Fail("completion works on a single view's points with estimated normals; this input's "
         "normals come from ", SourceName(source), " (use estimated normals, or no completion)");
  }
  if (asked && !o.remove_plane && !o.up) {
    Fail("completion needs the up direction: remove the table plane (--remove-plane) or give "
         "--up X,Y,Z");
  }
  if (source == NormalSource::kEstimate && o.orientation == NormalOrientation::kKeep) {
    Fail("orientation 'keep' applies to a file's normals; estimated normals need auto, viewpoint "
         "or outward");
  }
  return source;
}

// The columns of `p` whose coordinates are finite, each within what single precision holds.
std::vector<int> FinitePoints(const Eigen::Matrix3Xd& p) {
  const int n = static_cast<int>(p.cols());
  std::vector<int> idx;
  idx.reserve(n);
  for (int i = 0; i < n; ++i) {
    if (p.col(i).allFinite()) idx.push_back(i);
  }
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
  return idx;
}

// What PrepareObject carries from step to step: the columns kept, their normals and
// curvatures, and what is known of the normals.
struct Prepared {
  std::vector<int> idx;
  Eigen::Matrix3Xd nrm;
  Eigen::VectorXd curv;
  NormalEvidence evidence;
};

// A mesh's vertex normals from its faces, for the kept vertices that have one.
void FaceNormals(const Surface& surface, Prepared* w, PipelineReport* report) {
  const auto tn = Clock::now();
  const Eigen::Matrix3Xd vn = MeshVertexNormals(surface.points, surface.triangles);
  std::vector<int> kept;
  for (int i : w->idx) {
    if (vn.col(i).allFinite() && UsableNormal(vn.col(i), 0.0)) kept.push_back(i);
  }
  w->idx = std::move(kept);
  w->nrm.resize(3, w->idx.size());
  for (size_t k = 0; k < w->idx.size(); ++k) w->nrm.col(k) = vn.col(w->idx[k]).stableNormalized();
  w->curv = Eigen::VectorXd::Zero(w->idx.size());
  report->normals = "faces";
  report->normals_ms = MsSince(tn);
}

// A file's stored normals, the usable ones, checked against the front end's own orientation
// (and re-oriented where most disagree) unless `o` keeps them.
void FileNormals(const Surface& surface, const PipelineOptions& o, Prepared* w,
                 PipelineReport* report, StageClock& stages) {
  const Eigen::Matrix3Xd& p = surface.points;
  std::vector<int> kept;
  for (int i : w->idx) {
    const Eigen::Vector3d v = surface.normals.col(i);
    if (v.allFinite() && UsableNormal(v, 1e-12)) kept.push_back(i);
  }
  w->idx = std::move(kept);
  w->nrm.resize(3, w->idx.size());
  for (size_t k = 0; k < w->idx.size(); ++k) {
    w->nrm.col(k) = surface.normals.col(w->idx[k]).stableNormalized();
  }
  w->curv = Eigen::VectorXd::Zero(w->idx.size());
  report->normals = "file";
  if (o.orientation == NormalOrientation::kKeep || w->idx.empty()) return;
  stages.Begin("orientation_check", "checking the file's normal orientation");
  const auto tn = Clock::now();
  Eigen::Matrix3Xd sub(3, w->idx.size());
  for (size_t k = 0; k < w->idx.size(); ++k) sub.col(k) = p.col(w->idx[k]);
  const internal::FileOrientation check =
      internal::OrientLikeTheFrontEnd(sub, SensorFor(surface, o, p, w->idx), o.normal_neighbours,
                                      &w->nrm, &w->evidence.file_disagrees);
  report->file_normals_disagreeing = check.disagreeing;
  report->file_normals_reoriented = check.reoriented;
  report->file_normals_checked =
      check.sampled > 0 ? check.sampled : static_cast<int>(w->idx.size());
  if (report->file_normals_reoriented) report->normals = "file, re-oriented";
  report->normals_ms = MsSince(tn);
}

// A sensor's cloud before its normals: the table plane removed, a cluster kept and the
// outliers removed, as `o` asks. Returns the plane's inlier distance.
double Segment(const Surface& surface, const PipelineOptions& o,
               const std::optional<Eigen::Vector3d>& sensor, double diag, Prepared* w,
               PipelineReport* report, StageClock& stages) {
  const Eigen::Matrix3Xd& p = surface.points;
  const double plane_distance = o.plane_distance > 0 ? o.plane_distance : 0.004 * diag;
  if (o.remove_plane) {
    stages.Begin("plane", "removing the table plane");
    Eigen::Vector4d plane;
    report->plane_inliers = internal::RemovePlane(p, sensor, plane_distance, &w->idx, &plane);
    w->evidence.table = plane;
    report->up = plane.head<3>();
    report->table = plane;
    if (w->idx.empty()) {
      Fail("nothing is left once the plane is removed (distance ", plane_distance, ")");
    }
  }
  if (o.cluster != ClusterChoice::kNone) {
    stages.Begin("cluster", "clustering");
    const double tolerance =
        o.cluster_tolerance > 0 ? o.cluster_tolerance : 4.0 * internal::MedianSpacing(p, w->idx);
    if (!(tolerance > 0)) Fail("cannot cluster ", w->idx.size(), " coincident points");
    report->clusters = internal::KeepCluster(p, o, tolerance, &w->idx);
  }
  return plane_distance;
}

// The report's line for estimated normals: their neighbourhood, their orientation, and how many
// points took their neighbours from the pixel grid.
std::string EstimatedNormalsName(const PipelineOptions& o, bool towards_sensor,
                                 int pixel_searches, size_t searched) {
  std::ostringstream what;
  what << "estimated (";
  if (o.normal_radius > 0) {
    what << "radius " << o.normal_radius;
  } else {
    what << "k = " << o.normal_neighbours;
  }
  what << (towards_sensor ? ", towards the sensor" : ", outward");
  if (pixel_searches > 0) {
    what << "; neighbours from the pixel grid at " << pixel_searches << " of " << searched
         << " points";
  }
  what << ")";
  return what.str();
}

// The points of `p` at the columns `idx`, as a matrix.
Eigen::Matrix3Xd KeptPoints(const Eigen::Matrix3Xd& p, const std::vector<int>& idx) {
  Eigen::Matrix3Xd pts(3, idx.size());
  for (size_t k = 0; k < idx.size(); ++k) pts.col(k) = p.col(idx[k]);
  return pts;
}

// A single view's unseen side, completed when `o` asks or by default: the completed object, or
// nothing when there was no completion or the default found none to explain the view (the view
// is then planned as seen, and the report says why).
std::optional<PreparedObject> TryCompletion(const Eigen::Matrix3Xd& p,
                                            const std::vector<int>& finite,
                                            const std::optional<Eigen::Vector3d>& sensor,
                                            const PipelineOptions& o, Prepared* w,
                                            PipelineReport& report, Clock::time_point t0,
                                            StageClock& stages) {
  PipelineOptions chosen = o;
  chosen.complete = ChooseCompletion(o, sensor.has_value(), &report.completion_reason);
  if (chosen.complete == Completion::kNone) return std::nullopt;
  stages.Begin("completion", "completing the unseen side");
  Eigen::Matrix3Xd pts = KeptPoints(p, w->idx);
  try {
    Complete(p, finite, *sensor, chosen, &pts, &w->nrm, &w->curv, &w->idx, &w->evidence, &report);
  } catch (const std::exception& e) {
    // By default a view that no candidate explains is planned as it was seen, and says so.
    if (o.complete != Completion::kDefault) throw;
    if (!dynamic_cast<const CompletionFailed*>(&e) &&
        !dynamic_cast<const std::invalid_argument*>(&e)) {
      throw;
    }
    report.completion_reason = std::string("not completed: ") + e.what();
    return std::nullopt;
  }
  return Finish(pts, w->nrm, w->curv, w->idx, o, report, t0, stages, w->evidence);
}

// Estimated normals, for a sensor's cloud or bare points: segmented (Segment), outliers removed,
// PCA normals oriented towards the sensor or outward, the table's refusals, then the completion.
// The completed object, or nothing when the view is planned as seen (`w` then holds it).
std::optional<PreparedObject> EstimatedNormals(const Surface& surface, const PipelineOptions& o,
                                               double diag, Prepared* w, PipelineReport& report,
                                               Clock::time_point t0, StageClock& stages) {
  const Eigen::Matrix3Xd& p = surface.points;
  const bool asked = o.complete != Completion::kNone && o.complete != Completion::kDefault;
  const std::optional<Eigen::Vector3d> sensor = SensorFor(surface, o, p, w->idx);
  if (asked && !sensor) {
    Fail("completion needs the sensor origin: the input has no VIEWPOINT outside its points "
         "(give --viewpoint X,Y,Z)");
  }
  const std::vector<int> finite = w->idx;  // everything the sensor returned
  const double plane_distance = Segment(surface, o, sensor, diag, w, &report, stages);
  const auto tn = Clock::now();
  if (o.remove_outliers) {
    stages.Begin("outliers", "removing outliers");
    report.outliers = internal::RemoveOutliers(p, o, &w->idx, surface.width, surface.height);
  }
  if (static_cast<int>(w->idx.size()) < 3) {
    Fail("only ", w->idx.size(), " points are left to estimate normals from");
  }
  stages.Begin("normals", "estimating normals");
  int pixel_searches = 0;
  const size_t searched = w->idx.size();
  internal::EstimateNormals(p, o, sensor, &w->idx, &w->nrm, &w->curv, &w->evidence.neighbourhoods,
                            surface.width, surface.height, &pixel_searches);
  w->evidence.estimated = true;
  w->evidence.sensor = sensor;
  report.normals_ms = MsSince(tn);
  report.single_view = sensor.has_value();
  report.normals = EstimatedNormalsName(o, sensor.has_value(), pixel_searches, searched);
  if (w->evidence.table) {
    RefuseFaceAsTable(p, finite, w->idx, *w->evidence.table, plane_distance);
    RefuseFlat(p, w->idx, *w->evidence.table, o.table_clearance);
  }
  return TryCompletion(p, finite, sensor, o, w, report, t0, stages);
}

}  // namespace

PreparedObject PrepareObject(const Surface& surface, const PipelineOptions& o) {
  const auto t0 = Clock::now();
  Validate(o);
  StageClock stages(o);
  PipelineReport report;
  const Eigen::Matrix3Xd& p = surface.points;
  report.input_points = static_cast<int>(p.cols());
  if (p.cols() == 0) Fail("the input holds no points");
  const NormalSource source = ChooseNormalSource(surface, o);
  if (o.up) report.up = o.up->normalized();
  stages.Begin("finite", "removing invalid points");
  Prepared w;
  w.idx = FinitePoints(p);
  report.finite_points = static_cast<int>(w.idx.size());
  const double diag = Diagonal(p, w.idx);
  if (source == NormalSource::kFaces && o.mesh_samples > 0) {
    stages.Begin("mesh_samples", "sampling the mesh surface");
    const auto tn = Clock::now();
    SurfaceSamples s = SampleSurface(p, surface.triangles, o.mesh_samples, o.seed);
    report.normals = "samples";
    report.normals_ms = MsSince(tn);
    std::vector<int> src(s.points.cols(), -1);
    return Finish(s.points, s.normals, Eigen::VectorXd::Zero(s.points.cols()), src, o, report, t0,
                  stages);
  }
  if (source == NormalSource::kFaces) {
    stages.Begin("face_normals", "computing normals from the faces");
    FaceNormals(surface, &w, &report);
  } else if (source == NormalSource::kFile) {
    FileNormals(surface, o, &w, &report, stages);
  } else if (std::optional<PreparedObject> completed =
                 EstimatedNormals(surface, o, diag, &w, report, t0, stages)) {
    return std::move(*completed);
  }
  if (report.completion_reason.empty()) {
    report.completion_reason = std::string("normals from ") + SourceName(source) +
                               ": planned as given";
  }
  return Finish(KeptPoints(p, w.idx), w.nrm, w.curv, w.idx, o, report, t0, stages, w.evidence);
}

PreparedObject PrepareViews(const std::vector<Surface>& views, const PipelineOptions& o) {
  if (views.empty()) Fail("no views to merge");
  if (views.size() == 1) return PrepareObject(views[0], o);
  if (o.complete != Completion::kNone && o.complete != Completion::kDefault) {
    Fail("completion works on one view; ", views.size(),
         " views are merged (plan them without completion)");
  }
  const auto t0 = Clock::now();
  // Each view alone: its normals towards its own sensor, no downsampling or crop yet.
  PipelineOptions per_view = o;
  per_view.orientation = NormalOrientation::kViewpoint;
  per_view.crop_box.reset();
  per_view.crop_sphere.reset();
  per_view.crop_indices.clear();
  per_view.flat_fraction = 1.0;
  per_view.target_points = 0;  // the confidence too is each view's: its normals come from it
  per_view.complete = Completion::kNone;  // merged views see the object from around it
  std::vector<PreparedObject> parts;
  PipelineReport report;
  StageClock stages(o);
  Eigen::Index total = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    try {
      PipelineOptions vo = per_view;
      if (views[v].normals.cols() > 0 && o.normals != NormalSource::kEstimate) {
        vo.orientation = NormalOrientation::kAuto;
      }
      if (o.orientation == NormalOrientation::kKeep) vo.orientation = o.orientation;
      parts.push_back(PrepareObject(views[v], vo));
    } catch (const std::invalid_argument& e) {
      Fail("view ", v + 1, ": ", e.what());
    }
    const PipelineReport& r = parts.back().report;
    if (r.file_normals_disagreeing >= 0) {
      report.file_normals_disagreeing = std::max(0, report.file_normals_disagreeing) +
                                        r.file_normals_disagreeing;
    }
    report.file_normals_reoriented = report.file_normals_reoriented || r.file_normals_reoriented;
    report.noise = std::max(report.noise, r.noise);
    report.input_points += r.input_points;
    report.finite_points += r.finite_points;
    report.plane_inliers += r.plane_inliers;
    report.clusters += r.clusters;
    report.outliers += r.outliers;
    report.normals_ms += r.normals_ms;
    AddStages(r.stages, &report.stages);
    total += parts.back().points.cols();
  }
  report.normals = parts[0].report.normals + ", " + std::to_string(views.size()) + " views merged";
  report.single_view = false;
  report.completion_reason = std::to_string(views.size()) + " views merged: not completed";
  Eigen::Matrix3Xd pts(3, total), nrm(3, total);
  Eigen::VectorXd curv(total);
  NormalEvidence evidence;
  evidence.given.error.resize(total);
  evidence.given.orientation_confidence.resize(total);
  std::vector<int> source;
  Eigen::Index col = 0;
  int offset = 0;
  for (size_t v = 0; v < parts.size(); ++v) {
    const Eigen::Index c = parts[v].points.cols();
    pts.middleCols(col, c) = parts[v].points;
    nrm.middleCols(col, c) = parts[v].normals;
    curv.segment(col, c) = parts[v].curvature;
    evidence.given.error.segment(col, c) = parts[v].uncertainty.error;
    evidence.given.orientation_confidence.segment(col, c) =
        parts[v].uncertainty.orientation_confidence;
    for (int s : parts[v].source_index) source.push_back(s < 0 ? -1 : s + offset);
    col += c;
    offset += static_cast<int>(views[v].points.cols());
  }
  return Finish(pts, nrm, curv, source, o, report, t0, stages, evidence);
}

}  // namespace fcgrasp::frontend
