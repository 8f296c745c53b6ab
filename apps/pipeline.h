#pragma once

// The point-cloud stages of the front end: the one part of the tool that needs PCL.

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "apps/hand_placer.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::apps {

/// What the tool calls of the PCL front end: frontend::PrepareViews (plan on a file) and the
/// frontend benchmarks; and of the hand library, LoadHandPlacer (plan --hand). PCL's libraries cost 0.1 s of dynamic relocation at every start of a
/// program that links them, so the fcgrasp executable loads these from a plugin
/// (fcgrasp_pipeline.so, pipeline_plugin.cc) the first time a command needs them, and
/// `plan --object`, `check`, `bench paper` and `--help` start without PCL. The tests link them
/// directly (pipeline_linked.cc, which the plugin holds too).
struct PipelineFunctions {
  frontend::PreparedObject (*prepare_views)(const std::vector<frontend::Surface>& views,
                                            const frontend::PipelineOptions& options);
  int (*run_bench_frontend)(const std::vector<std::string>& args, std::ostream& out,
                            std::ostream& err);
  int (*run_bench_singleview)(const std::vector<std::string>& args, std::ostream& out,
                              std::ostream& err);
  /// `fcgrasp bench hand` (bench/hand_bench.h), or a line saying this build has no hand.
  int (*run_bench_hand)(const std::vector<std::string>& args, std::ostream& out,
                        std::ostream& err);
  /// LoadHandPlacer (hand_placer.h): the hand library, for `plan --hand`.
  std::unique_ptr<HandPlacer> (*load_hand)(const std::string& path,
                                           const std::vector<std::string>& tips);
};

/// What `fcgrasp bench` says in a build without the benchmarks (FCGRASP_BUILD_BENCH=OFF).
inline constexpr const char* kNoBenchmarks =
    "fcgrasp bench: this build of fcgrasp has no benchmarks (configured with "
    "-DFCGRASP_BUILD_BENCH=OFF, as ./dev.sh demo does; ./dev.sh build builds them)\n";

/// The functions, from the plugin or linked in, whichever this program was built with. Throws
/// std::runtime_error naming the plugin's path and the loader's reason when it cannot be
/// loaded.
const PipelineFunctions& Pipeline();

/// The linked-in table (pipeline_linked.cc), which the plugin exports.
const PipelineFunctions& LinkedPipeline();

}  // namespace fcgrasp::apps
