#pragma once
// Whether a placed hand collides: with the object's points, with the table, or with itself.
//
// - The palm and every link but the distal ones keep `clearance` from every object point; a
//   distal link (the last moving joint's) may come as close as its contact allows, but no point
//   may lie inside it. Its box is wider than the tip sphere on the reference hand (27.5 mm
//   against 24 mm), so a contact far off the pad is not taken.
// - No object point lies inside a tip sphere by more than `penetration`: the sphere touches its
//   contact, it does not sink into the surface around it.
// - No box corner lies below the table plane, when there is one.
// - No two fingers' links intersect (FCL's box-box test), no two fingertip spheres overlap, and
//   no fingertip sphere meets another finger's box or the palm's.
// A point against a box is an exact test in the box's frame (three comparisons); FCL decides
// the boxes against each other.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/hand/hand_placement.h"

namespace fcgrasp::hand {

/// A collision: one line naming the links, and the finger whose link it is (-1: the palm; for two
/// fingers' links, the second finger).
struct Collision {
  std::string what;  ///< the line, e.g. "link 'link_2' goes below the table"
  int finger = -1;   ///< the finger of the link; -1 for the palm
};

/// The first collision of the hand at `placement`, or nullopt. `object`: the object's points,
/// completed ones included, in the placement's frame. Throws std::invalid_argument on a negative
/// or non-finite clearance or penetration, a table without a finite unit normal, non-finite
/// points, or joint values of the wrong sizes.
std::optional<Collision> FirstCollision(const HandModel& hand, const HandPlacement& placement,
                                        const Eigen::Matrix3Xd& object,
                                        const CollisionOptions& options = {});

/// Whether a corner of `box` at `pose` (its centre and axes, in the table's frame) lies below the
/// plane n . x + d = 0, `table` = (n, d).
bool BelowTable(const LinkBox& box, const Eigen::Isometry3d& pose, const Eigen::Vector4d& table);

/// The smallest distance (input units) from `object`'s points to the palm's and the non-distal
/// links' boxes of `placement`, 0 for a point inside one, +infinity without points or boxes: the
/// margin the clearance test kept (distal links and tips touch the object by design).
double SmallestClearance(const HandModel& hand, const HandPlacement& placement,
                         const Eigen::Matrix3Xd& object);

/// FirstCollision's line, or "" when nothing collides.
std::string FindCollision(const HandModel& hand, const HandPlacement& placement,
                          const Eigen::Matrix3Xd& object, const CollisionOptions& options = {});

}  // namespace fcgrasp::hand
