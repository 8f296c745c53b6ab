// The nodelet's views merged through tf2 (views.test): clouds in camera frames, grasps in the
// fixed frame, with a static transform, with a camera that moves between two views, and with a
// transform that never comes.
#include <fcgrasp/ForceClosureGraspArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <Eigen/Geometry>
#include <mutex>
#include <string>
#include <vector>

#include "cloud_conversion.h"
#include "fcgrasp/builtin_objects.h"
#include "grasp_checks.h"

namespace fcgrasp::ros1 {
namespace {

using Array = fcgrasp::ForceClosureGraspArray;

// The built-in sphere (the paper's 762 points) moved to a radius of 5 cm at `kCentre` in the
// world frame.
const Eigen::Vector3d kCentre(0.4, -0.2, 0.75);
constexpr double kRadius = 0.05;

geometry_msgs::TransformStamped Transform(const std::string& child, const Eigen::Isometry3d& pose,
                                          ros::Time stamp) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = "world";
  t.header.stamp = stamp;
  t.child_frame_id = child;
  t.transform.translation.x = pose.translation().x();
  t.transform.translation.y = pose.translation().y();
  t.transform.translation.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.linear());
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  return t;
}

// A camera at `eye` looking at the sphere, its optical frame rotated about the viewing axis by
// `roll` so that no axis of the camera is a world axis.
Eigen::Isometry3d CameraAt(const Eigen::Vector3d& eye, double roll) {
  const Eigen::Vector3d z = (kCentre - eye).normalized();
  const Eigen::Vector3d x = z.unitOrthogonal();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = eye;
  return pose;
}

// The sphere's points (with normals) in the cap of half-angle 60 degrees that faces a camera at
// `camera`, or all of them, expressed in the camera's frame. A 60 degree cap alone has every
// Coulomb cone of mu 0.5 (26.6 degrees) in one open half-space: no grasp exists on it.
sensor_msgs::PointCloud2 SphereSeenFrom(const Eigen::Isometry3d& camera, const std::string& frame,
                                        bool cap_only, ros::Time stamp) {
  const Eigen::Vector3d towards = (camera.translation() - kCentre).normalized();
  const ObjectModel sphere = MakeSphere();
  std::vector<int> kept;
  for (int i = 0; i < sphere.size(); ++i) {
    if (!cap_only || sphere.normals().col(i).dot(towards) > 0.5) kept.push_back(i);
  }
  frontend::Surface s;
  s.points.resize(3, static_cast<Eigen::Index>(kept.size()));
  s.normals.resize(3, static_cast<Eigen::Index>(kept.size()));
  const Eigen::Isometry3d to_camera = camera.inverse();
  for (size_t k = 0; k < kept.size(); ++k) {
    const Eigen::Vector3d p = kCentre + kRadius * sphere.points().col(kept[k]).normalized();
    s.points.col(static_cast<Eigen::Index>(k)) = to_camera * p;
    s.normals.col(static_cast<Eigen::Index>(k)) = to_camera.linear() * sphere.normals().col(kept[k]);
  }
  sensor_msgs::PointCloud2 cloud = CloudFromSurface(s, frame);
  cloud.header.stamp = stamp;
  return cloud;
}

// Every contact lies on the sphere in the world frame and its normal points out of it there.
::testing::AssertionResult OnTheWorldSphere(const Array& a) {
  for (const auto& g : a.grasps) {
    for (const auto& c : g.contacts) {
      const Eigen::Vector3d p(c.position.x, c.position.y, c.position.z);
      const Eigen::Vector3d n(c.normal.x, c.normal.y, c.normal.z);
      if (std::abs((p - kCentre).norm() - kRadius) > 1e-5 ||
          (p - kCentre).normalized().dot(n) < 0.999) {
        return ::testing::AssertionFailure()
               << "contact at (" << p.transpose() << ") with normal (" << n.transpose()
               << ") is not on the sphere of radius " << kRadius << " at (" << kCentre.transpose()
               << ") in the world frame";
      }
      if (!c.observed) return ::testing::AssertionFailure() << "a seen point flagged predicted";
    }
  }
  return ::testing::AssertionSuccess();
}

// One planner's input and output.
class Planner {
 public:
  Planner(ros::NodeHandle& nh, const std::string& name) {
    pub_ = nh.advertise<sensor_msgs::PointCloud2>("/" + name + "/input", 1);
    sub_ = nh.subscribe("/" + name + "/grasps", 10, &Planner::OnGrasps, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20);
    while ((pub_.getNumSubscribers() == 0 || sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
  }
  ~Planner() { sub_.shutdown(); }
  bool Connected() const { return pub_.getNumSubscribers() > 0 && sub_.getNumPublishers() > 0; }

  // Publishes a cloud and waits for the answer to it.
  Array Send(const sensor_msgs::PointCloud2& cloud) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      received_.clear();
    }
    pub_.publish(cloud);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30);
    while (ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!received_.empty()) return received_.back();
      }
      ros::WallDuration(0.01).sleep();
    }
    ADD_FAILURE() << "no grasp array within 30 s";
    return Array();
  }

 private:
  void OnGrasps(const Array& a) {
    std::lock_guard<std::mutex> lock(mutex_);
    received_.push_back(a);
  }
  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::vector<Array> received_;
};

