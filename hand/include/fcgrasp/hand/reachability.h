#pragma once
// Where each fingertip can be: a map, per finger, of the cells of space (in the palm's frame)
// that its tip sphere's centre reaches within its joint limits, from the forward kinematics of
// a grid over those limits (a reachability map, as the grasp planners that sample the palm first
// precompute: Zacharias et al. 2007, and the palm-first route of FRoGGeR's Allegro experiments).
//
// The map over-approximates: a cell counts as reached when a grid posture's tip lies in it or in
// a cell next to it, since the grid's postures lie further apart than a cell. It only decides
// which contacts to try a finger on; the inverse kinematics decides each one, from the posture
// the map stored for the cell.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fcgrasp/hand/hand_model.h"

namespace fcgrasp::hand {

/// Per finger, the cells of space (palm frame) its tip sphere's centre reaches, each with the
/// grid postures that reach it (see the top of this header). Immutable once built.
class ReachabilityMap {
 public:
  /// The map of `hand` at cells `cell` wide (input units, > 0), each finger's joints sampled at
  /// `steps` values across their limits (>= 2; steps^joints postures per finger, fewer steps
  /// for a finger of so many joints that this passes 20,000, but at least 2). Throws
  /// std::invalid_argument on a bad cell or step count, or a cell so small that a finger's box
  /// of cells would pass 16.7 million.
  explicit ReachabilityMap(const HandModel& hand, double cell = 0.01, int steps = 7);

  /// Number of fingers mapped: the hand's.
  int fingers() const { return static_cast<int>(grids_.size()); }
  /// Whether finger `f`'s tip centre may reach `x` (palm frame; nothing beyond a million cells)
  /// with its end towards a surface of outward normal `n` (palm frame): some posture of the cell
  /// points the finger's last link within 45 degrees of -n, so that the sphere touches with its
  /// end, not with the side of the link, which is wider than the sphere on the reference hand.
  bool Reaches(int f, const Eigen::Vector3d& x, const Eigen::Vector3d& n) const;
  /// Of those postures, the one whose tip lies nearest `x`, or nullptr when there is none.
  const Eigen::VectorXd* Posture(int f, const Eigen::Vector3d& x, const Eigen::Vector3d& n) const;
  /// Cells reached per finger, and the postures sampled, for the bench's report.
  std::vector<size_t> cells() const;
  /// Grid postures sampled, summed over the fingers.
  long postures() const { return postures_; }

 private:
  // A grid posture listed in a cell, and its tip's distance to the cell's centre.
  struct Entry {
    int posture;
    double from_centre;
  };
  // Per finger: the box of cells its postures reach, each cell's postures (those whose tips lie
  // in it or in a cell next to it, nearest the cell's centre first: Posture stops early on that
  // order) at entries[start[i] .. start[i + 1]) for cell i. A dense box, not a hash, and the
  // early stop: the palm-first search looks up every point for every finger at every palm
  // (11 million lookups in 1 s on the YCB mug), and `fcgrasp bench hand` sampled 6% more palms
  // in the same time (20,865 against 19,686), with the same postures.
  struct Grid {
    Eigen::Array3i lo = Eigen::Array3i::Zero(), dims = Eigen::Array3i::Zero();
    std::vector<int> start;
    std::vector<Entry> entries;
    size_t reached = 0;  // cells holding a posture
    long Index(const Eigen::Array3i& cell) const {
      const Eigen::Array3i i = cell - lo;
      return (static_cast<long>(i.x()) * dims.y() + i.y()) * dims.z() + i.z();
    }
  };
  // Finger f's grid from its postures' tips.
  void Fill(int f);
  double cell_;
  long postures_ = 0;
  std::vector<Grid> grids_;
  // Per finger: each grid posture and its tip.
  std::vector<std::vector<Eigen::VectorXd>> joints_;
  std::vector<std::vector<Eigen::Vector3d>> tips_;
  // Per finger and posture: the unit direction from the last joint's axis to the tip's centre
  // (zero where the last joint slides: no direction is asked of it).
  std::vector<std::vector<Eigen::Vector3d>> ends_;
};

}  // namespace fcgrasp::hand
