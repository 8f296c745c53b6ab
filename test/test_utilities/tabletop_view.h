#pragma once

// What a depth camera at `sensor` sees of a table with an upright cylinder on it, for the tests
// of single views (the tool's and the nodelet's): the table (z = 0, 0.4 m square, a 3 mm grid)
// and the cylinder's side and top (radius r, height h; h = 0 for no cylinder) where they face
// the sensor, a 1.5 mm grid, with Gaussian noise on every coordinate.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace fcgrasp::test {

inline std::vector<Eigen::Vector3d> TabletopView(double r, double h, const Eigen::Vector3d& sensor,
                                                 double noise = 0.0005, std::uint64_t seed = 11) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<Eigen::Vector3d> pts;
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    if (n.dot(sensor - p) <= 0) return;
    pts.push_back(p + Eigen::Vector3d(gauss(gen), gauss(gen), gauss(gen)));
  };
  for (double x = -0.2; x <= 0.2; x += 0.003) {
    for (double y = -0.2; y <= 0.2; y += 0.003) {
      if (std::hypot(x, y) > r) add({x, y, 0.0}, Eigen::Vector3d::UnitZ());
    }
  }
  if (h <= 0) return pts;
  const int around = static_cast<int>(2 * M_PI * r / 0.0015);
  for (int k = 0; k < around; ++k) {
    const double a = 2 * M_PI * k / around;
    const Eigen::Vector3d n(std::cos(a), std::sin(a), 0.0);
    for (double z = 0.0015; z < h; z += 0.0015) add(Eigen::Vector3d(r * n.x(), r * n.y(), z), n);
  }
  for (double x = -r; x <= r; x += 0.0015) {
    for (double y = -r; y <= r; y += 0.0015) {
      if (std::hypot(x, y) < r) add({x, y, h}, Eigen::Vector3d::UnitZ());
    }
  }
  return pts;
}

}  // namespace fcgrasp::test
