#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fcgrasp/frontend/surface.h"
#include "fcgrasp/object_model.h"

/// fcgrasp's front end (fcgrasp::pcl, headers <fcgrasp/frontend/*.h>): reads meshes and point
/// clouds (LoadSurface), turns them into points with outward normals for the planner
/// (PrepareObject, PrepareViews) and writes the grasps to PLY and SVG files (export.h). PCL stays
/// out of its headers.
namespace fcgrasp::frontend {

/// Largest coordinate magnitude PrepareObject takes, in the input's units (absolute): PCL works in
/// single precision, whose squared distances must stay finite (3.4e38); larger is an error.
inline constexpr double kMaxCoordinate = 1e15;

/// Where normals point (DESIGN.md conventions). Estimated normals are oriented so; a file's
/// normals are checked against the same orientation and re-oriented when most of them disagree.
enum class NormalOrientation {
  kAuto,       ///< a single view when a sensor origin is known and outside the points' box,
               ///< a complete object otherwise
  kViewpoint,  ///< towards the sensor origin (a single view)
  kOutward,    ///< out of a complete object: consistent propagation over the neighbour graph
  kKeep,       ///< a file's normals exactly as they are (an error for estimated normals)
};

/// Share of a file's normals that must disagree with the front end's own orientation for all of
/// them to be re-oriented. A correctly oriented file disagrees only where that orientation fails
/// (thin walls: 2.8% of the points of clean samples of the YCB bowl, 2.3% of the mug's); a file
/// whose normals were never oriented (PCA normals, each sign a coin toss) disagrees at about
/// half, and one whose normals all point inward at nearly all.
inline constexpr double kReorientFraction = 0.25;

/// How the unseen side of a single view is completed (pcl_frontend/src/completion.cc): the
/// established answers to a partial view (Bohg et al., ICRA 2011; Miller et al., ICRA 2003).
/// Completion needs the sensor origin, and the up direction (a removed table's normal, or
/// PipelineOptions::up); the added points are PreparedObject::observed false.
enum class Completion {
  /// kAuto where completion applies: a single view (estimated normals, a sensor origin outside
  /// the points) with a support (a removed table, or PipelineOptions::up). kNone otherwise (a
  /// mesh, a file's normals, merged views, a view without a support), and kNone too when no
  /// candidate explains the view, planning on what was seen. PipelineReport::completion_reason
  /// says which and why.
  kDefault,
  kNone,       ///< plan on what was seen
  kSymmetry,   ///< mirror the view about the best plane that contains the up direction
  kPrimitive,  ///< the best of a cylinder, a sphere and a box fitted to the view (PCL's RANSAC)
  kAuto,       ///< whichever of all those leaves the fewest points where the sensor saw nothing
};

/// An input that is valid but shows nothing a hand can grasp: an object standing less than
/// twice PipelineOptions::table_clearance above its table. The message gives its height. The
/// tool exits 1, as when no grasp exists.
class UngraspableObject : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A view that no completion explains: every candidate puts too many of its points where the
/// sensor saw empty space, or fits too few of the seen points. The message names each
/// candidate's figures. The input itself is valid (the tool exits 1, as when no grasp exists).
class CompletionFailed : public UngraspableObject {
 public:
  using UngraspableObject::UngraspableObject;
};

/// Where the normals of the prepared points come from.
enum class NormalSource {
  kAuto,      ///< a mesh's face normals, else the file's normals, else estimated
  kFile,      ///< the file's normals (an error when it has none)
  kFaces,     ///< area-weighted face normals of a mesh (an error without faces)
  kEstimate,  ///< estimated from the points (PCA of the neighbours), whatever the file has
};

/// Which cluster Euclidean clustering keeps.
enum class ClusterChoice {
  kNone,     ///< no clustering
  kLargest,  ///< the cluster with the most points
  kNearest,  ///< the cluster with the point nearest `cluster_near`
};

/// Settings of PrepareObject. Distances are in the input's units; a value <= 0 means "relative":
/// the stated fraction of the diagonal of the finite points' bounding box.
struct PipelineOptions {
  /// Where the normals come from.
  NormalSource normals = NormalSource::kAuto;
  /// Orientation of estimated normals.
  NormalOrientation orientation = NormalOrientation::kAuto;
  /// Sensor origin overriding the file's (single-view orientation).
  std::optional<Eigen::Vector3d> viewpoint;
  /// Neighbours for normal estimation (k nearest); used when normal_radius <= 0.
  int normal_neighbours = 100;
  /// Radius for normal estimation (> 0 replaces k nearest), input units.
  double normal_radius = 0.0;
  /// Threads for normal estimation (0: all cores).
  int threads = 0;
  /// Statistical outlier removal before normal estimation (estimated normals only).
  bool remove_outliers = true;
  /// Neighbours and standard-deviation multiplier of the outlier removal (PCL's defaults 50, 1
  /// are for dense scans; 20, 2 keep thin parts).
  int outlier_neighbours = 20;
  /// The multiplier (> 0): a point is removed when its mean distance to its outlier_neighbours
  /// nearest exceeds the mean of those distances by more than this many standard deviations.
  double outlier_stddev = 2.0;
  /// Remove the largest plane (a table) found by RANSAC, keeping the points on the sensor's side.
  bool remove_plane = false;
  /// RANSAC inlier distance; <= 0: 0.4% of the diagonal.
  double plane_distance = 0.0;
  /// Euclidean clustering after plane removal.
  ClusterChoice cluster = ClusterChoice::kNone;
  /// The point kNearest picks its cluster by.
  Eigen::Vector3d cluster_near = Eigen::Vector3d::Zero();
  /// Cluster tolerance (largest gap inside a cluster); <= 0: 4 times the median distance
  /// between neighbouring points (the scan's resolution).
  double cluster_tolerance = 0.0;
  /// Clusters smaller than this are ignored.
  int min_cluster_points = 50;
  /// Points sampled uniformly on a mesh's surface instead of its vertices (0: the vertices).
  int mesh_samples = 0;
  /// Grasp region, applied after normal estimation: an axis-aligned box ...
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> crop_box;
  /// ... a ball (centre, radius) ...
  std::optional<std::pair<Eigen::Vector3d, double>> crop_sphere;
  /// ... and indices of input points (as in the file, before any filtering); all that are given
  /// must hold.
  std::vector<int> crop_indices;
  /// Keep only this fraction of the region, the points whose neighbourhoods are flattest (the
  /// smallest surface variation lambda0 / (l0 + l1 + l2) of the normal estimation's PCA): "prefer
  /// flat neighbourhoods", where estimated normals are reliable. 1 keeps all; needs estimated
  /// normals to mean anything (other sources have zero variation everywhere).
  double flat_fraction = 1.0;
  /// Downsample the region to about this many points (0: keep all): one real point per voxel of
  /// a grid whose size is searched for, so every kept point has its full-resolution normal.
  int target_points = 3000;
  /// Keep the whole object at full resolution in PreparedObject::object_points (a hand's
  /// obstacle, `plan --hand` and the nodelet's ~hand_description); off, nothing is copied.
  bool keep_object_points = false;
  /// Estimate each estimated normal's error bound and orientation confidence
  /// (PreparedObject::uncertainty; pcl_frontend/src/normal_confidence.cc explains how), and mark
  /// a file's normals that disagree with the front end's orientation as unsure, so
  /// that the planner narrows each contact's cone by its own bound and leaves out the points
  /// that may point inward. Off: every normal counts as exact, as before there were bounds.
  bool normal_confidence = true;
  /// Standard deviation of the sensor's depth noise, input units; <= 0: estimated from the
  /// points (the median residual of the neighbourhoods' plane fits).
  double noise = 0.0;
  /// Completion of a single view's unseen side (estimated normals only; one view). kDefault
  /// completes a single view that has a support and leaves everything else as it is.
  Completion complete = Completion::kDefault;
  /// The up direction, for completion when no table is removed (a removed table's normal, on
  /// the sensor's side, is used instead when there is one).
  std::optional<Eigen::Vector3d> up;
  /// Added to the error bound of every predicted point's normal (radians, >= 0), beyond the
  /// completion's own: a primitive's points get its fit's angular error, a mirrored point its
  /// source's bound plus twice the mirror plane's uncertainty (pcl_frontend/src/completion*.cc).
  /// 0: those bounds alone. (A flat 10 degrees stood here before the completions had bounds of
  /// their own; it excluded every predicted point of a box.)
  double predicted_normal_error = 0.0;
  /// Once a table is removed, the points within this height of it are not contacts: a finger
  /// cannot reach under an object that stands on the table. Input units, >= 0 (0: none); the
  /// default is a fingertip's radius in metres.
  double table_clearance = 0.01;
  /// Seed of the mesh sampling.
  std::uint64_t seed = 1;
  /// Called at the start of each step with its name ("estimating normals"), for progress lines.
  std::function<void(const std::string&)> on_step;
};

/// What each step did, for the user's summary and the JSON.
struct PipelineReport {
  int input_points = 0;       ///< points (or mesh vertices) read
  int finite_points = 0;      ///< after removing NaN / Inf
  int plane_inliers = 0;      ///< removed as the plane
  int clusters = 0;           ///< clusters found
  int outliers = 0;           ///< removed by the statistical filter
  int object_points = 0;      ///< the object at full resolution, with normals
  int region_points = 0;      ///< after cropping and the curvature filter
  int output_points = 0;      ///< after downsampling: what the planner gets
  std::string normals;        ///< "file", "faces", "samples" or "estimated (k = 20, viewpoint)"
  bool single_view = false;   ///< normals were oriented towards a sensor
  double downsample_leaf = 0; ///< voxel size of the downsampling, 0 when none
  double noise = 0;           ///< the noise used for the confidences (given or estimated), 0 when none
  /// A file's normals that disagreed with the front end's orientation, and whether they were all
  /// re-oriented for it (more than kReorientFraction disagreed); -1 when not checked.
  int file_normals_disagreeing = -1;
  /// True when all of a file's normals were re-oriented (see file_normals_disagreeing).
  bool file_normals_reoriented = false;
  /// The points that check looked at: all of them, or a sample of 1,000 that agreed with the
  /// front end's outward orientation at every point (then the rest were not checked); -1 when
  /// not checked.
  int file_normals_checked = -1;
  /// The completion used: "none", "symmetry", "horizontal symmetry", "two symmetries" (both
  /// planes: an object lying on its side), "cylinder", "sphere" or "box".
  std::string completion = "none";
  /// Why it was chosen, in a few words ("a single view over a removed table: completed by
  /// default (--complete none turns it off)", "a single view with no support: not completed
  /// (...)", "not completed: no completion explains the view (...)").
  std::string completion_reason;
  int predicted_points = 0;   ///< points the completion added, at full resolution
  /// Share of the added points that lie where the sensor saw empty space (the visibility score
  /// the completion was chosen by); -1 without completion.
  double completion_free_space = -1;
  /// Each completion candidate tried, with its figures, for the summary.
  std::string completion_candidates;
  /// The support's up direction: a removed table's normal (towards the sensor's side), or
  /// PipelineOptions::up; zero when there is neither. Pictures are drawn in its frame.
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  /// The removed table, n . x + d = 0 with unit n = up: the object lies where n . x + d > 0.
  std::optional<Eigen::Vector4d> table;
  /// Points left out as contacts because they lie within table_clearance of the table.
  int table_clearance_excluded = 0;
  double completion_ms = 0;   ///< time spent completing the view
  double normals_ms = 0;      ///< time spent estimating and orienting normals
  double total_ms = 0;        ///< time of the whole pipeline
  /// One step's wall time.
  struct StageTime {
    std::string name;  ///< "finite", "plane", "cluster", "outliers", "normals", "completion", ...
    double ms = 0;     ///< wall time of the step, milliseconds
  };
  /// Each step's wall time, in the order they ran ("finite", "orientation_check", "plane",
  /// "cluster", "outliers", "normals", "completion", "crop", "downsampling", "confidence"; merged
  /// views sum each step over the views). Their sum is total_ms but for the checks between steps.
  std::vector<StageTime> stages;
};

/// The points the planner gets.
struct PreparedObject {
  Eigen::Matrix3Xd points;       ///< the region, downsampled
  Eigen::Matrix3Xd normals;      ///< unit, outward
  Eigen::VectorXd curvature;     ///< surface variation per point (0 when not estimated)
  /// How far each normal can be trusted, for ObjectModel: the error bound (radians) is 0 for a
  /// mesh's faces and a file's normals, the estimator's own evidence for estimated normals
  /// (PipelineOptions::normal_confidence); the orientation confidence is 1 but where the
  /// surface's other side lies within a few noise widths, or where a file's normal disagrees
  /// with the front end's orientation.
  NormalUncertainty uncertainty;
  std::vector<int> source_index; ///< index of each point in the input (file) order (-1: added)
  /// Per point: seen by the sensor (true) or predicted by the completion (false), for
  /// ObjectModelOptions::observed.
  std::vector<bool> observed;
  /// Centroid and largest centroid distance of the whole object at full resolution, so that the
  /// torque reference does not move when the region is cropped (DESIGN.md conventions).
  Eigen::Vector3d torque_reference = Eigen::Vector3d::Zero();
  /// The largest distance of a point of the whole object from torque_reference (input units).
  double torque_scale = 1.0;
  /// The whole object at full resolution (seen and predicted points, before the crop and the
  /// downsampling): what a hand placed on the planner's points must not collide with. With
  /// estimated normals (a sensor's cloud) each point is moved onto the plane through its 30
  /// nearest, so that the hand meets the surface rather than the sensor's noise. Empty unless
  /// PipelineOptions::keep_object_points.
  Eigen::Matrix3Xd object_points;
  /// What each step did.
  PipelineReport report;
};

/// Turns what a file holds into the planner's points: NaN removal; for meshes, face normals or
/// surface samples; for clouds without normals, optional plane removal and clustering, outlier
/// removal, normal estimation (PCL, on `threads` cores) and orientation; then the grasp region
/// (crop, curvature) and downsampling. Throws std::invalid_argument with the offending value on
/// bad options, on a finite coordinate beyond kMaxCoordinate and on input that leaves nothing
/// ("all 307200 points are NaN", "the region holds 0 of 13704 points").
PreparedObject PrepareObject(const Surface& surface, const PipelineOptions& options);

/// Several registered views of one object (same frame): each view's normals are estimated and
/// oriented towards its own sensor origin (each needs one: a PCD VIEWPOINT or the file's normals),
/// then the views are merged into one complete object and prepared as above.
PreparedObject PrepareViews(const std::vector<Surface>& views, const PipelineOptions& options);

}  // namespace fcgrasp::frontend
