// The normals' confidence as the planner gets it from PrepareObject: error bounds and
// orientation confidences of estimated normals, the points they exclude, and the check of a
// file's normals against the front end's own orientation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::frontend {
namespace {

constexpr double kNoise = 0.001;  // 1 mm, in metres like the YCB meshes

// Uniform samples of the surface of an axis-aligned box of the given size centred at the
// origin, with their true outward normals, and Gaussian noise of `noise` on the positions.
struct Samples {
  Surface cloud;
  Eigen::Matrix3Xd truth;
};

Samples BoxSurface(const Eigen::Vector3d& size, int count, double noise, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  std::normal_distribution<double> gauss(0.0, noise);
  const double areas[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  std::discrete_distribution<int> face(
      {areas[0], areas[0], areas[1], areas[1], areas[2], areas[2]});
  Samples s;
  s.cloud.points.resize(3, count);
  s.truth.resize(3, count);
  for (int i = 0; i < count; ++i) {
    const int f = face(gen);
    const int axis = f / 2;
    const double sign = f % 2 ? 1.0 : -1.0;
    Eigen::Vector3d p(unit(gen) * size.x(), unit(gen) * size.y(), unit(gen) * size.z());
    p(axis) = sign * 0.5 * size(axis);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n(axis) = sign;
    for (int r = 0; r < 3; ++r) p(r) += gauss(gen);
    s.cloud.points.col(i) = p;
    s.truth.col(i) = n;
  }
  return s;
}

PipelineOptions Estimated() {
  PipelineOptions o;
  o.normals = NormalSource::kEstimate;
  o.orientation = NormalOrientation::kOutward;
  o.threads = 2;
  return o;
}

SynthesisResult Plan(const PreparedObject& p, int grasps = 5) {
  ObjectModelOptions mo;
  mo.torque_reference = p.torque_reference;
  mo.torque_scale = p.torque_scale;
  SynthesisOptions so;
  so.grasps = grasps;
  so.time_limit_s = 20;
  return PlanGrasps(ObjectModel(p.points, p.normals, mo, p.uncertainty), so);
}

// Every grasp of `p` holds with the true normals (`truth`, by input index) at its contacts, each
// contact's cone rebuilt around its true normal and decided by the exact checker.
void ExpectHoldWithTrueNormals(const PreparedObject& p, const Eigen::Matrix3Xd& truth_by_source,
                               const std::vector<Grasp>& grasps) {
  ObjectModelOptions mo;
  mo.torque_reference = p.torque_reference;
  mo.torque_scale = p.torque_scale;
  Eigen::Matrix3Xd truth(3, p.points.cols());
  for (Eigen::Index k = 0; k < p.points.cols(); ++k)
    truth.col(k) = truth_by_source.col(p.source_index[k]);
  const ObjectModel real(p.points, truth, mo);
  const FrictionCone cone(0.5, 3);
  const ExactClosureChecker checker;
  for (Grasp g : grasps) {
    for (size_t c = 0; c < g.contacts.size(); ++c)
      g.edges[c] = cone.Edges(truth.col(g.contacts[c]));
    EXPECT_TRUE(checker.Check(GraspWrenches(real, g)).force_closure);
  }
}

// The distance from a point to the nearest edge of the box (the lines where two faces meet).
double EdgeDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& size) {
  const Eigen::Vector3d gap = (0.5 * size - p.cwiseAbs()).cwiseAbs();  // to each face's plane
  double best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) best = std::min(best, std::hypot(gap(a), gap(b)));
  }
  return best;
}

