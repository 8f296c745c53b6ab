#include "apps/check_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/plan_command.h"
#include "cli/json.h"

namespace fcgrasp::apps {
namespace {

using cli::ParseJson;
using nlohmann::json;
using ::testing::HasSubstr;

struct VerbRun {
  int code;
  std::string out, err;
};

VerbRun Call(int (*verb)(const std::vector<std::string>&, std::ostream&, std::ostream&),
             std::vector<std::string> args) {
  std::ostringstream out, err;
  const int code = verb(args, out, err);
  return {code, out.str(), err.str()};
}

std::string Temp(const std::string& name, const std::string& text = "") {
  const std::string path = ::testing::TempDir() + "/" + name;
  if (!text.empty()) std::ofstream(path) << text;
  return path;
}

// plan --verify fills epsilon; check on the same file gives the same verdicts and epsilon.
TEST(CheckCommandTest, ChecksWhatPlanWroteAndAgreesWithVerify) {
  const std::string plan = Temp("plan.json");
  const VerbRun p = Call(RunPlan, {"--grasps", "4", "--verify", "--json", plan});
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_THAT(p.out, HasSubstr("exact: force closure, epsilon"));
  const VerbRun c = Call(RunCheck, {plan, "--json", "-"});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_THAT(c.err, HasSubstr("4 of 4 grasps are force closure"));
  std::ifstream f(plan);
  const json planned = ParseJson(std::string(std::istreambuf_iterator<char>(f), {}));
  const json checked = ParseJson(c.out);
  ASSERT_EQ(checked.at("grasps").size(), 4u);
  for (size_t g = 0; g < 4; ++g) {
    const json& r = checked.at("grasps")[g];
    EXPECT_TRUE(r.at("force_closure").get<bool>());
    EXPECT_GT(r.at("lp_margin").get<double>(), 0.0);
    EXPECT_TRUE(r.at("rank").is_number_integer());
    EXPECT_EQ(r.at("rank").get<int>(), 6);
    const double eps = planned.at("grasps")[g].at("epsilon").get<double>();
    EXPECT_GT(eps, 0.0);
    EXPECT_NEAR(r.at("epsilon").get<double>(), eps, 1e-12);
  }
  // The keys in their order.
  const nlohmann::ordered_json in_order = nlohmann::ordered_json::parse(c.out);
  std::vector<std::string> keys, grasp_keys;
  for (const auto& [k, unused] : in_order.items()) keys.push_back(k);
  for (const auto& [k, unused] : in_order.at("grasps")[0].items()) grasp_keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"input", "torque_reference", "torque_scale", "grasps",
                                            "timing_ms"}));
  EXPECT_EQ(grasp_keys, (std::vector<std::string>{"force_closure", "epsilon", "lp_margin", "rank",
                                                  "degeneracy"}));
  EXPECT_EQ(checked.at("input").get<std::string>(), plan);
  EXPECT_TRUE(checked.at("timing_ms").at("check").is_number());
}

TEST(CheckCommandTest, EdgesOptionalTorqueFrameOptionalAndNonClosingGraspsExitOne) {
  // Four contacts at a regular tetrahedron's vertices (close), then four on one plane (never
  // close). No edges: built from mu and cone_edges.
  const std::string file = Temp("hand.json", R"({
    "mu": 0.5, "cone_edges": 3,
    "grasps": [
      { "contacts": [ { "position": [1, 1, 1], "normal": [1, 1, 1] },
                      { "position": [1, -1, -1], "normal": [1, -1, -1] },
                      { "position": [-1, 1, -1], "normal": [-1, 1, -1] },
                      { "position": [-1, -1, 1], "normal": [-1, -1, 1] } ] },
      { "contacts": [ { "position": [0, 0, 1], "normal": [0, 0, 1] },
                      { "position": [1, 0, 1], "normal": [0, 0, 1] },
                      { "position": [0, 1, 1], "normal": [0, 0, 1] },
                      { "position": [1, 1, 1], "normal": [0, 0, 1] } ] } ] })");
  const VerbRun r = Call(RunCheck, {file});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("grasp 1: force closure (exact)"));
  EXPECT_THAT(r.out, HasSubstr("grasp 2: NOT force closure (exact), epsilon 0"));
  EXPECT_THAT(r.out, HasSubstr("centroid of the contacts"));
  EXPECT_THAT(r.out, HasSubstr("1 of 2 grasps are force closure"));
  // --mu overrides the file's: less friction, a smaller ball.
  const auto epsilon_with = [&](const std::string& mu) {
    const VerbRun j = Call(RunCheck, {file, "--mu", mu, "--json", "-"});
    return ParseJson(j.out).at("grasps")[0].at("epsilon").get<double>();
  };
  EXPECT_LT(epsilon_with("0.05"), epsilon_with("0.5"));
  EXPECT_GT(epsilon_with("0.05"), 0.0);
}

