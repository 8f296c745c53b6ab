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

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <random>
#include <set>

#include "cloud_conversion.h"
#include "grasp_checks.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp::ros1 {
namespace {

using Array = fcgrasp::ForceClosureGraspArray;

// The built-in sphere as a camera would see it... all of it: a complete object 0.5 m in front.
// Without normals, a denser sphere (7,080 points): estimated at k = 100 on the paper's 762
// points, each neighbourhood spans 40 degrees of the sphere, and the normals' error bounds then
// leave no point to plan on (normal_confidence.cc), as a coarse cloud should.
sensor_msgs::PointCloud2 SphereCloud(bool with_normals) {
  const ObjectModel sphere = with_normals ? MakeSphere() : MakeSphere(0.05, 60, 118);
  frontend::Surface s;
  s.points = sphere.points();
  if (with_normals) s.normals = sphere.normals();
  sensor_msgs::PointCloud2 cloud = CloudFromSurface(s, "camera_optical");
  cloud.header.stamp = ros::Time(1234, 5678);
  return cloud;
}

// Every grasp's normal_tolerance_deg and min_mu are thresholds of the exact checker, from the
// message's own numbers: force closure with every contact's cone of coefficient mu narrowed by
// the tolerance - 0.01 deg, not with + 0.01 deg (or only by the rounding of the doubles).
::testing::AssertionResult RobustnessFiguresHold(const Array& a) {
  const ExactClosureChecker checker;
  const Eigen::Vector3d c(a.torque_reference.x, a.torque_reference.y, a.torque_reference.z);
  const FrictionCone cone(1.0, static_cast<int>(a.cone_edges));
  constexpr double kDeg = 3.14159265358979323846 / 180;
  for (size_t g = 0; g < a.grasps.size(); ++g) {
    const auto& grasp = a.grasps[g];
    auto closes = [&](double angle) {
      WrenchMatrix w(6, grasp.contacts.size() * a.cone_edges);
      Eigen::Matrix3Xd edges;
      int col = 0;
      for (const auto& contact : grasp.contacts) {
        const Eigen::Vector3d p(contact.position.x, contact.position.y, contact.position.z);
        const Eigen::Vector3d n(contact.normal.x, contact.normal.y, contact.normal.z);
        cone.Edges(n, NarrowedMu(a.mu, angle), &edges);
        for (Eigen::Index e = 0; e < edges.cols(); ++e) {
          w.col(col++) = PrimitiveWrench(p, edges.col(e), c, a.torque_scale);
        }
      }
      const ExactCheckResult r = checker.Check(w);
      return r.force_closure && r.epsilon >= 1e-15;
    };
    const double tolerance = grasp.normal_tolerance_deg * kDeg;
    if (!(tolerance > 0) ||
        std::abs(tolerance - (std::atan(a.mu) - std::atan(grasp.min_mu))) > 1e-9) {
      return ::testing::AssertionFailure()
             << "grasp " << g << ": tolerance " << grasp.normal_tolerance_deg << " deg, min_mu "
             << grasp.min_mu << " at mu " << a.mu;
    }
    if (!closes(tolerance - 0.01 * kDeg)) {
      return ::testing::AssertionFailure() << "grasp " << g << " does not close at its tolerance "
                                           << grasp.normal_tolerance_deg << " - 0.01 deg";
    }
    if (tolerance + 0.01 * kDeg < std::atan(a.mu) && closes(tolerance + 0.01 * kDeg)) {
      return ::testing::AssertionFailure() << "grasp " << g << " still closes past its tolerance "
                                           << grasp.normal_tolerance_deg << " + 0.01 deg";
    }
  }
  return ::testing::AssertionSuccess();
}

class PlannerTest : public ::testing::Test {
 protected:
  // The subscriptions go before the members their callbacks write: shutdown() waits for a
  // callback that the spinner thread is running (ASan once caught OnMarkers writing into a
  // destroyed last_markers_ as a test ended).
  ~PlannerTest() override {
    sub_.shutdown();
    markers_.shutdown();
  }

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
    // Where the time went: one time per stage, from the conversion to the grasps' epsilon,
    // adding up to no more than the whole.
    ASSERT_EQ(a.stage_names.size(), a.stage_times.size());
    ASSERT_GE(a.stage_names.size(), 4u);
    EXPECT_EQ(a.stage_names.front(), "convert");
    EXPECT_EQ(a.stage_names.end()[-2], "plan");
    EXPECT_EQ(a.stage_names.back(), "epsilon");
    const bool estimated = std::find(a.stage_names.begin(), a.stage_names.end(), "normals") !=
                           a.stage_names.end();
    EXPECT_EQ(estimated, !normals);
    double sum = 0;
    for (double t : a.stage_times) sum += t;
    EXPECT_LE(sum, a.planning_time + 1e-6);
    EXPECT_TRUE(AllForceClosure(a));
    EXPECT_TRUE(RobustnessFiguresHold(a));
    EXPECT_EQ(a.mu, 0.5);
    EXPECT_EQ(a.cone_edges, 3u);
    // File normals are exact; estimated ones on this smooth, dense sphere keep every point.
    EXPECT_EQ(a.excluded_orientation, 0u);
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

// A good cloud in one of the layouts a driver may send: little- or big-endian, with padding at the
// end of each point and row, with or without normals (then estimated).
sensor_msgs::PointCloud2 GoodCloud(int variant) {
  const bool normals = variant % 10 != 9;  // every tenth has its normals estimated
  sensor_msgs::PointCloud2 c = SphereCloud(normals);
  if (variant % 3 == 1) {
    // Big-endian: the same values with their bytes reversed.
    c.is_bigendian = true;
    for (size_t i = 0; i + 4 <= c.data.size(); i += 4) std::reverse(&c.data[i], &c.data[i] + 4);
  } else if (variant % 3 == 2) {
    // 4 bytes of padding after each point and 8 after the row.
    const uint32_t step = c.point_step + 4;
    std::vector<uint8_t> data(static_cast<size_t>(c.width) * step + 8, 0xab);
    for (uint32_t p = 0; p < c.width; ++p) {
      std::memcpy(&data[p * step], &c.data[p * c.point_step], c.point_step);
    }
    c.point_step = step;
    c.row_step = c.width * step + 8;
    c.data = data;
  }
  return c;
}

// A malformed cloud mutated from a good one: each kind is bad on its own whatever its random
// details, and `expected` is what the answer's message must say.
sensor_msgs::PointCloud2 BadCloud(std::mt19937* gen, std::string* kind, std::string* expected) {
  std::mt19937& g = *gen;
  const auto uniform = [&g](uint64_t lo, uint64_t hi) {
    return std::uniform_int_distribution<uint64_t>(lo, hi)(g);
  };
  sensor_msgs::PointCloud2 c = GoodCloud(static_cast<int>(uniform(0, 8)));
  const size_t coordinate = uniform(0, 2);  // x, y or z
  switch (uniform(0, 14)) {
    case 0:
      *kind = "empty";
      (uniform(0, 1) ? c.width : c.height) = 0;
      *expected = "the cloud is empty";
      break;
    case 1:
      *kind = "missing coordinate";
      c.fields.erase(c.fields.begin() + static_cast<long>(coordinate));
      *expected = "no field";
      break;
    case 2:
      *kind = "point_step too small";
      c.point_step = static_cast<uint32_t>(uniform(0, 11));
      *expected = "point_step";
      break;
    case 3:
      *kind = "row_step too small";
      c.row_step = static_cast<uint32_t>(uniform(0, c.width * c.point_step - 1));
      *expected = "row_step";
      break;
    case 4:
      *kind = "truncated data";
      c.data.resize(uniform(0, uint64_t{c.height} * c.row_step - 1));
      *expected = "data has";
      break;
    case 5:
      *kind = "sizes that overflow";
      c.width = 0xffffffffu - static_cast<uint32_t>(uniform(0, 16));
      c.height = static_cast<uint32_t>(uniform(1, 0xffffffffu));
      c.row_step = 0xffffffffu;
      *expected = c.width * uint64_t{c.point_step} > 0xffffffffu ? "row_step" : "data has";
      break;
    case 6: {
      *kind = "wrong datatype";
      const uint8_t types[] = {1, 2, 3, 4, 5, 6, 9, 200};
      c.fields[uniform(0, c.fields.size() - 1)].datatype = types[uniform(0, 7)];
      *expected = "datatype";
      break;
    }
    case 7:
      *kind = "count > 1";
      c.fields[uniform(0, c.fields.size() - 1)].count = static_cast<uint32_t>(uniform(2, 1000));
      *expected = "count";
      break;
    case 8:
      *kind = "duplicated field";
      c.fields.push_back(c.fields[uniform(0, c.fields.size() - 1)]);
      *expected = "appears twice";
      break;
    case 9:
      *kind = "field past point_step";
      c.fields[uniform(0, c.fields.size() - 1)].offset =
          c.point_step - static_cast<uint32_t>(uniform(0, 3));
      *expected = "is too small for field";
      break;
    case 10:
      if (c.fields.size() == 6) {
        *kind = "incomplete normals";
        c.fields.erase(c.fields.begin() + static_cast<long>(uniform(3, 5)));
        *expected = "normals need all of";
        break;
      }
      [[fallthrough]];
    case 11: {
      *kind = "all NaN";
      c = SphereCloud(uniform(0, 1) == 1);
      const float nan = std::numeric_limits<float>::quiet_NaN();
      for (size_t i = 0; i + 4 <= c.data.size(); i += 4) std::memcpy(&c.data[i], &nan, 4);
      *expected = "NaN";
      break;
    }
    case 12:
      *kind = "fewer points than fingers";
      c = SphereCloud(true);
      c.width = static_cast<uint32_t>(uniform(2, 3));  // one point would "coincide"
      c.row_step = c.width * c.point_step;
      c.data.resize(c.row_step);
      *expected = "fingers";
      break;
    case 13: {
      *kind = "coordinate beyond single precision's use";
      c = SphereCloud(true);
      const float huge = static_cast<float>(std::pow(10.0, uniform(16, 38)));
      std::memcpy(&c.data[uniform(0, c.width - 1) * c.point_step + 4 * coordinate], &huge, 4);
      *expected = "more than the 1e+15";
      break;
    }
    default: {
      *kind = "zero normals";
      c = SphereCloud(true);
      const float zero = 0.0f;
      for (uint32_t p = 0; p < c.width; ++p) {
        for (int k = 3; k < 6; ++k) std::memcpy(&c.data[p * c.point_step + 4 * k], &zero, 4);
      }
      *expected = "no points with a valid normal";
    }
  }
  return c;
}

// A stream of malformed clouds interleaved with good ones: every bad cloud gets BAD_INPUT with
// a one-line message saying what is wrong, every good one its force-closure grasps, and the
// nodelet is alive and serving at the end. Each cloud is stamped, so an answer is matched to the
// cloud it answers (a stale answer would show).
TEST_F(PlannerTest, SurvivesAStreamOfBadCloudsAndServesEveryGoodOne) {
  std::mt19937 gen(20240701);
  int good = 0, bad = 0;
  std::set<std::string> kinds;
  for (int i = 1; i <= 300; ++i) {
    const bool send_good = i % 4 == 0;  // bad clouds come in runs of three
    std::string kind = "good", expected;
    sensor_msgs::PointCloud2 cloud =
        send_good ? GoodCloud(i / 4) : BadCloud(&gen, &kind, &expected);
    SCOPED_TRACE("message " + std::to_string(i) + ": " + kind);
    cloud.header.stamp = ros::Time(i, 0);
    const Array a = Send(cloud);
    ASSERT_EQ(a.header.stamp, ros::Time(i, 0)) << "not the answer to this cloud: " << a.message;
    if (send_good) {
      ++good;
      ASSERT_EQ(a.status, Array::OK) << a.message;
      ASSERT_EQ(a.grasps.size(), 5u);
      ASSERT_TRUE(AllForceClosure(a));
    } else {
      ++bad;
      kinds.insert(kind);
      ASSERT_EQ(a.status, Array::BAD_INPUT) << a.message;
      ASSERT_TRUE(a.grasps.empty());
      ASSERT_NE(a.message.find(expected), std::string::npos) << a.message;
      ASSERT_EQ(a.message.find('\n'), std::string::npos) << a.message;
    }
  }
  EXPECT_EQ(good, 75);
  EXPECT_EQ(bad, 225);
  EXPECT_EQ(kinds.size(), 15u);  // every kind of malformation came
  // Alive: the service answers too, a bad request with BAD_INPUT and a good one with grasps.
  ASSERT_TRUE(ros::service::waitForService("/planner/plan", ros::Duration(20)));
  fcgrasp::PlanForceClosureGrasps srv;
  std::string kind, expected;
  srv.request.cloud = BadCloud(&gen, &kind, &expected);
  srv.request.seed = -1;
  ASSERT_TRUE(ros::service::call("/planner/plan", srv));
  EXPECT_EQ(srv.response.result.status, Array::BAD_INPUT) << kind;
  srv.request.cloud = GoodCloud(0);
  ASSERT_TRUE(ros::service::call("/planner/plan", srv));
  EXPECT_EQ(srv.response.result.status, Array::OK) << srv.response.result.message;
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
  // The instrumented build's time limit, as the .test files give the other planners theirs.
  if (const char* limit = std::getenv("FCGRASP_ROSTEST_TIME_LIMIT")) {
    nh.setParam("/cone_planner/time_limit", std::atof(limit));
  }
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