// A 6 cm cube with 1 mm noise: no point is doubtful about its side; the points whose bound
// reaches the friction angle are the ones near the edges, where PCA mixes two faces; the face
// centres are kept; the bound covers the true error almost everywhere, and grasps hold with the
// true normals at every contact (each edge force in the true Coulomb cone).
TEST(NormalConfidence, OnACubeTheEdgesAreExcludedAndTheFacesKept) {
  const Eigen::Vector3d size(0.06, 0.06, 0.06);
  const Samples s = BoxSurface(size, 30000, kNoise, 1);
  const PreparedObject p = PrepareObject(s.cloud, Estimated());
  ASSERT_EQ(p.uncertainty.error.size(), p.points.cols());
  const SynthesisResult r = Plan(p);
  EXPECT_EQ(r.stats.excluded_orientation, 0);
  EXPECT_GT(r.stats.excluded_normal_error, 0);
  long excluded = 0, near_edges = 0, centres = 0, centres_kept = 0, covered = 0;
  const double friction_angle = std::atan(0.5);
  for (Eigen::Index k = 0; k < p.points.cols(); ++k) {
    const double d = EdgeDistance(p.points.col(k), size);
    const bool out = p.uncertainty.error(k) >= friction_angle;
    excluded += out;
    near_edges += out && d < 0.015;
    if (d > 0.02) {
      ++centres;
      centres_kept += !out;
    }
    const double angle =
        std::acos(std::clamp(p.normals.col(k).dot(s.truth.col(p.source_index[k])), -1.0, 1.0));
    covered += angle <= p.uncertainty.error(k);
  }
  EXPECT_EQ(excluded, r.stats.excluded_normal_error);
  // The quadric's chi-square test errs on a fraction of a percent of the face points, which then
  // take the conservative bound; one of them reached the friction angle in the instrumented
  // clang build (907 of 908 near the edges), none with gcc.
  EXPECT_GE(near_edges, 0.99 * static_cast<double>(excluded))
      << "the excluded points lie within 15 mm of an edge";
  EXPECT_GT(centres, 100);
  EXPECT_EQ(centres_kept, centres) << "no face centre is excluded";
  EXPECT_GE(covered, 0.95 * static_cast<double>(p.points.cols()));
  ASSERT_EQ(r.grasps.size(), 5u);
}

// Uniform samples of a closed cylinder (radius r, height h, axis z, centred) or of a sphere
// (radius r), with their true normals and Gaussian noise.
Samples CylinderSurface(double r, double h, int count, double noise, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, noise);
  const double side = 2 * M_PI * r * h, cap = M_PI * r * r;
  Samples s;
  s.cloud.points.resize(3, count);
  s.truth.resize(3, count);
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p, n;
    const double pick = unit(gen) * (side + 2 * cap);
    if (pick < side) {
      const double a = 2 * M_PI * unit(gen);
      n << std::cos(a), std::sin(a), 0.0;
      p << r * n.x(), r * n.y(), (unit(gen) - 0.5) * h;
    } else {
      const double rho = r * std::sqrt(unit(gen)), a = 2 * M_PI * unit(gen);
      const double top = pick < side + cap ? 1.0 : -1.0;
      n << 0.0, 0.0, top;
      p << rho * std::cos(a), rho * std::sin(a), top * 0.5 * h;
    }
    for (int k = 0; k < 3; ++k) p(k) += gauss(gen);
    s.cloud.points.col(i) = p;
    s.truth.col(i) = n;
  }
  return s;
}

Samples SphereSurface(double r, int count, double noise, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Samples s;
  s.cloud.points.resize(3, count);
  s.truth.resize(3, count);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(gauss(gen), gauss(gen), gauss(gen)).normalized();
    s.truth.col(i) = n;
    s.cloud.points.col(i) = r * n + noise * Eigen::Vector3d(gauss(gen), gauss(gen), gauss(gen));
  }
  return s;
}

// How the bounds of `p` compare with the true errors, over the points `which` selects.
struct BoundFigures {
  double coverage = 0, tightness = 0, false_exclusions = 0;
  long points = 0;
};

template <typename Select>
BoundFigures Figures(const PreparedObject& p, const Samples& s, Select which) {
  std::vector<double> bounds, errors;
  long covered = 0, false_excluded = 0;
  for (Eigen::Index k = 0; k < p.points.cols(); ++k) {
    if (!which(p.points.col(k))) continue;
    const double angle =
        std::acos(std::clamp(p.normals.col(k).dot(s.truth.col(p.source_index[k])), -1.0, 1.0));
    bounds.push_back(p.uncertainty.error(k));
    errors.push_back(angle);
    covered += angle <= p.uncertainty.error(k);
    false_excluded += p.uncertainty.error(k) >= std::atan(0.5) && angle < std::atan(0.5);
  }
  BoundFigures f;
  f.points = static_cast<long>(bounds.size());
  if (bounds.empty()) return f;
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  f.coverage = static_cast<double>(covered) / f.points;
  f.tightness = median(bounds) / median(errors);
  f.false_exclusions = static_cast<double>(false_excluded) / f.points;
  return f;
}

