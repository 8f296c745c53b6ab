// Completion of single views (PipelineOptions::complete): synthetic depth images of a cylinder
// and a box standing on a table, their unseen sides predicted, flagged and planned on.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::frontend {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A shape standing on the table z = 0: the first hit of a ray, and the distance of a point from
// the true surface.
struct Shape {
  virtual ~Shape() = default;
  virtual std::optional<double> Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const = 0;
  virtual double Distance(const Eigen::Vector3d& q) const = 0;
  virtual double Height() const = 0;
  /// The outward normal of the surface nearest `q`.
  virtual Eigen::Vector3d Normal(const Eigen::Vector3d& q) const = 0;
};

// Upright cylinder of radius r and height h on the origin.
struct Cylinder : Shape {
  double r, h;
  Cylinder(double radius, double height) : r(radius), h(height) {}
  std::optional<double> Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    double best = std::numeric_limits<double>::infinity();
    // The side: |(o + t d)_xy| = r.
    const double a = d.x() * d.x() + d.y() * d.y();
    const double b = 2 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4 * a * c;
    if (a > 0 && disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const double z = o.z() + t * d.z();
      if (t > 0 && z >= 0 && z <= h) best = t;
    }
    // The top cap.
    if (d.z() != 0) {
      const double t = (h - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (t > 0 && p.head<2>().norm() <= r) best = std::min(best, t);
    }
    if (std::isfinite(best)) return best;
    return std::nullopt;
  }
  double Distance(const Eigen::Vector3d& q) const override {
    const double radial = q.head<2>().norm();
    const double side = std::hypot(radial - r, std::max({0.0, q.z() - h, -q.z()}));
    const double top = std::hypot(std::max(0.0, radial - r), q.z() - h);
    return std::min(side, top);
  }
  double Height() const override { return h; }
  Eigen::Vector3d Normal(const Eigen::Vector3d& q) const override {
    const double radial = q.head<2>().norm();
    if (std::abs(q.z() - h) < std::abs(radial - r)) return Eigen::Vector3d::UnitZ();
    return Eigen::Vector3d(q.x(), q.y(), 0.0).normalized();
  }
};

// A box of the given size standing on the origin, turned by `yaw` about z.
struct Box : Shape {
  Eigen::Vector3d half;
  Eigen::Matrix3d r;  // box to world
  Eigen::Vector3d at;  // the centre of its base, in the box's frame
  Box(const Eigen::Vector3d& size, double yaw, const Eigen::Vector2d& shift = {0, 0})
      : half(size / 2), at(shift.x(), shift.y(), 0.0) {
    r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  Eigen::Vector3d Local(const Eigen::Vector3d& q) const {
    return r.transpose() * q - at - Eigen::Vector3d(0, 0, half.z());
  }
  std::optional<double> Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    const Eigen::Vector3d lo = Local(o), ld = r.transpose() * d;
    double enter = 0, leave = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (ld(k) == 0) {
        if (std::abs(lo(k)) > half(k)) return std::nullopt;
        continue;
      }
      double t0 = (-half(k) - lo(k)) / ld(k), t1 = (half(k) - lo(k)) / ld(k);
      if (t0 > t1) std::swap(t0, t1);
      enter = std::max(enter, t0);
      leave = std::min(leave, t1);
    }
    if (enter > leave || enter <= 0) return std::nullopt;
    return enter;
  }
  double Distance(const Eigen::Vector3d& q) const override {
    const Eigen::Vector3d l = Local(q).cwiseAbs() - half;
    const double outside = l.cwiseMax(0.0).norm();
    return outside > 0 ? outside : -l.maxCoeff();
  }
  double Height() const override { return 2 * half.z(); }
  Eigen::Vector3d Normal(const Eigen::Vector3d& q) const override {
    const Eigen::Vector3d l = Local(q);
    int face = 0;
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const double gap = std::abs(half(k) - std::abs(l(k)));
      if (gap < nearest) {
        nearest = gap;
        face = k;
      }
    }
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n(face) = l(face) < 0 ? -1.0 : 1.0;
    return r * n;
  }
};

// Upright cylinder of elliptic section (semi-axes a along x, b along y) and height h on the
// origin: a bottle's body, with two vertical planes of symmetry.
struct EllipticCylinder : Shape {
  double a, b, h;
  EllipticCylinder(double ax, double by, double height) : a(ax), b(by), h(height) {}
  // In coordinates scaled to the unit circle.
  static Eigen::Vector3d Scale(const Eigen::Vector3d& q, double sx, double sy) {
    return {q.x() * sx, q.y() * sy, q.z()};
  }
  std::optional<double> Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    return Cylinder(1.0, h).Hit(Scale(o, 1 / a, 1 / b), Scale(d, 1 / a, 1 / b));
  }
  double Distance(const Eigen::Vector3d& q) const override {
    // The nearest point of the section, by its angle (fine steps), and of the top cap.
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3600; ++k) {
      const double t = 2 * kPi * k / 3600;
      const Eigen::Vector2d e(a * std::cos(t), b * std::sin(t));
      best = std::min(best, std::hypot((q.head<2>() - e).norm(),
                                       std::max({0.0, q.z() - h, -q.z()})));
    }
    const Eigen::Vector2d s(q.x() / a, q.y() / b);
    if (s.norm() <= 1) best = std::min(best, std::abs(q.z() - h));
    return best;
  }
  double Height() const override { return h; }
  Eigen::Vector3d Normal(const Eigen::Vector3d& q) const override {
    const Eigen::Vector2d s(q.x() / a, q.y() / b);
    if (std::abs(q.z() - h) < std::abs(s.norm() - 1) * std::min(a, b)) {
      return Eigen::Vector3d::UnitZ();
    }
    return Eigen::Vector3d(q.x() / (a * a), q.y() / (b * b), 0.0).normalized();
  }
};

