#pragma once

// Output files: checked before any work, written at the end.

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "cli/arguments.h"

namespace fcgrasp::cli {

/// Checks before any work that an output file can be created: `path` is not a directory and its
/// directory exists (and is one). Throws a UsageError naming the flag, the path and the problem.
/// "-" (standard output) passes when `dash_is_stdout`.
inline void RequireWritable(const std::string& flag, const std::string& path,
                            bool dash_is_stdout = false) {
  namespace fs = std::filesystem;
  if (path.empty()) throw UsageError(flag + ": empty file name");
  if (dash_is_stdout && path == "-") return;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw UsageError(flag + ": '" + path + "' is a directory");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw UsageError(flag + ": cannot write '" + path + "': " +
                     (fs::exists(parent, ec)
                          ? "'" + parent.string() + "' is not a directory"
                          : "directory '" + parent.string() + "' does not exist"));
  }
}

/// Creates `path` and lets `write` fill it; on failure one line "cannot write 'PATH' (REASON)"
/// for the caller to prefix, else empty.
inline std::string WriteFile(const std::string& path,
                             const std::function<void(std::ostream&)>& write) {
  // A 1 MiB buffer, set before the file opens: a plan's 30 MB JSON then takes 30 writes, not
  // 4,000.
  std::vector<char> buffer(1 << 20);
  std::ofstream f;
  f.rdbuf()->pubsetbuf(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  f.open(path, std::ios::binary);
  if (!f) return "cannot write '" + path + "' (" + std::strerror(errno) + ")";
  write(f);
  f.close();
  if (!f) return "cannot write '" + path + "' (write error)";
  return "";
}

/// Writes `text` to `path`, as above.
inline std::string WriteFile(const std::string& path, const std::string& text) {
  return WriteFile(path, [&text](std::ostream& f) { f << text; });
}

}  // namespace fcgrasp::cli
