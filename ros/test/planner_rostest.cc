// End-to-end tests of the planner nodelet, run by rostest (planner.test starts a nodelet manager
// with fcgrasp/GraspPlannerNodelet as /planner): clouds in, grasp arrays out.
#include <dynamic_reconfigure/Reconfigure.h>
#include <fcgrasp/ForceClosureGraspArray.h>
#include <fcgrasp/PlanForceClosureGrasps.h>
#include <gtest/gtest.h>
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <limits>
#include <mutex>

#include "cloud_conversion.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp::ros1 {
namespace {

using Array = fcgrasp::ForceClosureGraspArray;

// The built-in sphere as a camera would see it... all of it: a complete object 0.5 m in front.
sensor_msgs::PointCloud2 SphereCloud(bool with_normals) {
  const ObjectModel sphere = MakeSphere();
  frontend::Surface s;
  s.points = sphere.points();
  if (with_normals) s.normals = sphere.normals();
  sensor_msgs::PointCloud2 cloud = CloudFromSurface(s, "camera_optical");
  cloud.header.stamp = ros::Time(1234, 5678);
  return cloud;
}

// Every grasp of the array is force closure by the exact checker, from the message's own numbers.
::testing::AssertionResult AllForceClosure(const Array& a) {
  const ExactClosureChecker checker;
  const Eigen::Vector3d c(a.torque_reference.x, a.torque_reference.y, a.torque_reference.z);
  for (size_t g = 0; g < a.grasps.size(); ++g) {
    int columns = 0;
    for (const auto& contact : a.grasps[g].contacts) columns += contact.force_edges.size();
    WrenchMatrix w(6, columns);
    int col = 0;
    for (const auto& contact : a.grasps[g].contacts) {
      const Eigen::Vector3d p(contact.position.x, contact.position.y, contact.position.z);
      for (const auto& f : contact.force_edges) {
        w.col(col++) = PrimitiveWrench(p, Eigen::Vector3d(f.x, f.y, f.z), c, a.torque_scale);
      }
    }
    const ExactCheckResult r = checker.Check(w);
    if (!r.force_closure) return ::testing::AssertionFailure() << "grasp " << g << " is not";
    if (std::isfinite(a.grasps[g].epsilon) && std::abs(r.epsilon - a.grasps[g].epsilon) > 1e-9) {
      return ::testing::AssertionFailure() << "grasp " << g << " epsilon " << a.grasps[g].epsilon
                                           << " but the checker says " << r.epsilon;
    }
  }
  return ::testing::AssertionSuccess();
}

class PlannerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/planner/input", 1);
    sub_ = nh_.subscribe("/planner/grasps", 10, &PlannerTest::OnGrasps, this);
    markers_ = nh_.subscribe("/planner/markers", 10, &PlannerTest::OnMarkers, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20);
    while ((pub_.getNumSubscribers() == 0 || sub_.getNumPublishers() == 0 ||
            markers_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(pub_.getNumSubscribers(), 0u) << "the planner does not subscribe /planner/input";
  }

  // Publishes a cloud and waits for the planner's answer to it.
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

  void OnGrasps(const Array& a) {
    std::lock_guard<std::mutex> lock(mutex_);
    received_.push_back(a);
  }
  void OnMarkers(const visualization_msgs::MarkerArray& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_markers_ = m;
  }

  ros::NodeHandle nh_;
  ros::Publisher pub_;
  ros::Subscriber sub_, markers_;
  std::mutex mutex_;
  std::vector<Array> received_;
  visualization_msgs::MarkerArray last_markers_;
};

TEST_F(PlannerTest, CloudInGraspsOutAllForceClosure) {
  for (bool normals : {true, false}) {
    SCOPED_TRACE(normals ? "with normals" : "normals estimated");
    const Array a = Send(SphereCloud(normals));
    EXPECT_EQ(a.status, Array::OK) << a.message;
    EXPECT_EQ(a.grasps.size(), 5u);
    EXPECT_EQ(a.header.frame_id, "camera_optical");
    EXPECT_EQ(a.header.stamp, ros::Time(1234, 5678));
    EXPECT_GT(a.planning_time, 0.0);
    EXPECT_TRUE(AllForceClosure(a));
    for (const auto& g : a.grasps) {
      EXPECT_EQ(g.contacts.size(), 4u);
      EXPECT_EQ(g.test, "basis");
      EXPECT_GT(g.epsilon, 0.0);
    }
  }
  // The markers follow each grasp array; wait for those of the last cloud.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (last_markers_.markers.size() == 16u || ros::WallTime::now() > deadline) break;
    }
    ros::WallDuration(0.01).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  // DELETEALL, then contacts, edges and a text per grasp.
  ASSERT_EQ(last_markers_.markers.size(), 1u + 3u * 5u);
  EXPECT_EQ(last_markers_.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(last_markers_.markers[1].header.frame_id, "camera_optical");
  EXPECT_EQ(last_markers_.markers[1].points.size(), 4u);
}

TEST_F(PlannerTest, BadCloudsGiveAClearStatusAndTheNextGoodOneIsServed) {
  struct Case {
    std::string name, message;
    sensor_msgs::PointCloud2 cloud;
  };
  std::vector<Case> cases;
  sensor_msgs::PointCloud2 c = SphereCloud(true);
  c.width = 0;
  c.data.clear();
  c.row_step = 0;
  cases.push_back({"empty", "empty", c});
  c = SphereCloud(false);
  for (size_t i = 0; i + 4 <= c.data.size(); i += 4) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&c.data[i], &nan, 4);
  }
  cases.push_back({"all NaN", "NaN", c});
  c = SphereCloud(true);
  c.fields.erase(c.fields.begin() + 1);  // y
  cases.push_back({"no y", "'y'", c});
  c = SphereCloud(true);
  c.point_step = 8;
  cases.push_back({"point_step", "point_step", c});
  c = SphereCloud(true);
  c.row_step = 10;
  cases.push_back({"row_step", "row_step", c});
  c = SphereCloud(true);
  c.data.resize(c.data.size() / 2);
  cases.push_back({"short data", "data has", c});
  c = SphereCloud(true);
  c.width = 3;
  c.row_step = 3 * c.point_step;
  c.data.resize(c.row_step);
  cases.push_back({"3 points", "fingers", c});
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    const Array bad = Send(k.cloud);
    EXPECT_EQ(bad.status, Array::BAD_INPUT) << bad.message;
    EXPECT_NE(bad.message.find(k.message), std::string::npos) << bad.message;
    EXPECT_TRUE(bad.grasps.empty());
    const Array good = Send(SphereCloud(true));
    EXPECT_EQ(good.status, Array::OK) << good.message;
  }
}