// A bent tube lying on the table z = 0, a banana's shape: a tube of radius `rho` around an arc
// of radius `bend` in a horizontal plane (through the origin, curving towards -x), over angles
// -half..half, its ends rounded. Its cross-sections are each symmetric about the vertical plane
// through the arc, and no one plane mirrors the whole.
struct BentTube : Shape {
  double bend, half, rho;
  BentTube(double arc_radius, double half_angle, double radius)
      : bend(arc_radius), half(half_angle), rho(radius) {}
  // The arc's point nearest `q`.
  Eigen::Vector3d Spine(const Eigen::Vector3d& q) const {
    const double angle = std::clamp(std::atan2(q.y(), q.x() + bend), -half, half);
    return {bend * std::cos(angle) - bend, bend * std::sin(angle), rho};
  }
  double Signed(const Eigen::Vector3d& q) const { return (q - Spine(q)).norm() - rho; }
  std::optional<double> Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    // Sphere tracing on the exact distance.
    double t = 0.0;
    for (int step = 0; step < 400 && t < 3.0; ++step) {
      const double f = Signed(o + t * d);
      if (f < 1e-7) return t;
      t += f;
    }
    return std::nullopt;
  }
  double Distance(const Eigen::Vector3d& q) const override { return std::abs(Signed(q)); }
  double Height() const override { return 2 * rho; }
  Eigen::Vector3d Normal(const Eigen::Vector3d& q) const override {
    return (q - Spine(q)).normalized();
  }
};

// Two shapes as one: the nearer hit, the nearer surface.
struct Union : Shape {
  const Shape &a, &b;
  Union(const Shape& first, const Shape& second) : a(first), b(second) {}
  std::optional<double> Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    const std::optional<double> s = a.Hit(o, d), t = b.Hit(o, d);
    if (s && t) return std::min(*s, *t);
    return s ? s : t;
  }
  double Distance(const Eigen::Vector3d& q) const override {
    return std::min(a.Distance(q), b.Distance(q));
  }
  double Height() const override { return std::max(a.Height(), b.Height()); }
  Eigen::Vector3d Normal(const Eigen::Vector3d& q) const override {
    return a.Distance(q) < b.Distance(q) ? a.Normal(q) : b.Normal(q);
  }
};

// A shape moved by `by`.
struct Moved : Shape {
  const Shape& s;
  Eigen::Vector3d by;
  Moved(const Shape& shape, const Eigen::Vector3d& offset) : s(shape), by(offset) {}
  std::optional<double> Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    return s.Hit(o - by, d);
  }
  double Distance(const Eigen::Vector3d& q) const override { return s.Distance(q - by); }
  double Height() const override { return s.Height() + by.z(); }
  Eigen::Vector3d Normal(const Eigen::Vector3d& q) const override { return s.Normal(q - by); }
};

// A 640 x 480 camera (focal 525 px) 0.7 m from the shape's middle at the given azimuth and
// elevation: its eye and its optical axes (x right, y down, z forward).
struct Camera {
  Eigen::Vector3d eye, x, y, z;
};

Camera LookingAt(const Shape& s, double azimuth_deg, double elevation_deg) {
  const Eigen::Vector3d target(0, 0, s.Height() / 2);
  const double az = azimuth_deg * kPi / 180, el = elevation_deg * kPi / 180;
  Camera c;
  c.eye = target + 0.7 * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                         std::sin(el));
  c.z = (target - c.eye).normalized();
  c.x = c.z.cross(Eigen::Vector3d::UnitZ()).normalized();
  c.y = c.z.cross(c.x);
  return c;
}

// Calls hit(u, v, q) for each pixel of the image's middle 300 x 300 whose ray meets the shape or
// the 1 m table around it, q the point seen there with `noise` on its depth.
template <class Hit>
void Cast(const Shape& s, const Camera& c, double noise, std::uint64_t seed, Hit&& hit) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  for (int v = 90; v < 390; ++v) {
    for (int u = 170; u < 470; ++u) {
      const Eigen::Vector3d d =
          (c.x * (u - 319.5) / 525 + c.y * (v - 239.5) / 525 + c.z).normalized();
      std::optional<double> t = s.Hit(c.eye, d);
      const double tt = -c.eye.z() / d.z();
      const Eigen::Vector3d on_table = c.eye + tt * d;
      if (!t && d.z() < 0 && std::abs(on_table.x()) < 0.5 && std::abs(on_table.y()) < 0.5) t = tt;
      if (!t) continue;
      const double depth = *t * d.dot(c.z) + gauss(gen);
      hit(u, v, Eigen::Vector3d(c.eye + d * (depth / d.dot(c.z))));
    }
  }
}

// That camera's depth image with depth noise, the shape and the table around it, as a list of
// points in the world's frame.
Surface View(const Shape& s, double azimuth_deg, double elevation_deg, double noise,
             std::uint64_t seed) {
  const Camera c = LookingAt(s, azimuth_deg, elevation_deg);
  std::vector<Eigen::Vector3d> pts;
  Cast(s, c, noise, seed, [&](int, int, const Eigen::Vector3d& q) { pts.push_back(q); });
  Surface out;
  out.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (size_t k = 0; k < pts.size(); ++k) out.points.col(static_cast<Eigen::Index>(k)) = pts[k];
  out.viewpoint = c.eye;
  out.viewpoint_is_default = false;
  return out;
}

