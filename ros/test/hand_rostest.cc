// The planner nodelet for a hand (hand.test): the reference hand's URDF as ~hand_description (a
// string) and as ~hand_description_file (planner.launch); every answer's palm pose and joints are
// checked here by the hand's own forward kinematics, independently of the nodelet's placement.
#include <fcgrasp/ForceClosureGraspArray.h>
#include <fcgrasp/PlanForceClosureGrasps.h>
#include <gtest/gtest.h>
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cloud_conversion.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/hand/pre_grasp.h"
#include "grasp_checks.h"
#include "grasp_planning.h"

namespace fcgrasp::ros1 {
namespace {

using Array = fcgrasp::ForceClosureGraspArray;

std::string UrdfPath() {
  std::string path;
  ros::NodeHandle().getParam("/hand_urdf_path", path);
  return path;
}

// The built-in box (10 x 6 x 4 cm) with its normals, as a complete object in the camera's frame.
sensor_msgs::PointCloud2 BoxCloud() {
  const ObjectModel box = MakeBox();
  frontend::Surface s;
  s.points = box.points();
  s.normals = box.normals();
  return CloudFromSurface(s, "camera_optical");
}

Array Plan(const std::string& planner, int grasps) {
  fcgrasp::PlanForceClosureGrasps srv;
  srv.request.cloud = BoxCloud();
  srv.request.grasps = grasps;
  srv.request.seed = -1;
  EXPECT_TRUE(ros::service::waitForService(planner + "/plan", ros::Duration(30)));
  EXPECT_TRUE(ros::service::call(planner + "/plan", srv));
  return srv.response.result;
}

Eigen::Vector3d V(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }
Eigen::Vector3d V(const geometry_msgs::Vector3& p) { return {p.x, p.y, p.z}; }

// Per finger, its joints in `state`, which must name every joint of the hand in its order.
std::vector<Eigen::VectorXd> FingerJoints(const hand::HandModel& h,
                                          const sensor_msgs::JointState& state) {
  std::vector<Eigen::VectorXd> q;
  size_t k = 0;
  for (const hand::Finger& f : h.fingers()) {
    q.emplace_back(static_cast<Eigen::Index>(f.joints.size()));
    for (size_t j = 0; j < f.joints.size(); ++j, ++k) {
      EXPECT_LT(k, state.name.size());
      if (k >= state.name.size() || k >= state.position.size()) return q;
      EXPECT_EQ(state.name[k], f.joints[j]);
      q.back()(static_cast<Eigen::Index>(j)) = state.position[k];
    }
  }
  EXPECT_EQ(k, state.name.size());
  return q;
}

// Every grasp has the hand: its tips (forward kinematics of the message's joints at its palm
// pose) at their contacts' p + r n within 1 mm, and at p + (r + 2 cm) n in the pre-grasp, each
// contact touched by one finger, every joint within its limits.
void ExpectHandReachesEveryGrasp(const Array& a, const hand::HandModel& h) {
  for (size_t g = 0; g < a.grasps.size(); ++g) {
    SCOPED_TRACE("grasp " + std::to_string(g));
    const fcgrasp::ForceClosureGrasp& grasp = a.grasps[g];
    ASSERT_TRUE(grasp.has_hand);
    EXPECT_EQ(grasp.hand_root_link, h.root_link());
    ASSERT_EQ(grasp.hand_tips.size(), h.fingers().size());
    ASSERT_EQ(grasp.finger_contacts.size(), h.fingers().size());
    ASSERT_EQ(grasp.tip_errors.size(), h.fingers().size());
    std::vector<int> touched(grasp.finger_contacts.begin(), grasp.finger_contacts.end());
    std::sort(touched.begin(), touched.end());
    for (size_t c = 0; c < touched.size(); ++c) EXPECT_EQ(touched[c], static_cast<int>(c));
    const geometry_msgs::Pose& pp = grasp.palm_pose;
    const Eigen::Quaterniond rotation(pp.orientation.w, pp.orientation.x, pp.orientation.y,
                                      pp.orientation.z);
    ASSERT_NEAR(rotation.norm(), 1.0, 1e-9);
    Eigen::Isometry3d palm;
    tf2::fromMsg(pp, palm);
    const std::vector<Eigen::VectorXd> q = FingerJoints(h, grasp.hand_state);
    const std::vector<Eigen::VectorXd> pre = FingerJoints(h, grasp.pre_grasp_state);
    double margin = 1e9;
    for (size_t f = 0; f < h.fingers().size(); ++f) {
      const hand::Finger& finger = h.fingers()[f];
      EXPECT_EQ(grasp.hand_tips[f], finger.tip_link);
      ASSERT_EQ(q[f].size(), finger.lower.size());
      for (Eigen::Index k = 0; k < q[f].size(); ++k) {
        EXPECT_GE(q[f](k), finger.lower(k));
        EXPECT_LE(q[f](k), finger.upper(k));
        EXPECT_GE(pre[f](k), finger.lower(k));
        EXPECT_LE(pre[f](k), finger.upper(k));
        margin = std::min({margin, q[f](k) - finger.lower(k), finger.upper(k) - q[f](k)});
      }
      const fcgrasp::GraspContact& c = grasp.contacts.at(grasp.finger_contacts[f]);
      const Eigen::Vector3d p = V(c.position), n = V(c.normal);
      const double tip = (palm * h.TipCentre(static_cast<int>(f), q[f]) - (p + finger.tip_radius * n)).norm();
      EXPECT_LE(tip, 1e-3) << finger.tip_link;
      EXPECT_NEAR(grasp.tip_errors[f], tip, 1e-9);
      const Eigen::Vector3d back = p + (finger.tip_radius + hand::kPreGraspStandoff) * n;
      EXPECT_LE((palm * h.TipCentre(static_cast<int>(f), pre[f]) - back).norm(), 1e-3)
          << finger.tip_link << " at the pre-grasp";
    }
    EXPECT_NEAR(grasp.joint_limit_margin, margin, 1e-12);
    EXPECT_GE(grasp.hand_clearance, 0.002 - 1e-9);  // ~hand_clearance's default
  }
}

// `planner`'s answer for the box: `grasps` grasps, force closure, each reached by the hand.
Array ExpectHandGrasps(const std::string& planner, int grasps, const hand::HandModel& h) {
  const Array a = Plan(planner, grasps);
  EXPECT_EQ(a.status, Array::OK) << a.message;
  EXPECT_EQ(a.grasps.size(), static_cast<size_t>(grasps)) << a.message;
  EXPECT_TRUE(AllForceClosure(a));
  ExpectHandReachesEveryGrasp(a, h);
  return a;
}

TEST(HandPlanner, TheUrdfStringsHandReachesEveryGrasp) {
  const hand::HandModel h = hand::HandModel::FromUrdfFile(UrdfPath());
  const Array a = ExpectHandGrasps("/hand_planner", 3, h);
  ASSERT_EQ(a.grasps.size(), 3u);
  EXPECT_NE(a.message.find("the hand reached"), std::string::npos) << a.message;
  // RViz: each grasp's hand as its collision boxes and tip spheres (ns hand_N), the spheres
  // where the contacts want the tips.
  const visualization_msgs::MarkerArray markers = GraspMarkers(a, 0.0, &h);
  std::vector<Eigen::VectorXd> rest;
  for (const hand::Finger& f : h.fingers()) rest.push_back(Eigen::VectorXd::Zero(f.lower.size()));
  const size_t boxes = h.Boxes(rest).size();
  for (size_t g = 0; g < a.grasps.size(); ++g) {
    const std::string ns = "hand_" + std::to_string(g + 1);
    std::vector<Eigen::Vector3d> spheres;
    size_t cubes = 0;
    for (const visualization_msgs::Marker& m : markers.markers) {
      if (m.ns != ns) continue;
      EXPECT_EQ(m.header.frame_id, a.header.frame_id);
      if (m.type == visualization_msgs::Marker::CUBE) ++cubes;
      if (m.type == visualization_msgs::Marker::SPHERE) spheres.push_back(V(m.pose.position));
    }
    EXPECT_EQ(cubes, boxes) << ns;
    ASSERT_EQ(spheres.size(), h.fingers().size()) << ns;
    for (size_t f = 0; f < h.fingers().size(); ++f) {
      const fcgrasp::GraspContact& c = a.grasps[g].contacts.at(a.grasps[g].finger_contacts[f]);
      EXPECT_LE((spheres[f] - (V(c.position) + h.fingers()[f].tip_radius * V(c.normal))).norm(),
                1e-3) << ns << " tip " << f;
    }
  }
}

TEST(HandPlanner, PlannerLaunchTakesTheUrdfFile) {
  ExpectHandGrasps("/file_hand_planner", 2, hand::HandModel::FromUrdfFile(UrdfPath()));
}

// Bad hand parameters: one line naming the problem (ReadParams, what the nodelet logs when it
// refuses to load), and the nodelet does not load.
void ExpectRefused(const std::string& name, const std::string& expected) {
  std::string why;
  try {
    ReadParams(ros::NodeHandle(name));
  } catch (const std::invalid_argument& e) {
    why = e.what();
  }
  EXPECT_NE(why.find(expected), std::string::npos) << name << ": '" << why << "'";
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  nodelet::Loader loader(false);
  nodelet::M_string remappings;
  nodelet::V_string args;
  bool loaded = true;
  try {
    loaded = loader.load(name, "fcgrasp/GraspPlannerNodelet", remappings, args);
  } catch (const std::exception&) {
    loaded = false;
  }
  EXPECT_FALSE(loaded) << name;
}

TEST(HandPlanner, BadHandParametersAreRefused) {
  ros::NodeHandle nh;
  std::ifstream file(UrdfPath());
  std::stringstream urdf;
  urdf << file.rdbuf();
  ASSERT_GT(urdf.str().size(), 1000u) << UrdfPath();
  nh.setParam("/bad_hand_a/hand_description", "<robot name='x'><link name=");
  ExpectRefused("/bad_hand_a", "~hand_description: hand URDF: not a URDF");
  nh.setParam("/bad_hand_b/hand_description_file", "/nonexistent/hand.urdf");
  ExpectRefused("/bad_hand_b", "~hand_description_file /nonexistent/hand.urdf: hand URDF: cannot read");
  nh.setParam("/bad_hand_c/hand_description", urdf.str());
  nh.setParam("/bad_hand_c/hand_tips", "link_3_tip, link_7_tip,link_11_tip , no_such_link");
  ExpectRefused("/bad_hand_c", "no_such_link");
  nh.setParam("/bad_hand_d/hand_description", urdf.str());
  nh.setParam("/bad_hand_d/fingers", 5);
  ExpectRefused("/bad_hand_d", "~fingers is 5 but the hand fcgrasp_reference_hand_left has 4");
  nh.setParam("/bad_hand_e/hand_description", urdf.str());
  nh.setParam("/bad_hand_e/hand_description_file", UrdfPath());
  ExpectRefused("/bad_hand_e", "~hand_description and ~hand_description_file are both set");
  nh.setParam("/bad_hand_f/hand_tips", "link_3_tip");
  ExpectRefused("/bad_hand_f", "~hand_tips needs ~hand_description or ~hand_description_file");
  nh.setParam("/bad_hand_g/hand_description", 3);
  ExpectRefused("/bad_hand_g", "~hand_description must be a string");
  nh.setParam("/bad_hand_h/hand_description", urdf.str());
  nh.setParam("/bad_hand_h/hand_clearance", -0.001);
  ExpectRefused("/bad_hand_h", "~hand_clearance must be finite and >= 0, got -0.001");
  // Tips as a list of names work as well as one string: the hand's four in another order.
  nh.setParam("/hand_tips_list/hand_description", urdf.str());
  nh.setParam("/hand_tips_list/hand_tips",
              std::vector<std::string>{"link_7_tip", "link_3_tip", "link_11_tip", "link_15_tip"});
  const PlannerParams listed = ReadParams(ros::NodeHandle("/hand_tips_list"));
  ASSERT_TRUE(listed.hand.has_value());
  EXPECT_EQ(listed.hand->fingers()[0].tip_link, "link_7_tip");
  EXPECT_EQ(listed.synthesis.fingers, 4);
  EXPECT_TRUE(listed.pipeline.keep_object_points);
}

}  // namespace
}  // namespace fcgrasp::ros1

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "hand_rostest");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
