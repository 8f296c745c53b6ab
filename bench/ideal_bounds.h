#pragma once

// What the frontend bench's bound targets leave to any estimator on a given mesh: the true
// error there is against each face's normal, and the faces turn below what the noise lets any
// fit resolve (the bench's roughness: a face normal against the mean normal of the samples within
// three noise widths). A bound that covers that turning must pay for it where it cannot see it.
//
// The ideal estimator here knows far more than the points tell: its own error against the
// resolved normal, exactly (its normal's side included), and how rough the faces are around each
// point (the mean roughness of the other points within kRegion). It does not know each face's
// own turn.
// Its bound is that error plus an allowance per cell: kGroups groups of equal size of like
// regional roughness, each split into kErrorBins of like own error. The allowances are chosen to
// cover kCoverage of all points and come nearest the bench's other two targets (tightness 3,
// false exclusions 10%). Where even it misses them, no estimator that knows no more meets the
// targets on that mesh. The floors depend on what it is told: with allowances per roughness
// group alone (no error bins), the power drill's least false exclusions were 23.1% and the
// spoon's 21.9%; with the error bins, 9.8% and 10.0%. Only the floor that orientation sets on a
// thin wall (OrientationFalseExclusionFloor) holds for every estimator.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "bench/figures.h"
#include "bench/wall_thickness.h"
#include "fcgrasp/frontend/point_grid.h"