TEST(CheckCommandTest, BadFilesAndUsageExitTwoNamingTheProblem) {
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"{\"grasps\": [", "line 1, column 13: unexpected end of input"},
      {"{}", "missing JSON member \"grasps\""},
      {"{\"grasps\": 3}", "grasps: expected a JSON array, found number"},
      {R"({"mu": 0.5, "grasps": [{"contacts": [{"position": [0, 0], "normal": [0, 0, 1]}]}]})",
       "grasps[0].contacts[0].position: expected 3 numbers, found 2"},
      {R"({"mu": 0.5, "grasps": [{"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 0]}]}]})",
       "grasps[0].contacts[0].normal: zero length"},
      {R"({"grasps": [{"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1]}]}]})",
       "contacts without edges need mu"},
      {R"({"mu": -1, "grasps": [{"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1]}]}]})",
       "mu must be finite and > 0, got -1"},
      {R"({"mu": 0.5, "grasps": [{"contacts": [{"position": [0, 0, "x"], "normal": [0, 0, 1]}]}]})",
       "position[2]: expected a JSON number, found string"},
      {"[]", "top level: expected a JSON object, found array"},
      {R"({"grasps": [5]})", "grasps[0]: expected a JSON object, found number"},
      {R"({"grasps": [{}]})", "grasps[0]: missing JSON member \"contacts\""},
      {R"({"grasps": [{"contacts": {}}]})",
       "grasps[0].contacts: expected a JSON array, found object"},
      {R"({"grasps": [{"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "edges": [[1, 0]]}]}]})",
       "grasps[0].contacts[0].edges[0]: expected 3 numbers, found 2"},
      {R"({"grasps": [{"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "edges": []}]}]})",
       "grasps[0].contacts[0].edges: empty"},
      {R"({"mu": 0.5, "cone_edges": 2.5, "grasps": [{"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1]}]}]})",
       "cone_edges: expected an integer in [3, 128], got 2.5"},
      {R"({"mu": "x", "grasps": [{"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1]}]}]})",
       "mu: expected a JSON number, found string"},
      {R"({"torque_reference": [0, 0, 0], "torque_scale": 0, "grasps": []})",
       "torque_scale must be finite and > 0, got 0"},
      {"{\"grasps\": [],\n \"x\" 1}", "line 2, column "},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string file = Temp("bad" + std::to_string(i) + ".json", cases[i].text);
    const VerbRun r = Call(RunCheck, {file});
    EXPECT_EQ(r.code, 2) << cases[i].text;
    EXPECT_THAT(r.err, HasSubstr(cases[i].message)) << cases[i].text;
    EXPECT_THAT(r.err, HasSubstr("bad" + std::to_string(i) + ".json"));
  }
  EXPECT_EQ(Call(RunCheck, {}).code, 2);
  EXPECT_THAT(Call(RunCheck, {Temp("missing.json")}).err, HasSubstr("missing.json: cannot open (No such file or directory)"));
  EXPECT_THAT(Call(RunCheck, {"x.json", "--bogus"}).err, HasSubstr("unknown option '--bogus'"));
  EXPECT_EQ(Call(RunCheck, {"--help"}).code, 0);
}

TEST(CheckCommandTest, PlanWithTheClassicTestIsVerifiedToo) {
  const VerbRun p =
      Call(RunPlan, {"--test", "classic", "--grasps", "3", "--verify", "--json", "-"});
  ASSERT_EQ(p.code, 0) << p.err;
  const json j = ParseJson(p.out);
  for (const json& g : j.at("grasps")) {
    EXPECT_EQ(g.at("test").get<std::string>(), "classic");
    EXPECT_GT(g.at("epsilon").get<double>(), 0.0);
  }
  const VerbRun big = Call(RunPlan, {"--edges", "64", "--verify"});
  EXPECT_EQ(big.code, 2);
  EXPECT_THAT(big.err, HasSubstr("--verify needs the hull of fingers x edges = 256 wrenches"));
  const VerbRun bad = Call(RunPlan, {"--test", "hull"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err,
              HasSubstr("--test: unknown test 'hull' (known: basis, cone, cone-full, classic)"));
}

TEST(CheckCommandTest, PlanWithTheConeTestsNamesThemAndIsVerified) {
  for (const std::string test : {"cone", "cone-full"}) {
    double first_margins = 0.0;
    for (const bool deepest : {false, true}) {
      std::vector<std::string> args = {"--test", test, "--grasps", "4", "--verify", "--json", "-"};
      if (deepest) args.push_back("--deepest");
      const VerbRun p = Call(RunPlan, args);
      ASSERT_EQ(p.code, 0) << p.err;
      const json j = ParseJson(p.out);
      ASSERT_EQ(j.at("grasps").size(), 4u) << test;
      double margins = 0.0;
      for (const json& g : j.at("grasps")) {
        EXPECT_EQ(g.at("test").get<std::string>(), test);
        EXPECT_GT(g.at("epsilon").get<double>(), 0.0) << test;
        EXPECT_GT(g.at("test_margin").get<double>(), 0.0) << test;
        EXPECT_LE(g.at("test_margin").get<double>(), 1.0) << test;
        margins += g.at("test_margin").get<double>();
      }
      if (deepest) {
        EXPECT_GT(margins, first_margins) << test << ": --deepest kept shallower completions";
      } else {
        first_margins = margins;
      }
    }
  }
}

}  // namespace
}  // namespace fcgrasp::apps
