#pragma once

// Command-line arguments: reading numbers, the usage errors they raise, and numbers as messages
// show them. The options themselves are declared in option_table.h.

#include <Eigen/Core>
#include <charconv>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace fcgrasp::cli {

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

/// `value` as a message shows it: the shortest text that ParseNumber reads back as exactly
/// `value` ("nan", "inf" and "-inf" for those).
inline std::string NumberText(double value) {
  char buf[32];  // the longest shortest form, "-2.2250738585072014e-308", has 24
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

/// `x` with exactly `digits` digits after the point ("0.5000"), for summaries.
inline std::string FixedText(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

/// "[x, y, z]" with NumberText's numbers, for messages.
inline std::string Vector3Text(const Eigen::Vector3d& v) {
  return "[" + NumberText(v.x()) + ", " + NumberText(v.y()) + ", " + NumberText(v.z()) + "]";
}

/// A UsageError "FLAG must be WHAT, got VALUE" unless `ok`.
template <typename T>
void Require(bool ok, const std::string& flag, const std::string& what, T value) {
  if (ok) return;
  std::ostringstream s;
  s << flag << " must be " << what << ", got " << value;
  throw UsageError(s.str());
}

}  // namespace fcgrasp::cli