TEST(Views, StaticTransformPutsTheGraspsInTheFixedFrame) {
  ros::NodeHandle nh;
  tf2_ros::StaticTransformBroadcaster statics;
  const Eigen::Isometry3d camera = CameraAt(kCentre + Eigen::Vector3d(0.3, 0.4, 0.2), 0.7);
  statics.sendTransform(Transform("static_camera", camera, ros::Time(0)));
  Planner planner(nh, "static_planner");
  ASSERT_TRUE(planner.Connected());
  // A complete object (all of the sphere) seen in the camera's frame.
  const Array a = planner.Send(SphereSeenFrom(camera, "static_camera", false, ros::Time::now()));
  ASSERT_EQ(a.status, Array::OK) << a.message;
  EXPECT_EQ(a.header.frame_id, "world");
  EXPECT_EQ(a.views, 1u);
  EXPECT_EQ(a.grasps.size(), 3u);
  EXPECT_TRUE(OnTheWorldSphere(a));
  EXPECT_TRUE(AllForceClosure(a));
}

TEST(Views, TwoViewsOfAMovingCameraMergeIntoTheWholeObject) {
  ros::NodeHandle nh;
  tf2_ros::TransformBroadcaster broadcaster;
  Planner planner(nh, "moving_planner");
  ASSERT_TRUE(planner.Connected());
  // The camera moves half-way round the sphere between its two views.
  const ros::Time t1 = ros::Time::now();
  const ros::Time t2 = t1 + ros::Duration(1.0);
  const Eigen::Isometry3d a = CameraAt(kCentre + Eigen::Vector3d(0.5, 0.05, 0.1), 0.3);
  const Eigen::Isometry3d b = CameraAt(kCentre + Eigen::Vector3d(-0.5, -0.05, -0.1), 2.1);
  for (int repeat = 0; repeat < 5; ++repeat) {
    broadcaster.sendTransform(Transform("moving_camera", a, t1));
    broadcaster.sendTransform(Transform("moving_camera", b, t2));
    ros::WallDuration(0.05).sleep();
  }
  // The first view alone is a cap: every cone in one half-space.
  const Array first = planner.Send(SphereSeenFrom(a, "moving_camera", true, t1));
  EXPECT_EQ(first.status, Array::NO_GRASP_EXISTS) << first.message;
  EXPECT_EQ(first.views, 1u);
  // With the second, looked up at its own stamp, the two opposite caps hold the sphere; had the
  // first pose been used for both, they would coincide and still face one way.
  const Array both = planner.Send(SphereSeenFrom(b, "moving_camera", true, t2));
  ASSERT_EQ(both.status, Array::OK) << both.message;
  EXPECT_EQ(both.views, 2u);
  EXPECT_EQ(both.header.frame_id, "world");
  EXPECT_EQ(both.grasps.size(), 3u);
  EXPECT_TRUE(OnTheWorldSphere(both));
  EXPECT_TRUE(AllForceClosure(both));
}

TEST(Views, AMissingTransformIsBadInputNamingBothFrames) {
  ros::NodeHandle nh;
  Planner planner(nh, "static_planner");
  ASSERT_TRUE(planner.Connected());
  const Eigen::Isometry3d camera = CameraAt(kCentre + Eigen::Vector3d(0.3, 0.4, 0.2), 0.7);
  const ros::WallTime start = ros::WallTime::now();
  const Array a = planner.Send(SphereSeenFrom(camera, "nowhere_camera", false, ros::Time::now()));
  EXPECT_EQ(a.status, Array::BAD_INPUT);
  EXPECT_NE(a.message.find("'nowhere_camera'"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("'world'"), std::string::npos) << a.message;
  EXPECT_TRUE(a.grasps.empty());
  // It waited for ~tf_timeout (0.5 s), not for ever.
  EXPECT_LT((ros::WallTime::now() - start).toSec(), 10.0);
  // And the planner still serves the next good cloud.
  tf2_ros::StaticTransformBroadcaster statics;
  statics.sendTransform(Transform("static_camera", camera, ros::Time(0)));
  const Array next = planner.Send(SphereSeenFrom(camera, "static_camera", false, ros::Time::now()));
  EXPECT_EQ(next.status, Array::OK) << next.message;
}

}  // namespace
}  // namespace fcgrasp::ros1

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "views_rostest");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int code = RUN_ALL_TESTS();
  spinner.stop();
  return code;
}