// dynamic_reconfigure changes the run-time settings of the running nodelet.
TEST_F(PlannerTest, ReconfigureChangesTheNumberOfGrasps) {
  auto set_grasps = [](int n) {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::IntParameter p;
    p.name = "grasps";
    p.value = n;
    srv.request.config.ints.push_back(p);
    EXPECT_TRUE(ros::service::call("/planner/set_parameters", srv));
  };
  ASSERT_TRUE(ros::service::waitForService("/planner/set_parameters", ros::Duration(20)));
  set_grasps(2);
  const Array two = Send(SphereCloud(true));
  EXPECT_EQ(two.status, Array::OK) << two.message;
  EXPECT_EQ(two.grasps.size(), 2u);
  set_grasps(5);
  EXPECT_EQ(Send(SphereCloud(true)).grasps.size(), 5u);
}

TEST(PlannerService, SameSeedSameGrasps) {
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService("/planner/plan", ros::Duration(20)));
  auto call = [&](long seed) {
    fcgrasp::PlanForceClosureGrasps srv;
    srv.request.cloud = SphereCloud(true);
    srv.request.seed = seed;
    srv.request.grasps = 4;
    EXPECT_TRUE(ros::service::call("/planner/plan", srv));
    EXPECT_EQ(srv.response.result.status, Array::OK) << srv.response.result.message;
    EXPECT_TRUE(AllForceClosure(srv.response.result));
    std::vector<std::vector<int>> sets;
    for (const auto& g : srv.response.result.grasps) {
      std::vector<int> s;
      for (const auto& contact : g.contacts) s.push_back(contact.index);
      sets.push_back(s);
    }
    EXPECT_EQ(sets.size(), 4u);
    return sets;
  };
  EXPECT_EQ(call(7), call(7));
  EXPECT_NE(call(7), call(8));
}

// A bad parameter fails loading, with the reason in the log.
TEST(PlannerParameters, BadValueFailsLoading) {
  ros::NodeHandle nh;
  nh.setParam("/bad_planner/mu", -1.0);
  nodelet::Loader loader(false);
  nodelet::M_string remappings;
  nodelet::V_string args;
  bool loaded = true;
  try {
    loaded = loader.load("/bad_planner", "fcgrasp/GraspPlannerNodelet", remappings, args);
  } catch (const std::exception& e) {
    loaded = false;
    EXPECT_NE(std::string(e.what()).find("~mu must be in (0, 1000], got -1"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(loaded);
}

// ~test and ~deepest choose the planner's test: a nodelet loaded with the complete whole-cone test
// names it in every grasp, and its grasps are force closure; an unknown test fails loading.
TEST(PlannerParameters, ConeFullTestIsUsedAndNamed) {
  ros::NodeHandle nh;
  nh.setParam("/cone_planner/test", "cone-full");
  nh.setParam("/cone_planner/deepest", true);
  nh.setParam("/cone_planner/grasps", 3);
  nodelet::Loader loader(false);
  nodelet::M_string remappings;
  nodelet::V_string args;
  ASSERT_TRUE(loader.load("/cone_planner", "fcgrasp/GraspPlannerNodelet", remappings, args));
  std::mutex mutex;
  std::vector<Array> received;
  ros::Subscriber sub = nh.subscribe<Array>("/cone_planner/grasps", 1, [&](const auto& a) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(*a);
  });
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("/cone_planner/input", 1);
  ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20);
  while ((pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0) &&
         ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
  }
  pub.publish(SphereCloud(true));
  deadline = ros::WallTime::now() + ros::WallDuration(30);
  Array a;
  bool got = false;
  while (!got && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.01).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    if (!received.empty()) {
      a = received.back();
      got = true;
    }
  }
  ASSERT_TRUE(got) << "no grasp array from /cone_planner within 30 s";
  EXPECT_EQ(a.status, Array::OK) << a.message;
  ASSERT_EQ(a.grasps.size(), 3u);
  for (const auto& g : a.grasps) EXPECT_EQ(g.test, "cone-full");
  EXPECT_TRUE(AllForceClosure(a));
  loader.unload("/cone_planner");

  nh.setParam("/bad_test_planner/test", "hull");
  bool loaded = true;
  try {
    loaded = loader.load("/bad_test_planner", "fcgrasp/GraspPlannerNodelet", remappings, args);
  } catch (const std::exception& e) {
    loaded = false;
    EXPECT_NE(std::string(e.what()).find(
                  "~test must be one of basis, cone, cone-full, classic, got 'hull'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(loaded);
}

}  // namespace
}  // namespace fcgrasp::ros1

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "planner_rostest");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int code = RUN_ALL_TESTS();
  spinner.stop();
  return code;
}
