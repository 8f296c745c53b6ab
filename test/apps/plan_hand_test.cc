// `fcgrasp plan --hand`: every grasp it returns carries a hand placement that puts a fingertip
// on each contact, checked here from the JSON alone with the hand's own forward kinematics.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "apps/plan_command.h"
#include "cli/json.h"
#include "fcgrasp/hand/hand_model.h"

namespace fcgrasp::apps {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

const std::string kHand = std::string(FCGRASP_SOURCE_DIR) + "/data/hands/allegro_left.urdf";

struct PlanRun {
  int code;
  std::string out, err;
};

PlanRun Plan(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = RunPlan(args, out, err);
  return {code, out.str(), err.str()};
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

Eigen::Vector3d Vec(const json& v) {
  return Eigen::Vector3d(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
}

TEST(PlanHandTest, EveryGraspReturnedHasAFingertipOnEachContact) {
  const std::string path = ::testing::TempDir() + "/plan_hand.json";
  // The box: its palm-first search places both in 0.16 s here (the sphere's took 11 s, most of
  // it in palms whose reach holds no force-closure set, and ran past 300 s in the instrumented
  // build on CI). A generous limit: the instrumented build places some 30 times slower.
  const PlanRun r = Plan({"--object", "box", "--hand", kHand, "--grasps", "2", "--seed", "3",
                          "--time-limit", "300", "--json", path});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_THAT(r.out, HasSubstr("hand fcgrasp_reference_hand_left: the hand reached 2 of the"));
  EXPECT_THAT(r.out, HasSubstr("hand: tips"));
  const json j = cli::ParseJson(ReadFile(path));
  EXPECT_EQ(j.at("fingers").get<int>(), 4);  // the hand's, without --fingers
  EXPECT_EQ(j.at("hand").at("urdf").get<std::string>(), kHand);
  EXPECT_GE(j.at("hand").at("grasps_tried").get<int>(), 2);
  ASSERT_EQ(j.at("grasps").size(), 2u);

  const hand::HandModel model = hand::HandModel::FromUrdfFile(kHand);
  for (const json& g : j.at("grasps")) {
    const json& h = g.at("hand");
    // DESIGN.md's card.
    for (const char* key : {"palm_pose", "joints", "fingers", "pre_grasp_joints",
                            "limit_margin_rad", "clearance_mm"}) {
      EXPECT_TRUE(h.contains(key)) << key;
    }
    // The palm's pose, and each finger's joints by name, from the JSON.
    const json& xyzw = h.at("palm_pose").at("orientation");
    const Eigen::Quaterniond q(xyzw.at(3).get<double>(), xyzw.at(0).get<double>(),
                               xyzw.at(1).get<double>(), xyzw.at(2).get<double>());
    EXPECT_NEAR(q.norm(), 1.0, 1e-9);
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
    palm.linear() = q.normalized().toRotationMatrix();
    palm.translation() = Vec(h.at("palm_pose").at("position"));
    std::map<std::string, double> joints = h.at("joints").get<std::map<std::string, double>>();
    EXPECT_EQ(static_cast<int>(joints.size()), model.joint_count());
    std::map<std::string, double> pre =
        h.at("pre_grasp_joints").get<std::map<std::string, double>>();
    EXPECT_EQ(static_cast<int>(pre.size()), model.joint_count());
    // Each finger on a different contact, its sphere's centre at p + r n, its joints within
    // their limits; the smallest margin and the clearance as reported.
    const json& contacts = g.at("contacts");
    const json& fingers = h.at("fingers");
    ASSERT_EQ(fingers.size(), model.fingers().size());
    std::set<int> touched;
    double margin = 1e9;
    for (size_t f = 0; f < fingers.size(); ++f) {
      const hand::Finger& finger = model.fingers()[f];
      EXPECT_EQ(fingers.at(f).at("tip_link").get<std::string>(), finger.tip_link);
      const int c = fingers.at(f).at("contact").get<int>();
      ASSERT_GE(c, 0);
      ASSERT_LT(c, static_cast<int>(contacts.size()));
      EXPECT_TRUE(touched.insert(c).second) << "contact " << c << " touched twice";
      Eigen::VectorXd values(static_cast<Eigen::Index>(finger.joints.size()));
      for (size_t k = 0; k < finger.joints.size(); ++k) {
        const Eigen::Index i = static_cast<Eigen::Index>(k);
        ASSERT_TRUE(joints.count(finger.joints[k])) << finger.joints[k];
        values(i) = joints[finger.joints[k]];
        EXPECT_GE(values(i), finger.lower(i) - 1e-12);
        EXPECT_LE(values(i), finger.upper(i) + 1e-12);
        margin = std::min({margin, values(i) - finger.lower(i), finger.upper(i) - values(i)});
      }
      const Eigen::Vector3d centre = palm * model.TipCentre(static_cast<int>(f), values);
      const Eigen::Vector3d p = Vec(contacts.at(static_cast<size_t>(c)).at("position"));
      const Eigen::Vector3d n = Vec(contacts.at(static_cast<size_t>(c)).at("normal"));
      const double off = (centre - (p + finger.tip_radius * n)).norm();
      EXPECT_LT(off, 1e-3 + 1e-9) << finger.tip_link;
      EXPECT_NEAR(fingers.at(f).at("tip_error_mm").get<double>(), 1000 * off, 1e-6);
      // The pre-grasp: the same palm, the tip 2 cm further back along the normal, the joints
      // within their limits.
      Eigen::VectorXd open(values.size());
      for (size_t k = 0; k < finger.joints.size(); ++k) {
        const Eigen::Index i = static_cast<Eigen::Index>(k);
        ASSERT_TRUE(pre.count(finger.joints[k])) << finger.joints[k];
        open(i) = pre[finger.joints[k]];
        EXPECT_GE(open(i), finger.lower(i) - 1e-12);
        EXPECT_LE(open(i), finger.upper(i) + 1e-12);
      }
      const Eigen::Vector3d back = palm * model.TipCentre(static_cast<int>(f), open);
      EXPECT_LT((back - (p + (finger.tip_radius + 0.02) * n)).norm(), 1e-3 + 1e-9)
          << finger.tip_link << " at the pre-grasp";
    }
    EXPECT_NEAR(h.at("limit_margin_rad").get<double>(), margin, 1e-12);
    // The search keeps the palm and proximal links 2 mm from the object.
    EXPECT_GE(h.at("clearance_mm").get<double>(), 2.0 - 1e-9);
  }
}

TEST(PlanHandTest, AFileThatIsNoHandOrTheWrongFingerCountExitsTwoNamingIt) {
  PlanRun r = Plan({"--object", "sphere", "--hand", "/nonexistent/hand.urdf"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--hand /nonexistent/hand.urdf: "));
  r = Plan({"--object", "sphere", "--hand", kHand, "--fingers", "5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--fingers 5 but the hand fcgrasp_reference_hand_left"));
  EXPECT_THAT(r.err, HasSubstr("has 4 fingertips"));
  r = Plan({"--object", "sphere", "--hand-tips", "a,b,c,d"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--hand-tips needs --hand"));
  r = Plan({"--object", "sphere", "--hand", kHand, "--hand-tips", "a,,c"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--hand-tips: an empty name in 'a,,c'"));
  r = Plan({"--object", "sphere", "--hand", kHand, "--hand-tips", "no_such_link,b,c,d"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("no_such_link"));
  r = Plan({"--object", "sphere", "--hand", kHand, "--hand-clearance", "-0.001"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--hand-clearance"));
  EXPECT_THAT(r.err, HasSubstr("-0.001"));
  r = Plan({"--object", "sphere", "--hand-clearance", "0.003"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--hand-clearance needs --hand"));
}

// --hand-clearance: the palm and the proximal links keep the asked distance (the box's first
// grasp at the default 2 mm keeps 7.2 mm).
TEST(PlanHandTest, TheHandClearanceIsKept) {
  const std::string path = ::testing::TempDir() + "/plan_hand_clearance.json";
  const PlanRun r = Plan({"--object", "box", "--hand", kHand, "--hand-clearance", "0.008",
                          "--grasps", "1", "--time-limit", "300", "--json", path});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const json j = cli::ParseJson(ReadFile(path));
  ASSERT_EQ(j.at("grasps").size(), 1u);
  EXPECT_GE(j.at("grasps").at(0).at("hand").at("clearance_mm").get<double>(), 8.0 - 1e-9);
}

// --svg and --export-ply draw the hands of the first grasps: the PLY's hand vertices are its
// tip spheres' circles around the tip centres that forward kinematics gives from the JSON.
TEST(PlanHandTest, ThePicturesDrawTheFirstGraspsHands) {
  const std::string dir = ::testing::TempDir();
  const PlanRun r = Plan({"--object", "box", "--hand", kHand, "--grasps", "3", "--time-limit",
                          "300", "--svg", dir + "/plan_hand.svg", "--export-ply",
                          dir + "/plan_hand.ply", "--json", dir + "/plan_hand.json"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const std::string svg = ReadFile(dir + "/plan_hand.svg");
  EXPECT_THAT(svg, HasSubstr("class=\"hand\""));
  EXPECT_THAT(svg, HasSubstr("grasp 2: basis quality"));
  const std::string ply = ReadFile(dir + "/plan_hand.ply");
  EXPECT_THAT(ply, HasSubstr("comment hand of grasp 1: vertices "));
  EXPECT_THAT(ply, HasSubstr("comment hand of grasp 2: vertices "));
  EXPECT_THAT(ply, ::testing::Not(HasSubstr("comment hand of grasp 3")));
  // The first hand's tip spheres: a point of each at its radius from the FK tip centre.
  const hand::HandModel h = hand::HandModel::FromUrdfFile(kHand);
  const json g = cli::ParseJson(ReadFile(dir + "/plan_hand.json")).at("grasps").at(0).at("hand");
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  palm.translate(Vec(g.at("palm_pose").at("position")));
  const json& q = g.at("palm_pose").at("orientation");
  palm.rotate(Eigen::Quaterniond(q.at(3).get<double>(), q.at(0).get<double>(),
                                 q.at(1).get<double>(), q.at(2).get<double>()));
  std::istringstream in(ply);
  std::string line;
  long first = -1, vertices = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string a, b, c, d;
    words >> a >> b;
    if (a == "element" && b == "vertex") words >> vertices;
    if (line.rfind("comment hand of grasp 1: vertices ", 0) == 0) {
      first = std::stol(line.substr(std::string("comment hand of grasp 1: vertices ").size()));
    }
  }
  ASSERT_GE(first, 0);
  std::vector<Eigen::Vector3d> points;
  for (long k = 0; k < vertices && std::getline(in, line); ++k) {
    std::istringstream words(line);
    Eigen::Vector3d p;
    words >> p.x() >> p.y() >> p.z();
    points.push_back(p);
  }
  ASSERT_EQ(static_cast<long>(points.size()), vertices);
  for (size_t f = 0; f < h.fingers().size(); ++f) {
    const hand::Finger& finger = h.fingers()[f];
    Eigen::VectorXd joints(static_cast<Eigen::Index>(finger.joints.size()));
    for (size_t j = 0; j < finger.joints.size(); ++j) {
      joints(static_cast<Eigen::Index>(j)) = g.at("joints").at(finger.joints[j]).get<double>();
    }
    const Eigen::Vector3d centre = palm * h.TipCentre(static_cast<int>(f), joints);
    int on_sphere = 0;
    for (long k = first; k < vertices; ++k) {
      on_sphere += std::abs((points[static_cast<size_t>(k)] - centre).norm() - finger.tip_radius) < 1e-6;
    }
    EXPECT_GE(on_sphere, 48) << finger.tip_link;
  }
}

// Where the planner itself finds nothing (one flat face: every cone in one half-space), the
// hand was tried on nothing, and the planner's own reason is what the user reads.
TEST(PlanHandTest, WithoutAPlannedGraspThePlannersReasonIsGiven) {
  const std::string path = ::testing::TempDir() + "/plan_hand_face.xyz";
  {
    std::ofstream f(path);
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) f << i * 0.01 << ' ' << j * 0.01 << " 0 0 0 1\n";
    }
  }
  const std::string json_path = ::testing::TempDir() + "/plan_hand_face.json";
  const PlanRun r = Plan({path, "--hand", kHand, "--json", json_path});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("no force-closure grasp exists: every friction cone"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("0 of the 0")));
  const json j = cli::ParseJson(ReadFile(json_path));
  EXPECT_EQ(j.at("hand").at("grasps_tried").get<int>(), 0);
  EXPECT_THAT(j.at("stop_reason").get<std::string>(), ::testing::Not(HasSubstr("the hand reached")));
}

// A search that runs out of time says so, exits 1 when it reached none, and its JSON's
// stop_reason names the limit: the hand's summary when grasps were tried, the planner's own when
// none was planned in time (as under the sanitizers, several times slower).
TEST(PlanHandTest, NoGraspReachedWithinTheTimeLimitSaysSo) {
  const std::string path = ::testing::TempDir() + "/plan_hand_limit.json";
  const PlanRun r = Plan({"--object", "sphere", "--hand", kHand, "--grasps", "50", "--time-limit",
                          "0.05", "--json", path});
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.code << r.err;
  const json j = cli::ParseJson(ReadFile(path));
  const std::string reason = j.at("stop_reason").get<std::string>();
  if (j.at("hand").at("grasps_tried").get<int>() > 0) {
    EXPECT_THAT(r.out, HasSubstr("the time limit of 0.05 s ran out (--time-limit)")) << r.out;
    EXPECT_THAT(reason, HasSubstr("the time limit of 0.05 s ran out"));
    if (r.code == 1) {
      EXPECT_THAT(r.out, HasSubstr("no grasp the hand reaches: "));
    }
  } else {
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(reason, HasSubstr("time limit reached (0.05 s)"));
    EXPECT_THAT(r.out, ::testing::Not(HasSubstr("0 of the 0"))) << r.out;
  }
}

}  // namespace
}  // namespace fcgrasp::apps
