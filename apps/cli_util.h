#pragma once

// Small helpers the fcgrasp verbs share.

#include <Eigen/Core>
#include <charconv>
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
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw UsageError(flag + ": '" + text + "' is not a valid " +
                     (std::is_integral_v<T> ? "integer" : "number"));
  }
  return value;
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
