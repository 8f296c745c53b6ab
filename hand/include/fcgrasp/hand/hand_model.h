#pragma once
// A multi-finger hand from its URDF: one kinematic chain per fingertip, from the URDF's root link
// (the palm) to the tip link, with each joint's limits and each fingertip's sphere.
//
// The URDF is parsed with urdfdom and each chain is built as an orocos KDL chain, the way ROS's
// kdl_parser builds its tree (a joint's axis and origin in its parent link, a segment per child
// link), but from urdfdom's model directly: kdl_parser pulls in roscpp and rosconsole, which the
// library and the tool do not otherwise need. KDL stays out of this header.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace fcgrasp::hand {

/// Which links are the fingertips, and their radii.
struct HandOptions {
  /// The fingertip links, one per finger; empty: every leaf link of the URDF (a link that is no
  /// joint's parent), by name in natural order (digits as numbers: link_3_tip, link_7_tip,
  /// link_11_tip, link_15_tip).
  std::vector<std::string> tips;
  /// Each tip's sphere radius (input units, > 0), in the order of `tips`; empty: each tip link's
  /// own collision sphere.
  std::vector<double> tip_radii;
};

/// One finger: the joints from the root to its tip, their limits and the tip's sphere.
struct Finger {
  /// The URDF link of the fingertip, the end of the chain.
  std::string tip_link;
  std::vector<std::string> joints;  ///< moving joints, root to tip
  /// `lower` and `upper`: the lower and the upper limit of each joint of `joints`.
  Eigen::VectorXd lower, upper;     ///< each joint's limits (radians, or metres when prismatic)
  /// Radius of the tip's sphere (input units): HandOptions::tip_radii's or the tip link's own.
  double tip_radius = 0.0;
};

/// A collision box of the hand, in the root link's frame.
struct LinkBox {
  std::string link;         ///< the URDF link whose collision box it is
  Eigen::Vector3d size;     ///< full edge lengths
  Eigen::Isometry3d pose;   ///< the box's centre and axes
  int finger = -1;          ///< -1: the root link's (the palm)
  bool distal = false;      ///< the link of the finger's last moving joint
};

/// A multi-finger hand from its URDF (see the top of this header): its fingers' kinematic
/// chains, joint limits and tip spheres, and its links' collision boxes. Copies share the
/// chains, which are never modified.
class HandModel {
 public:
  /// The hand of the URDF file at `path`. Throws std::invalid_argument with one line naming the
  /// problem: an unreadable file, a document urdfdom cannot parse, no tips, a tip that is not a
  /// link or not a leaf, a continuous, floating, planar or mimic joint on a finger (the chains
  /// need bounded, independent joints), a joint two fingers share, a tip without a sphere, or
  /// fewer than 4 fingers (the method needs n >= 4 contacts).
  static HandModel FromUrdfFile(const std::string& path, const HandOptions& options = {});
  /// The same from the URDF document itself (a `robot_description` string).
  static HandModel FromUrdfString(const std::string& urdf, const HandOptions& options = {});

  /// The URDF's robot name.
  const std::string& name() const;
  /// The URDF's root link: every pose is in its frame.
  const std::string& root_link() const;
  /// The fingers, one per tip, in the order of the tips; finger indices count in this order.
  const std::vector<Finger>& fingers() const;
  /// The moving joints of all fingers.
  int joint_count() const;

  /// The centre of finger `f`'s tip sphere, in the root link's frame, at joint values `q` (one
  /// per joint of the finger; not clamped to the limits). Throws std::invalid_argument on a bad
  /// finger index or a `q` of the wrong size.
  Eigen::Vector3d TipCentre(int f, const Eigen::VectorXd& q) const;

  /// Joint values of finger `f`, within its limits, that bring its tip sphere's centre to
  /// `target` (root link's frame), by damped least squares on the tip's position from `*q` (and,
  /// with `restart`, also from the middle of the limits when `*q` does not reach). Returns the
  /// distance left between the centre and the target; `*q` holds the values that reach closest.
  double ReachTip(int f, const Eigen::Vector3d& target, Eigen::VectorXd* q,
                  bool restart = true) const;

  /// Every collision box of the URDF's links (boxes only; the tips are spheres) at joint values
  /// `q`, one vector per finger, in the root link's frame.
  std::vector<LinkBox> Boxes(const std::vector<Eigen::VectorXd>& q) const;
  /// Finger `f`'s collision boxes alone at its joint values `q`, in the root link's frame (as
  /// Boxes gives them). Throws std::invalid_argument on a bad finger index or a `q` of the
  /// wrong size.
  std::vector<LinkBox> FingerBoxes(int f, const Eigen::VectorXd& q) const;

 private:
  struct Chains;
  HandModel() = default;
  std::string name_, root_;
  std::vector<Finger> fingers_;
  std::shared_ptr<const Chains> chains_;
};

}  // namespace fcgrasp::hand
