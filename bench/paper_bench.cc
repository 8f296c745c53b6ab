#include "bench/paper_bench.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "cli/arguments.h"
#include "cli/option_table.h"
#include "cli/json.h"
#include "cli/output_file.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/candidate_kernel.h"
#include "fcgrasp/classic_closure_test.h"
#include "fcgrasp/closure_test.h"
#include "fcgrasp/cone_closure_test.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/lp_closure_test.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::bench {
namespace {

using cli::UsageError;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

struct Sizes {
  int quantile_sets;   // random first-contact sets whose qualities define Th1..Th4
  int table1_sets;     // first-contact sets per threshold, each against all 759 candidates
  int t2_new;          // grasps per alpha, ours (the headline: one call of >= 10,000 in full)
  int t2_classic;      // grasps per alpha, classic
  int t3_grasps;       // grasps per threshold and method for the epsilon means
  int fig4_new;        // grasps per threshold, ours
  int fig4_classic;    // grasps per threshold, classic
  int speedup_grasps;  // grasps for the thread speed-up
  int m8_new;          // grasps at m = 8, ours
  int m8_classic;      // grasps at m = 8, classic
};

constexpr Sizes kFull{4000, 300, 10000, 300, 300, 1000, 150, 20000, 1000, 40};
constexpr Sizes kQuick{300, 4, 100, 10, 10, 50, 5, 400, 20, 2};

// The paper's numbers (Tables I-III), printed next to ours.
constexpr double kPaperClassicI[5] = {315, 349, 366, 392, 419};
constexpr double kPaperNewI[5] = {59, 82, 96, 118, 149};
constexpr double kPaperClassicII[4] = {4.07, 3.99, 4.07, 4.06};
constexpr double kPaperNewII[4] = {1.23, 1.09, 0.99, 0.90};
constexpr double kPaperClassicIII[5] = {0.0689, 0.0700, 0.0731, 0.0826, 0.0955};
constexpr double kPaperNewIII[5] = {0.1431, 0.1445, 0.1458, 0.1545, 0.1627};
constexpr double kAlphas[4] = {0.0, 0.3, 0.6, 0.9};

struct FirstSet {
  std::array<int, 3> contacts;
  WrenchMatrix wrenches;
  WrenchBasis best;
};

// A random first-contact set of the sphere that the paper's loop would keep: not already force
// closure, best basis at least `threshold` (any three distinct sphere points are non-aligned).
FirstSet DrawFirstSet(const ObjectModel& sphere, const FrictionCone& cone, double threshold,
                      std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(0, sphere.size() - 1);
  for (;;) {
    FirstSet f;
    f.contacts = {pick(rng), pick(rng), pick(rng)};
    if (f.contacts[0] == f.contacts[1] || f.contacts[0] == f.contacts[2] ||
        f.contacts[1] == f.contacts[2])
      continue;
    f.wrenches.resize(6, 9);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Matrix3Xd e = cone.Edges(sphere.normals().col(f.contacts[i]));
      for (int j = 0; j < 3; ++j)
        f.wrenches.col(3 * i + j) = sphere.WrenchAt(f.contacts[i], e.col(j));
    }
    f.best = FindBestBasis(f.wrenches, 3);
    if (f.best.quality < std::max(threshold, kMinBasisQuality)) continue;
    if (LpClosureTest(f.wrenches).force_closure) continue;
    return f;
  }
}

// Every usable basis of the 9 wrenches (the paper's completeness test uses all of them).
std::vector<SufficientClosureTest> AllBases(const WrenchMatrix& w) {
  std::vector<SufficientClosureTest> tests;
  for (unsigned mask = 0; mask < 512; ++mask) {
    if (__builtin_popcount(mask) != 6) continue;
    WrenchBasis b;
    int k = 0;
    for (int bit = 0; bit < 9; ++bit)
      if (mask >> bit & 1u) b.vectors.col(k++) = w.col(bit);
    b.quality = HypertetrahedronQuality(b.vectors);
    if (b.quality >= kMinBasisQuality) tests.emplace_back(b);
  }
  return tests;
}

struct Table1Row {
  double threshold = 0, classic = 0, all_bases = 0, best_basis = 0;
  double cone = 0, cone_full = 0;  // the complete cone tests: normal force, whole cone
  long false_positives = 0;  // a test of ours accepted, classic decided "not force closure"
  long qhull_undecided = 0;
  long candidates = 0;
  // Classic completions the whole-cone test rejected, and the largest qhull epsilon among them
  // (boundary cases have epsilon near 0).
  long cone_full_missed = 0, cone_full_missed_clear = 0;  // clear: qhull epsilon > 1e-9
  double cone_full_missed_max_epsilon = 0;
  // Acceptances of the cone tests re-decided by the exact checker (when asked), and how many
  // of them it rejected.
  long exact_checked = 0, exact_false_positives = 0;
};

struct Figure3Point {
  double quality;
  double mean_epsilon;  // of the classic method's force-closure completions
};

