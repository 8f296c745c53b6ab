// Time per call of the complete tests, on the same random grasps of the 762-point sphere
// (mu 0.5), in one run: medians in microseconds. Prints figures; asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <vector>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/classic_closure_test.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/filtered_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/lp_closure_test.h"

namespace {

using fcgrasp::WrenchMatrix;

std::vector<WrenchMatrix> RandomGrasps(int fingers, int m, int count) {
  const fcgrasp::ObjectModel sphere = fcgrasp::MakeSphere();
  const fcgrasp::FrictionCone cone(0.5, m);
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> pick(0, sphere.size() - 1);
  std::vector<WrenchMatrix> out;
  for (int g = 0; g < count; ++g) {
    WrenchMatrix w(6, fingers * m);
    for (int i = 0; i < fingers; ++i) {
      const int p = pick(rng);
      const Eigen::Matrix3Xd e = cone.Edges(sphere.normals().col(p));
      for (int j = 0; j < m; ++j) w.col(i * m + j) = sphere.WrenchAt(p, e.col(j));
    }
    out.push_back(w);
  }
  return out;
}

double MedianUs(const std::vector<WrenchMatrix>& sets,
                const std::function<void(const WrenchMatrix&)>& f) {
  std::vector<double> us;
  for (const WrenchMatrix& w : sets) {
    const auto t0 = std::chrono::steady_clock::now();
    f(w);
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
  return us[us.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 400;
  fcgrasp::ExactCheckOptions verdict, epsilon, margin;
  verdict.compute_epsilon = false;
  margin.compute_epsilon = false;
  margin.compute_lp_margin = true;
  std::printf("median time per call (us), random grasps of the 762-point sphere, mu 0.5\n");
  std::printf("%-28s %12s %12s %12s\n", "test", "3 fingers m3", "4 fingers m3", "4 fingers m8");
  const std::vector<WrenchMatrix> sets[3] = {RandomGrasps(3, 3, count), RandomGrasps(4, 3, count),
                                             RandomGrasps(4, 8, count / 4)};
  struct Row {
    const char* name;
    std::function<void(const WrenchMatrix&)> f;
  };
  const std::vector<Row> rows = {
      {"LpClosureTest (double LP)", [](const WrenchMatrix& w) { fcgrasp::LpClosureTest(w); }},
      {"ClassicClosureTest (qhull)", [](const WrenchMatrix& w) { fcgrasp::ClassicClosureTest(w); }},
      {"exact verdict",
       [&](const WrenchMatrix& w) { fcgrasp::ExactClosureChecker(verdict).Check(w); }},
      {"exact verdict + epsilon",
       [&](const WrenchMatrix& w) { fcgrasp::ExactClosureChecker(epsilon).Check(w); }},
      {"filtered verdict + epsilon",
       [&](const WrenchMatrix& w) { fcgrasp::FilteredClosureChecker(epsilon).Check(w); }},
      {"exact LP margin",
       [&](const WrenchMatrix& w) { fcgrasp::ExactClosureChecker(margin).Check(w); }},
  };
  for (const Row& row : rows) {
    std::printf("%-28s %12.1f %12.1f %12.1f\n", row.name, MedianUs(sets[0], row.f),
                MedianUs(sets[1], row.f), MedianUs(sets[2], row.f));
  }
  return 0;
}
