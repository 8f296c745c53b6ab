// The point-cloud pipeline's stages, one file each (cloud_pipeline.cc runs them in order).
// Eigen types only: each stage that needs PCL converts the points itself (pcl_cloud.h), so that
// PCL's headers stay in the stages' files.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <stdexcept>
#include <vector>

#include "fcgrasp/frontend/cloud_pipeline.h"

namespace fcgrasp::frontend::internal {

/// Throws std::invalid_argument with the arguments written one after another.
template <typename... Args>
[[noreturn]] void Fail(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  throw std::invalid_argument(s.str());
}

// plane_removal.cc

/// Removes the largest plane (RANSAC on a subsample of at most 50,000 points, then every point
/// within `distance` of it) and the points on its far side from the sensor (without one, the
/// side with fewer points); returns how many points went, and the plane in `plane` when given:
/// unit normal n towards the kept side and offset d, so that n . x + d is a height above it.
/// Fails when no plane is found.
int RemovePlane(const Eigen::Matrix3Xd& p, const std::optional<Eigen::Vector3d>& sensor,
                double distance, std::vector<int>* idx, Eigen::Vector4d* plane = nullptr);

// clustering.cc

/// Median distance from a point to its nearest neighbour over a subsample of at most 2,000 of
/// the points `idx`: the scan's resolution.
double MedianSpacing(const Eigen::Matrix3Xd& p, const std::vector<int>& idx);

/// Euclidean clustering with `tolerance`; keeps the cluster `o.cluster` chooses in `idx` and
/// returns the number of clusters found. Fails when there is none of o.min_cluster_points.
int KeepCluster(const Eigen::Matrix3Xd& p, const PipelineOptions& o, double tolerance,
                std::vector<int>* idx);

// surface_smoothing.cc

/// Neighbours of each point in SmoothSurface's plane fits.
constexpr int kSmoothingNeighbours = 30;

/// `points` each moved onto the plane fitted through its kSmoothingNeighbours nearest (a
/// hand's obstacle without the sensor's noise); a point whose neighbours span no plane stays.
Eigen::Matrix3Xd SmoothSurface(const Eigen::Matrix3Xd& points, int threads);

// outlier_removal.cc

/// Statistical outlier removal (o.outlier_neighbours, o.outlier_stddev); returns how many went.
/// An organised cloud (`width` x `height` > 1, in its sensor's frame) finds the neighbours
/// through its pixel grid.
int RemoveOutliers(const Eigen::Matrix3Xd& p, const PipelineOptions& o, std::vector<int>* idx,
                   int width = 0, int height = 0);

// normal_estimation.cc

/// The neighbourhoods that normal estimation searched on a set of points (its k nearest, or its
/// radius when > 0), each as PCL's search returned it: point i's are count[i] indices from
/// index[offset[i]]. The normals' bounds search the same points with the same parameters, and
/// take these instead. Empty: none kept.
struct Neighbourhoods {
  int k = 0;
  double radius = 0.0;
  std::vector<long> offset;
  std::vector<int> count;
  std::vector<int> index;
  /// Whether these are the neighbourhoods of `points` points searched with k / radius.
  bool Cover(Eigen::Index points, int k_asked, double radius_asked) const {
    return static_cast<Eigen::Index>(count.size()) == points && points > 0 &&
           radius == radius_asked && (radius_asked > 0 || k == k_asked);
  }
};

/// PCA normals of the points `idx` (k nearest or a radius, on o.threads cores) oriented towards
/// `sensor` when there is one, outward otherwise; the surface variation in `curvature`. Points
/// whose normal cannot be estimated are dropped from `idx`. The neighbourhoods searched go to
/// `neighbourhoods` when given, when no point was dropped (their indices are the kept points').
/// When `p` is an organised cloud (`width` x `height` > 1) in its sensor's frame, the neighbours
/// come from its pixel grid (PixelNeighbours, exact), a k-d tree's only where it cannot
/// guarantee them; `pixel_searches` counts the former.
void EstimateNormals(const Eigen::Matrix3Xd& p, const PipelineOptions& o,
                     const std::optional<Eigen::Vector3d>& sensor, std::vector<int>* idx,
                     Eigen::Matrix3Xd* normals, Eigen::VectorXd* curvature,
                     Neighbourhoods* neighbourhoods = nullptr, int width = 0, int height = 0,
                     int* pixel_searches = nullptr);

// downsampling.cc

/// One real point per occupied voxel (the one nearest the voxel's centre), the voxel size
/// searched for so that about `target` points remain (all when target <= 0 or fewer points).
/// Returns column indices of `pts`, sorted; the voxel size in `leaf_out` (0 when none).
std::vector<int> Downsample(const Eigen::Matrix3Xd& pts, int target, double* leaf_out);

// normal_orientation.cc

/// Outward orientation of a complete object's normals (visibility votes from 64 directions, then
/// propagation over the neighbour graph, Hoppe et al. 1992); `local_neighbours` is the
/// neighbourhood that decides walls seen from both sides. `accurate_axes`: the normals' lines are
/// exact (a file's), so the visibility test can be as fine as the points' own scatter. Zero or
/// NaN normals stay zero.
void OrientOutward(const Eigen::Matrix3Xd& points, int local_neighbours, Eigen::Matrix3Xd* normals,
                   bool accurate_axes = false);

/// What OrientLikeTheFrontEnd found.
struct FileOrientation {
  int disagreeing = 0;      ///< the file's normals that the front end would orient the other way
  bool reoriented = false;  ///< all replaced by the front end's orientation
  int sampled = 0;          ///< > 0: only a sample of this many was checked, and it agreed
};

/// The outward orientation of a file's normals is checked on a sample of this many points first;
/// it stands when none of them faces away from the views that see it (normal_orientation.cc).
constexpr int kOrientationSample = 1000;

/// A file's normals checked against the front end's own orientation of the same lines: towards
/// `sensor` when there is one, outward otherwise. When more than kReorientFraction of them
/// disagree, every normal is replaced by the front end's orientation of it; otherwise each one
/// that disagrees is marked in `disagrees`. Neither happens where the front end's orientation
/// is the less consistent of the two between neighbours (a one-sided sheet, which is seen from
/// both sides): the file's normals then stand, unmarked.
FileOrientation OrientLikeTheFrontEnd(const Eigen::Matrix3Xd& points,
                                      const std::optional<Eigen::Vector3d>& sensor,
                                      int local_neighbours, Eigen::Matrix3Xd* normals,
                                      std::vector<char>* disagrees);

// normal_confidence.cc

/// The upper median of `v` (its element at size / 2 in order), 0 when empty.
double Median(std::vector<double> v);

/// Each normal's error bound and orientation confidence (PreparedObject).
struct NormalConfidence {
  Eigen::VectorXd error;        ///< radians
  Eigen::VectorXd orientation;  ///< probability in [0.5, 1]
  double noise = 0.0;           ///< the noise used, given or estimated
};

/// The confidence of the estimated normals at `queries` (columns of `points`), from the
/// neighbourhoods the estimator used (k nearest, or `radius` when > 0) over the whole object
/// `points` with its normals; `noise` <= 0 is estimated. `searched`: the normal estimation's
/// neighbourhoods, used instead of a search when they Cover these points and parameters.
/// `sensor`: a single view's origin. A depth sensor's noise lies along its rays, so a surface
/// facing it scatters by the full depth noise and one seen at a grazing angle by less: the
/// misfit test then takes each point's noise as the depth noise (`noise`, or estimated) times
/// the cosine of its incidence. The returned `noise` is the given one, or the median residual
/// along the normals either way (the orientation's width and the report use it).
NormalConfidence EstimateNormalConfidence(const Eigen::Matrix3Xd& points,
                                          const Eigen::Matrix3Xd& normals,
                                          const std::vector<int>& queries, int neighbours,
                                          double radius, double noise, int threads,
                                          const Neighbourhoods* searched = nullptr,
                                          const std::optional<Eigen::Vector3d>& sensor = {});

// sensor_view.cc

/// What one depth sensor saw, as a depth image around the object: per pixel of a virtual pinhole
/// camera at the sensor origin, looking at the object, the nearest depth returned there. It
/// tells whether a point the completion predicts could be there (DESIGN of Bohg et al. 2011: a
/// point in front of a measured depth lies in space the sensor saw empty).
class SensorView {
 public:
  /// `p` columns `idx`: every point the sensor returned (the table too); `target`: the object's
  /// centre, which the virtual camera looks at; `pixel`: the angle of a pixel (radians), about
  /// the scan's spacing over its distance; `extent`: the object's size, which the image covers
  /// twice over.
  SensorView(const Eigen::Matrix3Xd& p, const std::vector<int>& idx, const Eigen::Vector3d& sensor,
             const Eigen::Vector3d& target, double pixel, double extent);

