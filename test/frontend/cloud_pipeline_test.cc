#include "fcgrasp/frontend/cloud_pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace fcgrasp::frontend {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

// n points spread evenly on a sphere (Fibonacci lattice), optionally with Gaussian noise.
Eigen::Matrix3Xd SpherePoints(int n, double radius, const Eigen::Vector3d& centre,
                              double noise = 0.0, std::uint64_t seed = 1) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> g(0.0, noise > 0 ? noise : 1.0);
  Eigen::Matrix3Xd p(3, n);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    p.col(i) = centre + radius * Eigen::Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z);
    if (noise > 0) p.col(i) += Eigen::Vector3d(g(gen), g(gen), g(gen));
  }
  return p;
}

Surface Cloud(const Eigen::Matrix3Xd& p) {
  Surface s;
  s.points = p;
  return s;
}

std::string ErrorOf(const Surface& s, const PipelineOptions& o) {
  try {
    PrepareObject(s, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PrepareObject, CompleteObjectNormalsPointOutward) {
  const Eigen::Vector3d c(0.3, -0.2, 1.0);
  const Surface s = Cloud(SpherePoints(4000, 0.05, c));
  PipelineOptions o;
  o.target_points = 0;
  o.remove_outliers = false;  // an exact point count below
  const PreparedObject r = PrepareObject(s, o);
  EXPECT_FALSE(r.report.single_view);
  ASSERT_EQ(r.points.cols(), 4000);
  for (Eigen::Index i = 0; i < r.points.cols(); ++i) {
    const Eigen::Vector3d radial = (r.points.col(i) - c).normalized();
    ASSERT_GT(r.normals.col(i).dot(radial), 0.99) << "point " << i;
  }
  EXPECT_NEAR((r.torque_reference - c).norm(), 0.0, 1e-3);
  EXPECT_NEAR(r.torque_scale, 0.05, 1e-3);
}

TEST(PrepareObject, SingleViewNormalsPointToTheSensor) {
  // The half of a sphere a camera at the origin sees, 0.5 m in front of it.
  const Eigen::Vector3d c(0, 0, 0.5);
  const Eigen::Matrix3Xd all = SpherePoints(6000, 0.05, c);
  std::vector<int> front;
  for (int i = 0; i < all.cols(); ++i) {
    if (all(2, i) < c.z()) front.push_back(i);
  }
  Surface s;
  s.points.resize(3, front.size());
  for (size_t k = 0; k < front.size(); ++k) s.points.col(k) = all.col(front[k]);
  s.viewpoint = Eigen::Vector3d::Zero();  // PCL's default origin, outside the points' box
  PipelineOptions o;
  o.target_points = 0;
  o.remove_outliers = false;
  const PreparedObject r = PrepareObject(s, o);
  EXPECT_TRUE(r.report.single_view);
  for (Eigen::Index i = 0; i < r.points.cols(); ++i) {
    ASSERT_GT(r.normals.col(i).dot(-r.points.col(i)), 0.0) << "point " << i;
  }
  // The same cloud declared complete is oriented outward, which here is the same side.
  o.orientation = NormalOrientation::kOutward;
  const PreparedObject outward = PrepareObject(s, o);
  EXPECT_FALSE(outward.report.single_view);
  int agree = 0;
  for (Eigen::Index i = 0; i < outward.points.cols(); ++i) {
    agree += outward.normals.col(i).dot((outward.points.col(i) - c)) > 0;
  }
  EXPECT_GT(agree, 0.99 * outward.points.cols());
}

// Each estimated normal is the PCA normal of the point's k nearest (or radius) neighbours,
// turned towards the sensor, and the same on one thread as on two: checked against a brute-force
// search and a double-precision PCA (the front end's is PCL's, in single precision).
TEST(PrepareObject, EstimatedNormalsAreThePcaOfTheNeighbours) {
  const Eigen::Vector3d c(0.02, -0.01, 0.6);
  const Eigen::Matrix3Xd all = SpherePoints(3000, 0.05, c, 0.001, 3);
  std::vector<int> front;
  for (int i = 0; i < all.cols(); ++i) {
    if (all(2, i) < c.z() + 0.01) front.push_back(i);
  }
  Surface s;
  s.points.resize(3, front.size());
  for (size_t k = 0; k < front.size(); ++k) s.points.col(k) = all.col(front[k]);
  s.viewpoint = Eigen::Vector3d::Zero();
  const Eigen::Index n = s.points.cols();
  for (const double radius : {0.0, 0.008}) {
    PreparedObject first;
    for (const int threads : {1, 2}) {
      PipelineOptions o;
      o.target_points = 0;
      o.remove_outliers = false;
      o.normal_radius = radius;
      o.threads = threads;
      const PreparedObject r = PrepareObject(s, o);
      ASSERT_EQ(r.points.cols(), n) << "radius " << radius;
      if (threads == 1) {
        first = r;
        continue;
      }
      EXPECT_EQ(r.normals, first.normals) << "radius " << radius;
      EXPECT_EQ(r.uncertainty.error, first.uncertainty.error) << "radius " << radius;
    }
    for (Eigen::Index i = 0; i < n; i += 7) {
      std::vector<std::pair<double, Eigen::Index>> d;
      for (Eigen::Index j = 0; j < n; ++j) {
        d.emplace_back((first.points.col(j) - first.points.col(i)).norm(), j);
      }
      std::sort(d.begin(), d.end());
      if (radius == 0) d.resize(100);
      while (radius > 0 && d.back().first > radius) d.pop_back();
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& [dist, j] : d) mean += first.points.col(j);
      mean /= static_cast<double>(d.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const auto& [dist, j] : d) {
        cov += (first.points.col(j) - mean) * (first.points.col(j) - mean).transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      Eigen::Vector3d expected = eig.eigenvectors().col(0);
      if (expected.dot(-first.points.col(i)) < 0) expected = -expected;
      ASSERT_GT(first.normals.col(i).dot(expected), std::cos(0.05 * kPi / 180))
          << "point " << i << ", radius " << radius;
    }
  }
}

TEST(PrepareObject, DefaultViewpointInsideTheBoxMeansCompleteObject) {
  Surface s = Cloud(SpherePoints(2000, 0.05, Eigen::Vector3d::Zero()));
  s.viewpoint = Eigen::Vector3d::Zero();
  s.viewpoint_is_default = true;
  PipelineOptions o;
  o.target_points = 0;
  const PreparedObject r = PrepareObject(s, o);
  EXPECT_FALSE(r.report.single_view);
  EXPECT_GT(r.normals.col(0).dot(r.points.col(0)), 0.0);
  // A stated (non-default) viewpoint is a sensor even inside the box.
  s.viewpoint_is_default = false;
  EXPECT_TRUE(PrepareObject(s, o).report.single_view);
}

// A table (plane z = 0, 1 m square) with a ball of radius 5 cm resting on it and a smaller ball
// further away; a sensor above.
Surface TableScene() {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) pts.emplace_back(-0.5 + i * 0.005, -0.5 + j * 0.005, 0.0);
  }
  const Eigen::Matrix3Xd big = SpherePoints(5000, 0.05, Eigen::Vector3d(0, 0, 0.06));
  const Eigen::Matrix3Xd small = SpherePoints(1500, 0.03, Eigen::Vector3d(0.3, 0.3, 0.04));
  for (int i = 0; i < big.cols(); ++i) pts.push_back(big.col(i));
  for (int i = 0; i < small.cols(); ++i) pts.push_back(small.col(i));
  Surface s;
  s.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) s.points.col(i) = pts[i];
  s.viewpoint = Eigen::Vector3d(0, 0, 1.0);
  s.viewpoint_is_default = false;
  return s;
}

