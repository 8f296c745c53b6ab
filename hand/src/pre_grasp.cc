#include "fcgrasp/hand/pre_grasp.h"

#include <cmath>
#include <stdexcept>

#include "fcgrasp/hand/hand_collision.h"

namespace fcgrasp::hand {

std::optional<std::vector<Eigen::VectorXd>> PreGrasp(const HandModel& hand,
                                                     const HandPlacement& placement,
                                                     const Eigen::Matrix3Xd& points,
                                                     const Eigen::Matrix3Xd& normals,
                                                     const PlacementOptions& options,
                                                     const Eigen::Matrix3Xd* object,
                                                     double standoff, std::string* why) {
  const size_t n = hand.fingers().size();
  if (!(std::isfinite(standoff) && standoff >= 0)) {
    throw std::invalid_argument("the pre-grasp's stand-off must be finite and >= 0, got " +
                                std::to_string(standoff));
  }
  if (static_cast<size_t>(points.cols()) != n || static_cast<size_t>(normals.cols()) != n ||
      placement.finger.size() != n || placement.joints.size() != n) {
    throw std::invalid_argument("a pre-grasp needs one contact and one finger's joints per "
                                "finger of the hand (" + std::to_string(n) + ")");
  }
  HandPlacement open = placement;
  const Eigen::Isometry3d to_palm = placement.palm.inverse();
  for (size_t c = 0; c < n; ++c) {
    const int f = placement.finger[c];
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::Vector3d target =
        points.col(static_cast<Eigen::Index>(c)) +
        (finger.tip_radius + standoff) * normals.col(static_cast<Eigen::Index>(c));
    const double left =
        hand.ReachTip(f, to_palm * target, &open.joints[static_cast<size_t>(f)], true);
    if (!(left <= options.tolerance)) {
      if (why) *why = kPreGraspReason + finger.tip_link + " cannot stand back from its contact";
      return std::nullopt;
    }
  }
  static const Eigen::Matrix3Xd kNone(3, 0);
  const std::string collision =
      FindCollision(hand, open, object ? *object : kNone, options.collision);
  if (!collision.empty()) {
    if (why) *why = kPreGraspReason + collision;
    return std::nullopt;
  }
  return open.joints;
}

}  // namespace fcgrasp::hand
