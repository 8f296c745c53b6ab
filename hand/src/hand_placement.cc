#include "fcgrasp/hand/hand_placement.h"

#include "fcgrasp/hand/hand_collision.h"
#include "fcgrasp/hand/pre_grasp.h"
#include "mid_tips.h"

#include <Eigen/SVD>
#include <cmath>
#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fcgrasp::hand {
namespace {

// Rounds of a placement from an approach start, at most: a start that has not reached by then
// is left for the next.
constexpr int kApproachRounds = 15;
// A palm-first placement that reaches its contacts with a link against the object tries these
// palm moves (Nudges): back-offs, sideways shifts (input units: metres) and turns (radians).
// Most of a palm-first search's misses reach every contact with a link within the clearance
// (the mug: 524 of 708). With the 13 moves, `fcgrasp bench hand` placed 30 grasps free-floating
// instead of 21 (4 objects with 5 within 1 s instead of 2; first grasp, median 0.151 s instead of
// 0.187) and 11 on the table instead of 9 (5 objects with one instead of 4). Reseeding the
// fingers (Unfold) at every move as well placed 28 and took the median to 0.289 s.
constexpr double kNudgeBackOffs[] = {0.004, 0.008, 0.012};
constexpr double kNudgeShift = 0.005;
constexpr double kNudgeTurn = 0.15;

// The rigid motion T minimising sum |T a_i - b_i|^2 (Kabsch 1976; Umeyama 1991 without scale).
Eigen::Isometry3d Kabsch(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  const Eigen::Vector3d ca = a.rowwise().mean(), cb = b.rowwise().mean();
  const Eigen::Matrix3d h = (a.colwise() - ca) * (b.colwise() - cb).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = svd.matrixV() * d * svd.matrixU().transpose();
  t.translation() = cb - t.linear() * ca;
  return t;
}

struct Attempt {
  HandPlacement placement;
  bool done = false;
};

// One assignment: finger f takes target column `order[f]`, from the palm pose `start` (none: the
// one that carries the mid-limit tips onto the targets).
// `joints`: each finger's starting values (empty: the middle of its limits).
Attempt Place(const HandModel& hand, const Eigen::Matrix3Xd& targets, const std::vector<int>& order,
              const PlacementOptions& o, const std::optional<Eigen::Isometry3d>& start,
              const std::vector<Eigen::VectorXd>& joints = {}) {
  const int n = static_cast<int>(order.size());
  Eigen::Matrix3Xd goal(3, n), reached(3, n);
  for (int f = 0; f < n; ++f) goal.col(f) = targets.col(order[static_cast<size_t>(f)]);
  Attempt out;
  HandPlacement& p = out.placement;
  p.joints.resize(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    p.joints[static_cast<size_t>(f)] = joints.size() == static_cast<size_t>(n)
                                           ? joints[static_cast<size_t>(f)]
                                           : Eigen::VectorXd(0.5 * (finger.lower + finger.upper));
    reached.col(f) = hand.TipCentre(f, p.joints[static_cast<size_t>(f)]);
  }
  p.palm = start ? *start : Kabsch(reached, goal);
  p.tip_error = std::numeric_limits<double>::infinity();
  int stalled = 0;
  for (int round = 0; round < o.rounds; ++round) {
    double worst = 0.0;
    for (int f = 0; f < n; ++f) {
      // From the last round's values: the palm moves little from one round to the next.
      hand.ReachTip(f, p.palm.inverse() * goal.col(f), &p.joints[static_cast<size_t>(f)], false);
      reached.col(f) = hand.TipCentre(f, p.joints[static_cast<size_t>(f)]);
      worst = std::max(worst, (p.palm * reached.col(f) - goal.col(f)).norm());
    }
    // Stalled: five rounds without a tenth of a tolerance's gain.
    if (worst < p.tip_error - 0.1 * o.tolerance) {
      stalled = 0;
    } else if (++stalled >= 5) {
      p.tip_error = std::min(p.tip_error, worst);
      break;
    }
    p.tip_error = std::min(p.tip_error, worst);
    if (worst <= o.tolerance) break;
    p.palm = Kabsch(reached, goal);
  }
  p.finger.assign(static_cast<size_t>(n), -1);
  for (int f = 0; f < n; ++f) p.finger[static_cast<size_t>(order[static_cast<size_t>(f)])] = f;
  out.done = p.tip_error <= o.tolerance;
  return out;
}

using internal::MidTips;

// The assignment (finger f on contact order[f]) whose mid-limit tips, with the palm at `palm`,
// lie nearest the contacts (least sum of squared distances over all n! of them).
std::vector<int> NearestAssignment(const HandModel& hand, const Eigen::Isometry3d& palm,
                                   const Eigen::Matrix3Xd& points) {
  const Eigen::Matrix3Xd tips = MidTips(hand);
  const int n = static_cast<int>(tips.cols());
  std::vector<int> order(static_cast<size_t>(n)), best;
  std::iota(order.begin(), order.end(), 0);
  double least = std::numeric_limits<double>::infinity();
  do {
    double sum = 0.0;
    for (int f = 0; f < n; ++f) sum += (palm * tips.col(f) - points.col(order[static_cast<size_t>(f)])).squaredNorm();
    if (sum < least) {
      least = sum;
      best = order;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

// Palm poses outside the object, facing the contacts: along the contacts' mean outward normal,
// then each of 26 directions a (a cube's faces, edges and corners), the palm's +z face, which
// the fingers leave, looks along -a from beyond the object's furthest point in direction a, at
// kRolls turns about a, and its mid-limit tips' centre on the line through the contacts' centre.
std::vector<Eigen::Isometry3d> ApproachStarts(const HandModel& hand, const Eigen::Matrix3Xd& points,
                                              const Eigen::Matrix3Xd& normals,
                                              const Eigen::Matrix3Xd& object,
                                              const PlacementOptions& o) {
  constexpr int kRolls = 8;
  const Eigen::Vector3d centre = points.rowwise().mean();
  std::vector<Eigen::Vector3d> directions;
  const Eigen::Vector3d mean_normal = normals.rowwise().mean();
  if (mean_normal.norm() > 1e-6) directions.push_back(mean_normal.normalized());
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        if (x || y || z) directions.push_back(Eigen::Vector3d(x, y, z).normalized());
      }
    }
  }
  const Eigen::Matrix3Xd tips = MidTips(hand);
  const Eigen::Vector3d tips_centre = tips.rowwise().mean();
  std::vector<Eigen::Isometry3d> starts;
  for (const Eigen::Vector3d& a : directions) {
    double reach = 0.0;  // the object's extent beyond the centre along a
    for (Eigen::Index i = 0; i < object.cols(); ++i) reach = std::max(reach, a.dot(object.col(i) - centre));
    const Eigen::Vector3d z = -a, x = a.unitOrthogonal(), y = z.cross(x);
    for (int k = 0; k < kRolls; ++k) {
      const double roll = 2 * 3.14159265358979323846 * k / kRolls;
      Eigen::Matrix3d r;
      r.col(0) = std::cos(roll) * x + std::sin(roll) * y;
      r.col(1) = z.cross(r.col(0));
      r.col(2) = z;
      Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
      palm.linear() = r;
      // The palm's face just beyond the object along a, the tips' centre over the contacts'.
      const Eigen::Vector3d lateral = r * tips_centre - a * a.dot(r * tips_centre);
      palm.translation() = centre + a * (reach + o.collision.clearance) - lateral;
      starts.push_back(palm);
    }
  }
  return starts;
}

// A finger whose link collides takes another of its postures that reach the same target from
// the same palm (each finger has a joint to spare for a tip's position): its IK from kSeeds
// postures spread over its limits, the first that ends within the tolerance and clears that
// finger. Returns the collision that remains, if any.
// `goal`: per finger, its tip centre's target.
std::optional<Collision> Unfold(const HandModel& hand, const Eigen::Matrix3Xd& goal,
                                const Eigen::Matrix3Xd& obstacles, const PlacementOptions& o,
                                HandPlacement* p) {
  constexpr int kSeeds = 6;
  std::optional<Collision> c = FirstCollision(hand, *p, obstacles, o.collision);
  std::vector<char> tried(hand.fingers().size(), 0);
  while (c && c->finger >= 0 && !tried[static_cast<size_t>(c->finger)]) {
    const int f = c->finger;
    tried[static_cast<size_t>(f)] = 1;
    const Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::VectorXd kept = p->joints[static_cast<size_t>(f)];
    const Eigen::Vector3d target = goal.col(f);
    bool cleared = false;
    for (int s = 0; s < kSeeds && !cleared; ++s) {
      // Seeds from near the lower limits to near the upper ones, the joints alternating.
      Eigen::VectorXd q(finger.lower.size());
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        const double t = (s + 0.5) / kSeeds;
        q(j) = finger.lower(j) + ((j % 2) ? 1.0 - t : t) * (finger.upper(j) - finger.lower(j));
      }
      if (hand.ReachTip(f, p->palm.inverse() * target, &q, false) > o.tolerance) continue;
      p->joints[static_cast<size_t>(f)] = q;
      const std::optional<Collision> next = FirstCollision(hand, *p, obstacles, o.collision);
      if (!next || next->finger != f) {
        c = next;
        cleared = true;
      }
    }
    if (!cleared) p->joints[static_cast<size_t>(f)] = kept;
  }
  if (c) return c;
  p->tip_error = 0.0;
  for (int f = 0; f < static_cast<int>(hand.fingers().size()); ++f) {
    const Eigen::Vector3d tip = p->palm * hand.TipCentre(f, p->joints[static_cast<size_t>(f)]);
    p->tip_error = std::max(p->tip_error, (tip - goal.col(f)).norm());
  }
  return std::nullopt;
}