TEST(PrepareObject, RemovesTheTableAndKeepsTheChosenCluster) {
  const Surface s = TableScene();
  PipelineOptions o;
  o.remove_plane = true;
  o.plane_distance = 0.004;
  o.cluster = ClusterChoice::kLargest;
  o.cluster_tolerance = 0.02;
  o.target_points = 0;
  o.orientation = NormalOrientation::kOutward;
  const PreparedObject big = PrepareObject(s, o);
  EXPECT_EQ(big.report.clusters, 2);
  EXPECT_GE(big.report.plane_inliers, 40000);
  ASSERT_GT(big.points.cols(), 4000);
  for (Eigen::Index i = 0; i < big.points.cols(); ++i) {
    ASSERT_LT((big.points.col(i) - Eigen::Vector3d(0, 0, 0.06)).norm(), 0.051);
    ASSERT_GT(big.points(2, i), 0.004);
  }
  o.cluster = ClusterChoice::kNearest;
  o.cluster_near = Eigen::Vector3d(0.3, 0.3, 0.1);
  const PreparedObject small = PrepareObject(s, o);
  for (Eigen::Index i = 0; i < small.points.cols(); ++i) {
    ASSERT_LT((small.points.col(i) - Eigen::Vector3d(0.3, 0.3, 0.04)).norm(), 0.031);
  }
  // Each step that ran has its time, in order, and they add up to at most the whole.
  std::vector<std::string> names;
  double sum = 0;
  for (const PipelineReport::StageTime& t : big.report.stages) {
    names.push_back(t.name);
    EXPECT_GE(t.ms, 0) << t.name;
    sum += t.ms;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"finite", "plane", "cluster", "outliers", "normals",
                                             "crop", "downsampling", "confidence"}));
  EXPECT_LE(sum, big.report.total_ms);
  EXPECT_GT(sum, 0.5 * big.report.total_ms);
  // Too small a tolerance leaves no cluster of the minimum size: the message says what to do.
  o.cluster_tolerance = 1e-5;
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("cluster"));
}

