#include "fcgrasp/hand/reachability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fcgrasp::hand {
namespace {

// The largest cell coordinate a fingertip may have (a million cells a side), and the most cells
// a finger's box may hold (the reference hand's take about 10,000 each at 1 cm).
constexpr double kMaxCell = 1 << 20;
constexpr long kMaxBoxCells = 1L << 24;
// Most postures sampled per finger: fewer steps for a finger of many joints (steps^joints).
constexpr double kMaxPostures = 20000;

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
  grids_.resize(static_cast<size_t>(n));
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
      joints_[f].push_back(q);
      tips_[f].push_back(tip);
      ends_[f].push_back(EndDirection(hand, f, q, tip));
      ++postures_;
      Eigen::Index j = 0;  // the next grid posture: count in base `steps`
      while (j < dof && ++digit[static_cast<size_t>(j)] == finger_steps)
        digit[static_cast<size_t>(j++)] = 0;
      if (j == dof) break;
    }
    Fill(f);
  }
}

void ReachabilityMap::Fill(int f) {
  // Each posture in its tip's cell and the 26 around it, over the box of cells that holds them.
  const std::vector<Eigen::Vector3d>& tips = tips_[static_cast<size_t>(f)];
  std::vector<Eigen::Array3i> at(tips.size());
  Eigen::Array3i lo = Eigen::Array3i::Constant(std::numeric_limits<int>::max());
  Eigen::Array3i hi = Eigen::Array3i::Constant(std::numeric_limits<int>::min());
  for (size_t k = 0; k < tips.size(); ++k) {
    const Eigen::Array3d c = (tips[k] / cell_).array().floor();
    if (!c.allFinite() || c.abs().maxCoeff() > kMaxCell) {
      throw std::invalid_argument("a fingertip of finger " + std::to_string(f) +
                                  " lies beyond the reachability map's cells");
    }
    at[k] = c.cast<int>();
    lo = lo.min(at[k] - 1);
    hi = hi.max(at[k] + 1);
  }
  Grid& grid = grids_[static_cast<size_t>(f)];
  grid.lo = lo;
  grid.dims = tips.empty() ? Eigen::Array3i::Zero() : Eigen::Array3i(hi - lo + 1);
  const long count = static_cast<long>(grid.dims.x()) * grid.dims.y() * grid.dims.z();
  if (count > kMaxBoxCells) {
    std::ostringstream why;
    why << "reachability cell " << cell_ << " is too small for finger " << f << "'s reach: its box"
        << " would hold " << count << " cells (at most " << kMaxBoxCells << ")";
    throw std::invalid_argument(why.str());
  }
  std::vector<std::vector<Entry>> cells(static_cast<size_t>(count));
  for (size_t k = 0; k < tips.size(); ++k) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const Eigen::Array3i cell = at[k] + Eigen::Array3i(dx, dy, dz);
          const Eigen::Vector3d centre = cell_ * (cell.cast<double>() + 0.5).matrix();
          cells[static_cast<size_t>(grid.Index(cell))].push_back(
              {static_cast<int>(k), (tips[k] - centre).norm()});
        }
      }
    }
  }
  grid.start.assign(1, 0);
  grid.reached = 0;
  for (std::vector<Entry>& entries : cells) {
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
      return a.from_centre < b.from_centre || (a.from_centre == b.from_centre && a.posture < b.posture);
    });
    grid.entries.insert(grid.entries.end(), entries.begin(), entries.end());
    grid.start.push_back(static_cast<int>(grid.entries.size()));
    grid.reached += entries.empty() ? 0 : 1;
  }
}

bool ReachabilityMap::Reaches(int f, const Eigen::Vector3d& x, const Eigen::Vector3d& n) const {
  return Posture(f, x, n) != nullptr;
}

const Eigen::VectorXd* ReachabilityMap::Posture(int f, const Eigen::Vector3d& x,
                                                const Eigen::Vector3d& n) const {
  const size_t finger = static_cast<size_t>(f);
  const Grid& grid = grids_.at(finger);
  const Eigen::Array3d c = (x / cell_).array().floor();
  // Outside the box of reached cells (or not finite): no posture.
  if (!((c >= grid.lo.cast<double>()).all() && (c < (grid.lo + grid.dims).cast<double>()).all())) {
    return nullptr;
  }
  const long index = grid.Index(c.cast<int>());
  const Entry* first = grid.entries.data() + grid.start[static_cast<size_t>(index)];
  const Entry* last = grid.entries.data() + grid.start[static_cast<size_t>(index) + 1];
  // A tip `from_centre` from the cell's centre lies at least from_centre - |x - centre| from x:
  // past the nearest found by that much, the rest of the list (nearest the centre first) is
  // further still. The same posture as a scan of the whole list, in a fraction of its time.
  const Eigen::Vector3d centre = cell_ * (c + 0.5).matrix();
  const double offset = (x - centre).norm();
  int best = -1;
  double least2 = std::numeric_limits<double>::infinity();  // squared distance of the best
  for (const Entry* e = first; e != last; ++e) {
    const double gap = e->from_centre - offset;
    if (gap > 0 && gap * gap > least2 + 1e-12) break;
    const int k = e->posture;
    const Eigen::Vector3d& end = ends_[finger][static_cast<size_t>(k)];
    if (!end.isZero() && -end.dot(n) < kEndCos) continue;
    const double d2 = (tips_[finger][static_cast<size_t>(k)] - x).squaredNorm();
    if (d2 < least2 || (d2 == least2 && k < best)) {
      least2 = d2;
      best = k;
    }
  }
  return best < 0 ? nullptr : &joints_[finger][static_cast<size_t>(best)];
}

std::vector<size_t> ReachabilityMap::cells() const {
  std::vector<size_t> out;
  for (const Grid& grid : grids_) out.push_back(grid.reached);
  return out;
}

}  // namespace fcgrasp::hand