// Palm moves that may free a placement whose links touch the object: the palm backed off from
// the contacts, shifted across, or turned about the contacts' centre, each small enough that
// the fingers still reach (the placement's rounds then refit the palm from there).
std::vector<Eigen::Isometry3d> Nudges(const HandModel& hand, const Eigen::Isometry3d& palm,
                                      const Eigen::Matrix3Xd& goal) {
  const Eigen::Vector3d toward = palm.linear() * MidTips(hand).rowwise().mean().normalized();
  const Eigen::Vector3d side = toward.unitOrthogonal(), up = toward.cross(side);
  const Eigen::Vector3d centre = goal.rowwise().mean();
  std::vector<Eigen::Isometry3d> out;
  auto moved = [&](const Eigen::Vector3d& by) {
    Eigen::Isometry3d p = palm;
    p.translation() += by;
    out.push_back(p);
  };
  auto turned = [&](const Eigen::Vector3d& axis, double angle) {
    const Eigen::Isometry3d turn =
        Eigen::Translation3d(centre) * Eigen::AngleAxisd(angle, axis) * Eigen::Translation3d(-centre);
    out.push_back(turn * palm);
  };
  for (const double d : kNudgeBackOffs) moved(-d * toward);
  for (const double d : {-kNudgeShift, kNudgeShift}) {
    moved(d * side);
    moved(d * up);
  }
  for (const double a : {-kNudgeTurn, kNudgeTurn}) {
    turned(side, a);
    turned(up, a);
    turned(toward, a);
  }
  return out;
}

