// Replays every committed fuzz input through its fuzz target (fuzz/targets.h), in every build:
// the seed corpora (fuzz/corpus/<target>/) and the inputs that once crashed a target
// (fuzz/regressions/<target>/, one file per crash found, named after what it broke). A target
// traps on a crash or a broken invariant, which fails this test with the fuzzer's message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "targets.h"

namespace fcgrasp::fuzz {
namespace {

namespace fs = std::filesystem;

struct Input {
  std::string target;  // fuzz_load_pcd, fuzz_cloud, fuzz_planner ...
  fs::path path;
};

std::vector<Input> CommittedInputs() {
  std::vector<Input> inputs;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path root = fs::path(FCGRASP_FUZZ_DIR) / kind;
    if (!fs::is_directory(root)) continue;
    for (const auto& dir : fs::directory_iterator(root)) {
      if (!dir.is_directory()) continue;
      for (const auto& file : fs::directory_iterator(dir.path())) {
        if (file.is_regular_file()) inputs.push_back({dir.path().filename().string(), file.path()});
      }
    }
  }
  std::sort(inputs.begin(), inputs.end(),
            [](const Input& a, const Input& b) { return a.path < b.path; });
  return inputs;
}

class FuzzRegressionTest : public ::testing::TestWithParam<Input> {};

TEST_P(FuzzRegressionTest, RunsCleanThroughItsTarget) {
  const Input& input = GetParam();
#ifndef FCGRASP_FUZZ_CLOUD
  if (input.target == "fuzz_cloud") GTEST_SKIP() << "built without sensor_msgs headers";
#endif
  std::ifstream in(input.path, std::ios::binary);
  ASSERT_TRUE(in) << input.path;
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(RunTarget(input.target, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()),
            0);
}

std::string Name(const ::testing::TestParamInfo<Input>& info) {
  std::string name = info.param.path.parent_path().parent_path().filename().string() + "_" +
                     info.param.target + "_" + info.param.path.filename().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Committed, FuzzRegressionTest, ::testing::ValuesIn(CommittedInputs()),
                         Name);

TEST(FuzzRegressionTest, EveryTargetHasSeeds) {
  for (const char* target : {"fuzz_load_pcd", "fuzz_load_ply", "fuzz_load_obj", "fuzz_load_stl",
                             "fuzz_load_off", "fuzz_load_xyz", "fuzz_cloud", "fuzz_planner"}) {
    const fs::path dir = fs::path(FCGRASP_FUZZ_DIR) / "corpus" / target;
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    EXPECT_FALSE(fs::is_empty(dir)) << dir;
  }
}

}  // namespace
}  // namespace fcgrasp::fuzz