// `exact`: re-decide every acceptance of the cone tests with the exact checker.
Table1Row CompletenessRow(const ObjectModel& sphere, const FrictionCone& cone, double threshold,
                          int sets, std::mt19937_64& rng, std::vector<Figure3Point>* fig3,
                          bool exact) {
  Table1Row row;
  row.threshold = threshold;
  WrenchMatrix all(6, 12), with_force(6, 10);
  ExactCheckOptions verdict_only;
  verdict_only.compute_epsilon = false;
  const ExactClosureChecker checker(verdict_only);
  for (int s = 0; s < sets; ++s) {
    const FirstSet f = DrawFirstSet(sphere, cone, threshold, rng);
    const std::vector<SufficientClosureTest> bases = AllBases(f.wrenches);
    const SufficientClosureTest best(f.best);
    const ConeClosureTest facets(f.wrenches, f.best.columns);
    all.leftCols(9) = f.wrenches;
    with_force.leftCols(9) = f.wrenches;
    std::vector<double> epsilons;
    for (int c = 0; c < sphere.size(); ++c) {
      if (c == f.contacts[0] || c == f.contacts[1] || c == f.contacts[2]) continue;
      const Eigen::Matrix3Xd e = cone.Edges(sphere.normals().col(c));
      for (int j = 0; j < 3; ++j) all.col(9 + j) = sphere.WrenchAt(c, e.col(j));
      const ClassicTestResult q = ClassicClosureTest(all);
      const bool decided = q.status == QhullStatus::kOk || q.status == QhullStatus::kFlat;
      row.qhull_undecided += !decided;
      if (q.force_closure) {
        row.classic += 1;
        epsilons.push_back(q.epsilon);
      }
      const Wrench gamma = sphere.WrenchAt(c, -sphere.normals().col(c));
      const bool by_best = best.Accepts(gamma);
      bool by_any = by_best;
      for (size_t b = 0; b < bases.size() && !by_any; ++b) by_any = bases[b].Accepts(gamma);
      row.best_basis += by_best;
      row.all_bases += by_any;
      const bool by_cone = facets.TestForce(gamma).force_closure;
      const bool by_cone_full = facets.TestCone(all.rightCols(3)).force_closure;
      row.cone += by_cone;
      row.cone_full += by_cone_full;
      ++row.candidates;
      if ((by_any || by_cone || by_cone_full) && decided && !q.force_closure) ++row.false_positives;
      if (q.force_closure && !by_cone_full) {
        ++row.cone_full_missed;
        row.cone_full_missed_clear += q.epsilon > 1e-9;
        row.cone_full_missed_max_epsilon = std::max(row.cone_full_missed_max_epsilon, q.epsilon);
      }
      if (exact && by_cone_full) {
        ++row.exact_checked;
        row.exact_false_positives += !checker.Check(all).force_closure;
      }
      if (exact && by_cone) {
        with_force.col(9) = gamma;
        ++row.exact_checked;
        row.exact_false_positives += !checker.Check(with_force).force_closure;
      }
    }
    if (fig3) fig3->push_back({f.best.quality, Mean(epsilons)});
  }
  row.classic /= sets;
  row.all_bases /= sets;
  row.best_basis /= sets;
  row.cone /= sets;
  row.cone_full /= sets;
  return row;
}

struct Timing {
  // Per grasp: each grasp's own search time (Grasp::search_ms), one core.
  double mean_us = 0;
  double median_us = 0;
  double p95_us = 0;
  double wall_ms = 0;  // the whole PlanGrasps call
  double mean_epsilon = 0;
  int grasps = 0;
  // Grasps per second of wall time: what a user who asks for many grasps gets.
  double per_second() const { return wall_ms > 0 ? 1000.0 * grasps / wall_ms : 0.0; }
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

// Time per grasp (mean, median, p95 of the searches; one core) of one PlanGrasps call that asks
// `grasps` grasps, its wall time and, optionally, the mean exact epsilon.
Timing TimeGrasps(const ObjectModel& object, SynthesisOptions o, int grasps, bool epsilon) {
  o.grasps = grasps;
  o.threads = 1;
  o.time_limit_s = 300.0;
  const SynthesisResult r = PlanGrasps(object, o);
  Timing t;
  t.grasps = static_cast<int>(r.grasps.size());
  t.wall_ms = r.stats.elapsed_ms;
  std::vector<double> us, eps;
  const ExactClosureChecker checker;
  for (const Grasp& g : r.grasps) {
    us.push_back(1000.0 * g.search_ms);
    if (epsilon) eps.push_back(checker.Check(GraspWrenches(object, g)).epsilon);
  }
  t.mean_us = Mean(us);
  t.median_us = Median(us);
  t.p95_us = Quantile(us, 0.95);
  t.mean_epsilon = Mean(eps);
  return t;
}

ordered_json TimingJson(const Timing& t) {
  return {{"mean", t.mean_us}, {"median", t.median_us}, {"p95", t.p95_us}, {"grasps", t.grasps}};
}

SynthesisOptions Options(double alpha, double threshold, ClosureTestKind test, std::uint64_t seed,
                         bool deepest = false) {
  SynthesisOptions o;
  o.alpha = alpha;
  o.quality_threshold = threshold;
  o.test = test;
  o.seed = seed;
  o.deepest_completion = deepest;
  // The paper's loop finds grasps; their robustness figures are not part of what it times.
  o.measure_robustness = false;
  return o;
}

struct PerCandidate {
  // Nanoseconds per candidate of the block kernels (candidate_kernel.h), at the target in use
  // and capped to AVX2 and to the scalar reference; medians over the sets.
  double basis_ns = 0, basis_avx2_ns = 0, basis_scalar_ns = 0;  // the sufficient test (prop. 7)
  double cone_ns = 0, cone_avx2_ns = 0, cone_scalar_ns = 0;     // the cone test's facet scan
  double facets = 0;    // median facets of cone(W)
  double build_us = 0;  // median time to enumerate them, per first-contact set
  SimdTarget target = SimdTarget::kScalar;  // the target in use
};

// Both kernels over the sphere's unit normal-force wrenches, 64 contiguous candidates per call,
// on the same `sets` first-contact sets.
PerCandidate PerCandidateNs(const ObjectModel& sphere, const FrictionCone& cone, int sets,
                            std::mt19937_64& rng) {
  const CandidateWrenches& c = sphere.candidate_wrenches();
  const int n = c.size();
  auto scan_ns = [&](auto&& block) {
    std::vector<double> ns;
    std::uint64_t accepted = 0;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = Clock::now();
      for (int k = 0; k < 40; ++k) {
        for (int first = 0; first < n; first += kCandidateBlock)
          accepted ^= block(first, std::min(kCandidateBlock, n - first));
        // An empty asm that "changes" the bits: the compiler may not hoist the scan out of k.
        asm volatile("" : "+r"(accepted));
      }
      ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() /
                   (40.0 * n));
    }
    return Median(ns);
  };
  const SimdTarget best = ActiveSimdTarget();
  const std::vector<SimdTarget> supported = SupportedSimdTargets();
  const bool has_avx2 =
      std::find(supported.begin(), supported.end(), SimdTarget::kAvx2) != supported.end();
  std::vector<double> basis[3], cone_ns[3], facets, build_us;
  for (int s = 0; s < sets; ++s) {
    const FirstSet f = DrawFirstSet(sphere, cone, 0.0, rng);
    const SufficientClosureTest test(f.best);
    const auto t0 = Clock::now();
    const ConeClosureTest facet_test(f.wrenches, f.best.columns);
    build_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    facets.push_back(facet_test.facets());
    const SimdTarget targets[3] = {best, SimdTarget::kAvx2, SimdTarget::kScalar};
    for (int t = 0; t < 3; ++t) {
      if (t == 1 && !has_avx2) continue;
      CapSimdTarget(targets[t]);
      basis[t].push_back(scan_ns(
          [&](int first, int count) { return SufficientAcceptsRange(test.inverse(), c, first, count); }));
      cone_ns[t].push_back(scan_ns([&](int first, int count) {
        return ConeAcceptsRange(facet_test.facet_normals(), c, first, count);
      }));
    }
    CapSimdTarget(best);
  }
  PerCandidate r;
  r.basis_ns = Median(basis[0]);
  r.basis_avx2_ns = Median(basis[1]);
  r.basis_scalar_ns = Median(basis[2]);
  r.cone_ns = Median(cone_ns[0]);
  r.cone_avx2_ns = Median(cone_ns[1]);
  r.cone_scalar_ns = Median(cone_ns[2]);
  r.facets = Median(facets);
  r.build_us = Median(build_us);
  r.target = best;
  return r;
}

