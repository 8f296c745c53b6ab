// Median time and candidate count of one 4-finger grasp on the paper's 762-point sphere, over many
// seeds, for each alpha of the paper's Table II. Prints figures; asserts nothing.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/synthesis.h"

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 2000;
  const fcgrasp::ObjectModel sphere = fcgrasp::MakeSphere();
  std::printf(
      "one 4-finger grasp on the 762-point sphere, mu 0.5, m 3, Th0, nbpoints 100, %d seeds\n",
      runs);
  std::printf("%-6s %-16s %-16s %-14s %-14s\n", "alpha", "median_us", "median_candidates",
              "median_sets", "mean_us");
  for (double alpha : {0.0, 0.3, 0.6, 0.9}) {
    for (int variant = 0; variant < 3; ++variant) {
      const bool check = variant != 1;
      const bool classic = variant == 2;
      std::vector<double> us, candidates, sets;
      double total = 0.0;
      for (int seed = 1; seed <= runs; ++seed) {
        fcgrasp::SynthesisOptions o;
        o.alpha = alpha;
        o.seed = static_cast<std::uint64_t>(seed);
        o.reject_closing_first_contacts = check;
        if (classic) o.test = fcgrasp::ClosureTestKind::kClassic;
        const fcgrasp::SynthesisResult r = fcgrasp::PlanGrasps(sphere, o);
        if (r.grasps.size() != 1) {
          std::fprintf(stderr, "seed %d found no grasp\n", seed);
          return 1;
        }
        us.push_back(1000.0 * r.stats.elapsed_ms);
        total += 1000.0 * r.stats.elapsed_ms;
        candidates.push_back(static_cast<double>(r.stats.candidates_tested));
        sets.push_back(static_cast<double>(r.stats.iterations));
      }
      std::printf("%-6.1f %-16.1f %-16.0f %-14.0f %-14.1f %s\n", alpha, Median(us),
                  Median(candidates), Median(sets), total / runs,
                  classic ? "(classic qhull test, n-1 check on)"
                  : check ? "(n-1 closure check on)"
                          : "(n-1 closure check off)");
    }
  }
  return 0;
}
