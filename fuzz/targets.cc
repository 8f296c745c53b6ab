#include "targets.h"

#include <string>

#include "fuzz_util.h"

namespace fcgrasp::fuzz {

int RunTarget(std::string_view target, const uint8_t* data, size_t size) {
  constexpr std::string_view kLoad = "fuzz_load_";
  if (target.substr(0, kLoad.size()) == kLoad) {
    return LoadSurfaceTarget(target.substr(kLoad.size()), data, size);
  }
  if (target == "fuzz_planner") return PlannerTarget(data, size);
#ifdef FCGRASP_FUZZ_CLOUD
  if (target == "fuzz_cloud") return CloudTarget(data, size);
#endif
  Violated("unknown fuzz target " + std::string(target));
}

}  // namespace fcgrasp::fuzz