// The same as a depth camera's organised cloud, as a driver publishes it: 300 x 300 pixels in
// the camera's own optical frame, NaN where the ray meets nothing.
Surface OrganisedView(const Shape& s, double azimuth_deg, double elevation_deg, double noise,
                      std::uint64_t seed) {
  const Camera c = LookingAt(s, azimuth_deg, elevation_deg);
  Eigen::Matrix3d camera;
  camera << c.x, c.y, c.z;
  Surface out;
  out.width = 300;
  out.height = 300;
  out.points.setConstant(3, 300 * 300, std::numeric_limits<double>::quiet_NaN());
  Cast(s, c, noise, seed, [&](int u, int v, const Eigen::Vector3d& q) {
    out.points.col((v - 90) * 300 + (u - 170)) = camera.transpose() * (q - c.eye);
  });
  out.viewpoint = Eigen::Vector3d::Zero();
  out.viewpoint_is_default = false;
  return out;
}

PipelineOptions SingleView(Completion how) {
  PipelineOptions o;
  o.remove_plane = true;
  o.cluster = ClusterChoice::kLargest;
  o.complete = how;
  o.threads = 2;
  return o;
}

// Median distance of the predicted points from the true surface, and how many there are.
double MedianPredictedError(const PreparedObject& p, const Shape& s, int* predicted) {
  std::vector<double> d;
  for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
    if (!p.observed[static_cast<size_t>(i)]) d.push_back(std::abs(s.Distance(p.points.col(i))));
  }
  *predicted = static_cast<int>(d.size());
  if (d.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// How many predicted points' normals lie within their error bound of the true surface's.
long PredictedWithinBounds(const PreparedObject& p, const Shape& s) {
  long covered = 0;
  for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
    if (p.observed[static_cast<size_t>(i)]) continue;
    const double error =
        std::acos(std::clamp(p.normals.col(i).dot(s.Normal(p.points.col(i))), -1.0, 1.0));
    covered += error <= p.uncertainty.error(i) ? 1 : 0;
  }
  return covered;
}

// A lying object's view completed by its spine: the predicted points within `max_error` of the
// true surface (median), more than `min_predicted` of them (their count in `predicted`), and at
// least `within` of their normals within their bounds.
void ExpectSpineImage(const PreparedObject& p, const Shape& s, double max_error, int min_predicted,
                      double within, int* predicted) {
  ASSERT_EQ(p.report.completion, "spine symmetry") << p.report.completion_candidates;
  EXPECT_LE(MedianPredictedError(p, s, predicted), max_error);
  EXPECT_GT(*predicted, min_predicted);
  EXPECT_GE(PredictedWithinBounds(p, s), within * *predicted);
}

ObjectModel Model(const PreparedObject& p) {
  ObjectModelOptions mo;
  mo.torque_reference = p.torque_reference;
  mo.torque_scale = p.torque_scale;
  mo.observed = p.observed;
  return ObjectModel(p.points, p.normals, mo, p.uncertainty);
}

struct Case {
  const char* name;
  const Shape* shape;
  Completion how;
  const char* chosen;  // the completion's choice, or nullptr for any
};

TEST(Completion, RecoversTheTrueSurfaceOfCylinderAndBoxViewsWithin2mm) {
  const Cylinder can(0.04, 0.12);
  const Box box(Eigen::Vector3d(0.07, 0.16, 0.21), 0.5);
  const Case cases[] = {{"cylinder, primitive", &can, Completion::kPrimitive, "cylinder"},
                        {"cylinder, auto", &can, Completion::kAuto, nullptr},
                        {"cylinder, symmetry", &can, Completion::kSymmetry, "symmetry"},
                        {"box, primitive", &box, Completion::kPrimitive, "box"},
                        {"box, auto", &box, Completion::kAuto, nullptr},
                        {"box, symmetry", &box, Completion::kSymmetry, "symmetry"}};
  // Median error bound per case: 2 mm, but a box mirrored about a plane (rather than fitted)
  // whose offset the visibility test knows to about the spacing: 6 mm.
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const PreparedObject p = PrepareObject(View(*c.shape, 30, 40, 0.001, 7), SingleView(c.how));
    if (c.chosen) {
      EXPECT_EQ(p.report.completion, c.chosen);
    }
    int predicted = 0;
    const double error = MedianPredictedError(p, *c.shape, &predicted);
    // The hidden side: a good share of the planner's points, near the true surface.
    EXPECT_GT(predicted, static_cast<int>(p.points.cols() / 4));
    const bool mirrored_box = c.shape == &box && c.how == Completion::kSymmetry;
    EXPECT_LE(error, mirrored_box ? 0.006 : 0.002) << predicted << " predicted points";
    // The predicted normals are the true surface's: a mirror plane turned from the true one
    // still hides its image, but turns the normals where its image meets the seen surface.
    std::vector<double> turned;
    for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
      if (p.observed[static_cast<size_t>(i)]) continue;
      turned.push_back(std::acos(std::clamp(
          p.normals.col(i).dot(c.shape->Normal(p.points.col(i))), -1.0, 1.0)));
    }
    std::nth_element(turned.begin(), turned.begin() + static_cast<long>(turned.size() / 2),
                     turned.end());
    // A mirror plane is found to the fine search's degree or two: a box's turned normals show it.
    EXPECT_LE(turned[turned.size() / 2], (mirrored_box ? 6.0 : 3.0) * kPi / 180)
        << turned[turned.size() / 2] * 180 / kPi << " deg";
    EXPECT_GT(p.report.predicted_points, 0);
    EXPECT_GE(p.report.completion_free_space, 0.0);
    EXPECT_LE(p.report.completion_free_space, 0.15);
    // Predicted points came from no input point.
    for (size_t i = 0; i < p.observed.size(); ++i) {
      if (p.observed[i]) {
        ASSERT_GE(p.source_index[i], 0);
      } else {
        ASSERT_EQ(p.source_index[i], -1);
      }
    }
  }
}

