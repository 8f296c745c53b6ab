// Every object of the shared data set (../shared/data) through the front end and the planner, as
// `fcgrasp plan FILE` runs it. Skips with a message when the data set is absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "fcgrasp/exact_checker.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/frontend/mesh.h"
#include "fcgrasp/frontend/surface.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::frontend {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SharedFiles() {
  std::vector<std::string> files;
  const fs::path root(FCGRASP_SHARED_DATA_DIR);
  if (!fs::is_directory(root)) return files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".ply" || ext == ".pcd") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

ObjectModel Model(const PreparedObject& p) {
  ObjectModelOptions mo;
  mo.torque_reference = p.torque_reference;
  mo.torque_scale = p.torque_scale;
  return ObjectModel(p.points, p.normals, mo);
}

// Each file gives grasps that the exact checker confirms, or, for a single view that cannot be
// grasped, the one-sided verdict with its certificate (milk.pcd, and the mug of the tabletop
// scene once its table is removed).
TEST(SharedData, EveryFileGivesGraspsOrTheOneSidedVerdict) {
  const std::vector<std::string> files = SharedFiles();
  if (files.empty()) GTEST_SKIP() << "shared data set " FCGRASP_SHARED_DATA_DIR " is absent";
  const ExactClosureChecker checker;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const Surface s = LoadSurface(file);
    PipelineOptions po;
    const bool scene = file.find("table_scene") != std::string::npos;
    if (scene) {
      po.remove_plane = true;
      po.cluster = ClusterChoice::kLargest;
    }
    const PreparedObject p = PrepareObject(s, po);
    if (scene) {
      // The mug alone: about 15,000 points in a box of a mug's size.
      EXPECT_GT(p.report.object_points, 10000);
      const Eigen::Vector3d extent = p.points.rowwise().maxCoeff() - p.points.rowwise().minCoeff();
      EXPECT_LT(extent.maxCoeff(), 0.2);
      EXPECT_TRUE(p.report.single_view);
    }
    SynthesisOptions so;
    so.grasps = 3;
    so.time_limit_s = 10;
    const ObjectModel model = Model(p);
    const SynthesisResult r = PlanGrasps(model, so);
    if (r.stop_reason == StopReason::kOneSidedForces) {
      EXPECT_TRUE(p.report.single_view) << "only single views are one-sided here";
      continue;
    }
    EXPECT_EQ(r.grasps.size(), 3u) << Describe(r.stop_reason, so);
    for (const Grasp& g : r.grasps) {
      EXPECT_TRUE(checker.Check(GraspWrenches(model, g)).force_closure);
    }
  }
}

// Normals estimated from noisy samples (1 mm) of the YCB meshes point outward for >= 99% of the
// points on the objects without thin walls. The bowl, the mug and the spoon (walls of a few
// millimetres, seen from both sides) are known misses and are measured, not asserted, by
// `fcgrasp bench frontend`.
TEST(SharedData, EstimatedNormalsOfYcbObjectsPointOutward) {
  const fs::path ycb = fs::path(FCGRASP_SHARED_DATA_DIR) / "ycb";
  if (!fs::is_directory(ycb)) GTEST_SKIP() << ycb.string() << " is absent";
  for (const char* name : {"003_cracker_box", "006_mustard_bottle", "011_banana", "013_apple",
                           "021_bleach_cleanser", "035_power_drill", "048_hammer"}) {
    SCOPED_TRACE(name);
    const Surface mesh = LoadSurface((ycb / (std::string(name) + ".ply")).string());
    const SurfaceSamples samples = SampleSurface(mesh.points, mesh.triangles, 20000, 1);
    Surface cloud;
    cloud.points = samples.points;
    std::mt19937_64 gen(7);
    std::normal_distribution<double> noise(0.0, 0.001);
    for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
      for (int r = 0; r < 3; ++r) cloud.points(r, i) += noise(gen);
    }
    PipelineOptions po;
    po.target_points = 0;
    const PreparedObject p = PrepareObject(cloud, po);
    ASSERT_FALSE(p.report.single_view);
    long outward = 0;
    for (Eigen::Index k = 0; k < p.points.cols(); ++k) {
      outward += p.normals.col(k).dot(samples.normals.col(p.source_index[k])) > 0;
    }
    EXPECT_GE(static_cast<double>(outward), 0.99 * static_cast<double>(p.points.cols()));
  }
}

}  // namespace
}  // namespace fcgrasp::frontend