std::string Fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

bool Plot(const std::filesystem::path& dir, const std::string& name, const std::string& script,
          std::ostream& err) {
  const std::filesystem::path gp = dir / (name + ".gp");
  std::ofstream(gp) << "set terminal pngcairo size 900,600\nset output '"
                    << (dir / (name + ".png")).string()
                    << "'\nset datafile separator ','\nset key top left\nset grid\n"
                    << script;
  const std::string command = "gnuplot '" + gp.string() + "' 2>/dev/null";
  if (std::system(command.c_str()) != 0) {
    err << "fcgrasp bench: gnuplot failed or is missing (" << name
        << ".png not written; the CSV is there)\n";
    return false;
  }
  return true;
}

}  // namespace

namespace {

// The paper bench's options, acting on these.
cli::OptionTable PaperTable(std::filesystem::path* dir, std::string* json_path, bool* quick,
                            std::uint64_t* seed, int* threads) {
  cli::OptionTable t(
      "usage: fcgrasp bench paper [options]",
      "Reproduces the paper's Tables I-III and Figures 3-4 on the 762-point sphere (mu 0.5,\n"
      "m 3), ours and the classic qhull method in the same run, and measures the speed\n"
      "targets. Writes CSV, PNG plots and report.md to DIR (default bench_paper).\n"
      "The other benches: fcgrasp bench frontend|singleview|hand --help.",
      "");
  t.Group("options");
  t.Value("--out", "DIR", "where report.md, table1-3.csv and the figures go (default bench_paper)",
          [dir](const std::string& v) { *dir = v; });
  t.Value("--json", "FILE", "headline figures as JSON",
          [json_path](const std::string& v) { *json_path = v; });
  t.Flag("--quick", "small sample sizes (seconds, for tests); figures are then rough",
         [quick] { *quick = true; });
  t.Number("--seed", "S", "seed of every random draw (default 1)", seed);
  t.Number("--threads", "N", "threads for the speed-up measurement (default: all cores)", threads,
           cli::Range<int>{[](int n) { return n >= 0; }, ">= 0"});
  return t;
}

}  // namespace

std::string BenchUsage() {
  std::filesystem::path dir;
  std::string json_path;
  bool quick = false;
  std::uint64_t seed = 0;
  int threads = 0;
  return PaperTable(&dir, &json_path, &quick, &seed, &threads).Usage();
}

