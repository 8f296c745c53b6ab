#pragma once

// The tool's view of the hand library (hand/): a hand loaded from its URDF, placed on each
// planned grasp's contacts. The library needs urdfdom, KDL and FCL, whose relocations every
// start of the executable would pay; like the point-cloud stages, it is reached through the
// plugin (pipeline.h), loaded when `plan --hand` first needs it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fcgrasp/frontend/export.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::apps {

/// A hand placed on a grasp's contacts.
struct PlacedHand {
  /// The hand's root link (its palm) in the object's frame.
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  /// Per finger, in the hand's order: its tip link, the contact it touches (its position in the
  /// grasp's contacts) and the distance of its sphere's centre from that contact's p + r n
  /// (input units).
  struct Finger {
    std::string tip_link;
    int contact = -1;
    double tip_error = 0.0;
  };
  std::vector<Finger> fingers;
  /// Every moving joint, finger by finger from the root: its name and value (radians, or metres
  /// for a prismatic joint).
  std::vector<std::pair<std::string, double>> joints;
  /// The same joints at the pre-grasp: the palm where it is, each tip 2 cm back along its
  /// contact's normal (hand/include/fcgrasp/hand/pre_grasp.h).
  std::vector<std::pair<std::string, double>> pre_grasp_joints;
  /// The smallest distance of a joint from either of its limits.
  double limit_margin = 0.0;
  /// The smallest distance from the object's points to the palm and the non-distal links.
  double clearance = 0.0;
  /// Its collision boxes and tip spheres at the grasp, in the object's frame (--svg, --export-ply).
  frontend::HandShapes shapes;
};

/// What `plan --hand` found (hand_grasps.h's PlanHandGrasps).
struct HandSearch {
  /// The planner's last answer, its grasps those the hand reached.
  SynthesisResult result;
  /// One per grasp of result.grasps.
  std::vector<PlacedHand> hands;
  /// Planned grasps tried, and what became of them (DescribeHandGrasps).
  int tried = 0;
  std::string summary;
};

/// The clearance `plan --hand` keeps by default (hand::CollisionOptions::clearance's default).
constexpr double kHandClearance = 0.002;

/// A hand, loaded once.
class HandPlacer {
 public:
  virtual ~HandPlacer() = default;
  /// The URDF's robot name.
  virtual const std::string& name() const = 0;
  /// Its fingertips, one per finger: a grasp needs as many contacts.
  virtual int fingers() const = 0;
  /// Up to options.grasps grasps of `object` the hand reaches free of collisions with
  /// `obstacle` (the object at full resolution) and with `table` (n . x + d = 0, the object on
  /// its positive side) when given, within options.time_limit_s for planning and placing; the
  /// palm and the non-distal links keep `clearance` (input units) from the obstacle.
  virtual HandSearch Search(const ObjectModel& object, const SynthesisOptions& options,
                            const Eigen::Matrix3Xd& obstacle,
                            const std::optional<Eigen::Vector4d>& table,
                            double clearance) const = 0;
};

/// What a build without the hand library (FCGRASP_BUILD_HAND=OFF) says to `plan --hand`.
inline constexpr const char* kNoHandLibrary =
    "this build of fcgrasp has no hand library (configured with -DFCGRASP_BUILD_HAND=OFF, as "
    "./dev.sh demo does; ./dev.sh build builds it)";

/// The hand of the URDF at `path`, with these tip links (empty: its leaf links). Throws
/// std::invalid_argument with the file and the reason when it cannot be read or is no hand
/// (hand_model.h), and std::runtime_error when this build has no hand library.
std::unique_ptr<HandPlacer> LoadHandPlacer(const std::string& path,
                                           const std::vector<std::string>& tips);

}  // namespace fcgrasp::apps
