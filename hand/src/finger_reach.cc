// A finger's inverse kinematics for its tip's position: damped least squares (Wampler 1986;
// Buss 2004) on the tip's position Jacobian (from KDL's segment poses), each step clamped to the
// joint limits.
// KDL's own position solvers (ChainIkSolverPos_LMA, _NR_JL) solve for a full 6D pose; a fingertip
// sphere touches its contact from any orientation, so only its centre's position is asked for.
#include <kdl/chain.hpp>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "chains.h"
#include "fcgrasp/hand/hand_model.h"

namespace fcgrasp::hand {
namespace {

constexpr int kIterations = 200;
constexpr double kDamping = 0.005;  // metres: the step's damping, about a fingertip's size / 2
constexpr double kConverged = 1e-6;  // metres
constexpr double kStall = 1e-3;      // share of the distance gained per step ...
constexpr int kStallSteps = 5;       // ... below which, this many times in a row, it stops

Eigen::Vector3d ToEigen(const KDL::Vector& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

// The tip's position and, when `jac` is given, its 3 x n position Jacobian, in one pass over the
// chain's segments (KDL's Segment::pose): a revolute joint moves the tip at axis x (tip -
// origin), a prismatic one along its axis, both taken in the root's frame where the segment
// starts, as the joint's axis and origin are given in that frame. KDL's ChainFkSolverPos and
// ChainJntToJacSolver each walk the chain again, and took three quarters of a placement's time
// together.
Eigen::Vector3d TipAndJacobian(const KDL::Chain& chain, const Eigen::VectorXd& q,
                               Eigen::Matrix3Xd* jac) {
  // Each joint's axis and origin in the root's frame, and whether it slides.
  thread_local std::vector<Eigen::Vector3d> axes, origins;
  thread_local std::vector<char> slides;
  axes.clear();
  origins.clear();
  slides.clear();
  KDL::Frame f = KDL::Frame::Identity();
  Eigen::Index j = 0;
  for (const KDL::Segment& segment : chain.segments) {
    const KDL::Joint& joint = segment.getJoint();
    if (joint.getType() == KDL::Joint::None) {
      f = f * segment.pose(0.0);
      continue;
    }
    if (jac) {
      axes.push_back(ToEigen(f.M * joint.JointAxis()));
      origins.push_back(ToEigen(f * joint.JointOrigin()));
      const KDL::Joint::JointType type = joint.getType();
      slides.push_back(type == KDL::Joint::TransAxis || type == KDL::Joint::TransX ||
                       type == KDL::Joint::TransY || type == KDL::Joint::TransZ);
    }
    f = f * segment.pose(q(j++));
  }
  const Eigen::Vector3d tip = ToEigen(f.p);
  if (jac) {
    jac->resize(3, j);
    for (Eigen::Index k = 0; k < j; ++k) {
      const size_t at = static_cast<size_t>(k);
      jac->col(k) = slides[at] ? axes[at] : axes[at].cross(tip - origins[at]);
    }
  }
  return tip;
}

// One descent from `*q`; returns the distance left.
double Descend(const KDL::Chain& chain, const Finger& finger, const Eigen::Vector3d& target,
               Eigen::VectorXd* q) {
  *q = q->cwiseMax(finger.lower).cwiseMin(finger.upper);
  Eigen::Matrix3Xd j;
  Eigen::VectorXd step(q->size()), next(q->size());
  double before = std::numeric_limits<double>::infinity();
  int slow = 0;
  for (int it = 0; it < kIterations; ++it) {
    const Eigen::Vector3d e = target - TipAndJacobian(chain, *q, &j);
    const double left = e.norm();
    if (left < kConverged) break;
    // Stalled: kStallSteps steps in a row gaining less than kStall of the distance (against a
    // limit, or at the nearest the finger gets).
    slow = left > before * (1.0 - kStall) ? slow + 1 : 0;
    if (slow >= kStallSteps) break;
    before = left;
    const Eigen::Matrix3d a = j * j.transpose() + kDamping * kDamping * Eigen::Matrix3d::Identity();
    step.noalias() = j.transpose() * a.ldlt().solve(e);
    next = (*q + step).cwiseMax(finger.lower).cwiseMin(finger.upper);
    if ((next - *q).norm() < 1e-12) break;  // pinned at the limits
    *q = next;
  }
  return (target - TipAndJacobian(chain, *q, nullptr)).norm();
}

}  // namespace

double HandModel::ReachTip(int f, const Eigen::Vector3d& target, Eigen::VectorXd* q,
                           bool restart) const {
  if (f < 0 || f >= static_cast<int>(fingers_.size())) {
    throw std::invalid_argument("finger " + std::to_string(f) + " of " + std::to_string(fingers_.size()));
  }
  if (!q) throw std::invalid_argument("ReachTip needs joint values to start from and to fill");
  const Finger& finger = fingers_[static_cast<size_t>(f)];
  const KDL::Chain& chain = chains_->chain[static_cast<size_t>(f)];
  if (q->size() != finger.lower.size()) *q = 0.5 * (finger.lower + finger.upper);
  Eigen::VectorXd from_seed = *q;
  const double seeded = Descend(chain, finger, target, &from_seed);
  Eigen::VectorXd from_middle = 0.5 * (finger.lower + finger.upper);
  const double middle = !restart || seeded < kConverged ? seeded + 1.0
                                                        : Descend(chain, finger, target, &from_middle);
  *q = seeded <= middle ? from_seed : from_middle;
  return std::min(seeded, middle);
}

}  // namespace fcgrasp::hand