// Distance from a point on the shape's surface to its nearest edge (a cylinder's rims, a
// box's edges), for the tests of the bounds there.
double EdgeDistance(const Cylinder& c, const Eigen::Vector3d& q) {
  const double radial = q.head<2>().norm();
  const double to_rim = std::min(q.z(), c.h - q.z());
  return std::abs(radial - c.r) < to_rim ? to_rim : c.r - radial;  // on the side, or a cap
}

double EdgeDistance(const Box& b, const Eigen::Vector3d& q) {
  const Eigen::Vector3d l = b.Local(q);
  int face = 0;  // the coordinate at its half-size: the face the point is on
  for (int k = 1; k < 3; ++k) {
    if (b.half(k) - std::abs(l(k)) < b.half(face) - std::abs(l(face))) face = k;
  }
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (k != face) d = std::min(d, b.half(k) - std::abs(l(k)));
  }
  return d;
}

// The predicted points' bounds come from the completion: a fitted cylinder's or box's points get
// its fit's angular error (a few degrees: its normals are exact on its own surface), not the
// seen normals' edges, except at its own edges and rims (a right angle: no contact); a mirrored
// point its source's bound and more. Either way the bound covers the true error at the
// predicted points.
TEST(Completion, PredictedPointsGetTheCompletionsOwnBounds) {
  const Cylinder can(0.04, 0.12);
  const Box box(Eigen::Vector3d(0.07, 0.16, 0.21), 0.5);
  const Case cases[] = {{"cylinder, primitive", &can, Completion::kPrimitive, "cylinder"},
                        {"box, primitive", &box, Completion::kPrimitive, "box"},
                        {"cylinder, symmetry", &can, Completion::kSymmetry, "symmetry"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const PreparedObject p = PrepareObject(View(*c.shape, 30, 40, 0.001, 7), SingleView(c.how));
    ASSERT_EQ(p.report.completion, c.chosen);
    long predicted = 0, covered = 0, excluded_inside = 0, at_edges = 0, excluded_at_edges = 0;
    double largest_inside = 0.0;
    for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
      if (p.observed[static_cast<size_t>(i)]) continue;
      ++predicted;
      const Eigen::Vector3d q = p.points.col(i);
      const double bound = p.uncertainty.error(i);
      const double error =
          std::acos(std::clamp(p.normals.col(i).dot(c.shape->Normal(q)), -1.0, 1.0));
      covered += error <= bound;
      const double edge = c.shape == &can ? EdgeDistance(can, q) : EdgeDistance(box, q);
      const bool excluded = bound >= std::atan(0.5);
      if (edge > 0.01) {
        excluded_inside += excluded;
        largest_inside = std::max(largest_inside, bound);
      } else if (edge < 0.001) {
        ++at_edges;
        excluded_at_edges += excluded;
      }
    }
    ASSERT_GT(predicted, 100);
    EXPECT_GE(covered, 0.95 * predicted);
    if (c.how == Completion::kPrimitive) {
      // Away from its edges, one bound for the whole fitted surface, a few degrees; at an edge a
      // point may lie on either face: no contact. (The box's hidden edges are placed from the
      // seen points' extent, up to 9 mm off here: "away" is 10 mm.)
      EXPECT_EQ(excluded_inside, 0);
      EXPECT_LT(largest_inside, 6.0 * kPi / 180) << largest_inside * 180 / kPi << " deg";
      EXPECT_GT(at_edges, 5);
      EXPECT_EQ(excluded_at_edges, at_edges);
    }
  }
}

// An oval bottle seen obliquely: a vertical plane turned from either of its planes of symmetry
// can hide its image behind the seen surface as well as the true plane does, but turns the
// normals where its image meets the seen side. The mirror image's normals are the true ones.
TEST(Completion, AnOvalBottlesMirrorKeepsItsNormals) {
  const EllipticCylinder bottle(0.03, 0.05, 0.19);
  for (const double azimuth : {30.0, 60.0, 120.0}) {
    SCOPED_TRACE(azimuth);
    const PreparedObject p =
        PrepareObject(View(bottle, azimuth, 35, 0.001, 9), SingleView(Completion::kSymmetry));
    ASSERT_EQ(p.report.completion, "symmetry") << p.report.completion_candidates;
    std::vector<double> turned;
    for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
      if (p.observed[static_cast<size_t>(i)]) continue;
      turned.push_back(std::acos(std::clamp(
          p.normals.col(i).dot(bottle.Normal(p.points.col(i))), -1.0, 1.0)));
    }
    ASSERT_GT(turned.size(), 100u);
    std::sort(turned.begin(), turned.end());
    EXPECT_LE(turned[turned.size() / 2], 5.0 * kPi / 180)
        << turned[turned.size() / 2] * 180 / kPi << " deg";
    EXPECT_LE(turned[turned.size() * 9 / 10], 15.0 * kPi / 180)
        << turned[turned.size() * 9 / 10] * 180 / kPi << " deg";
  }
}