int RunBenchPaper(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::filesystem::path dir = "bench_paper";
  std::string json_path;
  bool quick = false;
  std::uint64_t seed = 1;
  int threads = 0;
  try {
    size_t a = 0;
    if (a < args.size() && args[a] == "paper")
      ++a;
    else if (!args.empty() && args[0] != "--help" && args[0] != "-h")
      throw UsageError("unknown benchmark '" + args[0] +
                       "' (known: paper, frontend, singleview, hand)");
    if (!PaperTable(&dir, &json_path, &quick, &seed, &threads)
             .Parse(std::vector<std::string>(args.begin() + a, args.end()))) {
      out << BenchUsage();
      return 0;
    }
    if (args.empty()) throw UsageError("which benchmark? (known: paper, frontend, singleview, hand)");
    std::filesystem::create_directories(dir);
    if (!json_path.empty()) cli::RequireWritable("--json", json_path);
  } catch (const UsageError& e) {
    err << "fcgrasp bench: " << e.what() << " (see fcgrasp bench --help)\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    err << "fcgrasp bench: cannot create '" << dir.string() << "': " << e.code().message() << "\n";
    return 2;
  }

  const auto start = Clock::now();
  const Sizes sz = quick ? kQuick : kFull;
  const ObjectModel sphere = MakeSphere();
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(seed);
  auto progress = [&](const std::string& what) {
    out << "[" << Fixed(std::chrono::duration<double>(Clock::now() - start).count(), 1) << " s] "
        << what << std::endl;
  };

  // Thresholds: quantiles 0.2 .. 0.8 of the best-basis quality of random first-contact sets.
  progress("thresholds from " + std::to_string(sz.quantile_sets) + " random first-contact sets");
  std::vector<double> qualities;
  for (int i = 0; i < sz.quantile_sets; ++i)
    qualities.push_back(DrawFirstSet(sphere, cone, 0.0, rng).best.quality);
  std::sort(qualities.begin(), qualities.end());
  std::array<double, 5> th{};
  for (int k = 1; k < 5; ++k) th[k] = qualities[qualities.size() * k / 5];

  // Table I and Figure 3.
  std::array<Table1Row, 5> t1;
  std::vector<Figure3Point> fig3;
  for (int k = 0; k < 5; ++k) {
    progress("Table I, Th" + std::to_string(k) + ": " + std::to_string(sz.table1_sets) +
             " first-contact sets x 759 candidates");
    t1[k] = CompletenessRow(sphere, cone, th[k], sz.table1_sets, rng, k == 0 ? &fig3 : nullptr,
                            /*exact=*/k == 0);
  }

  // Table II: time per grasp, Th0.
  progress("Table II: time per grasp, ours and classic, alpha 0 .. 0.9");
  std::array<Timing, 4> t2_new, t2_classic, t2_cone, t2_cone_full;
  for (int a = 0; a < 4; ++a) {
    t2_cone[a] = TimeGrasps(sphere, Options(kAlphas[a], 0.0, ClosureTestKind::kCone, seed),
                            sz.t2_new, false);
    t2_cone_full[a] = TimeGrasps(
        sphere, Options(kAlphas[a], 0.0, ClosureTestKind::kConeFull, seed), sz.t2_new, false);
    t2_new[a] = TimeGrasps(sphere, Options(kAlphas[a], 0.0, ClosureTestKind::kBasis, seed),
                           sz.t2_new, false);
    t2_classic[a] = TimeGrasps(sphere, Options(kAlphas[a], 0.0, ClosureTestKind::kClassic, seed),
                               sz.t2_classic, false);
  }

  // Table III and Figure 4.
  progress("Table III: mean epsilon at alpha 1; Figure 4: time per grasp against threshold");
  std::array<Timing, 5> t3_new, t3_classic, t3_cone, t3_cone_full, f4_new, f4_classic,
      f4_cone_full;
  for (int k = 0; k < 5; ++k) {
    t3_cone[k] =
        TimeGrasps(sphere, Options(1.0, th[k], ClosureTestKind::kCone, seed), sz.t3_grasps, true);
    t3_cone_full[k] = TimeGrasps(sphere, Options(1.0, th[k], ClosureTestKind::kConeFull, seed),
                                 sz.t3_grasps, true);
    f4_cone_full[k] = TimeGrasps(sphere, Options(0.0, th[k], ClosureTestKind::kConeFull, seed),
                                 sz.fig4_new, false);
    t3_new[k] =
        TimeGrasps(sphere, Options(1.0, th[k], ClosureTestKind::kBasis, seed), sz.t3_grasps, true);
    t3_classic[k] = TimeGrasps(sphere, Options(1.0, th[k], ClosureTestKind::kClassic, seed),
                               sz.t3_grasps, true);
    f4_new[k] =
        TimeGrasps(sphere, Options(0.0, th[k], ClosureTestKind::kBasis, seed), sz.fig4_new, false);
    f4_classic[k] = TimeGrasps(sphere, Options(0.0, th[k], ClosureTestKind::kClassic, seed),
                               sz.fig4_classic, false);
  }

  // Which completion to keep: the first accepted (the paper) or the deepest by the test's margin,
  // scanning nbpoints candidates (alpha 0), Th0.
  progress("selection: first accepted or deepest margin, alpha 0");
  constexpr ClosureTestKind kKinds[4] = {ClosureTestKind::kBasis, ClosureTestKind::kCone,
                                         ClosureTestKind::kConeFull, ClosureTestKind::kClassic};
  std::array<Timing, 4> sel_first, sel_deep;
  for (int t = 0; t < 4; ++t) {
    const int grasps = kKinds[t] == ClosureTestKind::kClassic ? sz.t2_classic : sz.t3_grasps;
    sel_first[t] = TimeGrasps(sphere, Options(0.0, 0.0, kKinds[t], seed), grasps, true);
    sel_deep[t] = TimeGrasps(sphere, Options(0.0, 0.0, kKinds[t], seed, true), grasps, true);
  }

  progress("per-candidate cost, m = 8, thread speed-up");
  const PerCandidate pc = PerCandidateNs(sphere, cone, quick ? 3 : 30, rng);
  const double per_candidate_ns = pc.basis_ns;
  SynthesisOptions m8 = Options(0.0, 0.0, ClosureTestKind::kBasis, seed);
  m8.cone_edges = 8;
  const Timing m8_new = TimeGrasps(sphere, m8, sz.m8_new, false);
  m8.test = ClosureTestKind::kCone;
  const Timing m8_cone = TimeGrasps(sphere, m8, sz.m8_new, false);
  m8.test = ClosureTestKind::kConeFull;
  const Timing m8_cone_full = TimeGrasps(sphere, m8, sz.m8_new, false);
  m8.test = ClosureTestKind::kClassic;
  const Timing m8_classic = TimeGrasps(sphere, m8, sz.m8_classic, false);

  // Thread speed-up: the median ratio of three alternating serial / parallel runs (the machine
  // is shared, one pair is noisy), each parallel run checked for the serial run's grasps. One
  // pair runs first, untimed in the median, and is reported on its own: the process's first
  // parallel run touches its helper's fresh memory (its malloc arena: about 6 MB of grasps for
  // 20,000), and on this machine's virtual cores took 101 ms where the next ones took 72-75.
  SynthesisOptions many = Options(0.0, 0.0, ClosureTestKind::kBasis, seed);
  many.grasps = sz.speedup_grasps;
  many.time_limit_s = 300.0;
  bool same = true;
  std::vector<double> ratios;
  double first_pair = 0.0;
  for (int rep = 0; rep < 4; ++rep) {
    many.threads = 1;
    const SynthesisResult serial = PlanGrasps(sphere, many);
    many.threads = threads;
    const SynthesisResult parallel = PlanGrasps(sphere, many);
    same = same && serial.grasps.size() == parallel.grasps.size();
    for (size_t i = 0; same && i < serial.grasps.size(); ++i)
      same = serial.grasps[i].contacts == parallel.grasps[i].contacts;
    const double ratio = serial.stats.elapsed_ms / parallel.stats.elapsed_ms;
    if (rep == 0) {
      first_pair = ratio;
    } else {
      ratios.push_back(ratio);
    }
  }
  const double speedup = Median(ratios);
  const int used_threads =
      threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());

  // Headline figures (Th0, alpha 0 for time; alpha 1 for epsilon, as Table III).
  const double new_us = t2_new[0].mean_us, classic_us = t2_classic[0].mean_us;
  const double ratio = new_us / classic_us;
  const double ratio_median = t2_new[0].median_us / t2_classic[0].median_us;
  const double grasps_per_second = t2_new[0].per_second();
  const double eps_ratio = t3_new[0].mean_epsilon / t3_classic[0].mean_epsilon;
  long false_positives = 0;
  for (const auto& row : t1) false_positives += row.false_positives;
  const double cone_us = t2_cone[0].mean_us, cone_full_us = t2_cone_full[0].mean_us;
  const double cone_completeness = t1[0].cone / t1[0].classic;
  const double cone_full_completeness = t1[0].cone_full / t1[0].classic;
  double cone_full_completeness_min = 1.0;
  for (const auto& row : t1)
    cone_full_completeness_min = std::min(cone_full_completeness_min, row.cone_full / row.classic);
  const double cone_candidate_ratio = pc.cone_ns / pc.basis_ns;

  // CSV files.
  {
    std::ofstream f(dir / "table1.csv");
    f << "threshold_index,threshold,classic,new_all_bases,new_best_basis,all_over_classic,"
         "best_over_classic,paper_classic,paper_new,cone,cone_full,cone_over_classic,"
         "cone_full_over_classic\n";
    for (int k = 0; k < 5; ++k)
      f << k << ',' << th[k] << ',' << t1[k].classic << ',' << t1[k].all_bases << ','
        << t1[k].best_basis << ',' << t1[k].all_bases / t1[k].classic << ','
        << t1[k].best_basis / t1[k].classic << ',' << kPaperClassicI[k] << ',' << kPaperNewI[k]
        << ',' << t1[k].cone << ',' << t1[k].cone_full << ',' << t1[k].cone / t1[k].classic << ','
        << t1[k].cone_full / t1[k].classic << '\n';
  }
  {
    std::ofstream f(dir / "table2.csv");
    f << "alpha,new_us,classic_us,new_over_classic,paper_new_ms,paper_classic_ms,cone_us,"
         "cone_full_us,new_median_us,classic_median_us,cone_median_us,cone_full_median_us\n";
    for (int a = 0; a < 4; ++a)
      f << kAlphas[a] << ',' << t2_new[a].mean_us << ',' << t2_classic[a].mean_us << ','
        << t2_new[a].mean_us / t2_classic[a].mean_us << ',' << kPaperNewII[a] << ','
        << kPaperClassicII[a] << ',' << t2_cone[a].mean_us << ',' << t2_cone_full[a].mean_us
        << ',' << t2_new[a].median_us << ',' << t2_classic[a].median_us << ','
        << t2_cone[a].median_us << ',' << t2_cone_full[a].median_us << '\n';
  }
  {
    std::ofstream f(dir / "table3.csv");
    f << "threshold_index,threshold,new_epsilon,classic_epsilon,new_over_classic,paper_new,"
         "paper_classic,cone_epsilon,cone_full_epsilon\n";
    for (int k = 0; k < 5; ++k)
      f << k << ',' << th[k] << ',' << t3_new[k].mean_epsilon << ',' << t3_classic[k].mean_epsilon
        << ',' << t3_new[k].mean_epsilon / t3_classic[k].mean_epsilon << ',' << kPaperNewIII[k]
        << ',' << kPaperClassicIII[k] << ',' << t3_cone[k].mean_epsilon << ','
        << t3_cone_full[k].mean_epsilon << '\n';
  }
  {
    std::ofstream f(dir / "selection.csv");
    f << "test,first_epsilon,deepest_epsilon,first_us,deepest_us\n";
    for (int t = 0; t < 4; ++t)
      f << ToString(kKinds[t]) << ',' << sel_first[t].mean_epsilon << ','
        << sel_deep[t].mean_epsilon << ',' << sel_first[t].mean_us << ','
        << sel_deep[t].mean_us << '\n';
  }
  {
    std::ofstream f(dir / "figure3.csv");
    f << "first_contact_quality,mean_epsilon_of_completions\n";
    for (const auto& p : fig3) f << p.quality << ',' << p.mean_epsilon << '\n';
  }
  {
    std::ofstream f(dir / "figure4.csv");
    f << "threshold,new_us,classic_us,cone_full_us\n";
    for (int k = 0; k < 5; ++k)
      f << th[k] << ',' << f4_new[k].mean_us << ',' << f4_classic[k].mean_us << ','
        << f4_cone_full[k].mean_us << '\n';
  }
  // Both figures are drawn even when the first fails.
  const bool figure3 =
      Plot(dir, "figure3",
           "set title 'Figure 3: mean epsilon of the force-closure completions'\n"
           "set xlabel 'basis quality of the first three contacts (eq. 4)'\n"
           "set ylabel 'mean epsilon (largest ball, qhull)'\n"
           "plot '" +
               (dir / "figure3.csv").string() +
               "' every ::1 using 1:2 with points pt 7 ps 0.6 title 'first-contact sets'\n",
           err);
  const bool figure4 =
      Plot(dir, "figure4",
           "set title 'Figure 4: time per 4-finger grasp against the threshold'\n"
           "set xlabel 'threshold (basis quality)'\nset ylabel 'mean time per grasp (us)'\n"
           "set logscale y\n"
           "plot '" +
               (dir / "figure4.csv").string() +
               "' every ::1 using 1:2 with linespoints lw 2 title 'ours (sufficient test)', '' "
               "every ::1 using 1:3 with linespoints lw 2 title 'classic (qhull)', '' every ::1 "
               "using 1:4 with linespoints lw 2 title 'cone-full (complete cone test)'\n",
           err);
  const bool plotted = figure3 && figure4;

  // Markdown report.
  std::ostringstream md;
  md << "# fcgrasp: the paper's experiments, reproduced\n\n"
     << "762-point sphere, mu 0.5, m 3, seed " << seed << (quick ? ", QUICK sizes" : "")
     << ", ours and the classic qhull method in the same run. Thresholds Th1..Th4 are the "
        "20/40/60/80% "
        "quantiles of the best-basis quality of "
     << sz.quantile_sets << " random first-contact sets: ";
  for (int k = 0; k < 5; ++k) md << (k ? ", " : "") << "Th" << k << " = " << Fixed(th[k], 4);
  md << ".\n\n## Table I: solutions per first-contact set (" << sz.table1_sets
     << " sets x 759 candidates per threshold)\n\n"
     << "| | Th0 | Th1 | Th2 | Th3 | Th4 |\n|---|---|---|---|---|---|\n| classic |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t1[k].classic, 1) << " |";
  md << "\n| ours, all bases |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t1[k].all_bases, 1) << " |";
  md << "\n| ours, best basis |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t1[k].best_basis, 1) << " |";
  md << "\n| all bases / classic |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(100 * t1[k].all_bases / t1[k].classic, 2) << "% |";
  md << "\n| best basis / classic |";
  for (int k = 0; k < 5; ++k)
    md << ' ' << Fixed(100 * t1[k].best_basis / t1[k].classic, 2) << "% |";
  md << "\n| cone test, normal force |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t1[k].cone, 1) << " |";
  md << "\n| cone test, whole cone (cone-full) |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t1[k].cone_full, 1) << " |";
  md << "\n| cone / classic |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(100 * t1[k].cone / t1[k].classic, 2) << "% |";
  md << "\n| cone-full / classic |";
  for (int k = 0; k < 5; ++k)
    md << ' ' << Fixed(100 * t1[k].cone_full / t1[k].classic, 2) << "% |";
  md << "\n| paper: classic / new / ratio |";
  for (int k = 0; k < 5; ++k)
    md << ' ' << kPaperClassicI[k] << " / " << kPaperNewI[k] << " / "
       << Fixed(100 * kPaperNewI[k] / kPaperClassicI[k], 2) << "% |";
  long missed = 0, missed_clear = 0, candidates = 0;
  double missed_eps = 0;
  for (const auto& row : t1) {
    missed += row.cone_full_missed;
    missed_clear += row.cone_full_missed_clear;
    candidates += row.candidates;
    missed_eps = std::max(missed_eps, row.cone_full_missed_max_epsilon);
  }
  md << "\n\nFalse positives (a test of ours accepted, qhull decided not force closure): "
     << false_positives << " over " << candidates << " candidates. Classic completions that "
     << "cone-full rejected: " << missed << " (largest qhull epsilon among them " << missed_eps
     << "). At Th0 every acceptance of the cone tests (" << t1[0].exact_checked << ", over "
     << t1[0].candidates << " candidates) was re-decided by the exact checker: "
     << t1[0].exact_false_positives << " not force closure."
     << "\n\n## Table II: mean time per grasp, Th0 (one core)\n\n"
     << "Each figure is the mean of one PlanGrasps call's per-grasp search times (ours: "
     << sz.t2_new << " grasps per call; classic: " << sz.t2_classic << "); medians in table2.csv.\n\n"
     << "| alpha | 0 | 0.3 | 0.6 | 0.9 |\n|---|---|---|---|---|\n| classic (us) |";
  for (int a = 0; a < 4; ++a) md << ' ' << Fixed(t2_classic[a].mean_us, 1) << " |";
  md << "\n| ours (us) |";
  for (int a = 0; a < 4; ++a) md << ' ' << Fixed(t2_new[a].mean_us, 1) << " |";
  md << "\n| ours / classic |";
  for (int a = 0; a < 4; ++a)
    md << ' ' << Fixed(100 * t2_new[a].mean_us / t2_classic[a].mean_us, 2) << "% |";
  md << "\n| cone (us) |";
  for (int a = 0; a < 4; ++a) md << ' ' << Fixed(t2_cone[a].mean_us, 1) << " |";
  md << "\n| cone-full (us) |";
  for (int a = 0; a < 4; ++a) md << ' ' << Fixed(t2_cone_full[a].mean_us, 1) << " |";
  md << "\n| paper: classic / new (ms) |";
  for (int a = 0; a < 4; ++a) md << ' ' << kPaperClassicII[a] << " / " << kPaperNewII[a] << " |";
  md << "\n\n## Table III: mean epsilon of the grasps found, alpha 1 (exact checker)\n\n"
     << "| | Th0 | Th1 | Th2 | Th3 | Th4 |\n|---|---|---|---|---|---|\n| classic |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t3_classic[k].mean_epsilon, 4) << " |";
  md << "\n| ours |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t3_new[k].mean_epsilon, 4) << " |";
  md << "\n| ours / classic |";
  for (int k = 0; k < 5; ++k)
    md << ' ' << Fixed(t3_new[k].mean_epsilon / t3_classic[k].mean_epsilon, 3) << " |";
  md << "\n| cone |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t3_cone[k].mean_epsilon, 4) << " |";
  md << "\n| cone-full |";
  for (int k = 0; k < 5; ++k) md << ' ' << Fixed(t3_cone_full[k].mean_epsilon, 4) << " |";
  md << "\n| paper: classic / new |";
  for (int k = 0; k < 5; ++k) md << ' ' << kPaperClassicIII[k] << " / " << kPaperNewIII[k] << " |";
  md << "\n\n## Selection: first accepted completion or deepest margin (alpha 0, Th0)\n\n"
     << "Each test's margin: beta's relative depth (basis), the smallest normalised facet "
        "distance (cone, cone-full), qhull's epsilon (classic). Mean exact epsilon, mean time "
        "per grasp.\n\n| test | first: epsilon | deepest: epsilon | first: us | deepest: us "
        "|\n|---|---|---|---|---|\n";
  for (int t = 0; t < 4; ++t)
    md << "| " << ToString(kKinds[t]) << " | " << Fixed(sel_first[t].mean_epsilon, 4) << " | "
       << Fixed(sel_deep[t].mean_epsilon, 4) << " | " << Fixed(sel_first[t].mean_us, 1)
       << " | " << Fixed(sel_deep[t].mean_us, 1) << " |\n";
  md << "\n## Figures\n\n"
     << (plotted ? "![Figure 3](figure3.png)\n\n![Figure 4](figure4.png)\n\n"
                 : "(gnuplot was not available: see figure3.csv and figure4.csv)\n\n")
     << "## Targets\n\n| target | measured | met |\n|---|---|---|\n"
     << "| ours / classic per grasp <= 0.02 (means; Th0, alpha 0) | " << Fixed(ratio, 4)
     << " (medians: " << Fixed(ratio_median, 4) << ") | " << (ratio <= 0.02 ? "yes" : "no") << " |\n"
     << "| >= 100,000 grasps/s on one core (grasps / wall time of one call of "
     << t2_new[0].grasps << ") | " << Fixed(grasps_per_second, 0) << " grasps/s (mean "
     << Fixed(new_us, 2) << " us, median " << Fixed(t2_new[0].median_us, 2) << " us, p95 "
     << Fixed(t2_new[0].p95_us, 2) << " us) | " << (grasps_per_second >= 100000 ? "yes" : "no")
     << " |\n"
     << "| per-candidate test <= 1.2 ns (" << ToString(pc.target) << ") | "
     << Fixed(per_candidate_ns, 2) << " ns (scalar " << Fixed(pc.basis_scalar_ns, 2) << " ns) | "
     << (per_candidate_ns <= 1.2 ? "yes" : "no") << " |\n"
     << "| per-candidate test capped to AVX2 <= 2 ns | " << Fixed(pc.basis_avx2_ns, 2) << " ns | "
     << (pc.basis_avx2_ns > 0 && pc.basis_avx2_ns <= 2 ? "yes" : "no") << " |\n"
     << "| cone test per facet and candidate (" << ToString(pc.target) << "; AVX2; scalar) | "
     << Fixed(pc.cone_ns / pc.facets, 3) << " ns; " << Fixed(pc.cone_avx2_ns / pc.facets, 3)
     << " ns; " << Fixed(pc.cone_scalar_ns / pc.facets, 3) << " ns | reported |\n"
     << "| mean epsilon ours / classic >= 1.9 (Th0) | " << Fixed(eps_ratio, 3) << " | "
     << (eps_ratio >= 1.9 ? "yes" : "no") << " |\n"
     << "| >= 1.85x speed-up on " << used_threads << " threads, same grasps | " << Fixed(speedup, 2)
     << "x (the process's first pair: " << Fixed(first_pair, 2)
     << "x), same grasps: " << (same ? "yes" : "NO") << " | "
     << (speedup >= 1.85 && same ? "yes" : "no") << " |\n"
     << "| m = 8: mean time per grasp | ours " << Fixed(m8_new.mean_us, 1) << " us, cone "
     << Fixed(m8_cone.mean_us, 1) << " us, cone-full " << Fixed(m8_cone_full.mean_us, 1)
     << " us, classic " << Fixed(m8_classic.mean_us, 1) << " us | reported |\n"
     << "| m = 8: cone-full per grasp <= 2x basis (means) | "
     << Fixed(m8_cone_full.mean_us / m8_new.mean_us, 2) << "x (medians: "
     << Fixed(m8_cone_full.median_us / m8_new.median_us, 2) << "x) | "
     << (m8_cone_full.mean_us <= 2 * m8_new.mean_us ? "yes" : "no") << " |\n"
     << "| cone-full finds >= 99% of classic's completions (Th0; lowest threshold) | "
     << Fixed(100 * cone_full_completeness, 2) << "% (" << Fixed(100 * cone_full_completeness_min, 2)
     << "%) | " << (cone_full_completeness >= 0.99 ? "yes" : "no") << " |\n"
     << "| 0 false positives (exact checker, >= 100,000 candidates) | "
     << t1[0].exact_false_positives << " of " << t1[0].exact_checked << " acceptances over "
     << t1[0].candidates << " candidates | "
     << (t1[0].exact_false_positives == 0 && t1[0].candidates >= 100000 ? "yes" : "no") << " |\n"
     << "| cone per candidate <= 3x basis | " << Fixed(pc.cone_ns, 2) << " ns vs "
     << Fixed(pc.basis_ns, 2) << " ns: " << Fixed(cone_candidate_ratio, 2) << "x (median of "
     << (quick ? 3 : 30) << " sets; " << Fixed(pc.facets, 0) << " facets, built in "
     << Fixed(pc.build_us, 2) << " us) | " << (cone_candidate_ratio <= 3 ? "yes" : "no") << " |\n"
     << "| cone per grasp <= 1.5x basis | " << Fixed(cone_us, 2) << " us: "
     << Fixed(cone_us / new_us, 2) << "x | " << (cone_us <= 1.5 * new_us ? "yes" : "no") << " |\n"
     << "| cone-full per grasp <= 1.5x basis | " << Fixed(cone_full_us, 2) << " us: "
     << Fixed(cone_full_us / new_us, 2) << "x | " << (cone_full_us <= 1.5 * new_us ? "yes" : "no")
     << " |\n";
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  md << "\nTotal run time: " << Fixed(seconds, 1) << " s.\n";
  std::ofstream(dir / "report.md") << md.str();

  if (!json_path.empty()) {
    ordered_json j;
    j["per_grasp_us"] = {{"new", TimingJson(t2_new[0])},
                         {"classic", TimingJson(t2_classic[0])},
                         {"cone", TimingJson(t2_cone[0])},
                         {"cone_full", TimingJson(t2_cone_full[0])}};
    j["per_grasp_us_median"] = {{"new", t2_new[0].median_us},
                                {"classic", t2_classic[0].median_us},
                                {"cone", t2_cone[0].median_us},
                                {"cone_full", t2_cone_full[0].median_us}};
    j["ratio_new_classic"] = ratio;
    j["ratio_new_classic_median"] = ratio_median;
    j["per_candidate_ns"] = per_candidate_ns;
    j["per_candidate_ns_avx2"] = pc.basis_avx2_ns;
    j["per_candidate_ns_scalar"] = pc.basis_scalar_ns;
    j["simd_target"] = ToString(pc.target);
    j["per_candidate_ns_cone"] = pc.cone_ns;
    j["per_candidate_ns_cone_avx2"] = pc.cone_avx2_ns;
    j["per_candidate_ns_cone_scalar"] = pc.cone_scalar_ns;
    j["cone_facets_median"] = pc.facets;
    j["cone_build_us_median"] = pc.build_us;
    j["grasps_per_second"] = grasps_per_second;
    j["grasps_per_second_from_median"] = 1e6 / t2_new[0].median_us;
    j["epsilon_mean"] = {{"new", t3_new[0].mean_epsilon},
                         {"classic", t3_classic[0].mean_epsilon},
                         {"cone", t3_cone[0].mean_epsilon},
                         {"cone_full", t3_cone_full[0].mean_epsilon}};
    ordered_json selection = ordered_json::object();
    for (int t = 0; t < 4; ++t) {
      selection[ToString(kKinds[t])] = {{"first", sel_first[t].mean_epsilon},
                                        {"deepest", sel_deep[t].mean_epsilon}};
    }
    j["epsilon_selection"] = std::move(selection);
    j["completeness_th0"] = {{"all_bases", t1[0].all_bases / t1[0].classic},
                             {"best_basis", t1[0].best_basis / t1[0].classic},
                             {"cone", cone_completeness},
                             {"cone_full", cone_full_completeness}};
    j["cone_exact_check"] = {{"candidates", t1[0].candidates},
                             {"acceptances_checked", t1[0].exact_checked},
                             {"false_positives", t1[0].exact_false_positives}};
    j["cone_full_missed"] = missed;
    j["cone_full_missed_clear"] = missed_clear;
    j["threads_speedup"] = speedup;
    j["threads_speedup_first_pair"] = first_pair;
    j["threads"] = used_threads;
    j["same_grasps_across_threads"] = same;
    j["per_grasp_us_m8"] = {{"new", TimingJson(m8_new)},
                            {"classic", TimingJson(m8_classic)},
                            {"cone", TimingJson(m8_cone)},
                            {"cone_full", TimingJson(m8_cone_full)}};
    j["false_positives"] = false_positives;
    j["thresholds"] = th;
    j["quick"] = quick;
    j["seconds"] = seconds;
    std::ofstream f(json_path, std::ios::binary);
    // The document and "epsilon_selection" one member per line.
    f << cli::DumpJson(j, 2);
    if (!f) {
      err << "fcgrasp bench: cannot write JSON to '" << json_path << "'\n";
      return 2;
    }
  }
  out << md.str() << "\nwritten to " << dir.string() << "/ (report.md, table1-3.csv, figure3-4)\n";
  return 0;
}

}  // namespace fcgrasp::bench