namespace fcgrasp::bench {

/// The ideal estimator's figures on one object (see the top of this header).
struct IdealBounds {
  double coverage = 0.0;          // share of points whose true error is within the bound
  double tightness = 0.0;         // median bound over median true error
  double false_exclusions = 0.0;  // share of points left out although usable
  // Exact floors over every choice of allowances that covers 95%: the least false exclusions,
  // and the least share of bounds above 3 times the median true error (tightness <= 3 needs
  // at most half).
  double least_false_exclusions = 0.0;
  double least_loose = 1.0;
  // What orientation alone costs any estimator, which the ideal one is spared by knowing its
  // side (OrientationFalseExclusionFloor).
  double orientation_floor = 0.0;
  /// Whether the targets are out of its reach (a floor misses them) or met by the allowances
  /// found; neither when the search found none that meets both and no floor rules them out.
  bool Unreachable() const {
    return least_false_exclusions > 0.10 || least_loose > 0.5 || orientation_floor > 0.10;
  }
  bool Met() const { return coverage >= 0.95 && tightness <= 3 && false_exclusions <= 0.10; }
};

namespace ideal_bounds_internal {

constexpr double kRegion = 0.006;  // metres: twice the scale the bench's 1 mm noise resolves
constexpr int kGroups = 20;     // of like regional roughness
constexpr int kErrorBins = 5;   // within each, of like own error
constexpr int kCells = kGroups * kErrorBins;
constexpr int kAllowances = 101;  // candidate allowances per cell: its needs' percentiles
constexpr double kCoverage = 0.95;

// The half-open range of `order` that part `g` of `parts` equal parts of `n` points holds.
inline std::pair<size_t, size_t> Part(size_t n, int g, int parts) {
  return {n * static_cast<size_t>(g) / parts, n * static_cast<size_t>(g + 1) / parts};
}

// Each point's regional roughness: the mean over the other points of `p` within kRegion (its own
// is what the ideal estimator does not know).
inline std::vector<double> RegionalRoughness(const Eigen::Matrix3Xd& p,
                                             const std::vector<double>& roughness) {
  const frontend::PointGrid grid(p, kRegion);
  std::vector<double> out(roughness.size());
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    double sum = 0.0;
    int count = 0;
    grid.ForEachNear(p.col(i), [&](int j) {
      if (j == i || (p.col(i) - p.col(j)).norm() > kRegion) return;
      sum += roughness[static_cast<size_t>(j)];
      ++count;
    });
    out[static_cast<size_t>(i)] = count ? sum / count : 0.0;
  }
  return out;
}

// One cell's candidate allowance: the points it covers, those it leaves out although usable,
// and the bounds it puts past `loose`.
struct Choice {
  double allowance = 0.0;
  long covered = 0, false_excluded = 0, above = 0;
};

// Per cell of `order` (kCells of equal size), its candidate allowances: the percentiles of what
// its points need (true error less the error against the resolved normal).
inline std::vector<std::vector<Choice>> GroupChoices(const std::vector<size_t>& order,
                                                     const std::vector<double>& resolved_error,
                                                     const std::vector<double>& error,
                                                     double usable, double loose) {
  const size_t n = order.size();
  std::vector<std::vector<Choice>> choices(kCells);
  for (int g = 0; g < kCells; ++g) {
    const auto [begin, end] = Part(n, g, kCells);
    std::vector<double> need;
    for (size_t k = begin; k < end; ++k) need.push_back(error[order[k]] - resolved_error[order[k]]);
    for (int c = 0; c < kAllowances; ++c) {
      Choice ch;
      ch.allowance = std::max(0.0, Quantile(need, c / (kAllowances - 1.0)));
      for (size_t k = begin; k < end; ++k) {
        const size_t j = order[k];
        const double bound = resolved_error[j] + ch.allowance;
        ch.covered += error[j] <= bound ? 1 : 0;
        ch.false_excluded += bound >= usable && error[j] < usable ? 1 : 0;
        ch.above += bound > loose ? 1 : 0;
      }
      const bool same = !choices[g].empty() && choices[g].back().covered == ch.covered &&
                        choices[g].back().false_excluded == ch.false_excluded &&
                        choices[g].back().above == ch.above;
      if (!same) choices[g].push_back(ch);  // a larger allowance that changes nothing
    }
  }
  return choices;
}

// One choice per group that covers at least `needed` points at the least false exclusions plus
// `weight` times the bounds above (exact: a dynamic programme over the covered count); empty if
// none covers them.
inline std::vector<int> CheapestCover(const std::vector<std::vector<Choice>>& choices,
                                      long needed, double weight) {
  long total = 0;
  for (const auto& group : choices) {
    long most = 0;
    for (const Choice& ch : group) most = std::max(most, ch.covered);
    total += most;
  }
  if (total < needed) return {};
  const double inf = std::numeric_limits<double>::infinity();
  const size_t groups = choices.size(), states = static_cast<size_t>(total) + 1;
  std::vector<double> cost(states, inf), next(states);
  std::vector<std::vector<int>> taken(groups, std::vector<int>(states, -1));
  cost[0] = 0.0;
  for (size_t g = 0; g < groups; ++g) {
    std::fill(next.begin(), next.end(), inf);
    for (size_t c = 0; c < states; ++c) {
      if (cost[c] == inf) continue;
      for (size_t k = 0; k < choices[g].size(); ++k) {
        const Choice& ch = choices[g][k];
        const size_t to = c + static_cast<size_t>(ch.covered);
        const double v = cost[c] + ch.false_excluded + weight * ch.above;
        if (to < states && v < next[to]) {
          next[to] = v;
          taken[g][to] = static_cast<int>(k);
        }
      }
    }
    cost.swap(next);
  }
  size_t at = static_cast<size_t>(needed);
  for (size_t c = at; c < states; ++c) at = cost[c] < cost[at] ? c : at;
  if (cost[at] == inf) return {};
  std::vector<int> pick(groups);
  for (size_t g = groups; g-- > 0;) {
    pick[g] = taken[g][at];
    at -= static_cast<size_t>(choices[g][pick[g]].covered);
  }
  return pick;
}

}  // namespace ideal_bounds_internal