// A placement `stuck` that reaches its targets with a link against the object, placed again
// from each of its palm's Nudges until one reaches them free of collisions (FirstCollision
// alone: no finger is reseeded here, which would cost Unfold's IK for every nudge). nullopt
// when none does or `out_of_time` says stop. `targets` by contact, `goal` by finger.
template <typename OutOfTime>
std::optional<Attempt> Nudged(const HandModel& hand, const HandPlacement& stuck,
                              const Eigen::Matrix3Xd& targets, const Eigen::Matrix3Xd& goal,
                              const Eigen::Matrix3Xd& obstacles, const PlacementOptions& o,
                              const OutOfTime& out_of_time) {
  const int n = static_cast<int>(stuck.finger.size());
  std::vector<int> order(static_cast<size_t>(n));  // finger f on contact order[f]
  for (int c = 0; c < n; ++c) order[static_cast<size_t>(stuck.finger[static_cast<size_t>(c)])] = c;
  PlacementOptions local = o;
  local.rounds = std::min(o.rounds, kApproachRounds);
  for (const Eigen::Isometry3d& palm : Nudges(hand, stuck.palm, goal)) {
    if (out_of_time()) break;
    Attempt b = Place(hand, targets, order, local, palm, stuck.joints);
    if (b.done && !FirstCollision(hand, b.placement, obstacles, o.collision) &&
        !Unfold(hand, goal, obstacles, o, &b.placement)) {
      return b;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<HandPlacement> PlaceHand(const HandModel& hand, const Eigen::Matrix3Xd& points,
                                       const Eigen::Matrix3Xd& normals, const PlacementOptions& o,
                                       const Eigen::Matrix3Xd* object, std::string* why) {
  const int n = static_cast<int>(hand.fingers().size());
  if (points.cols() != n || normals.cols() != n) {
    throw std::invalid_argument("the hand has " + std::to_string(n) + " fingers, got " +
                                std::to_string(points.cols()) + " contacts and " +
                                std::to_string(normals.cols()) + " normals");
  }
  if (!points.allFinite() || !normals.allFinite()) {
    throw std::invalid_argument("contacts and normals must be finite");
  }
  if (!(o.tolerance > 0) || o.rounds < 1) {
    throw std::invalid_argument("placement tolerance must be > 0 and rounds >= 1");
  }
  if (o.pre_grasp_standoff && !(std::isfinite(*o.pre_grasp_standoff) && *o.pre_grasp_standoff >= 0)) {
    throw std::invalid_argument("the pre-grasp's stand-off must be finite and >= 0, got " +
                                std::to_string(*o.pre_grasp_standoff));
  }
  bool timed_out = false;
  const auto out_of_time = [&] {
    timed_out = timed_out || (o.deadline && std::chrono::steady_clock::now() >= *o.deadline);
    return timed_out;
  };
  Eigen::Matrix3Xd unit(3, n);
  for (int c = 0; c < n; ++c) {
    const double length = normals.col(c).norm();
    if (!(length > 0)) throw std::invalid_argument("contact " + std::to_string(c) + " has a zero normal");
    unit.col(c) = normals.col(c) / length;
  }
  // Each finger's own radius: a contact's target moves with the finger it is given.
  auto targets_for = [&](const std::vector<int>& order) {
    Eigen::Matrix3Xd targets(3, n);
    for (int f = 0; f < n; ++f) {
      const int c = order[static_cast<size_t>(f)];
      targets.col(c) = points.col(c) + hand.fingers()[static_cast<size_t>(f)].tip_radius * unit.col(c);
    }
    return targets;
  };
  const Eigen::Matrix3Xd none(3, 0);
  const Eigen::Matrix3Xd& obstacles = object ? *object : none;
  int reached = 0, cleared = 0;
  std::string last_collision, last_pre_grasp;
  auto accept = [&](Attempt a, const Eigen::Matrix3Xd& targets) -> std::optional<HandPlacement> {
    if (!a.done) return std::nullopt;
    ++reached;
    Eigen::Matrix3Xd goal(3, n);
    for (int c = 0; c < n; ++c) goal.col(a.placement.finger[static_cast<size_t>(c)]) = targets.col(c);
    if (const std::optional<Collision> c = Unfold(hand, goal, obstacles, o, &a.placement)) {
      last_collision = c->what;
      // From a palm-first start only: the contact-first search tries up to 24 assignments and
      // 216 approaches per grasp, where nudging each one cost more than it found.
      if (!o.start) return std::nullopt;
      std::optional<Attempt> freed = Nudged(hand, a.placement, targets, goal, obstacles, o, out_of_time);
      if (!freed) return std::nullopt;
      a = std::move(*freed);
    }
    if (o.pre_grasp_standoff) {
      ++cleared;
      std::optional<std::vector<Eigen::VectorXd>> open = PreGrasp(
          hand, a.placement, points, unit, o, object, *o.pre_grasp_standoff, &last_pre_grasp);
      if (!open) return std::nullopt;
      a.placement.pre_grasp = std::move(*open);
    }
    return std::move(a.placement);
  };
  // A palm-first sample: its own start alone.
  if (o.start) {
    std::vector<int> sorted = o.start->order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> identity(static_cast<size_t>(n));
    std::iota(identity.begin(), identity.end(), 0);
    if (sorted != identity) {
      std::string given;
      for (int c : o.start->order) given += (given.empty() ? "" : ",") + std::to_string(c);
      throw std::invalid_argument("a placement's start must give each of the " + std::to_string(n) +
                                  " contacts to one finger, got order " + given);
    }
    if (!o.start->joints.empty()) {
      bool sized = o.start->joints.size() == static_cast<size_t>(n);
      for (int f = 0; sized && f < n; ++f) {
        sized = o.start->joints[static_cast<size_t>(f)].size() ==
                hand.fingers()[static_cast<size_t>(f)].lower.size();
      }
      if (!sized) {
        throw std::invalid_argument("a placement's start needs each of the " + std::to_string(n) +
                                    " fingers' joints, one value per joint, or none");
      }
    }
    PlacementOptions local = o;
    local.rounds = std::min(o.rounds, kApproachRounds);
    const Eigen::Matrix3Xd targets = targets_for(o.start->order);
    if (auto p = accept(Place(hand, targets, o.start->order, local, o.start->palm, o.start->joints),
                        targets)) {
      return p;
    }
  } else {
    // First every assignment from the palm that carries the mid-limit tips onto the targets, in
    // the permutations' order: the identity first (finger f on contact f), so that contacts
    // already ordered for the hand keep their fingers.
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    do {
      if (out_of_time()) break;
      const Eigen::Matrix3Xd targets = targets_for(order);
      if (auto p = accept(Place(hand, targets, order, o, std::nullopt), targets)) return p;
    } while (std::next_permutation(order.begin(), order.end()));
    // Then palms that start outside the object (ApproachStarts), each with the assignment that
    // puts the mid-limit tips nearest the targets.
    if (object && object->cols() > 0) {
      PlacementOptions local = o;
      local.rounds = std::min(o.rounds, kApproachRounds);
      for (const Eigen::Isometry3d& start : ApproachStarts(hand, points, unit, *object, o)) {
        if (out_of_time()) break;
        const std::vector<int> nearest = NearestAssignment(hand, start, points);
        const Eigen::Matrix3Xd targets = targets_for(nearest);
        if (auto p = accept(Place(hand, targets, nearest, local, start), targets)) return p;
      }
    }
  }
  if (why && timed_out) {
    *why = kOutOfTimeReason;
  } else if (why && cleared > 0) {
    const std::string last = last_pre_grasp.substr(std::string(kPreGraspReason).size());
    *why = kPreGraspReason + std::to_string(cleared) + " placements reach the contacts free of "
           "collisions, none with a pre-grasp (the last: " + last + ")";
  } else if (why) {
    *why = reached == 0 ? "no assignment of the contacts to the fingers brings every fingertip "
                          "within " + std::to_string(o.tolerance) + " of its contact"
                        : std::to_string(reached) + " placements reach the contacts, none "
                          "without a collision (the last: " + last_collision + ")";
  }
  return std::nullopt;
}

}  // namespace fcgrasp::hand
