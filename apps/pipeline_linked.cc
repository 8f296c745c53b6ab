// The point-cloud stages linked into the program: the table the plugin exports, and Pipeline()
// for the programs that link them (the tests).
#include "apps/pipeline.h"
#include "bench/frontend_bench.h"
#include "bench/singleview_bench.h"

namespace fcgrasp::apps {

const PipelineFunctions& LinkedPipeline() {
  static const PipelineFunctions functions{&frontend::PrepareViews, &bench::RunBenchFrontend,
                                           &bench::RunBenchSingleView, &LoadHandPlacer};
  return functions;
}

const PipelineFunctions& Pipeline() { return LinkedPipeline(); }

}  // namespace fcgrasp::apps