// An object lying on its side (a drill, a hammer, a banana) has no vertical plane of symmetry,
// but is symmetric about the horizontal plane halfway up: an L-shaped slab with unequal arms,
// 4 cm thick. Its horizontal image explains the view better than any vertical plane's (the
// best of which leaves 10-13% of its image in seen-empty space, just under the limit: then
// both planes' image is taken, see below), and lies within a few mm of the true surface, under
// its top, with normals within their bounds.
TEST(Completion, ALyingObjectIsMirroredAboutTheHorizontalPlaneHalfwayUp) {
  const Box long_arm(Eigen::Vector3d(0.16, 0.04, 0.04), 0.3, {0.0, 0.0});
  const Box short_arm(Eigen::Vector3d(0.04, 0.07, 0.04), 0.3, {0.06, 0.055});
  const Union slab(long_arm, short_arm);
  for (const double azimuth : {20.0, 200.0}) {
    SCOPED_TRACE(azimuth);
    const PreparedObject p =
        PrepareObject(View(slab, azimuth, 40, 0.001, 5), SingleView(Completion::kAuto));
    // The vertical plane along the long arm mirrors it truly, and its image of the short arm
    // lands where the sensor saw the table: both planes' image may be taken.
    ASSERT_TRUE(p.report.completion == "horizontal symmetry" ||
                p.report.completion == "two symmetries")
        << p.report.completion << ": " << p.report.completion_candidates;
    int predicted = 0;
    EXPECT_LE(MedianPredictedError(p, slab, &predicted), 0.003);
    // Its underside rests on the table: the plane is the lowest plausible one, not the middle
    // of the plausible offsets, which lies above it (the underside 3.7 mm up).
    {
      PipelineOptions o = SingleView(Completion::kAuto);
      o.table_clearance = 0;
      const PreparedObject all = PrepareObject(View(slab, azimuth, 40, 0.001, 5), o);
      std::vector<double> under;
      for (Eigen::Index i = 0; i < all.points.cols(); ++i) {
        if (!all.observed[static_cast<size_t>(i)] && all.normals(2, i) < -0.9) {
          under.push_back(all.points(2, i));
        }
      }
      ASSERT_GT(under.size(), 100u);
      std::nth_element(under.begin(), under.begin() + under.size() / 2, under.end());
      EXPECT_LE(std::abs(under[under.size() / 2]), 0.002) << "median underside height";
    }
    // The straight sides are seen whole, and the bottom is within the table clearance: what is
    // left is where the seen sides were shadowed.
    EXPECT_GT(predicted, 50);
    long covered = 0;
    for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
      if (p.observed[static_cast<size_t>(i)]) continue;
      EXPECT_LT(p.points(2, i), 0.045);
      const double error = std::acos(
          std::clamp(p.normals.col(i).dot(slab.Normal(p.points.col(i))), -1.0, 1.0));
      covered += error <= p.uncertainty.error(i) ? 1 : 0;
    }
    EXPECT_GE(covered, 0.9 * predicted);
  }
}

// The same slab seen from where the vertical plane along the long arm also explains the view
// (its image of the short arm falls where the sensor saw the table): the horizontal image alone
// predicts the underside, not the far side. Both planes' image predicts the far side too,
// within a few mm, with normals within their bounds.
TEST(Completion, ALyingObjectGetsItsFarSideFromBothPlanes) {
  const Box long_arm(Eigen::Vector3d(0.16, 0.04, 0.04), 0.3, {0.0, 0.0});
  const Box short_arm(Eigen::Vector3d(0.04, 0.07, 0.04), 0.3, {0.06, 0.055});
  const Union slab(long_arm, short_arm);
  {
    const Surface view = View(slab, 40, 30, 0.001, 5);
    const PreparedObject p = PrepareObject(view, SingleView(Completion::kAuto));
    ASSERT_EQ(p.report.completion, "two symmetries") << p.report.completion_candidates;
    int predicted = 0;
    EXPECT_LE(MedianPredictedError(p, slab, &predicted), 0.002);
    // The far side: predicted normals that face away from the camera, horizontally.
    Eigen::Vector3d toward = *view.viewpoint;
    toward.z() = 0;
    toward.normalize();
    int far = 0;
    long covered = 0;
    for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
      if (p.observed[static_cast<size_t>(i)]) continue;
      far += p.normals.col(i).dot(toward) < -0.7 ? 1 : 0;
      const double error = std::acos(
          std::clamp(p.normals.col(i).dot(slab.Normal(p.points.col(i))), -1.0, 1.0));
      covered += error <= p.uncertainty.error(i) ? 1 : 0;
    }
    EXPECT_GT(far, 50);
    EXPECT_GE(covered, 0.9 * predicted);
  }
}

