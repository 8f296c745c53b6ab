// FitModel (pcl_frontend/src/ransac_fit.h) runs PCL's sample consensus models as
// pcl::SACSegmentation does, without linking libpcl_segmentation into the front end: the same
// coefficients and inliers, bit for bit, on the four models the front end fits.
#include "ransac_fit.h"

#include <gtest/gtest.h>
#include <pcl/sample_consensus/sac_model_cylinder.h>
#include <pcl/sample_consensus/sac_model_parallel_plane.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/sample_consensus/sac_model_sphere.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <random>

namespace fcgrasp::frontend::internal {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;

// Points on a surface with 1 mm of noise, and a quarter as many strays in the unit cube.
template <typename Surface>
void Sample(Surface surface, int count, Cloud* cloud, Normals* normals) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::normal_distribution<float> noise(0.f, 0.001f);
  for (int k = 0; k < count; ++k) {
    Eigen::Vector3f p, n;
    surface(u(gen), u(gen), &p, &n);
    p += n * noise(gen);
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    normals->push_back(pcl::Normal(n.x(), n.y(), n.z()));
  }
  for (int k = 0; k < count / 4; ++k) {
    cloud->push_back(pcl::PointXYZ(u(gen) - 0.5f, u(gen) - 0.5f, u(gen)));
    const Eigen::Vector3f n = Eigen::Vector3f(u(gen) - 0.5f, u(gen) - 0.5f, u(gen)).normalized();
    normals->push_back(pcl::Normal(n.x(), n.y(), n.z()));
  }
}

// Runs `seg` (its model's own settings already made) with the settings the front end gives every
// fit, and expects FitModel on `model` with the same threshold and iterations to give its answer.
template <typename Segmentation>
void ExpectAsSegmentation(Segmentation* seg, int model_type, const Cloud::Ptr& cloud,
                          double threshold, int iterations,
                          const pcl::SampleConsensusModel<pcl::PointXYZ>::Ptr& model) {
  seg->setOptimizeCoefficients(true);
  seg->setModelType(model_type);
  seg->setMethodType(pcl::SAC_RANSAC);
  seg->setDistanceThreshold(threshold);
  seg->setMaxIterations(iterations);
  seg->setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients c;
  seg->segment(inliers, c);
  const std::optional<RansacFit> fit = FitModel(model, threshold, iterations);
  ASSERT_TRUE(fit.has_value());
  ASSERT_FALSE(c.values.empty());
  ASSERT_EQ(fit->coefficients.size(), static_cast<Eigen::Index>(c.values.size()));
  for (size_t i = 0; i < c.values.size(); ++i) EXPECT_EQ(fit->coefficients(i), c.values[i]) << i;
  EXPECT_EQ(fit->inliers, std::vector<int>(inliers.indices.begin(), inliers.indices.end()));
  EXPECT_GT(fit->inliers.size(), 100u);
}

TEST(RansacFitTest, PlaneAsSacSegmentation) {
  Cloud::Ptr cloud = pcl::make_shared<Cloud>();
  Normals normals;
  Sample([](float a, float b, Eigen::Vector3f* p, Eigen::Vector3f* n) {
    *p = Eigen::Vector3f(a - 0.5f, b - 0.5f, 0.1f * a);
    *n = Eigen::Vector3f(-0.1f, 0.f, 1.f).normalized();
  }, 2000, cloud.get(), &normals);
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  ExpectAsSegmentation(&seg, pcl::SACMODEL_PLANE, cloud, 0.004, 500,
                       pcl::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(cloud));
}

TEST(RansacFitTest, ParallelPlaneAsSacSegmentation) {
  Cloud::Ptr cloud = pcl::make_shared<Cloud>();
  Normals normals;
  Sample([](float a, float b, Eigen::Vector3f* p, Eigen::Vector3f* n) {
    *p = Eigen::Vector3f(0.2f + 0.05f * a, a - 0.5f, b);  // nearly vertical: parallel to z
    *n = Eigen::Vector3f(1.f, -0.05f, 0.f).normalized();
  }, 2000, cloud.get(), &normals);
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setAxis(up);
  seg.setEpsAngle(0.26);
  auto model = pcl::make_shared<pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ>>(cloud);
  model->setAxis(up);
  model->setEpsAngle(0.26);
  ExpectAsSegmentation(&seg, pcl::SACMODEL_PARALLEL_PLANE, cloud, 0.003, 300, model);
}

TEST(RansacFitTest, SphereAsSacSegmentation) {
  Cloud::Ptr cloud = pcl::make_shared<Cloud>();
  Normals normals;
  Sample([](float a, float b, Eigen::Vector3f* p, Eigen::Vector3f* n) {
    const float theta = 3.14159f * a, phi = 3.14159f * b;  // the half the camera sees
    *n = Eigen::Vector3f(std::cos(theta) * std::sin(phi), std::sin(theta) * std::sin(phi),
                         std::cos(phi));
    *p = Eigen::Vector3f(0.1f, 0.f, 0.3f) + 0.04f * *n;
  }, 2000, cloud.get(), &normals);
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setRadiusLimits(0.004, 0.2);
  auto model = pcl::make_shared<pcl::SampleConsensusModelSphere<pcl::PointXYZ>>(cloud);
  model->setRadiusLimits(0.004, 0.2);
  ExpectAsSegmentation(&seg, pcl::SACMODEL_SPHERE, cloud, 0.003, 400, model);
}

TEST(RansacFitTest, CylinderFromNormalsAsSacSegmentation) {
  Cloud::Ptr cloud = pcl::make_shared<Cloud>();
  Normals::Ptr normals = pcl::make_shared<Normals>();
  Sample([](float a, float b, Eigen::Vector3f* p, Eigen::Vector3f* n) {
    const float theta = 3.14159f * a;
    *n = Eigen::Vector3f(std::cos(theta), std::sin(theta), 0.f);
    *p = Eigen::Vector3f(0.f, 0.1f, 0.2f * b) + 0.035f * *n;
  }, 2000, cloud.get(), normals.get());
  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
  seg.setNormalDistanceWeight(0.1);
  seg.setRadiusLimits(0.004, 0.3);
  seg.setInputNormals(normals);
  auto model =
      pcl::make_shared<pcl::SampleConsensusModelCylinder<pcl::PointXYZ, pcl::Normal>>(cloud);
  model->setInputNormals(normals);
  model->setNormalDistanceWeight(0.1);
  model->setRadiusLimits(0.004, 0.3);
  ExpectAsSegmentation(&seg, pcl::SACMODEL_CYLINDER, cloud, 0.003, 400, model);
}

TEST(RansacFitTest, NothingOnAnEmptyOrTooSmallCloud) {
  Cloud::Ptr empty = pcl::make_shared<Cloud>();
  EXPECT_FALSE(FitModel(pcl::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(empty),
                        0.004, 100)
                   .has_value());
  Cloud::Ptr two = pcl::make_shared<Cloud>();
  two->push_back(pcl::PointXYZ(0, 0, 0));
  two->push_back(pcl::PointXYZ(1, 0, 0));
  EXPECT_FALSE(FitModel(pcl::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(two),
                        0.004, 100)
                   .has_value());
}

}  // namespace
}  // namespace fcgrasp::frontend::internal
