// Pipeline() for the fcgrasp executable: the point-cloud stages from the plugin, loaded on
// first use.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/pipeline.h"

namespace fcgrasp::apps {
namespace {

// Where the plugin is looked for: $FCGRASP_PIPELINE_PLUGIN, then beside the executable at the
// install layout's relative path (FCGRASP_PLUGIN_RELATIVE_PATH, set by CMake; the build tree
// has the same layout).
std::vector<std::string> Candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("FCGRASP_PIPELINE_PLUGIN"); env && *env) paths.push_back(env);
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    std::string dir(exe, static_cast<size_t>(n));
    dir.erase(dir.find_last_of('/') + 1);
    paths.push_back(dir + FCGRASP_PLUGIN_RELATIVE_PATH);
  }
  return paths;
}

const PipelineFunctions* Load() {
  std::string reasons;
  for (const std::string& path : Candidates()) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      reasons += (reasons.empty() ? "" : "; ") + std::string(why ? why : path);
      continue;
    }
    using Entry = const PipelineFunctions* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "fcgrasp_pipeline_functions"));
    if (!entry) {
      reasons += (reasons.empty() ? "" : "; ") + path + " has no fcgrasp_pipeline_functions";
      continue;
    }
    return entry();
  }
  throw std::runtime_error("cannot load the point-cloud front end (" + reasons +
                           "); set FCGRASP_PIPELINE_PLUGIN to the path of fcgrasp_pipeline.so");
}

}  // namespace

const PipelineFunctions& Pipeline() {
  static std::once_flag once;
  static const PipelineFunctions* functions = nullptr;
  std::call_once(once, [] { functions = Load(); });
  return *functions;
}

}  // namespace fcgrasp::apps
