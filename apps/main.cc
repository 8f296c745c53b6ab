// The fcgrasp command-line tool: `fcgrasp VERB [ARGS]`.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apps/check_command.h"
#include "apps/pipeline.h"
#include "apps/plan_command.h"
#ifdef FCGRASP_WITH_BENCH
#include "bench/paper_bench.h"
#endif
#include "fcgrasp/process_memory.h"

namespace {

constexpr const char* kUsage =
    "usage: fcgrasp VERB [ARGS]\n"
    "verbs:\n"
    "  plan    compute n-finger force-closure grasps of an object (fcgrasp plan --help)\n"
    "  check   decide force closure exactly for the grasps of a JSON file (fcgrasp check --help)\n"
    "  bench   reproduce the paper's tables next to the classic method (fcgrasp bench --help),\n"
    "          or measure the front end on ../shared/data (fcgrasp bench frontend --help)\n"
    "          and single depth views of it (fcgrasp bench singleview --help),\n"
    "          or the reference hand on its meshes (fcgrasp bench hand --help)\n";

}  // namespace

int main(int argc, char** argv) {
  // Usage errors are one line, like every other error; --help prints the usage.
  if (argc < 2) {
    std::cerr << "fcgrasp: no verb given (known: plan, check, bench; see fcgrasp --help)\n";
    return 2;
  }
  const std::string verb = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (verb == "--help" || verb == "-h" || verb == "help") {
    std::cout << kUsage;
    return 0;
  }
  // One cloud's buffers after another, and the benches' hundreds: freed memory is reused
  // rather than mapped again (process_memory.h has the measurement).
  fcgrasp::KeepFreedMemory();
  try {
    if (verb == "plan") return fcgrasp::apps::RunPlan(args, std::cout, std::cerr);
    if (verb == "check") return fcgrasp::apps::RunCheck(args, std::cout, std::cerr);
    if (verb == "bench") {
      if (!args.empty() && args[0] == "frontend") {
        return fcgrasp::apps::Pipeline().run_bench_frontend(args, std::cout, std::cerr);
      }
      if (!args.empty() && args[0] == "singleview") {
        return fcgrasp::apps::Pipeline().run_bench_singleview(args, std::cout, std::cerr);
      }
      if (!args.empty() && args[0] == "hand") {
        return fcgrasp::apps::Pipeline().run_bench_hand(args, std::cout, std::cerr);
      }
#ifdef FCGRASP_WITH_BENCH
      return fcgrasp::bench::RunBenchPaper(args, std::cout, std::cerr);
#else
      std::cerr << fcgrasp::apps::kNoBenchmarks;
      return 2;
#endif
    }
  } catch (const std::exception& e) {
    // Bad input is reported by the verbs themselves; this is for what no check foresaw.
    std::cerr << "fcgrasp " << verb << ": error: " << e.what() << "\n";
    return 2;
  }
  std::cerr << "fcgrasp: unknown verb '" << verb
            << "' (known: plan, check, bench; see fcgrasp --help)\n";
  return 2;
}
