#include "fcgrasp/hand/hand_collision.h"

#include <fcl/narrowphase/collision.h>
#include <fcl/geometry/shape/box.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <sstream>
#include <vector>

namespace fcgrasp::hand {
namespace {

// The object points within `margin` of the box (its frame's half sizes grown by the margin);
// with `first_only`, 1 at the first such point. A point beyond the grown box's circumscribed
// sphere is outside it: that test (a squared distance) settles most points before the box's
// frame is computed. Against the 30,000 to 100,000 vertices of a YCB mesh, instead of the planner's
// 3,000 points, most of a placement's time went to these scans.
int PointsIn(const LinkBox& box, const Eigen::Isometry3d& pose, const Eigen::Matrix3Xd& points,
             double margin, bool first_only) {
  const Eigen::Isometry3d to_box = pose.inverse();
  const Eigen::Array3d half = 0.5 * box.size.array() + margin;
  const Eigen::Vector3d centre = pose.translation();
  const double reach2 = half.matrix().squaredNorm();
  int inside = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if ((points.col(i) - centre).squaredNorm() > reach2) continue;
    if (((to_box * points.col(i)).array().abs() <= half).all()) {
      ++inside;
      if (first_only) return inside;
    }
  }
  return inside;
}

bool Intersect(const LinkBox& a, const Eigen::Isometry3d& pa, const LinkBox& b,
               const Eigen::Isometry3d& pb) {
  const fcl::CollisionObjectd oa(std::make_shared<fcl::Boxd>(a.size), pa);
  const fcl::CollisionObjectd ob(std::make_shared<fcl::Boxd>(b.size), pb);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&oa, &ob, request, result) > 0;
}

// A fingertip sphere against the other fingers' tips and boxes, and the palm's: the tips are
// links too, and the box-box test above does not see them (of random postures within the
// reference hand's limits clear of everything else, 3.7% had the thumb's tip in the palm).
std::optional<Collision> TipCollision(const HandModel& hand, const HandPlacement& placement,
                                      const std::vector<LinkBox>& boxes,
                                      const std::vector<Eigen::Isometry3d>& pose) {
  const size_t n = hand.fingers().size();
  std::vector<Eigen::Vector3d> centre(n);
  for (size_t f = 0; f < n; ++f) {
    centre[f] = placement.palm * hand.TipCentre(static_cast<int>(f), placement.joints[f]);
  }
  for (size_t a = 0; a < n; ++a) {
    const Finger& fa = hand.fingers()[a];
    for (size_t b = a + 1; b < n; ++b) {
      const Finger& fb = hand.fingers()[b];
      if ((centre[a] - centre[b]).norm() < fa.tip_radius + fb.tip_radius) {
        return Collision{"fingertips '" + fa.tip_link + "' and '" + fb.tip_link + "' overlap",
                         static_cast<int>(b)};
      }
    }
    for (size_t k = 0; k < boxes.size(); ++k) {
      if (boxes[k].finger == static_cast<int>(a)) continue;  // its own links hold it
      // The sphere's centre to the box: the part of its offset, in the box's frame, beyond the
      // half sizes.
      const Eigen::Array3d outside =
          ((pose[k].inverse() * centre[a]).array().abs() - 0.5 * boxes[k].size.array()).cwiseMax(0.0);
      if (outside.matrix().norm() < fa.tip_radius) {
        return Collision{"fingertip '" + fa.tip_link + "' meets link '" + boxes[k].link + "' of " +
                             (boxes[k].finger < 0 ? "the palm" : "another finger"),
                         static_cast<int>(a)};
      }
    }
  }
  return std::nullopt;
}

}  // namespace

bool BelowTable(const LinkBox& box, const Eigen::Isometry3d& pose, const Eigen::Vector4d& table) {
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d local(((corner & 1) ? 0.5 : -0.5) * box.size.x(),
                                ((corner & 2) ? 0.5 : -0.5) * box.size.y(),
                                ((corner & 4) ? 0.5 : -0.5) * box.size.z());
    if (table.head<3>().dot(pose * local) + table(3) < 0) return true;
  }
  return false;
}