// On smooth analytic surfaces with 1 mm of noise the bound covers the true error (a quadric
// models the bending, so the curvature is not counted as error) and excludes almost no point.
// Its median is about 4.5 times the median true error (measured 4.47 on the cylinder's side,
// 4.56 on the sphere): the neighbours' spread about the quadric's field is added whole, noise
// included (normal_confidence.cc says why), so the 3 is not reached here.
TEST(NormalConfidence, OnACylinderAndASphereTheBoundCoversTheErrorAndStaysTight) {
  const Samples cylinder = CylinderSurface(0.04, 0.12, 30000, kNoise, 4);
  const PreparedObject pc = PrepareObject(cylinder.cloud, Estimated());
  // The side away from the rims: a curved surface, no edge within the neighbourhoods.
  const BoundFigures side =
      Figures(pc, cylinder, [](const Eigen::Vector3d& q) { return std::abs(q.z()) < 0.04; });
  EXPECT_GT(side.points, 500);
  EXPECT_GE(side.coverage, 0.95);
  EXPECT_LE(side.tightness, 5.0);
  EXPECT_LE(side.false_exclusions, 0.01);
  const Samples sphere = SphereSurface(0.05, 30000, kNoise, 5);
  const PreparedObject ps = PrepareObject(sphere.cloud, Estimated());
  const BoundFigures all = Figures(ps, sphere, [](const Eigen::Vector3d&) { return true; });
  EXPECT_GE(all.coverage, 0.95);
  EXPECT_LE(all.tightness, 5.0);
  EXPECT_LE(all.false_exclusions, 0.01);
  EXPECT_EQ(Plan(ps).grasps.size(), 5u);
}

// Across a box's edge a quadric cannot follow the fold: there the conservative bound takes
// over, and it still covers the true error; the faces' middles keep every point (their true
// errors are a fraction of a degree, and the bound about 5 times that: measured 5.2).
TEST(NormalConfidence, AcrossABoxEdgeTheBoundCoversTheErrorAndTheFacesStayTight) {
  const Eigen::Vector3d size(0.08, 0.08, 0.08);
  const Samples s = BoxSurface(size, 30000, kNoise, 6);
  const PreparedObject p = PrepareObject(s.cloud, Estimated());
  const BoundFigures edges =
      Figures(p, s, [&](const Eigen::Vector3d& q) { return EdgeDistance(q, size) < 0.008; });
  const BoundFigures faces =
      Figures(p, s, [&](const Eigen::Vector3d& q) { return EdgeDistance(q, size) > 0.02; });
  EXPECT_GT(edges.points, 200);
  EXPECT_GT(faces.points, 200);
  EXPECT_GE(edges.coverage, 0.95);
  EXPECT_GE(faces.coverage, 0.95);
  EXPECT_LE(faces.tightness, 6.0);
  EXPECT_EQ(faces.false_exclusions, 0.0);
}

// The paper's 762-point sphere without its normals: each neighbourhood of 100 spans 40 degrees
// of it, which the quadric models; at the defaults it gives grasps (every point was excluded
// when the bound counted the sphere's own turning), and they hold with the true normals.
TEST(NormalConfidence, TheCoarseSphereWithEstimatedNormalsGivesGraspsThatHold) {
  const ObjectModel sphere = MakeSphere();
  Surface cloud;
  cloud.points = sphere.points();
  const PreparedObject p = PrepareObject(cloud, Estimated());
  const SynthesisResult r = Plan(p);
  ASSERT_EQ(r.grasps.size(), 5u) << Describe(r.stop_reason, SynthesisOptions{});
  ExpectHoldWithTrueNormals(p, sphere.normals(), r.grasps);
}

