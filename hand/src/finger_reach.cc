// A finger's inverse kinematics for its tip's position: damped least squares (Wampler 1986;
// Buss 2004) on the three position rows of KDL's Jacobian, each step clamped to the joint limits.
// KDL's own position solvers (ChainIkSolverPos_LMA, _NR_JL) solve for a full 6D pose; a fingertip
// sphere touches its contact from any orientation, so only its centre's position is asked for.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <limits>
#include <stdexcept>
#include <string>

#include "chains.h"
#include "fcgrasp/hand/hand_model.h"

namespace fcgrasp::hand {
namespace {

constexpr int kIterations = 200;
constexpr double kDamping = 0.005;  // metres: the step's damping, about a fingertip's size / 2
constexpr double kConverged = 1e-6;  // metres
constexpr double kStall = 1e-3;      // share of the distance gained per step ...
constexpr int kStallSteps = 5;       // ... below which, this many times in a row, it stops

// One descent from `*q`; returns the distance left.
double Descend(const KDL::Chain& chain, const Finger& finger, const Eigen::Vector3d& target,
               Eigen::VectorXd* q) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);
  const unsigned n = chain.getNrOfJoints();
  KDL::JntArray joints(n);
  KDL::Jacobian jac(n);
  KDL::Frame tip;
  *q = q->cwiseMax(finger.lower).cwiseMin(finger.upper);
  double before = std::numeric_limits<double>::infinity();
  int slow = 0;
  for (int it = 0; it < kIterations; ++it) {
    joints.data = *q;
    fk.JntToCart(joints, tip);
    const Eigen::Vector3d e = target - Eigen::Vector3d(tip.p.x(), tip.p.y(), tip.p.z());
    const double left = e.norm();
    if (left < kConverged) break;
    // Stalled: kStallSteps steps in a row gaining less than kStall of the distance (against a
    // limit, or at the nearest the finger gets).
    slow = left > before * (1.0 - kStall) ? slow + 1 : 0;
    if (slow >= kStallSteps) break;
    before = left;
    jac_solver.JntToJac(joints, jac);
    const Eigen::MatrixXd j = jac.data.topRows(3);
    const Eigen::Matrix3d a = j * j.transpose() + kDamping * kDamping * Eigen::Matrix3d::Identity();
    const Eigen::VectorXd step = j.transpose() * a.ldlt().solve(e);
    const Eigen::VectorXd next = (*q + step).cwiseMax(finger.lower).cwiseMin(finger.upper);
    if ((next - *q).norm() < 1e-12) break;  // pinned at the limits
    *q = next;
  }
  joints.data = *q;
  fk.JntToCart(joints, tip);
  return (target - Eigen::Vector3d(tip.p.x(), tip.p.y(), tip.p.z())).norm();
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