// A banana-like tube lying on the table, seen from above at either side: no one plane mirrors
// it, but each cross-section is symmetric about the vertical plane through its spine. The
// spine's image (with the horizontal one for the underside) predicts its far side within a few
// mm, with normals within their bounds, and its grasps hold on the true tube.
TEST(Completion, ACurvedLyingObjectIsMirroredAboutItsSpine) {
  const BentTube banana(0.15, 0.6, 0.018);
  const ExactClosureChecker checker;
  const FrictionCone cone(0.5, 3);
  for (const auto& [azimuth, elevation] : {std::pair{30.0, 30.0}, {200.0, 30.0}, {110.0, 55.0}}) {
    SCOPED_TRACE(std::to_string(azimuth) + " " + std::to_string(elevation));
    const PreparedObject p = PrepareObject(View(banana, azimuth, elevation, 0.001, 11),
                                           SingleView(Completion::kAuto));
    int predicted = 0;
    ASSERT_NO_FATAL_FAILURE(ExpectSpineImage(p, banana, 0.003, 200, 0.9, &predicted));
    SynthesisOptions so;
    so.grasps = 5;
    so.time_limit_s = 10;
    const ObjectModel model = Model(p);
    const SynthesisResult r = PlanGrasps(model, so);
    ASSERT_EQ(r.grasps.size(), 5u) << Describe(r.stop_reason, so);
    for (const Grasp& g : r.grasps) {
      // The contacts on the true tube, with its true normals.
      Eigen::Matrix3Xd q(3, 4), normals(3, 4);
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d x = model.points().col(g.contacts[static_cast<size_t>(c)]);
        normals.col(c) = banana.Normal(x);
        q.col(c) = banana.Spine(x) + banana.rho * normals.col(c);
      }
      ObjectModelOptions ro;
      ro.torque_reference = model.torque_reference();
      ro.torque_scale = model.torque_scale();
      const ObjectModel real(q, normals, ro);
      Grasp h;
      for (int c = 0; c < 4; ++c) {
        h.contacts.push_back(c);
        h.edges.push_back(cone.Edges(normals.col(c)));
      }
      EXPECT_TRUE(checker.Check(GraspWrenches(real, h)).force_closure);
    }
  }
}

// A hammer-like object lying on the table: a slightly bent handle with a head across one end that
// is not symmetric about the handle (it reaches 9.5 cm to one side, 3.5 cm to the other). The
// ridge's cubic follows the handle and leaves the head's slices out: the handle's far side is
// its image, the head's slices have none. The predicted normals' bounds are their sources' and
// the spine's: at azimuth 20 they cover 88.8% of the predicted points (91.0% when one noise
// stood for every seen point: the sources turned to the camera then took the conservative
// bound, and 72% of the predicted points could be contacts instead of 82%). The points they
// miss lie 3.3 mm off the true handle (median), where its normals have turned.
TEST(Completion, ASpineLeavesOutTheSlicesOffItsCurve) {
  const BentTube handle(0.5, 0.22, 0.015);
  const Box head(Eigen::Vector3d(0.13, 0.03, 0.03), 0.0, {-0.03, 0.125});
  const Union hammer(handle, head);
  for (const auto& [azimuth, elevation] : {std::pair{20.0, 30.0}, {160.0, 35.0}}) {
    SCOPED_TRACE(std::to_string(azimuth) + " " + std::to_string(elevation));
    const PreparedObject p = PrepareObject(View(hammer, azimuth, elevation, 0.001, 13),
                                           SingleView(Completion::kAuto));
    int predicted = 0;
    ASSERT_NO_FATAL_FAILURE(ExpectSpineImage(p, hammer, 0.003, 200, 0.85, &predicted));
    int on_head = 0;
    for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
      on_head += !p.observed[static_cast<size_t>(i)] && p.points(1, i) > 0.105 ? 1 : 0;
    }
    EXPECT_LT(on_head, 0.05 * predicted);
  }
}

// A depth camera's noise lies along its rays: a surface turned to it scatters by the whole depth
// noise, one seen at a grazing angle by a fraction of it. On a tube lying on the table, most of
// what the camera sees is seen at a slant; the strip that faces it keeps its points, their
// bounds covering their true errors.
TEST(Completion, TheSurfaceFacingTheCameraKeepsItsPoints) {
  const BentTube tube(1.0, 0.12, 0.02);
  for (const double azimuth : {0.0, 30.0}) {
    SCOPED_TRACE(azimuth);
    const Surface view = View(tube, azimuth, 30.0, 0.001, 17);
    const PreparedObject p = PrepareObject(view, SingleView(Completion::kNone));
    long facing = 0, covered = 0, left_out = 0;
    for (Eigen::Index i = 0; i < p.points.cols(); ++i) {
      const Eigen::Vector3d q = p.points.col(i);
      const Eigen::Vector3d ray = (q - *view.viewpoint).normalized();
      if (-ray.dot(tube.Normal(q)) < 0.9 || std::abs(q.y()) > 0.09) continue;
      ++facing;
      const double error = std::acos(std::clamp(p.normals.col(i).dot(tube.Normal(q)), -1.0, 1.0));
      covered += error <= p.uncertainty.error(i) ? 1 : 0;
      left_out += p.uncertainty.error(i) >= std::atan(0.5) ? 1 : 0;
    }
    EXPECT_GT(facing, 100);
    EXPECT_GE(covered, 0.95 * facing);
    EXPECT_EQ(left_out, 0);
  }
}


