// The point-cloud stages linked into the program: the table the plugin exports, and Pipeline()
// for the programs that link them (the tests).
#include "apps/pipeline.h"
#include "bench/frontend_bench.h"
#include "bench/singleview_bench.h"

#include <ostream>

#ifdef FCGRASP_WITH_HAND
#include "bench/hand_bench.h"
#endif

namespace fcgrasp::apps {
namespace {

int BenchHand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
#ifdef FCGRASP_WITH_HAND
  return bench::RunBenchHand(args, out, err);
#else
  (void)args;
  (void)out;
  err << "fcgrasp bench hand: this build of fcgrasp has no hand library (hand/ is built with "
         "the project's own build, ./dev.sh build, not in a catkin workspace)\n";
  return 2;
#endif
}

}  // namespace

const PipelineFunctions& LinkedPipeline() {
  static const PipelineFunctions functions{&frontend::PrepareViews, &bench::RunBenchFrontend,
                                           &bench::RunBenchSingleView, &BenchHand,
                                           &LoadHandPlacer};
  return functions;
}

const PipelineFunctions& Pipeline() { return LinkedPipeline(); }

}  // namespace fcgrasp::apps