// A plate 1.2 mm thick (its two sides closer than the noise can separate): nearly every point
// may point inward and is excluded, and the planner says so at once.
TEST(NormalConfidence, OnAThinWallThePointsMayPointInward) {
  const Samples s = BoxSurface(Eigen::Vector3d(0.08, 0.08, 0.0012), 30000, kNoise, 2);
  const PreparedObject p = PrepareObject(s.cloud, Estimated());
  const SynthesisResult r = Plan(p);
  EXPECT_GT(r.stats.excluded_orientation, 0.9 * static_cast<double>(p.points.cols()));
  EXPECT_GT(p.report.noise, 0.5 * kNoise);
  EXPECT_LT(p.report.noise, 2.0 * kNoise);
  // Every point that can still be a contact (a confident side, a bound below the friction
  // angle) points outward. (A point of the plate's rim may have a confident side but a normal
  // 90 degrees off: its bound excludes it.)
  for (Eigen::Index k = 0; k < p.points.cols(); ++k) {
    if (p.uncertainty.orientation_confidence(k) >= 0.99 &&
        p.uncertainty.error(k) < std::atan(0.5)) {
      EXPECT_GT(p.normals.col(k).dot(s.truth.col(p.source_index[k])), 0.0) << "point " << k;
    }
  }
  // The same plate 2 cm thick is a box like any other: its sides are kept.
  const Samples thick = BoxSurface(Eigen::Vector3d(0.08, 0.08, 0.02), 30000, kNoise, 2);
  const SynthesisResult rt = Plan(PrepareObject(thick.cloud, Estimated()));
  EXPECT_EQ(rt.stats.excluded_orientation, 0);
  EXPECT_EQ(rt.grasps.size(), 5u);
}

// Without the confidence, every point is a contact again, as before there were bounds.
TEST(NormalConfidence, OffMeansEveryNormalCountsAsExact) {
  const Samples s = BoxSurface(Eigen::Vector3d(0.06, 0.06, 0.06), 8000, kNoise, 3);
  PipelineOptions o = Estimated();
  o.normal_confidence = false;
  const PreparedObject p = PrepareObject(s.cloud, o);
  EXPECT_EQ(p.uncertainty.error, Eigen::VectorXd::Zero(p.points.cols()));
  EXPECT_EQ(p.uncertainty.orientation_confidence, Eigen::VectorXd::Ones(p.points.cols()));
}

// A file whose normals were never oriented (each sign a coin toss) is re-oriented: its normals
// then agree with the true outward ones (the front end's orientation errs at a point or two of
// the box's 6,000, compilers apart), and its grasps hold with them; `keep` keeps them; the
// oriented copy is left alone.
TEST(NormalConfidence, AFileWithNormalsFlippedAtRandomIsReoriented) {
  Samples s = BoxSurface(Eigen::Vector3d(0.06, 0.04, 0.03), 6000, 0.0, 4);
  Surface oriented = s.cloud;
  oriented.normals = s.truth;
  Surface flipped = oriented;
  std::mt19937_64 gen(5);
  int flips = 0;
  for (Eigen::Index i = 0; i < flipped.normals.cols(); ++i) {
    if (gen() & 1) {
      flipped.normals.col(i) *= -1.0;
      ++flips;
    }
  }
  ASSERT_GT(flips, 2800);
  PipelineOptions o;  // defaults: the file's normals, orientation auto
  const PreparedObject a = PrepareObject(oriented, o);
  EXPECT_FALSE(a.report.file_normals_reoriented);
  EXPECT_LE(a.report.file_normals_disagreeing, 6);
  EXPECT_GE(a.report.file_normals_disagreeing, 0);
  // The oriented copy agrees on the sample, so the rest is not looked at; the flipped one is
  // checked at every point.
  EXPECT_EQ(a.report.file_normals_checked, 1000);
  const PreparedObject b = PrepareObject(flipped, o);
  EXPECT_TRUE(b.report.file_normals_reoriented);
  EXPECT_EQ(b.report.file_normals_checked, b.report.object_points);
  EXPECT_NEAR(b.report.file_normals_disagreeing, flips, 0.01 * flips);
  EXPECT_EQ(b.report.normals, "file, re-oriented");
  long outward = 0;
  for (Eigen::Index k = 0; k < b.points.cols(); ++k) {
    outward += b.normals.col(k).dot(s.truth.col(b.source_index[k])) > 0;
  }
  EXPECT_GE(outward, b.points.cols() - 3);
  const SynthesisResult rb = Plan(b, 10);
  ASSERT_EQ(rb.grasps.size(), 10u);
  ExpectHoldWithTrueNormals(b, s.truth, rb.grasps);

  o.orientation = NormalOrientation::kKeep;
  const PreparedObject kept = PrepareObject(flipped, o);
  EXPECT_FALSE(kept.report.file_normals_reoriented);
  EXPECT_EQ(kept.report.file_normals_disagreeing, -1);
  long inward = 0;
  for (Eigen::Index k = 0; k < kept.points.cols(); ++k) {
    inward += kept.normals.col(k).dot(s.truth.col(kept.source_index[k])) < 0;
  }
  EXPECT_GT(inward, kept.points.cols() / 3);
}