  enum class Seen {
    kFree,     ///< the sensor saw past it: a measured depth lies beyond it by more than tolerance
    kSurface,  ///< within tolerance of a measured depth
    kHidden,   ///< behind what the sensor saw
    kUnknown,  ///< outside the image, or no depth measured near its pixel
  };
  /// Where `q` lies, with depth `tolerance` (input units).
  Seen Classify(const Eigen::Vector3d& q, double tolerance) const {
    return ClassifyInCamera(ToCamera(q), tolerance);
  }
  /// `q` in the image's frame: x and y across the viewing axis, z along it from the sensor.
  Eigen::Vector3d ToCamera(const Eigen::Vector3d& q) const { return axes_ * (q - sensor_); }
  /// Where the point at `c` in the image's frame (ToCamera) lies: a search that moves points
  /// along a line moves them along a line in that frame too, and transforms none of them.
  /// Inline: the mirror search asks it for every subsampled point of every plane it scores
  /// (about 2 million times on the mug scan).
  Seen ClassifyInCamera(const Eigen::Vector3d& c, double tolerance) const {
    int u, v;
    if (!Pixel(c, &u, &v)) return Seen::kUnknown;
    if (u < 1 || v < 1 || u >= width_ - 1 || v >= height_ - 1) return Seen::kUnknown;
    // The nearest depth over the pixel and its 8 neighbours: a point is called free only when
    // the sensor saw past it all around, so that a silhouette's edge does not count against it.
    const float nearest = depth_[static_cast<size_t>(v) * width_ + u];
    if (!std::isfinite(nearest)) return Seen::kUnknown;
    if (nearest > c.z() + tolerance) return Seen::kFree;
    if (nearest >= c.z() - tolerance) return Seen::kSurface;
    return Seen::kHidden;
  }
  /// A direction in the image's frame.
  Eigen::Vector3d DirectionToCamera(const Eigen::Vector3d& d) const { return axes_ * d; }
  const Eigen::Vector3d& sensor() const { return sensor_; }