TEST(PrepareObject, DropsNaNAndRefusesAllNaN) {
  Eigen::Matrix3Xd p = SpherePoints(500, 1.0, Eigen::Vector3d::Zero());
  p(1, 7) = std::numeric_limits<double>::quiet_NaN();
  p(0, 9) = std::numeric_limits<double>::infinity();
  PipelineOptions o;
  o.target_points = 0;
  const PreparedObject r = PrepareObject(Cloud(p), o);
  EXPECT_EQ(r.report.input_points, 500);
  EXPECT_EQ(r.report.finite_points, 498);
  EXPECT_TRUE(r.points.allFinite());
  EXPECT_TRUE(r.normals.allFinite());
  p.setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THAT(ErrorOf(Cloud(p), o), HasSubstr("all 500 points are NaN"));
  EXPECT_THAT(ErrorOf(Cloud(Eigen::Matrix3Xd(3, 0)), o), HasSubstr("no points"));
}

// The statistical filter takes out stray points (here 40 scattered a few cm off a sphere)
// and almost nothing of the surface.
TEST(PrepareObject, OutlierRemovalTakesOutStrayPoints) {
  const int surface = 4000;
  Eigen::Matrix3Xd p = SpherePoints(surface, 0.05, Eigen::Vector3d::Zero());
  p.conservativeResize(3, surface + 40);
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  for (int k = 0; k < 40; ++k) {
    Eigen::Vector3d q;
    do {
      q = Eigen::Vector3d(u(gen), u(gen), u(gen));
    } while (q.norm() < 0.07);
    p.col(surface + k) = q;
  }
  PipelineOptions o;
  o.target_points = 0;
  const PreparedObject r = PrepareObject(Cloud(p), o);
  EXPECT_GE(r.report.outliers, 40);
  EXPECT_LE(r.report.outliers, 40 + surface / 100);
  for (int s : r.source_index) EXPECT_LT(s, surface) << "stray point " << s << " kept";
}

