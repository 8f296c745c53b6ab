// Google Benchmark micro-benchmarks of the pieces the paper's timing is made of:
//   build/bin/fcgrasp_micro_benchmarks [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/candidate_kernel.h"
#include "fcgrasp/cone_closure_test.h"
#include "fcgrasp/classic_closure_test.h"
#include "fcgrasp/closure_test.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/grasp_robustness.h"
#include "fcgrasp/lp_closure_test.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp {
namespace {

const ObjectModel& Sphere() {
  static const ObjectModel sphere = MakeSphere();
  return sphere;
}

// Wrenches of `count` random contact sets of `fingers` contacts with m edges.
std::vector<WrenchMatrix> Sets(int fingers, int m, int count = 64) {
  const FrictionCone cone(0.5, m);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, Sphere().size() - 1);
  std::vector<WrenchMatrix> sets;
  while (static_cast<int>(sets.size()) < count) {
    WrenchMatrix w(6, fingers * m);
    for (int i = 0; i < fingers; ++i) {
      const int p = pick(rng);
      const Eigen::Matrix3Xd e = cone.Edges(Sphere().normals().col(p));
      for (int j = 0; j < m; ++j) w.col(i * m + j) = Sphere().WrenchAt(p, e.col(j));
    }
    sets.push_back(w);
  }
  return sets;
}

void BM_SufficientTestPerCandidate(benchmark::State& state) {
  const WrenchMatrix w = Sets(3, 3, 1)[0];
  const SufficientClosureTest test(FindBestBasis(w, 3));
  WrenchMatrix gammas(6, Sphere().size());
  for (int c = 0; c < Sphere().size(); ++c)
    gammas.col(c) = Sphere().WrenchAt(c, -Sphere().normals().col(c));
  for (auto _ : state) {
    int accepted = 0;
    for (int c = 0; c < gammas.cols(); ++c) accepted += test.Accepts(gammas.col(c));
    benchmark::DoNotOptimize(accepted);
  }
  state.SetItemsProcessed(state.iterations() * gammas.cols());
}
BENCHMARK(BM_SufficientTestPerCandidate);

// The candidate kernels at one SIMD target (the argument: 0 scalar, 1 SSE4, 2 AVX2, 3 AVX-512),
// over the sphere's 762 unit normal-force wrenches: contiguous blocks of 64 (the figure the
// paper's benchmark quotes) or gathered in a random order (as the planner draws them). A target
// this CPU lacks is skipped.
bool UseTarget(benchmark::State& state) {
  const auto target = static_cast<SimdTarget>(state.range(0));
  const std::vector<SimdTarget> supported = SupportedSimdTargets();
  if (std::find(supported.begin(), supported.end(), target) == supported.end()) {
    state.SkipWithError("target not supported on this CPU");
    return false;
  }
  CapSimdTarget(target);
  state.SetLabel(ToString(ActiveSimdTarget()));
  return true;
}

struct KernelInput {
  Matrix6d inverse;
  WrenchMatrix facets;
  std::vector<int> order;
};

const KernelInput& Kernel() {
  static const KernelInput input = [] {
    KernelInput k;
    // The first random set that does not close already, so that the cone test has facets.
    for (const WrenchMatrix& w : Sets(3, 3)) {
      const WrenchBasis basis = FindBestBasis(w, 3);
      const ConeClosureTest cone(w, basis.columns);
      if (cone.facets() == 0 || cone.overflowed()) continue;
      k.inverse = SufficientClosureTest(basis).inverse();
      k.facets = cone.facet_normals();
      break;
    }
    k.order.resize(Sphere().size());
    for (int i = 0; i < Sphere().size(); ++i) k.order[i] = i;
    std::shuffle(k.order.begin(), k.order.end(), std::mt19937_64(3));
    return k;
  }();
  return input;
}

