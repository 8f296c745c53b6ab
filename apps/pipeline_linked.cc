// The point-cloud stages linked into the program (the tests), and the table the plugin exports.
#include "apps/pipeline.h"
#include "bench/frontend_bench.h"

namespace fcgrasp::apps {

const PipelineFunctions& LinkedPipeline() {
  static const PipelineFunctions functions{&frontend::PrepareViews, &bench::RunBenchFrontend};
  return functions;
}

}  // namespace fcgrasp::apps