// Found by fuzz_load_xyz/pcd/obj (fuzz/regressions/): a finite double beyond float's range
// became Inf in PCL's cloud, and PCL's k-d tree aborted the process.
TEST(PrepareObject, RefusesCoordinatesBeyondSinglePrecisionNamingThePoint) {
  Eigen::Matrix3Xd p = SpherePoints(200, 0.05, Eigen::Vector3d::Zero());
  p(1, 17) = -4.1e306;
  EXPECT_THAT(ErrorOf(Cloud(p), PipelineOptions()),
              HasSubstr("point 17 has a coordinate of magnitude 4.1e+306, more than the 1e+15"));
  // Large but representable coordinates with their normals (PCL not involved) still work.
  Surface far = Cloud(SpherePoints(500, 5.0, Eigen::Vector3d(1e9, -1e9, 1e9)));
  far.normals = far.points.colwise() - Eigen::Vector3d(1e9, -1e9, 1e9);
  PipelineOptions o;
  o.target_points = 0;
  EXPECT_EQ(PrepareObject(far, o).points.cols(), 500);
}

// Found by fuzz_load_ply: a normal whose squared length overflows normalised to zero.
TEST(PrepareObject, FileNormalsOfAnyFiniteLengthBecomeUnit) {
  Surface s = Cloud(SpherePoints(50, 0.05, Eigen::Vector3d::Zero()));
  s.normals = s.points;
  s.normals.col(3) *= 1e300;
  s.normals.col(4) *= 1e-9;
  PipelineOptions o;
  o.target_points = 0;
  const PreparedObject r = PrepareObject(s, o);
  ASSERT_EQ(r.points.cols(), 50);
  for (Eigen::Index i = 0; i < 50; ++i) EXPECT_NEAR(r.normals.col(i).norm(), 1.0, 1e-12) << i;
}

TEST(PrepareObject, DownsamplesToRealPointsWithFullResolutionNormals) {
  const Surface s = Cloud(SpherePoints(20000, 0.1, Eigen::Vector3d::Zero()));
  PipelineOptions full_o;
  full_o.target_points = 0;
  const PreparedObject full = PrepareObject(s, full_o);
  PipelineOptions o;
  o.target_points = 1000;
  const PreparedObject r = PrepareObject(s, o);
  EXPECT_LE(r.points.cols(), 1000);
  EXPECT_GE(r.points.cols(), 900);
  EXPECT_GT(r.report.downsample_leaf, 0.0);
  // Every kept point is an input point and keeps the normal estimated at full resolution.
  std::vector<int> row_of(20000, -1);
  for (Eigen::Index k = 0; k < full.points.cols(); ++k) row_of[full.source_index[k]] = static_cast<int>(k);
  for (Eigen::Index k = 0; k < r.points.cols(); ++k) {
    const int src = r.source_index[k];
    ASSERT_EQ(r.points.col(k), s.points.col(src));
    ASSERT_GE(row_of[src], 0);
    ASSERT_LT((r.normals.col(k) - full.normals.col(row_of[src])).norm(), 1e-12);
  }
  // The torque reference is the whole object's, not the region's.
  EXPECT_LT(r.torque_reference.norm(), 1e-3);
}

