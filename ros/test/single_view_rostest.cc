// planner.launch at its defaults on what one depth camera sees of a can on a table: the cloud's
// frame is the camera's (its origin the sensor), and the answer is grasps on the completed can.
#include <fcgrasp/ForceClosureGraspArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <cmath>
#include <mutex>
#include <random>
#include <vector>

#include "cloud_conversion.h"

namespace fcgrasp::ros1 {
namespace {

using Array = fcgrasp::ForceClosureGraspArray;

// A table (z = 0, 0.4 m square, a 3 mm grid) and an upright cylinder (radius 3 cm, 10 cm tall)
// seen from `sensor`, 0.5 mm of noise, in the sensor's frame (no rotation: the planner finds the
// table's up direction itself).
frontend::Surface TabletopView(const Eigen::Vector3d& sensor) {
  std::mt19937_64 gen(5);
  std::normal_distribution<double> noise(0.0, 0.0005);
  std::vector<Eigen::Vector3d> pts;
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    if (n.dot(sensor - p) <= 0) return;
    pts.push_back(p - sensor + Eigen::Vector3d(noise(gen), noise(gen), noise(gen)));
  };
  const double r = 0.03, h = 0.1;
  for (double x = -0.2; x <= 0.2; x += 0.003) {
    for (double y = -0.2; y <= 0.2; y += 0.003) {
      if (std::hypot(x, y) > r) add({x, y, 0.0}, Eigen::Vector3d::UnitZ());
    }
  }
  const int around = static_cast<int>(2 * M_PI * r / 0.0015);
  for (int k = 0; k < around; ++k) {
    const double a = 2 * M_PI * k / around;
    const Eigen::Vector3d n(std::cos(a), std::sin(a), 0.0);
    for (double z = 0.0015; z < h; z += 0.0015) add(Eigen::Vector3d(r * n.x(), r * n.y(), z), n);
  }
  for (double x = -r; x <= r; x += 0.0015) {
    for (double y = -r; y <= r; y += 0.0015) {
      if (std::hypot(x, y) < r) add({x, y, h}, Eigen::Vector3d::UnitZ());
    }
  }
  frontend::Surface s;
  s.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) s.points.col(static_cast<Eigen::Index>(i)) = pts[i];
  return s;
}

TEST(SingleView, PlannerLaunchDefaultsCompleteAViewOverATableAndGiveGrasps) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<Array> received;
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("/camera/depth/points", 1);
  ros::Subscriber sub = nh.subscribe<Array>("/planner/grasps", 10, [&](const Array::ConstPtr& a) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(*a);
  });
  const ros::WallTime ready = ros::WallTime::now() + ros::WallDuration(30);
  while ((pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0) &&
         ros::WallTime::now() < ready) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(pub.getNumSubscribers(), 0u) << "planner.launch does not subscribe its input";
  sensor_msgs::PointCloud2 cloud = CloudFromSurface(TabletopView({0.45, 0.1, 0.35}), "camera");
  cloud.header.stamp = ros::Time(100, 0);
  pub.publish(cloud);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60);
  Array answer;
  bool got = false;
  while (!got && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.02).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    if (!received.empty()) {
      answer = received.back();
      got = true;
    }
  }
  ASSERT_TRUE(got) << "no grasp array within 60 s";
  EXPECT_EQ(answer.status, Array::OK) << answer.message;
  EXPECT_FALSE(answer.grasps.empty()) << answer.message;
  EXPECT_NE(answer.completion, "none") << answer.message;
  EXPECT_GT(answer.predicted_points, 0u);
  EXPECT_EQ(answer.views, 1u);
}

}  // namespace
}  // namespace fcgrasp::ros1

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "single_view_rostest");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int code = RUN_ALL_TESTS();
  spinner.stop();
  return code;
}
