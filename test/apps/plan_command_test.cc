#include "apps/plan_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "cli/json.h"
#include "fcgrasp/builtin_objects.h"
#include "test_utilities/closure_oracle.h"
#include "test_utilities/tabletop_view.h"

namespace fcgrasp::apps {
namespace {

using fcgrasp::test::TabletopView;
using cli::ParseJson;
using nlohmann::json;
using nlohmann::ordered_json;
using ::testing::HasSubstr;

struct PlanRun {
  int code;
  std::string out, err;
};

PlanRun Plan(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int code = RunPlan(args, out, err);
  return {code, out.str(), err.str()};
}

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

Eigen::Vector3d Vec(const json& v) {
  EXPECT_TRUE(v.is_array());
  EXPECT_EQ(v.size(), 3u);
  return Eigen::Vector3d(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
}

// An object's keys in the order of the document.
std::vector<std::string> Keys(const ordered_json& v) {
  std::vector<std::string> keys;
  for (const auto& [k, unused] : v.items()) keys.push_back(k);
  return keys;
}

// Checks a plan's JSON from its own numbers only: DESIGN.md's keys in their order and with their
// types, each edge in the Coulomb cone of its normal, and the wrenches rebuilt from positions,
// edges, torque reference and scale positively spanning R^6 (independent oracle). Returns the
// contact sets.
std::vector<std::vector<int>> CheckPlanJson(const std::string& text, int fingers, double mu,
                                            int edges) {
  const json j = ParseJson(text);
  const ordered_json in_order = ordered_json::parse(text);
  // DESIGN.md's keys, plus the robustness and stop fields, and the front end's report for files.
  const bool from_file = j.contains("pipeline");
  std::vector<std::string> keys = {"input",       "points",           "mu",
                                   "planning_mu", "normal_error_deg", "cone_edges",
                                   "fingers",     "torque_reference", "torque_scale",
                                   "seed",        "max_predicted",    "excluded",
                                   "grasps",      "timing_ms"};
  if (from_file) keys.push_back("pipeline");
  keys.push_back("stop_reason");
  EXPECT_EQ(Keys(in_order), keys);
  std::vector<std::string> timing = {"load", "normals", "completion", "plan"};
  if (from_file) {
    timing.push_back("front_end");
    timing.push_back("stages");
  }
  EXPECT_EQ(Keys(in_order.at("timing_ms")), timing);
  if (from_file) {
    // Every front-end step has its time, and they add up to no more than the front end's.
    double sum = 0;
    for (const auto& [stage, ms] : j.at("timing_ms").at("stages").items()) {
      EXPECT_TRUE(ms.is_number() && ms.get<double>() >= 0) << stage;
      sum += ms.get<double>();
    }
    EXPECT_LE(sum, j.at("timing_ms").at("front_end").get<double>() + 1e-6);
    EXPECT_TRUE(j.at("timing_ms").at("stages").contains("downsampling"));
  }
  EXPECT_TRUE(j.at("max_predicted").is_number_integer());
  EXPECT_EQ(Keys(in_order.at("excluded")),
            (std::vector<std::string>{"orientation", "normal_error"}));
  EXPECT_TRUE(j.at("excluded").at("orientation").is_number_integer());
  EXPECT_TRUE(j.at("excluded").at("normal_error").is_number_integer());
  if (from_file) {
    EXPECT_EQ(
        Keys(in_order.at("pipeline")),
        (std::vector<std::string>{"input_points", "finite_points", "plane_removed", "clusters",
                                  "outliers", "object_points", "region_points", "output_points",
                                  "normals", "single_view", "downsample_leaf", "noise",
                                  "file_normals_disagreeing", "file_normals_reoriented",
                                  "file_normals_checked",
                                  "completion", "predicted_points", "completion_free_space",
                                  "table_clearance_excluded", "completion_reason"}));
    for (const char* count : {"input_points", "finite_points", "plane_removed", "clusters",
                              "outliers", "object_points", "region_points", "output_points"}) {
      EXPECT_TRUE(j.at("pipeline").at(count).is_number_integer()) << count;
    }
    EXPECT_TRUE(j.at("pipeline").at("single_view").is_boolean());
  }
  // Counts are integers, as they always were.
  for (const char* count : {"points", "cone_edges", "fingers", "seed"}) {
    EXPECT_TRUE(j.at(count).is_number_integer()) << count;
  }
  EXPECT_TRUE(j.at("stop_reason").is_string());
  EXPECT_EQ(j.at("fingers").get<int>(), fingers);
  EXPECT_EQ(j.at("planning_mu").get<double>(), mu);  // the cone the edges come from
  EXPECT_EQ(j.at("cone_edges").get<int>(), edges);
  const Eigen::Vector3d c = Vec(j.at("torque_reference"));
  const double rho = j.at("torque_scale").get<double>();
  std::vector<std::vector<int>> sets;
  for (const ordered_json& g : in_order.at("grasps")) {
    // The design card's keys, test_margin (added with the cone tests) and the two robustness
    // figures, which agree with each other.
    EXPECT_EQ(Keys(g), (std::vector<std::string>{"contacts", "basis_quality", "epsilon", "test",
                                                 "test_margin", "normal_tolerance_deg",
                                                 "min_mu"}));
    const double tolerance = g.at("normal_tolerance_deg").get<double>();
    EXPECT_GT(tolerance, 0.0);
    EXPECT_NEAR(tolerance,
                (std::atan(j.at("mu").get<double>()) - std::atan(g.at("min_mu").get<double>())) *
                    180 / 3.14159265358979323846,
                1e-9);
    EXPECT_EQ(g.at("test").get<std::string>(), "basis");
    EXPECT_GT(g.at("test_margin").get<double>(), 0.0);
    EXPECT_GT(g.at("basis_quality").get<double>(), 0.0);
    EXPECT_TRUE(g.at("epsilon").is_null() || g.at("epsilon").is_number_float());
    const auto& contacts = g.at("contacts");
    EXPECT_EQ(static_cast<int>(contacts.size()), fingers);
    WrenchMatrix w(6, fingers * edges);
    std::vector<int> set;
    int col = 0;
    for (const ordered_json& contact : contacts) {
      std::vector<std::string> contact_keys = {"index", "observed", "position", "normal", "edges"};
      if (from_file) contact_keys.insert(contact_keys.begin() + 1, "source_index");
      EXPECT_EQ(Keys(contact), contact_keys);
      EXPECT_TRUE(contact.at("index").is_number_integer());
      EXPECT_TRUE(contact.at("observed").is_boolean());
      if (from_file) {
        EXPECT_TRUE(contact.at("source_index").is_number_integer());
      }
      set.push_back(contact.at("index").get<int>());
      const Eigen::Vector3d p = Vec(contact.at("position"));
      const Eigen::Vector3d n = Vec(contact.at("normal"));
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      EXPECT_EQ(static_cast<int>(contact.at("edges").size()), edges);
      for (const ordered_json& e : contact.at("edges")) {
        const Eigen::Vector3d f = Vec(e);
        const double normal = -f.dot(n);
        EXPECT_GT(normal, 0.0);
        EXPECT_LE((f + normal * n).norm(), mu * normal * (1 + 1e-12)) << "edge outside the cone";
        w.col(col++) = PrimitiveWrench(p, f, c, rho);
      }
    }
    EXPECT_TRUE(test::PositivelySpans(w));
    EXPECT_TRUE(test::ExactlyForceClosure(w));
    sets.push_back(set);
  }
  return sets;
}

TEST(PlanCommandTest, SphereGraspsAreForceClosureByTheirOwnJson) {
  const std::string path = TempPath("sphere.json");
  const PlanRun r = Plan({"--object", "sphere", "--grasps", "5", "--json", path});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("sphere (762 points), 4 fingers"));
  EXPECT_THAT(r.out, HasSubstr("found 5 of 5 grasps"));
  const auto sets = CheckPlanJson(ReadFile(path), 4, 0.5, 3);
  EXPECT_EQ(sets.size(), 5u);
  const json j = ParseJson(ReadFile(path));
  EXPECT_EQ(j.at("input").get<std::string>(), "sphere");
  EXPECT_EQ(j.at("points").get<int>(), 762);
  EXPECT_EQ(j.at("seed").get<int>(), 1);
  EXPECT_NEAR(j.at("torque_scale").get<double>(), 0.05, 1e-15);
}

// Top-level keys and each grasp's keys one per line, each contact on one line: the README's
// `sed -n '/"grasps"/,/"test"/p'` prints the first grasp.
TEST(PlanCommandTest, JsonHasOneKeyPerLineAndOneContactPerLine) {
  const PlanRun r = Plan({"--grasps", "2", "--json", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> lines;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GE(lines.size(), 30u);
  EXPECT_EQ(lines.front(), "{");
  EXPECT_EQ(lines.back(), "}");
  EXPECT_EQ(lines[1], "  \"input\": \"sphere\",");
  EXPECT_EQ(lines[2], "  \"points\": 762,");
  const auto grasps = std::find(lines.begin(), lines.end(), "  \"grasps\": [");
  ASSERT_NE(grasps, lines.end());
  EXPECT_EQ(grasps[1], "    {");
  EXPECT_EQ(grasps[2], "      \"contacts\": [");
  for (int c = 0; c < 4; ++c) {
    const std::string& contact = grasps[3 + c];
    EXPECT_EQ(contact.rfind("        {\"index\":", 0), 0u) << contact;
    EXPECT_EQ(contact.back(), c < 3 ? ',' : '}') << contact;
    EXPECT_NO_THROW(ParseJson(contact.substr(0, contact.find_last_of('}') + 1))) << contact;
  }
  EXPECT_EQ(grasps[7], "      ],");
  EXPECT_EQ(grasps[8].rfind("      \"basis_quality\": ", 0), 0u);
  EXPECT_EQ(grasps[9], "      \"epsilon\": null,");
  EXPECT_EQ(grasps[10], "      \"test\": \"basis\",");
  EXPECT_EQ(grasps[11].rfind("      \"test_margin\": ", 0), 0u);
  EXPECT_EQ(grasps[12].rfind("      \"normal_tolerance_deg\": ", 0), 0u);
  EXPECT_EQ(grasps[13].rfind("      \"min_mu\": ", 0), 0u);
  EXPECT_EQ(grasps[14], "    },");
  EXPECT_EQ(lines.end()[-2].rfind("  \"stop_reason\": ", 0), 0u);
  EXPECT_EQ(lines.end()[-3].rfind("  \"timing_ms\": {\"load\":", 0), 0u);
}

TEST(PlanCommandTest, OptionsReachThePlanner) {
  const PlanRun r =
      Plan({"--object", "box", "--fingers",   "5",    "--mu",    "0.7", "--edges",    "6",
            "--grasps", "3",   "--threshold", "0.01", "--alpha", "0.9", "--nbpoints", "50",
            "--seed",   "99",  "--threads",   "2",    "--json",  "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto sets = CheckPlanJson(r.out, 5, 0.7, 6);
  EXPECT_EQ(sets.size(), 3u);
  EXPECT_EQ(ParseJson(r.out).at("seed").get<int>(), 99);
  // With --json - the summary moves to standard error.
  EXPECT_THAT(r.err, HasSubstr("box (992 points), 5 fingers, mu 0.7, 6 cone edges, seed 99"));
}

void WriteSphere(const std::string& path, const std::string& format) {
  const ObjectModel s = MakeSphere();
  std::ofstream f(path);
  f.precision(17);
  if (format == "ply") {
    f << "ply\nformat ascii 1.0\nelement vertex " << s.size()
      << "\nproperty double x\nproperty double y\nproperty double z\n"
         "property double nx\nproperty double ny\nproperty double nz\nend_header\n";
  } else if (format == "pcd") {
    f << "VERSION .7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 8 8 8 8 8 8\n"
         "TYPE F F F F F F\nCOUNT 1 1 1 1 1 1\nWIDTH "
      << s.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << s.size() << "\nDATA ascii\n";
  }
  for (int i = 0; i < s.size(); ++i) {
    f << s.points()(0, i) << ' ' << s.points()(1, i) << ' ' << s.points()(2, i) << ' '
      << s.normals()(0, i) << ' ' << s.normals()(1, i) << ' ' << s.normals()(2, i) << '\n';
  }
}

// The same points read from a file give the same grasps as the built-in object.
TEST(PlanCommandTest, FilesWithNormalsPlanLikeTheBuiltInObject) {
  const PlanRun builtin = Plan({"--object", "sphere", "--grasps", "3", "--json", "-"});
  ASSERT_EQ(builtin.code, 0);
  const auto expected = CheckPlanJson(builtin.out, 4, 0.5, 3);
  for (const std::string format : {"xyz", "ply", "pcd"}) {
    const std::string path = TempPath("sphere." + format);
    WriteSphere(path, format);
    const PlanRun r = Plan({path, "--grasps", "3", "--json", "-"});
    ASSERT_EQ(r.code, 0) << format << ": " << r.err;
    EXPECT_EQ(CheckPlanJson(r.out, 4, 0.5, 3), expected) << format;
    EXPECT_EQ(ParseJson(r.out).at("input").get<std::string>(), path);
  }
}

TEST(PlanCommandTest, NoGraspExitsOneAndSaysWhichLimit) {
  const PlanRun r = Plan({"--threshold", "0.999", "--max-iterations", "300"});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("no force-closure grasp found: iteration limit reached (300"));
  EXPECT_THAT(r.out, HasSubstr("300 of 300 first-finger sets were below the basis quality "
                               "threshold: lower --threshold"));
  const PlanRun closing = Plan({"--fingers", "12", "--mu", "1", "--max-iterations", "200"});
  EXPECT_EQ(closing.code, 1);
  EXPECT_THAT(closing.out, HasSubstr("the first 11 fingers already closed without it"));
  EXPECT_THAT(closing.out, HasSubstr("--allow-closing-first"));
}

TEST(PlanCommandTest, BadUsageAndInputExitTwoNamingTheProblem) {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::string nan_file = TempPath("nan.xyz");
  std::ofstream(nan_file) << "0 0 0 0 0 1\n1 0 0 0 0 1\nnan 1 0 0 0 1\n0 1 1 0 0 1\n";
  const std::string three = TempPath("three.xyz");
  std::ofstream(three) << "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n";
  const std::string zero_normal = TempPath("zero.xyz");
  std::ofstream(zero_normal) << "0 0 0 0 0 1\n1 0 0 0 0 0\n0 1 0 0 0 1\n0 0 1 1 0 0\n";
  const std::vector<Case> cases = {
      {{"--mu", "0"}, "--mu must be in (0, 1000], got 0"},
      {{"--mu", "abc"}, "--mu: 'abc' is not a valid number"},
      {{"--fingers", "3"}, "--fingers must be in [4, 32], got 3"},
      {{"--fingers", "4.5"}, "--fingers: '4.5' is not a valid integer"},
      {{"--edges", "2"}, "--edges must be in [3, 128], got 2"},
      {{"--alpha", "-0.1"}, "alpha must be in [0, 1], got -0.1"},
      {{"--threads", "-2"}, "threads must be >= 0, got -2"},
      {{"--object", "teapot"}, "unknown built-in object 'teapot'"},
      {{"--bogus"}, "unknown option '--bogus'"},
      {{"--seed"}, "--seed needs a value"},
      {{TempPath("a.xyz"), TempPath("b.xyz")}, "a.xyz: cannot open"},
      {{"--object", "box", "x.xyz"}, "either FILEs or --object"},
      {{TempPath("missing.xyz")}, "missing.xyz"},
      // Sensor clouds carry NaN and zero normals: such points are dropped, and what is left
      // must still have a point per finger.
      {{nan_file}, "nan.xyz: 3 points left for 4 fingers"},
      {{zero_normal}, "zero.xyz: 3 points left for 4 fingers"},
      {{three}, "three.xyz: 3 points left for 4 fingers"},
      {{"--normal-error", "30"}, "--normal-error 30 degrees leaves no friction cone"},
      {{"--normal-error", "-1"}, "--normal-error must be in [0, 90) degrees, got -1"},
      {{"--crop-box", "0,0,0,1"}, "--crop-box: '0,0,0,1' has 4 numbers, expected 6"},
      {{"--cluster", "smallest"}, "--cluster: unknown choice 'smallest'"},
      {{"--normals", "guess"}, "--normals: unknown source 'guess'"},
      {{"--export-ply", "/nonexistent-dir/x.ply"}, "/nonexistent-dir/x.ply"},
      {{"--json", "/nonexistent-dir/x.json"}, "--json: cannot write '/nonexistent-dir/x.json'"},
  };
  for (const Case& c : cases) {
    const PlanRun r = Plan(c.args);
    EXPECT_EQ(r.code, 2) << c.args[0];
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args[0];
  }
}

// The option parser (CLI11) reads "--mu=0.3" as "--mu 0.3", and a repeated option's last value
// wins, as the hand-written parser's did; a negative number is a value, not an option.
TEST(PlanCommandTest, OptionsReadAsGnuToolsReadThem) {
  const PlanRun spaced = Plan({"--mu", "0.3", "--grasps", "2", "--json", "-"});
  const PlanRun joined = Plan({"--mu=0.3", "--grasps=2", "--json", "-"});
  const PlanRun repeated = Plan({"--mu", "0.8", "--mu", "0.3", "--grasps", "2", "--json", "-"});
  ASSERT_EQ(spaced.code, 0) << spaced.err;
  ASSERT_EQ(joined.code, 0) << joined.err;
  ASSERT_EQ(repeated.code, 0) << repeated.err;
  auto grasps = [](const PlanRun& r) {
    const json doc = json::parse(r.out);
    EXPECT_EQ(doc.at("mu").get<double>(), 0.3);
    return doc.at("grasps").dump();
  };
  EXPECT_EQ(grasps(joined), grasps(spaced));
  EXPECT_EQ(grasps(repeated), grasps(spaced));
  const PlanRun any = Plan({"--max-predicted", "-1", "--json", "-"});
  ASSERT_EQ(any.code, 0) << any.err;
  EXPECT_EQ(json::parse(any.out).at("max_predicted").get<int>(), -1);
  // Every option --help lists is one the parser takes (a value is given where it needs one).
  const std::string usage = Plan({"--help"}).out;
  EXPECT_THAT(usage, HasSubstr("usage: fcgrasp plan"));
  EXPECT_THAT(usage, HasSubstr("  --hand-clearance D"));
  EXPECT_THAT(usage, HasSubstr("exit status: 0 grasps found"));
}

// Positions only: the front end estimates outward normals, and the grasps hold by their JSON.
TEST(PlanCommandTest, PointsWithoutNormalsGetEstimatedNormals) {
  const ObjectModel s = MakeSphere(0.05, 40, 60);
  const std::string path = TempPath("bare_sphere.xyz");
  {
    std::ofstream f(path);
    f.precision(17);
    for (int i = 0; i < s.size(); ++i) {
      f << s.points()(0, i) << ' ' << s.points()(1, i) << ' ' << s.points()(2, i) << '\n';
    }
  }
  const PlanRun r = Plan({path, "--grasps", "3", "--verify", "--json", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  CheckPlanJson(r.out, 4, 0.5, 3);
  const json j = ParseJson(r.out);
  EXPECT_THAT(j.at("pipeline").at("normals").get<std::string>(), HasSubstr("estimated"));
  EXPECT_THAT(r.err, HasSubstr("front end: " + std::to_string(s.size()) + " points read"));
  for (const json& g : j.at("grasps")) {
    for (const json& c : g.at("contacts")) {
      // Outward: the estimated normal points away from the centre.
      EXPECT_GT(Vec(c.at("normal")).dot(Vec(c.at("position"))), 0.0);
    }
  }
}

// One face of a box: every friction cone in one half-space, so the tool says at once that no
// grasp exists and what to do, instead of searching until its limit.
TEST(PlanCommandTest, OneSidedCloudSaysNoGraspCanExist) {
  const std::string path = TempPath("face.xyz");
  {
    std::ofstream f(path);
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) f << i * 0.01 << ' ' << j * 0.01 << " 0 0 0 1\n";
    }
  }
  const PlanRun r = Plan({path, "--time-limit", "60"});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("no force-closure grasp exists: every friction cone of the 400 "
                               "points lies in one open half-space"));
  EXPECT_THAT(r.out, HasSubstr("d = (0.000, 0.000, -1.000)"));
  EXPECT_THAT(r.out, HasSubstr("even with the true Coulomb cones"));
  EXPECT_THAT(r.out, HasSubstr("merge views"));
  // With --normal-error the check still uses the user's cones, not the narrowed ones.
  const PlanRun narrowed = Plan({path, "--normal-error", "5"});
  EXPECT_EQ(narrowed.code, 1);
  EXPECT_THAT(narrowed.out, HasSubstr("no force-closure grasp exists"));
}

TEST(PlanCommandTest, WritesPicturesAndNarrowsTheConeForNormalErrors) {
  const std::string ply = TempPath("plan.ply"), svg = TempPath("plan.svg");
  std::remove(ply.c_str());
  std::remove(svg.c_str());
  const PlanRun r = Plan({"--grasps", "2", "--normal-error", "5", "--export-ply", ply, "--svg",
                          svg, "--json", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = ParseJson(r.out);
  EXPECT_EQ(j.at("mu").get<double>(), 0.5);
  const double planning = j.at("planning_mu").get<double>();
  // atan(planning mu) = atan(0.5) - 5 degrees.
  EXPECT_NEAR(std::atan(planning), std::atan(0.5) - 5 * 3.14159265358979323846 / 180, 1e-12);
  CheckPlanJson(r.out, 4, planning, 3);
  EXPECT_THAT(ReadFile(ply), HasSubstr("element edge"));
  EXPECT_THAT(ReadFile(svg), HasSubstr("</svg>"));
  EXPECT_THAT(r.err, HasSubstr("PLY written to " + ply));
}

TEST(PlanCommandTest, ManyGraspsAreSummarisedAndAllWritten) {
  const PlanRun r = Plan({"--grasps", "30", "--json", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("grasp 20:"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("grasp 21:")));
  EXPECT_THAT(r.err, HasSubstr("... and 10 more in the JSON"));
  EXPECT_EQ(ParseJson(r.out).at("grasps").size(), 30u);
}

TEST(PlanCommandTest, HelpListsEveryOption) {
  const PlanRun r = Plan({"--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* flag :
       {"--object", "--fingers", "--mu", "--edges", "--grasps", "--threshold", "--alpha",
        "--nbpoints", "--seed", "--json", "--help", "--normals", "--orientation", "--viewpoint",
        "--normal-k", "--normal-radius", "--keep-outliers", "--remove-plane", "--plane-distance",
        "--cluster", "--cluster-near", "--cluster-tolerance", "--mesh-samples", "--crop-box",
        "--crop-sphere", "--crop-indices", "--flat-fraction", "--points", "--normal-error",
        "--export-ply", "--svg"}) {
    EXPECT_THAT(r.out, HasSubstr(flag));
  }
}

}  // namespace
// The builtin box as a .xyz file with normals, every other one flipped when `flip`.
std::string WriteBoxFile(const std::string& name, bool flip) {
  const ObjectModel box = MakeBox();
  const std::string path = TempPath(name);
  std::ofstream f(path);
  f.precision(17);
  for (int i = 0; i < box.size(); ++i) {
    const double sign = flip && i % 2 ? -1.0 : 1.0;
    f << box.points()(0, i) << ' ' << box.points()(1, i) << ' ' << box.points()(2, i) << ' '
      << sign * box.normals()(0, i) << ' ' << sign * box.normals()(1, i) << ' '
      << sign * box.normals()(2, i) << '\n';
  }
  return path;
}

// A file whose normals point either way is re-oriented and said so in one line, and plans the
// grasps of its oriented copy; --orientation keep keeps them as they are.
TEST(PlanCommandTest, UnorientedFileNormalsAreReorientedInOneLine) {
  const PlanRun oriented = Plan({WriteBoxFile("box_oriented.xyz", false), "--grasps", "4",
                                 "--json", "-"});
  ASSERT_EQ(oriented.code, 0) << oriented.err;
  EXPECT_THAT(oriented.err, ::testing::Not(HasSubstr("re-oriented")));
  const std::string flipped = WriteBoxFile("box_flipped.xyz", true);
  const PlanRun r = Plan({flipped, "--grasps", "4", "--json", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("fcgrasp plan: " + flipped + ": the file's normals disagree with "
                               "the outward orientation at 496 of 992 points (50.0%): "
                               "re-oriented (--orientation keep keeps them)\n"));
  const json j = ParseJson(r.out);
  EXPECT_TRUE(j.at("pipeline").at("file_normals_reoriented").get<bool>());
  EXPECT_EQ(j.at("pipeline").at("file_normals_disagreeing").get<int>(), 496);
  EXPECT_EQ(CheckPlanJson(r.out, 4, 0.5, 3), CheckPlanJson(oriented.out, 4, 0.5, 3));
  const PlanRun kept = Plan({flipped, "--orientation", "keep", "--time-limit", "0.5"});
  EXPECT_THAT(kept.err, ::testing::Not(HasSubstr("re-oriented")));
  EXPECT_THAT(kept.out, HasSubstr("normals file;"));
}

// --rank orders the grasps by the figure, largest first; the figures are the JSON's.
TEST(PlanCommandTest, RankOrdersByToleranceOrEpsilon) {
  for (const std::string rank : {"tolerance", "epsilon"}) {
    const PlanRun r = Plan({"--object", "box", "--grasps", "8", "--rank", rank, "--json", "-"});
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = ParseJson(r.out);
    const std::string key = rank == "tolerance" ? "normal_tolerance_deg" : "epsilon";
    ASSERT_EQ(j.at("grasps").size(), 8u);
    for (size_t g = 1; g < 8; ++g) {
      EXPECT_GE(j.at("grasps")[g - 1].at(key).get<double>(), j.at("grasps")[g].at(key).get<double>())
          << rank << " " << g;
    }
    // The same set of grasps as found, in another order.
    const PlanRun found = Plan({"--object", "box", "--grasps", "8", "--json", "-"});
    auto a = CheckPlanJson(r.out, 4, 0.5, 3), b = CheckPlanJson(found.out, 4, 0.5, 3);
    EXPECT_NE(a, b);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
  }
  const PlanRun bad = Plan({"--rank", "quality"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "fcgrasp plan: --rank: unknown order 'quality' (known: found, epsilon, "
                     "tolerance) (see fcgrasp plan --help)\n");
  EXPECT_EQ(Plan({"--normal-confidence", "maybe"}).code, 2);
  EXPECT_EQ(Plan({"--noise", "-1"}).code, 2);
}

// --verify confirms each grasp's tolerance with the exact checker and says so.
TEST(PlanCommandTest, VerifyConfirmsTheRobustnessFigures) {
  const PlanRun r = Plan({"--object", "cylinder", "--grasps", "3", "--verify"});
  ASSERT_EQ(r.code, 0) << r.err;
  size_t confirmed = 0;
  for (size_t at = r.out.find("tolerance confirmed"); at != std::string::npos;
       at = r.out.find("tolerance confirmed", at + 1)) {
    ++confirmed;
  }
  EXPECT_EQ(confirmed, 3u) << r.out;
  EXPECT_THAT(r.out, HasSubstr(" deg  min mu 0."));
}

}  // namespace fcgrasp::apps

namespace fcgrasp::apps {
namespace {

// An ASCII PCD of a table (5 mm grid, 0.5 m square at z = 0) under a loose scatter of 1,500
// points in a 10 cm cube, seen from `VIEWPOINT 0.5 0.3 0.5`: a valid view of nothing that has a
// surface.
std::string WriteScatterView(const std::string& name) {
  const std::string path = TempPath(name);
  std::vector<Eigen::Vector3d> pts;
  for (int i = -50; i <= 50; ++i) {
    for (int k = -50; k <= 50; ++k) pts.emplace_back(0.005 * i, 0.005 * k, 0.0);
  }
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int i = 0; i < 1500; ++i) pts.emplace_back(u(gen), u(gen), 0.06 + u(gen));
  std::ofstream f(path);
  f << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << pts.size()
    << "\nHEIGHT 1\nVIEWPOINT 0.5 0.3 0.5 1 0 0 0\nPOINTS " << pts.size() << "\nDATA ascii\n";
  for (const Eigen::Vector3d& p : pts) f << p.x() << " " << p.y() << " " << p.z() << "\n";
  return path;
}

TEST(PlanCommandTest, CompletionOptionsAreCheckedAndNameWhatIsMissing) {
  const std::string scatter = WriteScatterView("scatter_view.pcd");
  const PlanRun bogus = Plan({scatter, "--complete", "mirror"});
  EXPECT_EQ(bogus.code, 2);
  EXPECT_THAT(bogus.err, HasSubstr("--complete: unknown completion 'mirror' (known: default, "
                                   "none, symmetry, primitive, auto)"));
  const PlanRun no_up = Plan({scatter, "--complete", "auto"});
  EXPECT_EQ(no_up.code, 2);
  EXPECT_THAT(no_up.err, HasSubstr("completion needs the up direction: remove the table plane "
                                   "(--remove-plane) or give --up X,Y,Z"));
  const PlanRun zero_up = Plan({scatter, "--complete", "auto", "--up", "0,0,0"});
  EXPECT_EQ(zero_up.code, 2);
  EXPECT_THAT(zero_up.err, HasSubstr("--up: the direction must not be zero"));
  const PlanRun too_many = Plan({"--max-predicted", "5"});
  EXPECT_EQ(too_many.code, 2);
  EXPECT_THAT(too_many.err, HasSubstr("--max-predicted"));
  const PlanRun clearance = Plan({"--table-clearance", "-1"});
  EXPECT_EQ(clearance.code, 2);
  EXPECT_THAT(clearance.err, HasSubstr("--table-clearance"));
}

// A view that no completion explains ends like "no grasp exists": exit 1 and one line saying
// so, without waiting for the planner's time limit.
TEST(PlanCommandTest, AViewNoCompletionExplainsExitsOneInOneLine) {
  const std::string scatter = WriteScatterView("scatter_view2.pcd");
  const PlanRun r = Plan({scatter, "--remove-plane", "--cluster", "largest", "--complete", "auto",
                          "--time-limit", "60"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("fcgrasp plan: " + scatter + ": no completion explains the view"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
}

// The tabletop mug scan completed: predicted contacts are flagged in the JSON and the summary,
// which calls the grasps force closure on the completed shape, never on the object.
TEST(PlanCommandTest, CompletedScanFlagsPredictedContacts) {
  const std::string mug = std::string(FCGRASP_SHARED_DATA_DIR) +
                          "/scans/table_scene_mug_stereo_textured.pcd";
  if (!std::ifstream(mug)) GTEST_SKIP() << "no shared data at " << mug;
  const std::string json_path = TempPath("mug_completed.json");
  // --time-limit 60: all 10 grasps as the seed decides, in the instrumented build too (the
  // whole process takes 0.23 s in the normal build, about 15 times that there).
  const PlanRun r = Plan({mug, "--remove-plane", "--cluster", "largest", "--complete", "auto",
                          "--grasps", "10", "--time-limit", "60", "--json", json_path});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("completion: symmetry, "));
  EXPECT_THAT(r.out, HasSubstr("each grasp is force closure on the completed shape"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("proven")));
  const std::string text = ReadFile(json_path);
  CheckPlanJson(text, 4, 0.5, 3);
  const json j = ParseJson(text);
  EXPECT_EQ(j.at("pipeline").at("completion").get<std::string>(), "symmetry");
  EXPECT_GT(j.at("pipeline").at("predicted_points").get<int>(), 0);
  EXPECT_EQ(j.at("max_predicted").get<int>(), 2);
  int predicted = 0, seen = 0;
  for (const json& g : j.at("grasps")) {
    int in_grasp = 0;
    for (const json& c : g.at("contacts")) {
      const bool observed = c.at("observed").get<bool>();
      (observed ? seen : predicted) += 1;
      in_grasp += observed ? 0 : 1;
      // A predicted point came from no input point.
      EXPECT_EQ(c.at("source_index").get<int>() < 0, !observed);
    }
    EXPECT_LE(in_grasp, 2);
  }
  EXPECT_GT(predicted, 0);
  EXPECT_GT(seen, 0);
  EXPECT_THAT(r.out, HasSubstr("completed shape: " + std::to_string(predicted) + " of the 40 "
                               "contacts are on predicted points"));
}

// An ASCII PCD of the points with a sensor origin.
std::string WriteView(const std::string& name, const std::vector<Eigen::Vector3d>& pts,
                      const Eigen::Vector3d& sensor) {
  const std::string path = TempPath(name);
  std::ofstream f(path);
  f << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << pts.size()
    << "\nHEIGHT 1\nVIEWPOINT " << sensor.x() << " " << sensor.y() << " " << sensor.z()
    << " 1 0 0 0\nPOINTS " << pts.size() << "\nDATA ascii\n";
  for (const Eigen::Vector3d& p : pts) f << p.x() << " " << p.y() << " " << p.z() << "\n";
  return path;
}

// A single view over a table is completed by default: the summary says so and why, the JSON's
// pipeline names the completion and its reason, and the grasps are planned on the completed
// shape. --complete none turns it off.
TEST(PlanCommandTest, ASingleViewOverATableIsCompletedByDefault) {
  const Eigen::Vector3d sensor(0.45, 0.1, 0.35);
  const std::string view = WriteView("cylinder_view.pcd", TabletopView(0.03, 0.1, sensor), sensor);
  const std::string json_path = TempPath("cylinder_view.json");
  const PlanRun r = Plan({view, "--remove-plane", "--cluster", "largest", "--json", json_path});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("single view: a single view over a removed table: completed by "
                               "default (--complete none turns it off)"));
  EXPECT_THAT(r.out, HasSubstr("each grasp is force closure on the completed shape"));
  const json j = ParseJson(ReadFile(json_path));
  EXPECT_NE(j.at("pipeline").at("completion").get<std::string>(), "none");
  EXPECT_THAT(j.at("pipeline").at("completion_reason").get<std::string>(),
              HasSubstr("completed by default"));
  EXPECT_GT(j.at("pipeline").at("predicted_points").get<int>(), 0);

  const PlanRun off = Plan({view, "--remove-plane", "--cluster", "largest", "--complete", "none",
                            "--time-limit", "2"});
  EXPECT_THAT(off.out, HasSubstr("single view: completion off"));
  EXPECT_THAT(off.out, ::testing::Not(HasSubstr("completion: ")));
}

// A mesh is a complete object: nothing is completed, and the summary has no single-view line.
TEST(PlanCommandTest, AMeshIsNotCompleted) {
  const std::string json_path = TempPath("mesh_plan.json");
  const PlanRun r =
      Plan({std::string(FCGRASP_SOURCE_DIR) + "/data/025_mug.ply", "--json", json_path});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("single view")));
  const json j = ParseJson(ReadFile(json_path));
  EXPECT_EQ(j.at("pipeline").at("completion").get<std::string>(), "none");
  EXPECT_EQ(j.at("pipeline").at("predicted_points").get<int>(), 0);
  EXPECT_THAT(j.at("pipeline").at("completion_reason").get<std::string>(),
              HasSubstr("planned as given"));
}

// A one-sided view with no support: the message names the options that would complete it, and
// the refusal is at once (the necessary check), not after the time limit.
TEST(PlanCommandTest, AOneSidedViewWithoutSupportNamesTheMissingOption) {
  std::vector<Eigen::Vector3d> disc;
  for (double x = -0.03; x <= 0.03; x += 0.001) {
    for (double y = -0.03; y <= 0.03; y += 0.001) {
      if (std::hypot(x, y) < 0.03) disc.emplace_back(x, y, 0.0);
    }
  }
  const std::string view = WriteView("disc_view.pcd", disc, Eigen::Vector3d(0, 0, 0.5));
  const PlanRun r = Plan({view, "--time-limit", "60"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("single view: a single view with no support: not completed"));
  EXPECT_THAT(r.out, HasSubstr("no support to complete it from: remove the table under it "
                               "(--remove-plane) or give the up direction (--up X,Y,Z)"));
  EXPECT_THAT(r.out, HasSubstr("no force-closure grasp exists: every friction cone"));
}

// A removed "table" that is a face of the object itself (the mug alone, its bottom the largest
// plane) is said to be so, instead of planning on what it left.
TEST(PlanCommandTest, APlaneThatIsAFaceOfTheObjectIsNotTakenForATable) {
  const std::string mug = std::string(FCGRASP_SOURCE_DIR) + "/data/025_mug.ply";
  const PlanRun r = Plan({mug, "--normals", "estimate", "--remove-plane"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("the removed plane is not under the object"));
  EXPECT_THAT(r.err, HasSubstr("plan without --remove-plane"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // Over a real table the same check lets the scene through.
  const Eigen::Vector3d sensor(0.45, 0.1, 0.35);
  const std::string view = WriteView("can_on_table.pcd", TabletopView(0.03, 0.1, sensor), sensor);
  const PlanRun table = Plan({view, "--remove-plane", "--cluster", "largest"});
  EXPECT_THAT(table.err, ::testing::Not(HasSubstr("not under the object")));
}

// An object lower than twice the table clearance is refused with its height, at once.
TEST(PlanCommandTest, AnObjectTooFlatToGraspIsRefusedWithItsHeight) {
  const Eigen::Vector3d sensor(0.4, 0.0, 0.4);
  const std::string view =
      WriteView("coaster_view.pcd", TabletopView(0.04, 0.012, sensor), sensor);
  const PlanRun r = Plan({view, "--remove-plane", "--cluster", "largest", "--time-limit", "60"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("above the table, less than twice the table clearance 0.01: too "
                               "flat to grasp"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A lower clearance lets the same object through to the planner.
  const PlanRun lower = Plan({view, "--remove-plane", "--cluster", "largest", "--table-clearance",
                              "0.002", "--time-limit", "2"});
  EXPECT_THAT(lower.err, ::testing::Not(HasSubstr("too flat")));
}

}  // namespace
}  // namespace fcgrasp::apps