TEST(PrepareObject, CropsTheRegion) {
  const Surface s = Cloud(SpherePoints(3000, 1.0, Eigen::Vector3d::Zero()));
  PipelineOptions o;
  o.target_points = 0;
  o.remove_outliers = false;
  o.crop_box = std::make_pair(Eigen::Vector3d(-2, -2, 0.5), Eigen::Vector3d(2, 2, 2));
  PreparedObject r = PrepareObject(s, o);
  ASSERT_GT(r.points.cols(), 0);
  EXPECT_GT(r.points.row(2).minCoeff(), 0.5);
  EXPECT_LT(r.torque_reference.norm(), 1e-2);  // still the whole sphere's centroid
  o.crop_box.reset();
  o.crop_sphere = std::make_pair(Eigen::Vector3d(1, 0, 0), 0.3);
  r = PrepareObject(s, o);
  for (Eigen::Index i = 0; i < r.points.cols(); ++i) {
    ASSERT_LE((r.points.col(i) - Eigen::Vector3d(1, 0, 0)).norm(), 0.3);
  }
  o.crop_sphere.reset();
  o.crop_indices = {5, 17, 2999, 4000};
  r = PrepareObject(s, o);
  EXPECT_THAT(r.source_index, ::testing::ElementsAre(5, 17, 2999));
  o.crop_indices.clear();
  o.crop_sphere = std::make_pair(Eigen::Vector3d(5, 5, 5), 0.1);
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("the grasp region holds 0 of the object's 3000 points"));
}

TEST(PrepareObject, FlatFractionDropsTheEdgesOfACube) {
  // The surface of a cube: points near its edges have curved PCA neighbourhoods.
  std::vector<Eigen::Vector3d> pts;
  for (int f = 0; f < 6; ++f) {
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < 40; ++j) {
        Eigen::Vector3d q;
        const double u = -1 + (i + 0.5) / 20.0, v = -1 + (j + 0.5) / 20.0;
        const double w = f % 2 ? 1.0 : -1.0;
        if (f / 2 == 0) q = {w, u, v};
        if (f / 2 == 1) q = {u, w, v};
        if (f / 2 == 2) q = {u, v, w};
        pts.push_back(q);
      }
    }
  }
  Surface s;
  s.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) s.points.col(i) = pts[i];
  PipelineOptions o;
  o.target_points = 0;
  o.normal_neighbours = 20;  // neighbourhoods of about 2.5 grid steps
  o.flat_fraction = 0.6;
  const PreparedObject r = PrepareObject(s, o);
  EXPECT_EQ(r.points.cols(), static_cast<Eigen::Index>(std::ceil(0.6 * pts.size())));
  // What is left are face points with normals along an axis.
  for (Eigen::Index i = 0; i < r.points.cols(); ++i) {
    ASSERT_GT(r.normals.col(i).cwiseAbs().maxCoeff(), 0.999);
    ASSERT_LT(r.points.col(i).cwiseAbs().minCoeff(), 0.95);
  }
}

// A hand's obstacle (keep_object_points) from a sensor's cloud is its surface without the
// noise: on a 5 cm sphere with 1 mm of noise, each point moved onto its neighbours' plane lies
// less than half as far from the sphere (rms), and no further inside than the planes' own
// curvature bias allows. A mesh's vertices are kept as they are.
TEST(PrepareObject, TheHandsObstacleIsTheSurfaceWithoutItsNoise) {
  const Eigen::Vector3d c(0.3, -0.2, 1.0);
  const Eigen::Matrix3Xd noisy = SpherePoints(4000, 0.05, c, 0.001);
  PipelineOptions o;
  o.keep_object_points = true;
  const PreparedObject r = PrepareObject(Cloud(noisy), o);
  ASSERT_GT(r.object_points.cols(), 3500);  // less the outliers removed
  auto rms = [&](const Eigen::Matrix3Xd& p) {
    return std::sqrt(((p.colwise() - c).colwise().norm().array() - 0.05).square().mean());
  };
  const double raw = rms(noisy), smoothed = rms(r.object_points);
  EXPECT_GT(raw, 0.0009);
  EXPECT_LT(smoothed, 0.5 * raw) << "raw " << raw << ", smoothed " << smoothed;
  const double mean_radius = (r.object_points.colwise() - c).colwise().norm().mean();
  EXPECT_GT(mean_radius, 0.05 - 0.0006);
  Surface mesh;
  mesh.points.resize(3, 4);
  mesh.points << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 3, 2}};
  EXPECT_EQ(PrepareObject(mesh, o).object_points, mesh.points);
}

