#pragma once

#include <Eigen/Core>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fcgrasp::internal {

/// "(x, y, z)" with enough digits to recognise the value in an error message.
template <typename Derived>
std::string FormatVector(const Eigen::MatrixBase<Derived>& v) {
  std::ostringstream out;
  out.precision(9);
  out << '(';
  for (Eigen::Index i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v(i);
  out << ')';
  return out.str();
}

/// Streams all arguments into one message and throws std::invalid_argument with it.
template <typename... Args>
[[noreturn]] void ThrowInvalid(const Args&... args) {
  std::ostringstream out;
  out.precision(9);
  (out << ... << args);
  throw std::invalid_argument(out.str());
}

}  // namespace fcgrasp::internal