/// The ideal estimator on points `p` with, per point (degrees), the estimate's error against the
/// resolved normal `resolved_error`, its true error `error` and the faces' `roughness`; a point
/// is usable below `usable` degrees and left out when its bound reaches it.
///
/// Tightness at most 3 is at most half the bounds above 3 times the median error, so each target
/// counts points, and the allowances are a choice per group under counted constraints. A dynamic
/// programme over the groups, exact in the covered points, finds for a weight w the allowances
/// that cover kCoverage with the least false exclusions plus w times the bounds above: w = 0
/// gives the least false exclusions any allowances reach, a large w the least loose bounds
/// (both floors are exact); the weights between give allowances that may meet both targets.
inline IdealBounds IdealEstimatorBounds(const Eigen::Matrix3Xd& p,
                                        const std::vector<double>& resolved_error,
                                        const std::vector<double>& error,
                                        const std::vector<double>& roughness, double usable) {
  using namespace ideal_bounds_internal;
  const size_t n = error.size();
  if (n < static_cast<size_t>(kCells)) return {};
  const std::vector<double> region = RegionalRoughness(p, roughness);
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return region[a] < region[b]; });
  for (int g = 0; g < kGroups; ++g) {  // each group's cells: its points by their own error
    const auto [begin, end] = Part(n, g, kGroups);
    std::sort(order.begin() + static_cast<long>(begin), order.begin() + static_cast<long>(end),
              [&](size_t a, size_t b) { return resolved_error[a] < resolved_error[b]; });
  }
  const double median_error = std::max(Median(error), 1e-12);
  const double loose = 3 * median_error;  // a bound past it counts against tightness 3
  const std::vector<std::vector<Choice>> choices =
      GroupChoices(order, resolved_error, error, usable, loose);
  const long needed = static_cast<long>(std::ceil(kCoverage * static_cast<double>(n)));
  IdealBounds best;
  best.least_false_exclusions = 1.0;
  double best_score = std::numeric_limits<double>::infinity();
  std::vector<double> weights = {0.0};  // 0, then 0.01 to about 1e4 in steps of 20%
  for (double w = 0.01; w < 1e4; w *= 1.2) weights.push_back(w);
  for (double w : weights) {
    const std::vector<int> pick = CheapestCover(choices, needed, w);
    if (pick.empty()) continue;
    long covered = 0, false_excluded = 0, above = 0;
    std::vector<double> bounds(n);
    for (int g = 0; g < kCells; ++g) {
      const Choice& ch = choices[g][pick[g]];
      covered += ch.covered;
      false_excluded += ch.false_excluded;
      above += ch.above;
      const auto [begin, end] = Part(n, g, kCells);
      for (size_t k = begin; k < end; ++k) bounds[order[k]] = resolved_error[order[k]] + ch.allowance;
    }
    const double share = static_cast<double>(false_excluded) / n;
    const double tightness = Median(bounds) / median_error;
    if (w == 0.0) best.least_false_exclusions = share;
    best.least_loose = std::min(best.least_loose, static_cast<double>(above) / n);
    const double score = std::max(share / 0.10, tightness / 3);
    if (score < best_score) {
      best_score = score;
      best.coverage = static_cast<double>(covered) / n;
      best.tightness = tightness;
      best.false_exclusions = share;
    }
  }
  return best;
}

/// What orientation alone leaves to any estimator, given each point's distance to the surface's
/// other side `other_side` and the noise `sigma`: a point lies on its own side of the wall's
/// mid-plane with probability p = Phi(t / 2 sigma), and no estimator can tell it from a point of
/// the other sheet (OwnSideChance). A point oriented the wrong way errs by nearly 180
/// degrees, so a bound that covers `coverage` of the points must reach 180 degrees, and so leave
/// the point out, on points whose chances of being wrong add up to all but 1 - coverage of the
/// points; each of them is right, and left out unduly, with its probability p. The least
/// expected share left out unduly takes the least likely first (p / (1 - p) grows with p: a
/// fractional knapsack), counting each as usable when on its side with `usable_share`.
inline double OrientationFalseExclusionFloor(const std::vector<double>& other_side, double sigma,
                                             double coverage, double usable_share) {
  if (other_side.empty() || !(sigma > 0)) return 0.0;
  std::vector<double> right;
  for (double t : other_side) right.push_back(OwnSideChance(t, sigma));
  std::sort(right.begin(), right.end());
  const double n = static_cast<double>(right.size());
  double wrong = 0.0;
  for (double p : right) wrong += 1.0 - p;
  double unduly = 0.0;
  for (double p : right) {
    const double excess = wrong - (1.0 - coverage) * n;  // wrong ones still to cover
    if (excess <= 0) break;
    const double part = std::min(1.0, excess / std::max(1.0 - p, 1e-12));
    unduly += part * p;
    wrong -= part * (1.0 - p);
  }
  return usable_share * unduly / n;
}

}  // namespace fcgrasp::bench