TEST(PrepareObject, MeshFacesGiveOutwardNormals) {
  // A tetrahedron with one face wound the wrong way.
  Surface s;
  s.points.resize(3, 4);
  s.points << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 3, 2}};
  PipelineOptions o;
  const PreparedObject r = PrepareObject(s, o);
  EXPECT_EQ(r.report.normals, "faces");
  const Eigen::Vector3d c(0.25, 0.25, 0.25);
  for (Eigen::Index i = 0; i < r.points.cols(); ++i) {
    EXPECT_GT(r.normals.col(i).dot(r.points.col(i) - c), 0.0) << "vertex " << i;
  }
  o.mesh_samples = 500;
  const PreparedObject samples = PrepareObject(s, o);
  EXPECT_EQ(samples.report.normals, "samples");
  EXPECT_EQ(samples.points.cols(), 500);
}

TEST(PrepareObject, NamesBadOptionsAndMissingNormals) {
  const Surface s = Cloud(SpherePoints(100, 1.0, Eigen::Vector3d::Zero()));
  PipelineOptions o;
  o.normals = NormalSource::kFile;
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("no normals"));
  o = {};
  o.normals = NormalSource::kFaces;
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("no faces"));
  o = {};
  o.normal_neighbours = 2;
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("got 2"));
  o = {};
  o.target_points = -5;
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("got -5"));
  o = {};
  o.crop_sphere = std::make_pair(Eigen::Vector3d::Zero(), -1.0);
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("got -1"));
  o = {};
  o.flat_fraction = 0;
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("flat fraction must be in (0, 1], got 0"));
  o = {};
  o.orientation = NormalOrientation::kViewpoint;
  EXPECT_THAT(ErrorOf(s, o), HasSubstr("needs a viewpoint"));
  Surface two = s;
  two.normals = Eigen::Matrix3Xd::Ones(3, 50);
  EXPECT_THAT(ErrorOf(two, PipelineOptions{}), HasSubstr("50 normals for 100 points"));
}

TEST(PrepareViews, TwoOppositeViewsMergeIntoACompleteObject) {
  // Two cameras 0.5 m above and below a ball of radius 5 cm; each sees the points that face it
  // (not grazing), so a band around the equator is in neither view.
  const Eigen::Matrix3Xd all = SpherePoints(6000, 0.05, Eigen::Vector3d::Zero());
  Surface front, back;
  int seen = 0;
  for (auto [view, z] : {std::pair{&front, -0.5}, std::pair{&back, 0.5}}) {
    const Eigen::Vector3d sensor(0, 0, z);
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < all.cols(); ++i) {
      const Eigen::Vector3d p = all.col(i);
      if ((sensor - p).normalized().dot(p.normalized()) > 0.2) pts.push_back(p);
    }
    view->points.resize(3, static_cast<Eigen::Index>(pts.size()));
    for (size_t i = 0; i < pts.size(); ++i) view->points.col(i) = pts[i];
    view->viewpoint = sensor;
    view->viewpoint_is_default = false;
    seen += static_cast<int>(pts.size());
  }
  PipelineOptions o;
  o.target_points = 0;
  o.remove_outliers = false;
  const PreparedObject r = PrepareViews({front, back}, o);
  EXPECT_FALSE(r.report.single_view);
  EXPECT_EQ(r.points.cols(), seen);
  for (Eigen::Index i = 0; i < r.points.cols(); ++i) {
    ASSERT_GT(r.normals.col(i).dot(r.points.col(i).normalized()), 0.95) << "point " << i;
  }
  // A view without a sensor origin cannot be oriented towards it.
  back.viewpoint.reset();
  try {
    PrepareViews({front, back}, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("view 2"));
  }
}

}  // namespace
}  // namespace fcgrasp::frontend
