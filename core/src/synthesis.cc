#include "fcgrasp/synthesis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include "fcgrasp/classic_closure_test.h"
#include "fcgrasp/closure_test.h"
#include "fcgrasp/lp_closure_test.h"
#include "fcgrasp/tolerances.h"
#include "fcgrasp/wrench_basis.h"
#include "format.h"
#include "random.h"

namespace fcgrasp {

using internal::ThrowInvalid;

const char* ToString(ClosureTestKind kind) {
  switch (kind) {
    case ClosureTestKind::kBasis:
      return "basis";
    case ClosureTestKind::kClassic:
      return "classic";
  }
  return "unknown";
}

std::string Describe(StopReason reason, const SynthesisOptions& options) {
  std::ostringstream out;
  switch (reason) {
    case StopReason::kFoundAll:
      out << "found all " << options.grasps << " requested grasps";
      break;
    case StopReason::kIterationLimit:
      out << "iteration limit reached (" << options.max_iterations << " first-contact sets)";
      break;
    case StopReason::kTimeLimit:
      out << "time limit reached (" << options.time_limit_s << " s)";
      break;
  }
  return out.str();
}

namespace {

void ValidateOptions(const SynthesisOptions& o, int points) {
  if (o.fingers < 4) ThrowInvalid("fingers must be >= 4, got ", o.fingers);
  if (o.fingers > SynthesisOptions::kMaxFingers) {
    ThrowInvalid("fingers must be <= ", SynthesisOptions::kMaxFingers, ", got ", o.fingers);
  }
  if (!(o.quality_threshold >= 0.0 && o.quality_threshold < 1.0)) {
    ThrowInvalid("quality threshold must be in [0, 1), got ", o.quality_threshold);
  }
  if (!(o.alpha >= 0.0 && o.alpha <= 1.0)) ThrowInvalid("alpha must be in [0, 1], got ", o.alpha);
  if (o.nbpoints < 1) ThrowInvalid("nbpoints must be >= 1, got ", o.nbpoints);
  if (o.grasps < 1) ThrowInvalid("number of grasps must be >= 1, got ", o.grasps);
  if (!(std::isfinite(o.min_contact_distance) && o.min_contact_distance >= 0.0)) {
    ThrowInvalid("minimum contact distance must be finite and >= 0, got ", o.min_contact_distance);
  }
  if (o.max_iterations < 1) ThrowInvalid("max iterations must be >= 1, got ", o.max_iterations);
  if (!(o.time_limit_s > 0.0)) ThrowInvalid("time limit must be > 0 s, got ", o.time_limit_s);
  if (o.test == ClosureTestKind::kClassic && o.fingers * o.cone_edges > kMaxHullWrenches) {
    ThrowInvalid(
        "the classic test builds a hull of fingers x cone edges = ", o.fingers * o.cone_edges,
        " wrenches per candidate, more than the ", kMaxHullWrenches, " accepted");
  }
  if (points < o.fingers) {
    ThrowInvalid("object has ", points, " points, fewer than the ", o.fingers, " fingers");
  }
}

std::vector<int> RegionOf(const SynthesisOptions& o, int points) {
  std::vector<int> region = o.region;
  if (region.empty()) {
    region.resize(points);
    for (int i = 0; i < points; ++i) region[i] = i;
    return region;
  }
  for (int i : region) {
    if (i < 0 || i >= points) {
      ThrowInvalid("region index ", i, " is outside the object's ", points, " points");
    }
  }
  std::sort(region.begin(), region.end());
  region.erase(std::unique(region.begin(), region.end()), region.end());
  if (static_cast<int>(region.size()) < o.fingers) {
    ThrowInvalid("region has ", region.size(), " distinct points, fewer than the ", o.fingers,
                 " fingers");
  }
  return region;
}

// True when the points are all on one line (prop. 6 needs non-aligned contacts).
bool Aligned(const ObjectModel& object, const int* idx, int count) {
  const double limit = 2.0 * kAlignedAreaRelative * object.torque_scale() * object.torque_scale();
  const Eigen::Vector3d p0 = object.points().col(idx[0]);
  for (int j = 1; j < count; ++j) {
    const Eigen::Vector3d a = object.points().col(idx[j]) - p0;
    for (int k = j + 1; k < count; ++k) {
      if (a.cross(object.points().col(idx[k]) - p0).norm() > limit) return false;
    }
  }
  return true;
}

}  // namespace

SynthesisResult PlanGrasps(const ObjectModel& object, const SynthesisOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const FrictionCone cone(options.mu, options.cone_edges);
  ValidateOptions(options, object.size());
  const std::vector<int> region = RegionOf(options, object.size());
  const int region_size = static_cast<int>(region.size());
  const int first_count = options.fingers - 1;
  const int m = cone.edges();
  const double min_d2 = options.min_contact_distance * options.min_contact_distance;

  // The nth finger is tested with its normal force -n (paper section VI), whose wrench is the
  // same for every first-contact set: computed once per point.
  WrenchMatrix normal_wrench(6, region_size);
  for (int r = 0; r < region_size; ++r) {
    normal_wrench.col(r) = object.WrenchAt(region[r], -object.normals().col(region[r]));
  }

  internal::Rng rng(options.seed);
  std::vector<int> pool(region_size);  // positions into `region`, shuffled in place
  for (int r = 0; r < region_size; ++r) pool[r] = r;
  std::vector<int> first(first_count);  // object indices of the first n-1 contacts
  WrenchMatrix wrenches(6, first_count * m);
  Eigen::Matrix3Xd edges(3, m);
  std::set<std::vector<int>> seen;
  const bool classic = options.test == ClosureTestKind::kClassic;
  // The wrenches a candidate is accepted on: the first n-1 contacts' edges, then the nth
  // finger's normal force (basis test) or its m edges (classic test).
  WrenchMatrix tested(6, first_count * m + (classic ? m : 1));

  SynthesisResult result;
  SynthesisStats& stats = result.stats;
  result.stop_reason = StopReason::kIterationLimit;
  // Limits beyond a day mean "no time limit" (and would overflow the clock's duration).
  const auto deadline = options.time_limit_s > 86400.0
                            ? Clock::time_point::max()
                            : start + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(options.time_limit_s));