std::optional<Collision> FirstCollision(const HandModel& hand, const HandPlacement& placement,
                                        const Eigen::Matrix3Xd& object, const CollisionOptions& o) {
  if (!(o.clearance >= 0) || !(o.penetration >= 0) || !std::isfinite(o.clearance) ||
      !std::isfinite(o.penetration)) {
    throw std::invalid_argument("hand clearance and penetration must be finite and >= 0, got " +
                                std::to_string(o.clearance) + " and " + std::to_string(o.penetration));
  }
  if (o.table && !(o.table->allFinite() && std::abs(o.table->head<3>().norm() - 1.0) < 1e-6)) {
    throw std::invalid_argument("the table plane needs a finite unit normal");
  }
  if (!object.allFinite()) throw std::invalid_argument("the object's points must be finite");
  const std::vector<LinkBox> boxes = hand.Boxes(placement.joints);
  std::vector<Eigen::Isometry3d> pose(boxes.size());
  for (size_t b = 0; b < boxes.size(); ++b) pose[b] = placement.palm * boxes[b].pose;
  std::ostringstream why;
  for (size_t b = 0; b < boxes.size(); ++b) {
    const double margin = boxes[b].distal ? 0.0 : o.clearance;
    if (PointsIn(boxes[b], pose[b], object, margin, true) > 0) {
      const int inside = PointsIn(boxes[b], pose[b], object, margin, false);  // for the message
      why << "link '" << boxes[b].link << "' " << (boxes[b].distal ? "meets" : "comes within the clearance of")
          << " the object (" << inside << " points)";
      return Collision{why.str(), boxes[b].finger};
    }
    if (o.table && BelowTable(boxes[b], pose[b], *o.table)) {
      return Collision{"link '" + boxes[b].link + "' goes below the table", boxes[b].finger};
    }
  }
  for (size_t f = 0; f < hand.fingers().size(); ++f) {
    const Finger& finger = hand.fingers()[f];
    const Eigen::Vector3d centre = placement.palm * hand.TipCentre(static_cast<int>(f), placement.joints[f]);
    const double inner = finger.tip_radius - o.penetration;
    int inside = 0;
    // Squared distances, against inner^2 when inner > 0 (a negative inner holds nothing).
    const double inner2 = inner > 0 ? inner * inner : -1.0;
    for (Eigen::Index i = 0; i < object.cols(); ++i) {
      inside += (object.col(i) - centre).squaredNorm() < inner2 ? 1 : 0;
    }
    if (inside > 0) {
      why << "fingertip '" << finger.tip_link << "' sinks into the object (" << inside << " points)";
      return Collision{why.str(), static_cast<int>(f)};
    }
    if (o.table && o.table->head<3>().dot(centre) + (*o.table)(3) < finger.tip_radius) {
      return Collision{"fingertip '" + finger.tip_link + "' goes below the table", static_cast<int>(f)};
    }
  }
  for (size_t a = 0; a < boxes.size(); ++a) {
    for (size_t b = a + 1; b < boxes.size(); ++b) {
      if (boxes[a].finger < 0 || boxes[b].finger < 0 || boxes[a].finger == boxes[b].finger) continue;
      if (Intersect(boxes[a], pose[a], boxes[b], pose[b])) {
        return Collision{"links '" + boxes[a].link + "' and '" + boxes[b].link + "' of two fingers intersect",
                         boxes[b].finger};
      }
    }
  }
  return TipCollision(hand, placement, boxes, pose);
}

double SmallestClearance(const HandModel& hand, const HandPlacement& placement,
                         const Eigen::Matrix3Xd& object) {
  double best2 = std::numeric_limits<double>::infinity();
  for (const LinkBox& box : hand.Boxes(placement.joints)) {
    if (box.distal) continue;
    const Eigen::Isometry3d to_box = (placement.palm * box.pose).inverse();
    const Eigen::Array3d half = 0.5 * box.size.array();
    for (Eigen::Index i = 0; i < object.cols(); ++i) {
      const Eigen::Array3d outside =
          ((to_box * object.col(i)).array().abs() - half).cwiseMax(0.0);
      best2 = std::min(best2, outside.matrix().squaredNorm());
    }
  }
  return std::sqrt(best2);
}

std::string FindCollision(const HandModel& hand, const HandPlacement& placement,
                          const Eigen::Matrix3Xd& object, const CollisionOptions& o) {
  const std::optional<Collision> c = FirstCollision(hand, placement, object, o);
  return c ? c->what : "";
}

}  // namespace fcgrasp::hand