// A file with a few wrong normals keeps its own but leaves those points out of the contacts:
// one in 20, and one in 200, which the check's sample of 1,000 still sees, so that every point
// is checked.
TEST(NormalConfidence, AFewDisagreeingFileNormalsAreNotContacts) {
  for (int every : {20, 200}) {
    SCOPED_TRACE("one normal in " + std::to_string(every) + " flipped");
    Samples s = BoxSurface(Eigen::Vector3d(0.06, 0.04, 0.03), 6000, 0.0, 6);
    Surface file = s.cloud;
    file.normals = s.truth;
    for (Eigen::Index i = 0; i < file.normals.cols(); i += every) file.normals.col(i) *= -1.0;
    PipelineOptions o;
    o.target_points = 0;
    const PreparedObject p = PrepareObject(file, o);
    const int flipped = 6000 / every;
    EXPECT_FALSE(p.report.file_normals_reoriented);
    EXPECT_EQ(p.report.file_normals_checked, p.report.object_points);
    EXPECT_EQ(p.report.file_normals_disagreeing, flipped);
    const SynthesisResult r = Plan(p);
    EXPECT_EQ(r.stats.excluded_orientation, flipped);
    for (const Grasp& g : r.grasps) {
      for (int c : g.contacts) EXPECT_NE(p.source_index[c] % every, 0) << "contact " << c;
    }
  }
}

TEST(NormalConfidence, KeepIsForFileNormals) {
  const Samples s = BoxSurface(Eigen::Vector3d(0.06, 0.06, 0.06), 2000, kNoise, 7);
  PipelineOptions o = Estimated();
  o.orientation = NormalOrientation::kKeep;
  try {
    PrepareObject(s.cloud, o);
    FAIL() << "keep with estimated normals was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("keep"), std::string::npos) << e.what();
  }
}

// Merged views keep each view's own confidence: a view with exact file normals has bounds of 0,
// a view whose normals were estimated has its own bounds, and `keep` still needs file normals.
TEST(NormalConfidence, MergedViewsKeepEachViewsConfidence) {
  const Samples a = BoxSurface(Eigen::Vector3d(0.06, 0.06, 0.06), 6000, 0.0, 8);
  Surface with_normals = a.cloud;
  with_normals.normals = a.truth;
  Samples b = BoxSurface(Eigen::Vector3d(0.06, 0.06, 0.06), 12000, kNoise, 9);
  b.cloud.viewpoint = Eigen::Vector3d(0.5, 0.2, 0.3);
  b.cloud.viewpoint_is_default = false;
  // The second view sees only the faces that face its sensor.
  Surface seen;
  std::vector<Eigen::Vector3d> kept;
  for (Eigen::Index i = 0; i < b.cloud.points.cols(); ++i) {
    if (b.truth.col(i).dot(*b.cloud.viewpoint - b.cloud.points.col(i)) > 0) {
      kept.push_back(b.cloud.points.col(i));
    }
  }
  seen.points.resize(3, static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) seen.points.col(i) = kept[i];
  seen.viewpoint = b.cloud.viewpoint;
  seen.viewpoint_is_default = false;
  PipelineOptions o;
  o.threads = 2;
  o.target_points = 0;
  const PreparedObject p = PrepareViews({with_normals, seen}, o);
  double file_max = 0.0, estimated_max = 0.0;
  for (Eigen::Index k = 0; k < p.points.cols(); ++k) {
    const bool from_file = p.source_index[k] < with_normals.points.cols();
    (from_file ? file_max : estimated_max) =
        std::max(from_file ? file_max : estimated_max, p.uncertainty.error(k));
  }
  EXPECT_EQ(file_max, 0.0);
  EXPECT_GT(estimated_max, 0.1);
  o.orientation = NormalOrientation::kKeep;
  EXPECT_THROW(PrepareViews({with_normals, seen}, o), std::invalid_argument);
}

}  // namespace
}  // namespace fcgrasp::frontend