template <bool kCone, bool kGathered>
void BM_CandidateKernel(benchmark::State& state) {
  if (!UseTarget(state)) return;
  const KernelInput& k = Kernel();
  const CandidateWrenches& c = Sphere().candidate_wrenches();
  const int n = c.size();
  for (auto _ : state) {
    std::uint64_t any = 0;
    for (int first = 0; first < n; first += kCandidateBlock) {
      const int count = std::min(kCandidateBlock, n - first);
      if (kGathered) {
        any ^= kCone ? ConeAcceptsBlock(k.facets, c, k.order.data() + first, count)
                     : SufficientAcceptsBlock(k.inverse, c, k.order.data() + first, count);
      } else {
        any ^= kCone ? ConeAcceptsRange(k.facets, c, first, count)
                     : SufficientAcceptsRange(k.inverse, c, first, count);
      }
    }
    benchmark::DoNotOptimize(any);
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["ns_per_candidate"] = benchmark::Counter(
      static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate |
                                                       benchmark::Counter::kInvert);
  if (kCone) state.counters["facets"] = static_cast<double>(k.facets.cols());
  CapSimdTarget(SimdTarget::kAvx512);
}
BENCHMARK_TEMPLATE(BM_CandidateKernel, false, false)->DenseRange(0, 3)->ArgName("target");
BENCHMARK_TEMPLATE(BM_CandidateKernel, false, true)->DenseRange(0, 3)->ArgName("target");
BENCHMARK_TEMPLATE(BM_CandidateKernel, true, false)->DenseRange(0, 3)->ArgName("target");
BENCHMARK_TEMPLATE(BM_CandidateKernel, true, true)->DenseRange(0, 3)->ArgName("target");

void BM_FindBestBasis(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const std::vector<WrenchMatrix> sets = Sets(3, m);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(FindBestBasis(sets[i++ % sets.size()], m));
}
BENCHMARK(BM_FindBestBasis)->Arg(3)->Arg(8);

void BM_FirstFingersClosureCheck(benchmark::State& state) {
  const std::vector<WrenchMatrix> sets = Sets(3, 3);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(LpClosureTest(sets[i++ % sets.size()]));
}
BENCHMARK(BM_FirstFingersClosureCheck);

void BM_ClassicHullPerCandidate(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const std::vector<WrenchMatrix> sets = Sets(4, m);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ClassicClosureTest(sets[i++ % sets.size()]));
}
BENCHMARK(BM_ClassicHullPerCandidate)->Arg(3)->Arg(8)->Unit(benchmark::kMicrosecond);

void BM_ExactEpsilon(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const std::vector<WrenchMatrix> sets = Sets(4, m, 16);
  const ExactClosureChecker checker;
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.Check(sets[i++ % sets.size()]));
}
BENCHMARK(BM_ExactEpsilon)->Arg(3)->Arg(8)->Unit(benchmark::kMicrosecond);

// One 4-finger grasp: a call that plans 100 grasps, reported per grasp.
void BM_OneGrasp(benchmark::State& state) {
  SynthesisOptions o;
  o.alpha = 0.0;
  o.grasps = 100;
  o.measure_robustness = false;  // the paper's loop alone (BM_GraspRobustness times the rest)
  o.cone_edges = static_cast<int>(state.range(0));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    o.seed = seed++;
    benchmark::DoNotOptimize(PlanGrasps(Sphere(), o));
  }
  state.SetItemsProcessed(state.iterations() * o.grasps);
}
BENCHMARK(BM_OneGrasp)->Arg(3)->Arg(8)->Unit(benchmark::kMillisecond);

// min_mu and normal_tolerance of one 4-finger grasp (the bisection on the complete LP).
void BM_GraspRobustness(benchmark::State& state) {
  SynthesisOptions o;
  o.alpha = 0.0;
  o.grasps = 64;
  o.cone_edges = static_cast<int>(state.range(0));
  o.measure_robustness = false;
  const SynthesisResult r = PlanGrasps(Sphere(), o);
  size_t i = 0;
  for (auto _ : state) {
    const Grasp& g = r.grasps[i++ % r.grasps.size()];
    benchmark::DoNotOptimize(MeasureGraspRobustness(Sphere(), g.contacts, o.mu, o.cone_edges));
  }
}
BENCHMARK(BM_GraspRobustness)->Arg(3)->Arg(8)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace fcgrasp

BENCHMARK_MAIN();