 private:
  // The pixel of a point in camera coordinates `c`; false outside the image or behind.
  bool Pixel(const Eigen::Vector3d& c, int* u, int* v) const {
    if (!(c.z() > 0)) return false;
    // In doubles first: a point nearly beside the sensor projects beyond any int.
    const double x = std::floor((c.x() / c.z() - u0_) / pixel_);
    const double y = std::floor((c.y() / c.z() - v0_) / pixel_);
    if (!(x >= 0 && y >= 0 && x < width_ && y < height_)) return false;
    *u = static_cast<int>(x);
    *v = static_cast<int>(y);
    return true;
  }

  Eigen::Vector3d sensor_;
  Eigen::Matrix3d axes_;  // rows: image x, image y, the viewing axis
  double pixel_ = 0.0;
  int width_ = 0, height_ = 0;
  double u0_ = 0.0, v0_ = 0.0;  // image coordinates (tangent units) of pixel (0, 0)
  // Per pixel away from the border, the nearest depth over it and its 8 neighbours; +inf where
  // none.
  std::vector<float> depth_;
};

// completion.cc, completion_symmetry.cc, completion_primitive.cc

/// Where an object stands: heights are up . x + offset (a removed table's plane), or along
/// `up` alone when there is no table (offset from the lowest seen point).
struct Support {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  bool table = false;  ///< the offset is a table's: nothing lies below height 0
  double Height(const Eigen::Vector3d& q) const { return up.dot(q) + offset; }
};

/// A candidate whose added points lie in seen-empty space more often than this contradicts the
/// view. Edges of a correct shape fall there at a few percent (the depth image's pixels are the
/// spacing wide, and a silhouette's pixels mix object and background).
constexpr double kMaxFreeSpace = 0.15;

/// What every completion candidate works from.
struct ViewToComplete {
  const Eigen::Matrix3Xd& points;   ///< the seen object, full resolution
  const Eigen::Matrix3Xd& normals;  ///< towards the sensor
  const SensorView& view;
  Support support;
  double spacing = 0.0;    ///< the scan's resolution (median neighbour distance)
  double tolerance = 0.0;  ///< depth tolerance of the visibility test and of the fits
  /// The normal estimation's neighbourhood (k nearest, or a radius when > 0) and the noise
  /// (<= 0: estimated), for the seen normals' bounds (EstimateNormalConfidence).
  int neighbours = 100;
  double radius = 0.0;
  double noise = 0.0;
  int threads = 0;  ///< for the bounds' neighbourhoods (0: one per core)
  /// The normal estimation's neighbourhoods of `points` (null or empty: searched again).
  const Neighbourhoods* neighbourhoods = nullptr;
};

/// One candidate completion: the points it adds and how well it explains the view.
struct CompletedShape {
  /// "symmetry", "horizontal symmetry", "two symmetries", "spine symmetry", "cylinder",
  /// "sphere", "box"
  std::string name;
  Eigen::Matrix3Xd points;         ///< the added (predicted) points
  Eigen::Matrix3Xd normals;        ///< their outward normals
  std::vector<int> origin;         ///< per added point: the seen point it mirrors, or -1
  /// Error bound (radians) of the added normals: a primitive's points' own (its fit's), or what
  /// a mirror adds to the bound of each point it mirrors (its plane's uncertainty).
  double normal_error = 0.0;
  /// Per added point, when not empty: its own error bound in place of normal_error (a point
  /// mirrored about two planes adds both planes' errors).
  std::vector<double> point_error;
  double free_space = 1.0;         ///< share of the added points in space the sensor saw empty
  double fit = 0.0;                ///< share of the seen points the shape explains
  std::string failure;             ///< why it does not explain the view; empty when it does
};

/// The view's mirror images: about the plane, among those that contain the up direction, that
/// the visibility test finds most plausible and that adds the most hidden surface ("symmetry"),
/// and about the horizontal plane, between the support and the view's top, that it finds most
/// plausible ("horizontal symmetry": an object lying on its side, a drill, a hammer, a banana,
/// is symmetric about the plane halfway up), and, when both explain something, about both
/// ("two symmetries": each image and their composition, the far side of a lying object), and
/// about a lying elongated object's spine (MirrorAboutSpine, with the horizontal plane when its
/// image's free space passes).
std::vector<CompletedShape> CompleteByMirrors(const ViewToComplete& v);

/// `mirrored` (an image of v.points, column for column, with its normals) kept as a
/// completion, as the mirrors' images are: the points the sensor does not contradict and that
/// are not on the seen surface, its free-space share, and its normal error (`plane_error`, or
/// the image's median disagreement with the seen normals where it meets them, if larger).
CompletedShape KeepMirrorImage(const ViewToComplete& v, const Eigen::Matrix3Xd& mirrored,
                               const Eigen::Matrix3Xd& mirrored_normals, double plane_error,
                               CompletedShape out);

/// Two mirrors' images of the view kept as a completion: column i, n + i and 2n + i of
/// `images` (3n columns) are seen point i's images about the first mirror, the second, and
/// both one after the other. The points the sensor does not contradict and that are not on the
/// seen surface are kept, each with the bound error(i, image) (image 0, 1 or 2), and the
/// images' free-space share; normal_error is the caller's.
CompletedShape KeepImages(const ViewToComplete& v, const Eigen::Matrix3Xd& images,
                          const Eigen::Matrix3Xd& image_normals,
                          const std::function<double(int, int)>& error, CompletedShape out);

/// A mirror plane d . x = t, and what its uncertainty turns a mirrored normal by.
struct MirrorPlane {
  Eigen::Vector3d d = Eigen::Vector3d::UnitZ();
  double t = 0.0;
  double error = 0.0;
};

/// A lying elongated object (a banana, a hammer's handle) mirrored about its spine ("spine
/// symmetry"): about the vertical plane through the top ridge of each cross-section, across
/// the ridge's own direction there, so that a curved object's far side is its near side's
/// image; and, when `horizontal` is given (its image explains the view), about that plane too,
/// each image alone and one after the other, as "two symmetries" does, for the underside. Fails
/// when the footprint is not elongated, the object stands taller than half its length, or the
/// spine's image alone lies in seen-empty space more than kMaxFreeSpace.
CompletedShape MirrorAboutSpine(const ViewToComplete& v, const std::optional<MirrorPlane>& horizontal);

/// A cylinder, a sphere and a box fitted to the view (PCL's RANSAC models), each with its
/// unseen surface sampled at the spacing.
std::vector<CompletedShape> CompleteByPrimitives(const ViewToComplete& v);

/// PCL's console silenced while it lives: RANSAC's degenerate samples are expected in the
/// primitives' fits (a box's face often has collinear triples), and PCL prints each one as an
/// error. It is set and restored by the thread that runs the completion, around every thread it
/// starts, since the level is one global.
class QuietPcl {
 public:
  QuietPcl();
  ~QuietPcl();
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  int before_;
};

/// The candidates of `how` (not kNone), the best one chosen; throws CompletionFailed naming each
/// candidate's figures when none explains the view.
CompletedShape CompleteView(const ViewToComplete& v, Completion how, std::string* candidates);

/// A single view completed as PipelineOptions `o` asks (o.complete, not kNone): `points`, its
/// `normals` (towards `sensor`) and surface variation `curvature` are the seen object; columns
/// `finite` of `p` are all the sensor returned (the table too), `table` a removed table plane.
/// Throws std::invalid_argument on fewer than 30 points, CompletionFailed when the points are
/// not a surface or no candidate explains them (CompleteView).
CompletedShape CompleteSeenView(const Eigen::Matrix3Xd& p, const std::vector<int>& finite,
                                const Eigen::Vector3d& sensor,
                                const std::optional<Eigen::Vector4d>& table,
                                const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals,
                                const Eigen::VectorXd& curvature, const PipelineOptions& o,
                                std::string* candidates,
                                const Neighbourhoods* neighbourhoods = nullptr);

/// The share of `points` in space the sensor saw empty, and the points that are not, in `kept`
/// (those on the seen surface, when `on_surface` is given, there instead).
double FreeSpaceShare(const ViewToComplete& v, const Eigen::Matrix3Xd& points,
                      std::vector<int>* kept, std::vector<int>* on_surface = nullptr);

}  // namespace fcgrasp::frontend::internal
