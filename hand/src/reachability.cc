#include "fcgrasp/hand/reachability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fcgrasp::hand {
namespace {

// Cell coordinates are packed 21 bits each (a million cells a side); a point further out is in
// no cell (kNoCell).
constexpr std::int64_t kBias = 1 << 20;
constexpr std::int64_t kNoCell = -1;
// Most postures sampled per finger: fewer steps for a finger of many joints (steps^joints).
constexpr double kMaxPostures = 20000;

std::int64_t Pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return ((x + kBias) << 42) | ((y + kBias) << 21) | (z + kBias);
}

// The largest angle between the finger's last link and -n at a contact, and the turn of the last
// joint that finds the link: a revolute joint moves the tip on a circle about its axis, whose
// centre the tips at q and q +- kTurn give. On the reference hand the distal box (27.5 mm wide,
// ending at the sphere's centre) stays off a flat surface touched within 61 degrees of the
// link's end (13.75 sin(a) < 12 mm); curved surfaces and the inverse kinematics' drift from the
// map's posture take some of that: in `fcgrasp bench hand`, 45 degrees gave grasps within 1 s
// on 8 of the 10 meshes, 60 degrees on 7 and 30 degrees on 7.
const double kEndCos = std::cos(45.0 * 3.14159265358979323846 / 180.0);
constexpr double kTurn = 0.05;

// The unit direction from the last joint's axis to the tip at `q`, or zero.
Eigen::Vector3d EndDirection(const HandModel& hand, int f, const Eigen::VectorXd& q,
                             const Eigen::Vector3d& tip) {
  Eigen::VectorXd a = q, b = q;
  a(a.size() - 1) += kTurn;
  b(b.size() - 1) -= kTurn;
  const Eigen::Vector3d pa = hand.TipCentre(f, a), pb = hand.TipCentre(f, b);
  // The circle's centre through tip, pa, pb: tip and its two neighbours are symmetric about the
  // radius through tip, so the centre lies along tip - (pa + pb) / 2, at distance r from tip
  // where the chord half-length s = |pa - pb| / 2 = r sin(kTurn).
  const Eigen::Vector3d inward = (pa + pb) / 2 - tip;
  const double s = (pa - pb).norm() / 2;
  if (!(inward.norm() > 1e-12) || !(s > 1e-12)) return Eigen::Vector3d::Zero();
  return -inward.normalized();
}

}  // namespace

ReachabilityMap::ReachabilityMap(const HandModel& hand, double cell, int steps) : cell_(cell) {
  if (!(cell > 0) || !std::isfinite(cell)) {
    std::ostringstream why;
    why << "reachability cell must be > 0, got " << cell;
    throw std::invalid_argument(why.str());
  }
  if (steps < 2)
    throw std::invalid_argument("reachability steps must be >= 2, got " + std::to_string(steps));
  const int n = static_cast<int>(hand.fingers().size());
  cells_.resize(static_cast<size_t>(n));
  joints_.resize(static_cast<size_t>(n));
  tips_.resize(static_cast<size_t>(n));
  ends_.resize(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::Index dof = finger.lower.size();
    const int finger_steps =
        std::max(2, std::min(steps, static_cast<int>(std::floor(std::pow(
                                        kMaxPostures, 1.0 / std::max<Eigen::Index>(1, dof))))));
    std::vector<int> digit(static_cast<size_t>(dof), 0);
    while (true) {
      Eigen::VectorXd q(dof);
      for (Eigen::Index j = 0; j < dof; ++j) {
        q(j) = finger.lower(j) + (finger.upper(j) - finger.lower(j)) *
                                     digit[static_cast<size_t>(j)] / (finger_steps - 1);
      }
      const Eigen::Vector3d tip = hand.TipCentre(f, q);
      const int index = static_cast<int>(joints_[f].size());
      joints_[f].push_back(q);
      tips_[f].push_back(tip);
      ends_[f].push_back(EndDirection(hand, f, q, tip));
      const Eigen::Vector3d c = tip / cell_;
      const std::int64_t x = std::llround(std::floor(c.x())), y = std::llround(std::floor(c.y())),
                         z = std::llround(std::floor(c.z()));
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) cells_[f][Pack(x + dx, y + dy, z + dz)].push_back(index);
      ++postures_;
      Eigen::Index j = 0;  // the next grid posture: count in base `steps`
      while (j < dof && ++digit[static_cast<size_t>(j)] == finger_steps)
        digit[static_cast<size_t>(j++)] = 0;
      if (j == dof) break;
    }
  }
}

std::int64_t ReachabilityMap::Key(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d c = (x / cell_).array().floor();
  if (!c.allFinite() || c.cwiseAbs().maxCoeff() >= static_cast<double>(kBias - 2)) return kNoCell;
  return Pack(std::llround(c.x()), std::llround(c.y()), std::llround(c.z()));
}

bool ReachabilityMap::Reaches(int f, const Eigen::Vector3d& x, const Eigen::Vector3d& n) const {
  return Posture(f, x, n) != nullptr;
}

const Eigen::VectorXd* ReachabilityMap::Posture(int f, const Eigen::Vector3d& x,
                                                const Eigen::Vector3d& n) const {
  const size_t finger = static_cast<size_t>(f);
  const auto& map = cells_.at(finger);
  const std::int64_t key = Key(x);
  if (key == kNoCell) return nullptr;
  const auto it = map.find(key);
  if (it == map.end()) return nullptr;
  int best = -1;
  double least = std::numeric_limits<double>::infinity();
  for (int k : it->second) {
    const Eigen::Vector3d& end = ends_[finger][static_cast<size_t>(k)];
    if (!end.isZero() && -end.dot(n) < kEndCos) continue;
    const double d2 = (tips_[finger][static_cast<size_t>(k)] - x).squaredNorm();
    if (d2 < least) {
      least = d2;
      best = k;
    }
  }
  return best < 0 ? nullptr : &joints_[finger][static_cast<size_t>(best)];
}

std::vector<size_t> ReachabilityMap::cells() const {
  std::vector<size_t> out;
  for (const auto& map : cells_) out.push_back(map.size());
  return out;
}

}  // namespace fcgrasp::hand
