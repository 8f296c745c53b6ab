// planner.launch at its defaults on what one depth camera sees of a can on a table: the cloud's
// frame is the camera's (its origin the sensor), and the answer is grasps on the completed can.
#include <fcgrasp/ForceClosureGraspArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <mutex>
#include <vector>

#include "cloud_conversion.h"
#include "test_utilities/tabletop_view.h"

namespace fcgrasp::ros1 {
namespace {

using Array = fcgrasp::ForceClosureGraspArray;

// The view of a can (radius 3 cm, 10 cm tall) on a table, in the sensor's frame (no rotation:
// the planner finds the table's up direction itself).
frontend::Surface CameraView(const Eigen::Vector3d& sensor) {
  const std::vector<Eigen::Vector3d> pts = fcgrasp::test::TabletopView(0.03, 0.1, sensor);
  frontend::Surface s;
  s.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) s.points.col(static_cast<Eigen::Index>(i)) = pts[i] - sensor;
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
  sensor_msgs::PointCloud2 cloud = CloudFromSurface(CameraView({0.45, 0.1, 0.35}), "camera");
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