// A lying tube with a rib along its top, 8 mm to one side of its middle: the crests follow the
// rib, and the image about them puts the far side where the sensor saw the table (the spine was
// refused, and the vertical plane's image gave 549 predicted points). The spine is moved across
// to where the sensor does not contradict its image, and predicts the far side.
TEST(Completion, ASpineWhoseImageTheSensorContradictsIsMovedAcross) {
  const BentTube tube(1.0, 0.12, 0.02);
  const double lateral = 0.008;
  const double rib_height = 0.02 + std::sqrt(0.02 * 0.02 - lateral * lateral) - 0.004;
  const BentTube rib_at_origin(1.0, 0.11, 0.004);
  const Moved rib(rib_at_origin, Eigen::Vector3d(lateral, 0, rib_height));
  const Union ribbed(tube, rib);
  for (const auto& [azimuth, elevation] : {std::pair{180.0, 55.0}, {250.0, 30.0}}) {
    SCOPED_TRACE(std::to_string(azimuth) + " " + std::to_string(elevation));
    const PreparedObject p = PrepareObject(View(ribbed, azimuth, elevation, 0.001, 11),
                                           SingleView(Completion::kAuto));
    int predicted = 0;
    ASSERT_NO_FATAL_FAILURE(ExpectSpineImage(p, ribbed, 0.0015, 1000, 0.9, &predicted));
  }
}

TEST(Completion, ContactsAreFlaggedAndAtMostMaxPredictedArePredicted) {
  const Cylinder can(0.04, 0.12);
  const PreparedObject p =
      PrepareObject(View(can, 120, 35, 0.001, 3), SingleView(Completion::kAuto));
  const ObjectModel model = Model(p);
  ASSERT_GT(model.predicted_points(), 0);
  const ExactClosureChecker checker;
  for (int k : {0, 1, 2, -1}) {
    SCOPED_TRACE(k);
    SynthesisOptions so;
    so.grasps = 8;
    so.max_predicted = k;
    so.time_limit_s = 5;
    const SynthesisResult r = PlanGrasps(model, so);
    if (k != 0) {
      ASSERT_FALSE(r.grasps.empty()) << Describe(r.stop_reason, so);
    }
    int any_predicted = 0;
    for (const Grasp& g : r.grasps) {
      ASSERT_EQ(g.observed.size(), g.contacts.size());
      int predicted = 0;
      for (size_t c = 0; c < g.contacts.size(); ++c) {
        EXPECT_EQ(g.observed[c], model.observed()[g.contacts[c]]);
        predicted += g.observed[c] ? 0 : 1;
      }
      if (k >= 0) {
        EXPECT_LE(predicted, k);
      }
      any_predicted += predicted;
      // Force closure on the completed model it was planned on.
      EXPECT_TRUE(checker.Check(GraspWrenches(model, g)).force_closure);
    }
    if (k != 0) {
      EXPECT_GT(any_predicted, 0) << "a single view's grasps need its unseen side";
    }
  }
}

TEST(Completion, TableClearanceKeepsContactsOffTheTable) {
  const Box box(Eigen::Vector3d(0.07, 0.16, 0.21), 0.5);
  PipelineOptions o = SingleView(Completion::kPrimitive);
  o.table_clearance = 0.02;
  const PreparedObject p = PrepareObject(View(box, 30, 40, 0.001, 7), o);
  EXPECT_GT(p.report.table_clearance_excluded, 0);
  // The table is z = 0 (within its RANSAC fit): no planner point below the clearance.
  EXPECT_GT(p.points.row(2).minCoeff(), 0.02 - 0.003);
  o.table_clearance = 0;
  const PreparedObject all = PrepareObject(View(box, 30, 40, 0.001, 7), o);
  EXPECT_EQ(all.report.table_clearance_excluded, 0);
  EXPECT_LT(all.points.row(2).minCoeff(), 0.01);
}

TEST(Completion, MissingOriginUpOrPointsIsAnErrorNamingIt) {
  const Cylinder can(0.04, 0.12);
  Surface no_origin = View(can, 30, 40, 0.001, 1);
  no_origin.viewpoint.reset();
  auto error = [](const Surface& s, const PipelineOptions& o) {
    try {
      PrepareObject(s, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(no_origin, SingleView(Completion::kAuto)).find("sensor origin"),
            std::string::npos);
  PipelineOptions no_up = SingleView(Completion::kSymmetry);
  no_up.remove_plane = false;
  no_up.cluster = ClusterChoice::kNone;
  EXPECT_NE(error(View(can, 30, 40, 0.001, 1), no_up).find("up direction"), std::string::npos);
  // --up instead of a table is enough.
  Surface object_only = View(can, 30, 40, 0.001, 1);
  {
    std::vector<Eigen::Vector3d> kept;
    for (Eigen::Index i = 0; i < object_only.points.cols(); ++i) {
      if (object_only.points(2, i) > 0.002) kept.push_back(object_only.points.col(i));
    }
    object_only.points.resize(3, static_cast<Eigen::Index>(kept.size()));
    for (size_t k = 0; k < kept.size(); ++k) object_only.points.col(static_cast<Eigen::Index>(k)) = kept[k];
  }
  no_up.up = Eigen::Vector3d(0, 0, 2);
  EXPECT_GT(PrepareObject(object_only, no_up).report.predicted_points, 0);
  // A handful of points.
  Surface few = object_only;
  few.points.conservativeResize(3, 20);
  EXPECT_NE(error(few, no_up).find("at least 30 points"), std::string::npos) << error(few, no_up);
  // A mesh's face normals, or several views: completion is for one view's estimated normals.
  Surface mesh;
  mesh.points = Eigen::Matrix3Xd::Random(3, 4);
  mesh.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  EXPECT_NE(error(mesh, SingleView(Completion::kAuto)).find("estimated normals"),
            std::string::npos);
  try {
    PrepareViews({object_only, object_only}, no_up);
    ADD_FAILURE() << "two views completed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one view"), std::string::npos) << e.what();
  }
}

