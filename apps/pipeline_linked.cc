// The point-cloud stages linked into the program: the table the plugin exports, and Pipeline()
// for the programs that link them (the tests).
#include "apps/pipeline.h"

#include <ostream>

#ifdef FCGRASP_WITH_BENCH
#include "bench/frontend_bench.h"
#include "bench/singleview_bench.h"
#endif
#if defined(FCGRASP_WITH_BENCH) && defined(FCGRASP_WITH_HAND)
#include "bench/hand_bench.h"
#endif

namespace fcgrasp::apps {
namespace {

#ifdef FCGRASP_WITH_BENCH
int BenchFrontend(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return bench::RunBenchFrontend(args, out, err);
}
int BenchSingleView(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return bench::RunBenchSingleView(args, out, err);
}
#else
int NoBenchmarks(const std::vector<std::string>&, std::ostream&, std::ostream& err) {
  err << kNoBenchmarks;
  return 2;
}
int (*const BenchFrontend)(const std::vector<std::string>&, std::ostream&, std::ostream&) =
    &NoBenchmarks;
int (*const BenchSingleView)(const std::vector<std::string>&, std::ostream&, std::ostream&) =
    &NoBenchmarks;
#endif

int BenchHand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
#if defined(FCGRASP_WITH_BENCH) && defined(FCGRASP_WITH_HAND)
  return bench::RunBenchHand(args, out, err);
#else
  (void)args;
  (void)out;
#ifdef FCGRASP_WITH_BENCH
  err << "fcgrasp bench hand: " << kNoHandLibrary << "\n";
#else
  err << kNoBenchmarks;
#endif
  return 2;
#endif
}

}  // namespace

const PipelineFunctions& LinkedPipeline() {
  static const PipelineFunctions functions{&frontend::PrepareViews, BenchFrontend,
                                           BenchSingleView, &BenchHand, &LoadHandPlacer};
  return functions;
}

const PipelineFunctions& Pipeline() { return LinkedPipeline(); }

}  // namespace fcgrasp::apps
