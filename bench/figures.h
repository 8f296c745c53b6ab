#pragma once

// What the benches print their figures with: medians, quantiles, fixed-point text, a target's
// verdict, and the JSON file.

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/json.h"

namespace fcgrasp::bench {

/// The q-quantile with linear interpolation between order statistics (0 for no value); q = 0.5
/// is the median, the mean of the two middle values for an even count.
inline double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(at);
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

inline double Median(std::vector<double> v) { return Quantile(std::move(v), 0.5); }

inline constexpr double kPi = 3.14159265358979323846;

/// An angle in radians, in degrees (the benches print angles in degrees).
inline double Degrees(double radians) { return radians * 180 / kPi; }

/// An angle in degrees, in radians.
inline double Radians(double degrees) { return degrees * kPi / 180; }

/// `x` with `digits` decimals.
inline std::string F(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

/// A target's verdict as the benches print it.
inline const char* Met(bool met) { return met ? "met" : "NOT met"; }

/// Writes `json` to `path` (nothing when empty), one member per line down to depth 2; false,
/// with one line naming the bench and the path on `err`, when it cannot be written.
inline bool WriteBenchJson(const std::string& path, const nlohmann::ordered_json& json,
                           const std::string& bench, std::ostream& err) {
  if (path.empty()) return true;
  std::ofstream f(path);
  f << cli::DumpJson(json, 2);
  if (!f) {
    err << "fcgrasp bench " << bench << ": cannot write '" << path << "'\n";
    return false;
  }
  return true;
}

}  // namespace fcgrasp::bench
