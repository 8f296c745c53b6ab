#pragma once

#include <cstdint>
#include <random>

namespace fcgrasp::internal {

/// Seeded generator with distributions written out here: std::uniform_*_distribution may differ
/// between standard libraries, and a seed must give the same grasps everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform integer in [0, n), n > 0, by rejection (no modulo bias).
  std::uint64_t UniformIndex(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x;
    do {
      x = engine_();
    } while (x >= limit);
    return x % n;
  }

  /// Uniform double in the open interval (0, 1).
  double UniformOpen() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace fcgrasp::internal