  auto far_enough = [&](int a, int b) {
    return (object.points().col(a) - object.points().col(b)).squaredNorm() >= min_d2;
  };

  while (static_cast<int>(result.grasps.size()) < options.grasps) {
    if (stats.iterations >= options.max_iterations) {
      result.stop_reason = StopReason::kIterationLimit;
      break;
    }
    if (Clock::now() >= deadline) {
      result.stop_reason = StopReason::kTimeLimit;
      break;
    }
    ++stats.iterations;

    // Step 2: n-1 distinct random contacts (partial Fisher-Yates on the pool).
    for (int s = 0; s < first_count; ++s) {
      std::swap(pool[s], pool[s + rng.UniformIndex(region_size - s)]);
      first[s] = region[pool[s]];
    }
    bool spaced = true;
    for (int a = 0; a < first_count && spaced; ++a)
      for (int b = a + 1; b < first_count && spaced; ++b) spaced = far_enough(first[a], first[b]);
    if (!spaced) {
      ++stats.rejected_spacing;
      continue;
    }
    if (Aligned(object, first.data(), first_count)) {
      ++stats.rejected_aligned;
      continue;
    }

    // Steps 3-8: wrenches, best basis, threshold.
    for (int i = 0; i < first_count; ++i) {
      cone.Edges(object.normals().col(first[i]), &edges);
      for (int j = 0; j < m; ++j) wrenches.col(i * m + j) = object.WrenchAt(first[i], edges.col(j));
    }
    const WrenchBasis basis = FindBestBasis(wrenches, m);
    if (!(basis.quality >= std::max(options.quality_threshold, kMinBasisQuality))) {
      ++stats.rejected_quality;
      continue;
    }
    // Whether the first n-1 contacts already close is decided lazily, at the first accepted
    // candidate: most first-contact sets find no candidate and never need the LP.
    int first_closing = -1;  // unknown
    const SufficientClosureTest test(basis);
    tested.leftCols(first_count * m) = wrenches;

    // Steps 9-26: scan up to nbpoints candidates (x > alpha) or try a single one.
    const int remaining = region_size - first_count;
    const int tries = rng.UniformOpen() > options.alpha ? std::min(options.nbpoints, remaining) : 1;
    for (int s = 0; s < tries; ++s) {
      // A hull per candidate (classic) can be slow enough to matter for the time limit.
      if (classic && Clock::now() >= deadline) break;
      const int slot = first_count + s;
      std::swap(pool[slot], pool[slot + rng.UniformIndex(remaining - s)]);
      const int candidate_pos = pool[slot];
      const int candidate = region[candidate_pos];
      bool spaced_candidate = true;
      for (int a = 0; a < first_count && spaced_candidate; ++a) {
        spaced_candidate = far_enough(first[a], candidate);
      }
      if (!spaced_candidate) continue;
      ++stats.candidates_tested;
      double margin = 0.0;
      if (classic) {
        // The classic method tests the whole linearised cone of the nth finger.
        cone.Edges(object.normals().col(candidate), &edges);
        for (int j = 0; j < m; ++j) {
          tested.col(first_count * m + j) = object.WrenchAt(candidate, edges.col(j));
        }
        const ClassicTestResult hull = ClassicClosureTest(tested);
        if (!hull.force_closure) continue;
        margin = hull.epsilon;
      } else {
        if (!test.Accepts(normal_wrench.col(candidate_pos))) continue;
        tested.col(first_count * m) = normal_wrench.col(candidate_pos);
        margin = test.Test(normal_wrench.col(candidate_pos)).margin;
      }

      std::vector<int> contacts = first;
      contacts.push_back(candidate);
      std::vector<int> key = contacts;
      std::sort(key.begin(), key.end());
      if (seen.count(key)) continue;  // same contact set as an earlier grasp
      if (options.reject_closing_first_contacts) {
        if (first_closing < 0) first_closing = LpClosureTest(wrenches).force_closure ? 1 : 0;
        if (first_closing == 1) {
          ++stats.rejected_closing;
          break;
        }
      }
      // The basis test multiplies by an explicit B^-1, whose round-off grows with cond(B)^2, and
      // qhull works in double: one complete LP test per accepted grasp makes a false acceptance
      // need two independent errors.
      if (!LpClosureTest(tested).force_closure) {
        ++stats.rejected_by_confirmation;
        continue;
      }
      seen.insert(std::move(key));

      Grasp grasp;
      grasp.contacts = std::move(contacts);
      for (int c : grasp.contacts) grasp.edges.push_back(cone.Edges(object.normals().col(c)));
      grasp.basis_quality = basis.quality;
      grasp.basis_columns = basis.columns;
      grasp.test_margin = margin;
      grasp.test = options.test;
      result.grasps.push_back(std::move(grasp));
      break;
    }
  }
  if (static_cast<int>(result.grasps.size()) == options.grasps) {
    result.stop_reason = StopReason::kFoundAll;
  }
  stats.elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return result;
}

WrenchMatrix GraspWrenches(const ObjectModel& object, const Grasp& grasp) {
  Eigen::Index columns = 0;
  for (const Eigen::Matrix3Xd& e : grasp.edges) columns += e.cols();
  WrenchMatrix w(6, columns);
  Eigen::Index col = 0;
  for (size_t i = 0; i < grasp.contacts.size(); ++i) {
    for (Eigen::Index j = 0; j < grasp.edges[i].cols(); ++j) {
      w.col(col++) = object.WrenchAt(grasp.contacts[i], grasp.edges[i].col(j));
    }
  }
  return w;
}

}  // namespace fcgrasp
