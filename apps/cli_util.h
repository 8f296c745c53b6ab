#pragma once

// Small helpers the fcgrasp verbs share.

#include <Eigen/Core>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "apps/json.h"

namespace fcgrasp::apps {

/// A usage error: the verb prints it with a pointer to --help and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The whole of `text` as a number, or a UsageError naming the flag and the text.
template <typename T>
T ParseNumber(const std::string& flag, const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (!text.empty() && ptr == end && ec == std::errc::result_out_of_range) {
    throw UsageError(flag + ": '" + text + "' is out of range");
  }
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw UsageError(flag + ": '" + text + "' is not a valid " +
                     (std::is_unsigned_v<T> ? "non-negative integer"
                                            : (std::is_integral_v<T> ? "integer" : "number")));
  }
  return value;
}

/// A UsageError "FLAG must be WHAT, got VALUE" unless `ok`.
template <typename T>
void Require(bool ok, const std::string& flag, const std::string& what, T value) {
  if (ok) return;
  std::ostringstream s;
  s << flag << " must be " << what << ", got " << value;
  throw UsageError(s.str());
}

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
                     (fs::exists(parent, ec) ? "'" + parent.string() + "' is not a directory"
                                             : "directory '" + parent.string() +
                                                   "' does not exist"));
  }
}

/// Writes `text` to `path`; on failure one line "cannot write 'PATH' (REASON)" for the caller to
/// prefix, else empty.
inline std::string WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) return "cannot write '" + path + "' (" + std::strerror(errno) + ")";
  f << text;
  f.close();
  if (!f) return "cannot write '" + path + "' (write error)";
  return "";
}

/// Walks a verb's arguments: `while (cursor.Next())`, then `cursor.arg()`, and for options that
/// take a value `cursor.Value()` or `cursor.Number<T>()` (UsageErrors name the flag).
class ArgCursor {
 public:
  explicit ArgCursor(const std::vector<std::string>& args, size_t first = 0)
      : args_(args), next_(first) {}
  bool Next() {
    if (next_ >= args_.size()) return false;
    current_ = next_++;
    return true;
  }
  const std::string& arg() const { return args_[current_]; }
  bool IsHelp() const { return arg() == "--help" || arg() == "-h"; }
  const std::string& Value() {
    if (next_ >= args_.size()) throw UsageError(arg() + " needs a value");
    return args_[next_++];
  }
  template <typename T>
  T Number() {
    const std::string& flag = arg();
    return ParseNumber<T>(flag, Value());
  }

 private:
  const std::vector<std::string>& args_;
  size_t next_;
  size_t current_ = 0;
};

/// "[x, y, z]" with shortest round-trip numbers.
inline std::string JsonVector3(const Eigen::Vector3d& v) {
  return "[" + JsonNumber(v.x()) + ", " + JsonNumber(v.y()) + ", " + JsonNumber(v.z()) + "]";
}

}  // namespace fcgrasp::apps