TEST(Completion, AViewNothingExplainsFailsSayingSo) {
  // A loose scatter of points over the table (foliage, a net): the camera sees the table through
  // it, so every mirror image and every primitive puts points where it saw nothing.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const Cylinder table_only(0.0001, 0.0001);
  Surface s = View(table_only, 30, 40, 0.0, 1);
  const Eigen::Index table = s.points.cols();
  s.points.conservativeResize(3, table + 1500);
  for (Eigen::Index i = 0; i < 1500; ++i) {
    s.points.col(table + i) = Eigen::Vector3d(u(gen), u(gen), 0.06 + u(gen));
  }
  try {
    const PreparedObject p = PrepareObject(s, SingleView(Completion::kAuto));
    ADD_FAILURE() << "a scatter was completed: " << p.report.completion << " ("
                  << p.report.completion_candidates << ")";
  } catch (const CompletionFailed& e) {
    EXPECT_EQ(std::string(e.what()).rfind("no completion explains the view", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("surface variation"), std::string::npos) << e.what();
  }
}

// The contacts of 5 grasps planned with seed 4 on the object.
std::vector<std::vector<int>> GraspsOf(const PreparedObject& object) {
  SynthesisOptions so;
  so.grasps = 5;
  so.seed = 4;
  so.time_limit_s = 10;
  std::vector<std::vector<int>> out;
  for (const Grasp& g : PlanGrasps(Model(object), so).grasps) out.push_back(g.contacts);
  return out;
}

// The same object, bit for bit: its completion, points, normals and bounds.
void ExpectSameObject(const PreparedObject& a, const PreparedObject& b) {
  EXPECT_EQ(a.report.completion, b.report.completion);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.uncertainty.error, b.uncertainty.error);
  EXPECT_EQ(a.uncertainty.orientation_confidence, b.uncertainty.orientation_confidence);
}

// The threads split what parallelises (the normals, the bounds' neighbourhoods, the
// mirror planes' orientations) by item, so one thread and several give the same object, bit for
// bit, and the same grasps for a seed: a standing can and a lying slab.
TEST(Completion, OneThreadAndSeveralGiveTheSameObjectAndGrasps) {
  const Cylinder can(0.035, 0.11);
  const Box slab(Eigen::Vector3d(0.16, 0.07, 0.04), 0.3);
  for (const Shape* shape : {static_cast<const Shape*>(&can), static_cast<const Shape*>(&slab)}) {
    const Surface view = View(*shape, 60, 40, 0.001, 3);
    std::vector<PreparedObject> runs;
    std::vector<std::vector<std::vector<int>>> grasps;
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      PipelineOptions o = SingleView(Completion::kAuto);
      o.threads = threads;
      runs.push_back(PrepareObject(view, o));
      grasps.push_back(GraspsOf(runs.back()));
    }
    ASSERT_NE(runs[0].report.completion, "none") << runs[0].report.completion_reason;
    for (size_t k = 1; k < runs.size(); ++k) {
      ExpectSameObject(runs[k], runs[0]);
      EXPECT_EQ(grasps[k], grasps[0]);
    }
    EXPECT_FALSE(grasps[0].empty());
  }
}

// An organised cloud's neighbours come from its pixel grid, exactly the k-d tree's: the same
// cloud with and without its organisation gives the same object, bit for bit, and the same
// grasps for a seed. The same cloud moved out of the camera's frame has no pinhole at its
// origin, and is searched by the tree.
TEST(Completion, OrganisedAndPlainCloudsGiveTheSameObjectAndGrasps) {
  const Cylinder can(0.035, 0.11);
  const Box slab(Eigen::Vector3d(0.16, 0.07, 0.04), 0.3);
  for (const Shape* shape : {static_cast<const Shape*>(&can), static_cast<const Shape*>(&slab)}) {
    const Surface organised = OrganisedView(*shape, 60, 40, 0.001, 3);
    Surface plain = organised;
    plain.width = plain.height = 0;
    Surface moved = organised;
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    moved.points = turn * organised.points;
    std::vector<PreparedObject> runs;
    std::vector<std::vector<std::vector<int>>> grasps;
    for (const Surface* view : {&organised, static_cast<const Surface*>(&plain)}) {
      runs.push_back(PrepareObject(*view, SingleView(Completion::kAuto)));
      grasps.push_back(GraspsOf(runs.back()));
    }
    EXPECT_NE(runs[0].report.normals.find("pixel grid"), std::string::npos) << runs[0].report.normals;
    EXPECT_EQ(runs[1].report.normals.find("pixel grid"), std::string::npos) << runs[1].report.normals;
    ASSERT_NE(runs[0].report.completion, "none") << runs[0].report.completion_reason;
    ExpectSameObject(runs[1], runs[0]);
    EXPECT_EQ(grasps[1], grasps[0]);
    EXPECT_FALSE(grasps[0].empty());
    const PreparedObject m = PrepareObject(moved, SingleView(Completion::kAuto));
    EXPECT_EQ(m.report.normals.find("pixel grid"), std::string::npos) << m.report.normals;
    EXPECT_EQ(m.report.completion, runs[0].report.completion) << m.report.completion_reason;
  }
}

}  // namespace
}  // namespace fcgrasp::frontend
