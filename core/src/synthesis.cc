#include "fcgrasp/synthesis.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

#include "fcgrasp/candidate_kernel.h"
#include "fcgrasp/classic_closure_test.h"
#include "fcgrasp/closure_test.h"
#include "fcgrasp/cone_closure_test.h"
#include "fcgrasp/grasp_robustness.h"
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
    case ClosureTestKind::kCone:
      return "cone";
    case ClosureTestKind::kConeFull:
      return "cone-full";
    case ClosureTestKind::kClassic:
      return "classic";
  }
  return "unknown";
}

bool ParseClosureTestKind(const std::string& name, ClosureTestKind* kind) {
  for (ClosureTestKind k : {ClosureTestKind::kBasis, ClosureTestKind::kCone,
                            ClosureTestKind::kConeFull, ClosureTestKind::kClassic}) {
    if (name == ToString(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

const char* ClosureTestNames() { return "basis, cone, cone-full, classic"; }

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
    case StopReason::kOneSidedForces:
      out << "every friction cone lies in one open half-space, so no grasp of these points can "
             "be force closure";
      break;
    case StopReason::kNoClosingSet:
      out << "the wrenches of all the points that can be contacts, with their cones, are not "
             "force closure together, so no grasp of them is";
      break;
    case StopReason::kTooFewContacts:
      out << "fewer than " << options.fingers
          << " points can be contacts once the uncertain normals are excluded";
      if (options.max_predicted >= 0 && options.max_predicted < options.fingers) {
        out << ", or fewer than " << options.fingers - options.max_predicted
            << " seen points (at most " << options.max_predicted << " predicted contacts)";
      }
      if (!options.finger_regions.empty()) out << ", or a finger has none of its own points left";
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
  if (!(o.normal_margin >= 0.0 && o.normal_margin < std::atan(o.mu))) {
    ThrowInvalid("normal margin must be in [0, atan(mu) = ", std::atan(o.mu), ") radians, got ",
                 o.normal_margin);
  }
  if (!(o.min_orientation_confidence >= 0.0 && o.min_orientation_confidence <= 1.0)) {
    ThrowInvalid("minimum orientation confidence must be in [0, 1], got ",
                 o.min_orientation_confidence);
  }
  if (o.threads < 0) ThrowInvalid("threads must be >= 0, got ", o.threads);
  if (o.max_predicted > o.fingers) {
    ThrowInvalid("max predicted contacts must be <= the ", o.fingers, " fingers (or < 0: no limit), got ",
                 o.max_predicted);
  }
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

using Clock = std::chrono::steady_clock;

// What every search stream reads and none writes.
struct SearchContext {
  const ObjectModel& object;
  const SynthesisOptions& options;
  FrictionCone cone;
  // The points that can be contacts, and the coefficient of each point's own cone.
  std::vector<int> region;
  // Per finger, its usable points (SynthesisOptions::finger_regions), sorted; empty: none given.
  std::vector<std::vector<int>> finger_region;
  std::vector<double> contact_mu;
  long excluded_normal_error = 0;
  long excluded_orientation = 0;
  // Seen points among `region`, and the predicted contacts a grasp may have (fingers: any).
  int observed_in_region = 0;
  int max_predicted = 0;
  // The nth finger is tested with its normal force -n (paper section VI), whose wrench is the
  // same for every first-contact set: the object's candidate_wrenches(), of unit length (the
  // verdicts and margins of the basis and cone tests do not depend on the length).
  const CandidateWrenches& candidates;
  // cone-full's filter (ConeAcceptsBlock's threshold): a candidate whose unit normal-force wrench
  // u has h . u >= this for some facet h of the first contacts' cone has every edge strictly
  // outside that facet, so the whole-cone test would reject it. Edge j is w(-n) + mu w(t_j),
  // |w(t_j)| <= sqrt(1 + |p - c|^2 / rho^2), hence h . e_j >= |w(-n)| h . u - mu sqrt(..) > 0
  // once h . u exceeds mu sqrt(..) / |w(-n)|: the largest of these over the region, with room
  // for round-off.
  double whole_cone_filter = 0.0;
  Clock::time_point deadline;
  int first_count;
  int m;
  double min_d2;
  bool classic;
  // The nth finger's whole cone is tested (cone-full, classic): m wrenches per candidate.
  bool whole_cone;
  bool cone_test;  // cone or cone-full
  // cone-full decides the first candidates of a set by the complete LP over all n m wrenches
  // and enumerates the facets only for a set that gets further: at m = 8 the enumeration costs
  // about three LPs (27 us against 9.5 us, 4 fingers), and most sets end at their first
  // candidate. ((n-1) m) / 12 candidates: none at m = 3 and 4 fingers, where the facets cost
  // about as much as one LP, two at m = 8. None when the deepest completion is kept, whose
  // margins must all come from the facets.
  int lp_candidates = 0;

  SearchContext(const ObjectModel& o, const SynthesisOptions& opt, Clock::time_point start)
      : object(o), options(opt), cone(opt.mu, opt.cone_edges), candidates(o.candidate_wrenches()) {
    ValidateOptions(opt, o.size());
    region = RegionOf(opt, o.size());
    // Each contact's own cone, narrowed by its normal's error bound and the global margin; the
    // points left with no cone, or whose normals may point inward, are not contacts.
    contact_mu.assign(o.size(), 0.0);
    std::vector<int> usable;
    usable.reserve(region.size());
    for (int i : region) {
      if (o.orientation_confidence()(i) < opt.min_orientation_confidence) {
        ++excluded_orientation;
        continue;
      }
      contact_mu[i] = NarrowedMu(opt.mu, o.normal_error()(i) + opt.normal_margin);
      if (!(contact_mu[i] > 0.0)) {
        ++excluded_normal_error;
        continue;
      }
      usable.push_back(i);
    }
    region = std::move(usable);
    max_predicted = opt.max_predicted < 0 ? opt.fingers : opt.max_predicted;
    // No predicted contact allowed: the predicted points are not contacts at all (nor in the
    // one-sided check).
    if (max_predicted == 0) {
      region.erase(std::remove_if(region.begin(), region.end(),
                                  [&](int i) { return !o.observed()[i]; }),
                   region.end());
    }
    for (int i : region) observed_in_region += o.observed()[i] ? 1 : 0;
    // Each finger's own points, among the usable ones.
    if (!opt.finger_regions.empty()) {
      if (static_cast<int>(opt.finger_regions.size()) != opt.fingers) {
        ThrowInvalid("finger_regions needs one list per finger (", opt.fingers, "), got ",
                     opt.finger_regions.size());
      }
      for (const std::vector<int>& given : opt.finger_regions) {
        std::vector<int> own = given;
        for (int i : own) {
          if (i < 0 || i >= o.size()) {
            ThrowInvalid("finger region index ", i, " is outside the object's ", o.size(),
                         " points");
          }
        }
        std::sort(own.begin(), own.end());
        own.erase(std::unique(own.begin(), own.end()), own.end());
        finger_region.emplace_back();
        std::set_intersection(own.begin(), own.end(), region.begin(), region.end(),
                              std::back_inserter(finger_region.back()));
      }
    }
    if (opt.test == ClosureTestKind::kConeFull) {
      for (int i : region) {
        const double lever = (o.points().col(i) - o.torque_reference()).norm() / o.torque_scale();
        const double normal = o.WrenchAt(i, -o.normals().col(i)).norm();
        whole_cone_filter =
            std::max(whole_cone_filter, contact_mu[i] * std::sqrt(1.0 + lever * lever) / normal);
      }
      whole_cone_filter = whole_cone_filter * (1.0 + 1e-9) + 1e-12;
    }
    // Limits beyond a day mean "no time limit" (and would overflow the clock's duration).
    const Clock::time_point from =
        opt.answer_started ? std::min(start, *opt.answer_started) : start;
    // The streams stop early enough for the answer to be back by the limit: they keep 1% of
    // it, at most 2 ms, for what follows the last draw (a stream's end, the merge). Without
    // it, every search that ran out of time returned 0.2-0.5 ms past its limit.
    const double keep = std::min(0.002, 0.01 * opt.time_limit_s);
    deadline = opt.time_limit_s > 86400.0
                   ? Clock::time_point::max()
                   : from + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(opt.time_limit_s - keep));
    first_count = opt.fingers - 1;
    m = cone.edges();
    min_d2 = opt.min_contact_distance * opt.min_contact_distance;
    classic = opt.test == ClosureTestKind::kClassic;
    whole_cone = classic || opt.test == ClosureTestKind::kConeFull;
    cone_test = opt.test == ClosureTestKind::kCone || opt.test == ClosureTestKind::kConeFull;
    if (opt.test == ClosureTestKind::kConeFull && !opt.deepest_completion) {
      lp_candidates = first_count * m / 12;
    }
  }

  bool FarEnough(int a, int b) const {
    // No minimum distance (the default): no distance to compute, 3 per candidate.
    return !(min_d2 > 0) || (object.points().col(a) - object.points().col(b)).squaredNorm() >= min_d2;
  }
};

// Candidates drawn and decided together in the nth-finger scan.
constexpr int kScanBlock = 16;
static_assert(kScanBlock <= kCandidateBlock, "a scan block must fit one kernel call");

// One search stream: the loop of section VI until it finds one grasp or hits a limit.
struct StreamResult {
  bool found = false;
  Grasp grasp;
  SynthesisStats stats;
  StopReason stop_reason = StopReason::kIterationLimit;
};

// Seed of stream k: SplitMix64 of (seed, k), so streams are independent of each other and of
// how many threads run them.
std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t k) {
  return internal::SplitMix64(seed + 0x9E3779B97F4A7C15ull * (k + 1));
}

// Working memory of one thread, reused by every stream it runs (no allocation per grasp).
struct Scratch {
  std::vector<int> pool;   // positions into `region` (per finger: the nth's), shuffled in place
  std::vector<int> first;  // object indices of the first n-1 contacts
  WrenchMatrix wrenches;
  Eigen::Matrix3Xd edges;
  // The wrenches a candidate is accepted on: the first n-1 contacts' edges, then the nth
  // finger's normal force (basis, cone) or its m edges (cone-full, classic).
  WrenchMatrix tested;

  // Each point's m edge wrenches once this thread has computed them (column p m + j), for the
  // first contacts: a point is drawn again and again (10,000 grasps on the paper's 762-point
  // sphere draw 66,000 first contacts), and its cone's edges and their torques were 5% of the
  // run. Only when they fit kMaxCachedWrenches columns; computed each time otherwise.
  static constexpr long kMaxCachedWrenches = 1L << 16;
  WrenchMatrix cached;
  std::vector<unsigned char> has_cached;

  explicit Scratch(const SearchContext& ctx)
      : pool(ctx.region.size()),
        first(ctx.first_count),
        wrenches(6, ctx.first_count * ctx.m),
        edges(3, ctx.m),
        tested(6, ctx.first_count * ctx.m + (ctx.whole_cone ? ctx.m : 1)) {
    const long points = ctx.object.points().cols();
    if (points * ctx.m <= kMaxCachedWrenches) {
      cached.resize(6, points * ctx.m);
      has_cached.assign(static_cast<size_t>(points), 0);
    }
  }

  // Point p's m edge wrenches into columns [column, column + m) of `out`.
  void ContactWrenches(const SearchContext& ctx, int p, WrenchMatrix* out, Eigen::Index column) {
    const int m = ctx.m;
    const bool cache = !has_cached.empty();
    if (cache && has_cached[static_cast<size_t>(p)]) {
      out->middleCols(column, m) = cached.middleCols(static_cast<Eigen::Index>(p) * m, m);
      return;
    }
    ctx.cone.Edges(ctx.object.normals().col(p), ctx.contact_mu[p], &edges);
    for (int j = 0; j < m; ++j) out->col(column + j) = ctx.object.WrenchAt(p, edges.col(j));
    if (cache) {
      cached.middleCols(static_cast<Eigen::Index>(p) * m, m) = out->middleCols(column, m);
      has_cached[static_cast<size_t>(p)] = 1;
    }
  }
};

// One search stream: the loop of section VI until it finds one grasp or hits a limit, as its
// steps. Run() draws first-contact sets (step 2), checks each (steps 3-8: wrenches, best basis,
// quality threshold, whether they already close), then scans or draws the nth finger (steps
// 9-26) and confirms the acceptance.
class SearchStream {
 public:
  SearchStream(const SearchContext& ctx, std::uint64_t stream_seed, Scratch* scratch)
      : ctx_(ctx), options_(ctx.options), object_(ctx.object), m_(ctx.m),
        first_count_(ctx.first_count), per_finger_(!ctx.finger_region.empty()), rng_(stream_seed),
        scratch_(*scratch), first_(scratch->first), wrenches_(scratch->wrenches),
        tested_(scratch->tested) {
    // Every stream starts from the same pool order, so its draws depend on its seed alone.
    for (size_t r = 0; r < ctx.region.size(); ++r) scratch_.pool[r] = static_cast<int>(r);
  }

  StreamResult Run() {
    const auto start = Clock::now();
    SynthesisStats& stats = out_.stats;
    while (!out_.found) {
      if (stats.iterations >= options_.max_iterations) {
        out_.stop_reason = StopReason::kIterationLimit;
        break;
      }
      if (Clock::now() >= ctx_.deadline) {
        out_.stop_reason = StopReason::kTimeLimit;
        break;
      }
      ++stats.iterations;
      if (!DrawFirstContacts() || !CheckFirstContacts()) continue;
      ScanNthFinger();
    }
    if (out_.found && options_.measure_robustness) {
      const GraspRobustness r = MeasureGraspRobustness(object_, out_.grasp.contacts, options_.mu,
                                                       options_.cone_edges, true);
      out_.grasp.min_mu = r.min_mu;
      out_.grasp.normal_tolerance = r.normal_tolerance;
    }
    stats.elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    out_.grasp.search_ms = stats.elapsed_ms;
    return std::move(out_);
  }

 private:
  // What a candidate's decision leaves the scan to do.
  enum class Next { kCandidate, kStop };

  // Step 2: n-1 distinct random contacts (partial Fisher-Yates on the pool), or one from each
  // finger's own points; false when they are too close, hold too many predicted points, or are
  // aligned.
  bool DrawFirstContacts() {
    SynthesisStats& stats = out_.stats;
    std::vector<int>& pool = scratch_.pool;
    const int region_size = static_cast<int>(ctx_.region.size());
    if (per_finger_) {
      for (int s = 0; s < first_count_; ++s) {
        const std::vector<int>& own = ctx_.finger_region[static_cast<size_t>(s)];
        first_[s] = own[static_cast<size_t>(rng_.UniformIndex(static_cast<int>(own.size())))];
      }
    } else {
      for (int s = 0; s < first_count_; ++s) {
        std::swap(pool[s], pool[s + rng_.UniformIndex(region_size - s)]);
        first_[s] = ctx_.region[pool[s]];
      }
    }
    bool spaced = true;
    for (int a = 0; a < first_count_ && spaced; ++a)
      for (int b = a + 1; b < first_count_ && spaced; ++b)
        spaced = ctx_.FarEnough(first_[a], first_[b]) && (!per_finger_ || first_[a] != first_[b]);
    if (!spaced) {
      ++stats.rejected_spacing;
      return false;
    }
    int predicted = 0;
    if (object_.predicted_points() > 0) {
      for (int a = 0; a < first_count_; ++a) predicted += object_.observed()[first_[a]] ? 0 : 1;
    }
    if (predicted > ctx_.max_predicted) {
      ++stats.rejected_predicted;
      return false;
    }
    // With the limit reached by the first contacts, the nth must be a seen point.
    nth_must_be_seen_ = predicted == ctx_.max_predicted;
    if (Aligned(object_, first_.data(), first_count_)) {
      ++stats.rejected_aligned;
      return false;
    }
    return true;
  }

  // Steps 3-8: the first contacts' cone-edge wrenches, their best basis (eq. 4) against the
  // threshold, and the test of the nth finger built on it; false when the quality falls short
  // or the first contacts are shown to close already (and such sets are rejected).
  bool CheckFirstContacts() {
    SynthesisStats& stats = out_.stats;
    for (int i = 0; i < first_count_; ++i) {
      scratch_.ContactWrenches(ctx_, first_[i], &wrenches_, i * m_);
    }
    basis_ = FindBestBasis(wrenches_, m_);
    if (!(basis_.quality >= std::max(options_.quality_threshold, kMinBasisQuality))) {
      ++stats.rejected_quality;
      return false;
    }
    tested_.leftCols(first_count_ * m_) = wrenches_;
    // Whether the first n-1 contacts already close is decided lazily, at the first accepted
    // candidate: most first-contact sets find no candidate and never need the LP. The cone tests
    // know it from their facets (none: cone(W) is all of R^6).
    first_closing_ = -1;  // unknown
    basis_test_.reset();
    cone_test_.reset();
    if (!ctx_.classic) {
      basis_test_.emplace(basis_);
      // B^-1 usually tells at once whether the first contacts close (a quarter of the random
      // sets do at m = 3, most at m = 8): those are rejected before any candidate or facet, and
      // the lazy LP is left for the sets it cannot tell.
      if (options_.reject_closing_first_contacts) {
        const BasisCertificate certificate = basis_test_->Certify(wrenches_, basis_.columns);
        if (certificate == BasisCertificate::kCloses) {
          ++stats.rejected_closing;
          return false;
        }
        if (certificate == BasisCertificate::kDoesNotClose) first_closing_ = 0;
      }
    }
    // cone-full: candidates decided by the complete LP before the facets are enumerated.
    lp_candidates_left_ = 0;
    if (ctx_.cone_test) {
      lp_candidates_left_ = options_.test == ClosureTestKind::kConeFull ? ctx_.lp_candidates : 0;
      if (lp_candidates_left_ == 0 && !BuildFacets()) {
        ++stats.rejected_closing;
        return false;
      }
    }
    return true;
  }

  // The cone tests' facets; false when they show that the first contacts close and such sets
  // are rejected.
  bool BuildFacets() {
    cone_test_.emplace(wrenches_, basis_.columns);
    // No facets: the first contacts close. Facets left (or overflowed ones) do not prove the
    // contrary within the DD's tolerance: the lazy LP below decides, as for the other tests.
    if (cone_test_->already_closes()) first_closing_ = 1;
    return !(first_closing_ == 1 && options_.reject_closing_first_contacts);
  }

  // Steps 9-26: scan up to nbpoints candidates (x > alpha) or try a single one. Candidates are
  // drawn kScanBlock at a time, whichever test runs and whatever the SIMD target, so a seed
  // draws the same candidates on every machine; the block kernels then decide a block at once.
  void ScanNthFinger() {
    const int nth_from = per_finger_ ? 0 : first_count_;  // the pool's positions for the nth
    const int remaining = per_finger_ ? static_cast<int>(ctx_.finger_region.back().size())
                                      : static_cast<int>(ctx_.region.size()) - first_count_;
    const int tries =
        rng_.UniformOpen() > options_.alpha ? std::min(options_.nbpoints, remaining) : 1;
    // The basis and cone tests decide a block of candidates at once (candidate_kernel.h); the
    // cone test only while it has its facets (with rank < 6 or an overflow it has none to scan).
    block_test_ = options_.test == ClosureTestKind::kBasis ||
                  (options_.test == ClosureTestKind::kCone && !cone_test_->closes_nothing() &&
                   !cone_test_->overflowed());
    deepest_ = -1;
    deepest_margin_ = -std::numeric_limits<double>::infinity();
    bool scan_over = false;
    for (int s0 = 0; s0 < tries && !scan_over; s0 += kScanBlock) {
      const int count = std::min(kScanBlock, tries - s0);
      int block[kScanBlock];
      const std::uint32_t far_mask = DrawCandidates(nth_from + s0, remaining - s0, count, block);
      const std::uint64_t passed = BlockVerdicts(block, count);
      for (int b = 0; b < count; ++b) {
        // A hull per candidate (classic) can be slow enough to matter for the time limit.
        if (ctx_.classic && Clock::now() >= ctx_.deadline) {
          scan_over = true;
          break;
        }
        if (!(far_mask >> b & 1u)) continue;
        ++out_.stats.candidates_tested;
        if ((block_test_ || block_filter_) && !(passed >> b & 1u)) continue;
        if (Decide(block[b]) == Next::kStop) {
          scan_over = true;
          break;
        }
      }
    }
    // The deepest completion: only that one is confirmed, after the scan.
    if (deepest_ >= 0) {
      LoadCandidate(deepest_);
      if (Confirms(deepest_)) {
        Record(deepest_, deepest_margin_);
      } else {
        ++out_.stats.rejected_by_confirmation;
      }
    }
  }

  // Draws `count` nth-finger candidates into `block` (pool positions from `slot`, `left` of them
  // not yet drawn); bit b of the result: candidate b may be tried (far enough from the first
  // contacts, and seen when it must be).
  std::uint32_t DrawCandidates(int slot, int left, int count, int* block) {
    std::vector<int>& pool = scratch_.pool;
    const std::vector<int>& nth_points = per_finger_ ? ctx_.finger_region.back() : ctx_.region;
    std::uint32_t far_mask = 0;
    for (int b = 0; b < count; ++b) {
      std::swap(pool[slot + b], pool[slot + b + rng_.UniformIndex(left - b)]);
      block[b] = nth_points[static_cast<size_t>(pool[slot + b])];
      bool far = true;
      for (int a = 0; a < first_count_ && far; ++a) {
        far = ctx_.FarEnough(first_[a], block[b]) && (!per_finger_ || first_[a] != block[b]);
      }
      if (nth_must_be_seen_ && !object_.observed()[block[b]]) far = false;
      far_mask |= static_cast<std::uint32_t>(far) << b;
    }
    return far_mask;
  }

  // The block kernels' verdicts on a block of candidates (bit b: candidate b passes): the basis
  // and cone tests' own (block_test_), or cone-full's filter once its facets are there, which
  // leaves out the candidates no force of whose cone can pass (block_filter_).
  std::uint64_t BlockVerdicts(const int* block, int count) {
    block_filter_ = options_.test == ClosureTestKind::kConeFull && cone_test_ &&
                    !cone_test_->closes_nothing() && !cone_test_->overflowed();
    if (block_test_) {
      return options_.test == ClosureTestKind::kBasis
                 ? SufficientAcceptsBlock(basis_test_->inverse(), ctx_.candidates, block, count)
                 : ConeAcceptsBlock(cone_test_->facet_normals(), ctx_.candidates, block, count);
    }
    if (block_filter_) {
      return ConeAcceptsBlock(cone_test_->facet_normals(), ctx_.candidates, block, count,
                              ctx_.whole_cone_filter);
    }
    return 0;
  }

  // One candidate, past the block kernels: accepted by the test, the first contacts shown not
  // to close, confirmed and recorded (or kept as the deepest so far); kStop ends the scan.
  Next Decide(int candidate) {
    SynthesisStats& stats = out_.stats;
    if (ctx_.whole_cone) LoadCandidate(candidate);
    double margin = 0.0;
    // cone-full before its facets: the complete LP decides, and is its own confirmation.
    bool decided_by_lp = false;
    if (options_.test == ClosureTestKind::kConeFull && !cone_test_) {
      if (lp_candidates_left_ > 0) {
        --lp_candidates_left_;
        const ClosureVerdict verdict = LpClosureTest(tested_, true);
        if (!verdict.force_closure) return Next::kCandidate;
        margin = verdict.margin;
        decided_by_lp = true;
      } else if (!BuildFacets()) {
        ++stats.rejected_closing;
        return Next::kStop;
      }
    }
    if (!decided_by_lp && !Accepts(candidate, block_test_, &margin)) return Next::kCandidate;
    if (options_.reject_closing_first_contacts && FirstContactsClose()) {
      ++stats.rejected_closing;
      return Next::kStop;
    }
    if (options_.deepest_completion) {
      if (margin > deepest_margin_) {
        deepest_ = candidate;
        deepest_margin_ = margin;
      }
      return Next::kCandidate;
    }
    if (!ctx_.whole_cone) LoadCandidate(candidate);
    if (!decided_by_lp && !Confirms(candidate)) {
      ++stats.rejected_by_confirmation;
      return Next::kCandidate;
    }
    Record(candidate, margin);
    return Next::kStop;
  }

  // Whether the first n-1 contacts close without the nth, decided at the first acceptance: by
  // the basis's certificate when it tells (their basis has quality >= kMinBasisQuality, so rank
  // 6 is known), by the LP otherwise.
  bool FirstContactsClose() {
    if (first_closing_ < 0 && basis_test_) {
      const BasisCertificate c = basis_test_->Certify(wrenches_, basis_.columns, true);
      if (c != BasisCertificate::kUnknown) first_closing_ = c == BasisCertificate::kCloses;
    }
    if (first_closing_ < 0) first_closing_ = LpClosureTest(wrenches_, true).force_closure ? 1 : 0;
    return first_closing_ == 1;
  }

  // The nth finger's wrenches as the test sees them, into `tested_`.
  void LoadCandidate(int candidate) {
    if (ctx_.whole_cone) {
      Eigen::Matrix3Xd& edges = scratch_.edges;
      ctx_.cone.Edges(object_.normals().col(candidate), ctx_.contact_mu[candidate], &edges);
      for (int j = 0; j < m_; ++j) {
        tested_.col(first_count_ * m_ + j) = object_.WrenchAt(candidate, edges.col(j));
      }
    } else {
      tested_.col(first_count_ * m_) = ctx_.candidates.col(candidate);
    }
  }

  // The test's verdict on the loaded candidate, with its margin; `passed`: the block kernel
  // already accepted it.
  bool Accepts(int candidate, bool passed, double* margin) {
    switch (options_.test) {
      case ClosureTestKind::kBasis: {
        const Wrench gamma = ctx_.candidates.col(candidate);
        if (!passed && !basis_test_->Accepts(gamma)) return false;
        *margin = basis_test_->Test(gamma).margin;
        return true;
      }
      case ClosureTestKind::kCone: {
        const Wrench gamma = ctx_.candidates.col(candidate);
        if (!passed && !cone_test_->Accepts(gamma)) return false;
        *margin = cone_test_->TestForce(gamma).margin;
        return true;
      }
      case ClosureTestKind::kConeFull: {
        const ConeTestResult r = cone_test_->TestCone(tested_.rightCols(m_));
        *margin = r.margin;
        return r.force_closure;
      }
      case ClosureTestKind::kClassic: {
        const ClassicTestResult hull = ClassicClosureTest(tested_);
        *margin = hull.epsilon;
        return hull.force_closure;
      }
    }
    return false;
  }

  // The acceptance re-decided: the basis test's explicit B^-1 by a backward-stable solve; the
  // cone tests' facets and qhull's double arithmetic by the complete LP.
  bool Confirms(int candidate) {
    if (options_.test == ClosureTestKind::kBasis) {
      return basis_test_->Confirms(ctx_.candidates.col(candidate));
    }
    return LpClosureTest(tested_, true).force_closure;
  }

  void Record(int candidate, double margin) {
    Grasp& grasp = out_.grasp;
    grasp.contacts = first_;
    grasp.contacts.push_back(candidate);
    for (int c : grasp.contacts) {
      grasp.observed.push_back(object_.observed()[c]);
      grasp.edges.emplace_back(3, m_);
      ctx_.cone.Edges(object_.normals().col(c), ctx_.contact_mu[c], &grasp.edges.back());
    }
    grasp.basis_quality = basis_.quality;
    grasp.basis_columns = basis_.columns;
    grasp.test_margin = margin;
    grasp.test = options_.test;
    out_.found = true;
  }

  const SearchContext& ctx_;
  const SynthesisOptions& options_;
  const ObjectModel& object_;
  const int m_;
  const int first_count_;
  // Each finger from its own points: the first n-1 drawn from theirs, the nth scanned in its own.
  const bool per_finger_;
  internal::Rng rng_;
  Scratch& scratch_;
  std::vector<int>& first_;   // the first n-1 contacts (object indices)
  WrenchMatrix& wrenches_;    // their m edge wrenches each
  WrenchMatrix& tested_;      // those, then the nth finger's
  StreamResult out_;
  // The current first-contact set: its basis, the tests built on it, whether it closes (-1:
  // not known yet), cone-full's LP decisions left, and whether the nth must be seen.
  WrenchBasis basis_;
  std::optional<SufficientClosureTest> basis_test_;
  std::optional<ConeClosureTest> cone_test_;
  int first_closing_ = -1;
  int lp_candidates_left_ = 0;
  bool nth_must_be_seen_ = false;
  // The current scan: whether the block kernels decide (block_test_) or filter (block_filter_),
  // and the deepest accepted candidate so far.
  bool block_test_ = false;
  bool block_filter_ = false;
  int deepest_ = -1;
  double deepest_margin_ = 0.0;
};

StreamResult SearchOne(const SearchContext& ctx, std::uint64_t stream_seed, Scratch* scratch) {
  return SearchStream(ctx, stream_seed, scratch).Run();
}

void Accumulate(const SynthesisStats& s, SynthesisStats* total) {
  total->iterations += s.iterations;
  total->rejected_spacing += s.rejected_spacing;
  total->rejected_aligned += s.rejected_aligned;
  total->rejected_quality += s.rejected_quality;
  total->rejected_closing += s.rejected_closing;
  total->rejected_predicted += s.rejected_predicted;
  total->candidates_tested += s.candidates_tested;
  total->rejected_by_confirmation += s.rejected_by_confirmation;
}

// The sorted contact sets of the grasps kept so far, to drop repeats: open addressing over one
// flat array of keys, so a key costs no allocation (a std::set of vectors was 9% of a planning
// run's profile, with its allocations).
class GraspKeySet {
 public:
  explicit GraspKeySet(int fingers) : fingers_(fingers), slots_(1024, -1) {}

  // Inserts the sorted contact set `key` (fingers_ entries); false when it was already there.
  bool Insert(const std::vector<int>& key) {
    if (2 * (count_ + 1) > slots_.size()) Grow();
    size_t slot = Find(key.data());
    if (slots_[slot] >= 0) return false;
    slots_[slot] = static_cast<long>(count_++);
    keys_.insert(keys_.end(), key.begin(), key.end());
    return true;
  }

 private:
  std::uint64_t Hash(const int* key) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < fingers_; ++i) h = internal::SplitMix64(h ^ static_cast<std::uint32_t>(key[i]));
    return h;
  }
  // The slot holding `key`, or the empty slot where it would go (linear probing).
  size_t Find(const int* key) const {
    const size_t mask = slots_.size() - 1;
    for (size_t slot = Hash(key) & mask;; slot = (slot + 1) & mask) {
      const long at = slots_[slot];
      if (at < 0 || std::equal(key, key + fingers_, keys_.data() + at * fingers_)) return slot;
    }
  }
  void Grow() {
    std::vector<long> old(slots_.size() * 2, -1);
    slots_.swap(old);
    for (size_t k = 0; k < count_; ++k) slots_[Find(keys_.data() + k * fingers_)] = static_cast<long>(k);
  }

  int fingers_;
  std::vector<long> slots_;  // index of a key in keys_, or -1; a power of two, at most half full
  std::vector<int> keys_;
  size_t count_ = 0;
};

// Takes the streams' results in stream order: each new contact set's grasp is kept until K are,
// and the first stream that found nothing ends the search with its reason.
class StreamMerger {
 public:
  StreamMerger(const SynthesisOptions& options, SynthesisResult* result)
      : wanted_(options.grasps), seen_(options.fingers), result_(result) {}

  // Merges `streams`, the results of consecutive streams, the earliest first.
  void Merge(std::vector<StreamResult>* streams) {
    for (StreamResult& s : *streams) {
      if (done()) return;
      Accumulate(s.stats, &result_->stats);
      if (!s.found) {
        result_->stop_reason = s.stop_reason;
        stopped_ = true;
        return;
      }
      key_.assign(s.grasp.contacts.begin(), s.grasp.contacts.end());
      std::sort(key_.begin(), key_.end());
      if (seen_.Insert(key_)) result_->grasps.push_back(std::move(s.grasp));
    }
  }
  // Whether the search is over: K grasps kept, or a stream found nothing.
  bool done() const {
    return stopped_ || static_cast<int>(result_->grasps.size()) >= wanted_;
  }

 private:
  int wanted_;
  GraspKeySet seen_;
  SynthesisResult* result_;
  std::vector<int> key_;
  bool stopped_ = false;
};

// Joins a thread when its scope ends, however it ends.
struct JoinOnExit {
  std::thread* thread;
  ~JoinOnExit() {
    if (thread->joinable()) thread->join();
  }
};

// Polls `ready` for up to a millisecond: true once it holds. A thread that sleeps between two
// chunks wakes 0.5-1 ms late on this machine's virtual cores (7% of a 14 ms chunk); the gap
// between chunks is a few microseconds.
template <typename Ready>
bool PollBriefly(const Ready& ready) {
  const auto until = Clock::now() + std::chrono::milliseconds(1);
  for (int polls = 0;; ++polls) {
    if (ready()) return true;
    if (polls % 64 == 63) {
      if (Clock::now() >= until) return false;
      std::this_thread::yield();
    }
  }
}

// Runs chunks of streams on `threads` threads: the caller's and helpers started once per search,
// which wait between chunks (starting the helpers for every chunk cost 0.3-0.5 ms of each
// 16 ms chunk in `fcgrasp bench paper`'s 2-thread run), polling before they sleep.
class StreamRunner {
 public:
  StreamRunner(const SearchContext& ctx, int threads) : ctx_(ctx) {
    for (int t = 1; t < threads; ++t) {
      try {
        helpers_.emplace_back([this] { Serve(); });
      } catch (const std::system_error&) {
        break;  // fewer threads to be had: the streams run on those there are
      }
    }
  }
  ~StreamRunner() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : helpers_) t.join();
  }
  StreamRunner(const StreamRunner&) = delete;
  StreamRunner& operator=(const StreamRunner&) = delete;

  // Runs streams [begin, end); stream k's result lands at k - begin.
  void Run(long begin, long end, std::vector<StreamResult>* results) {
    results->resize(end - begin);  // each slot is assigned by Work: its old contents go then
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      begin_ = begin;
      end_ = end;
      results_ = results;
      next_ = begin;
      busy_ = helpers_.size();
      ++chunk_;  // last: a helper that sees it sees the rest
    }
    wake_.notify_all();
    Scratch scratch(ctx_);
    Work(&scratch);
    if (PollBriefly([this] { return busy_ == 0; })) return;
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return busy_ == 0; });
  }

 private:
  void Work(Scratch* scratch) {
    long count = 0;
    for (long k = Take(&count); count > 0; k = Take(&count)) {
      for (long i = k; i < k + count; ++i) {
        (*results_)[i - begin_] = SearchOne(ctx_, StreamSeed(ctx_.options.seed, i), scratch);
      }
    }
  }
  // Hands out the next streams, guided (as OpenMP's schedule(guided)): a share of what is left,
  // down to single streams at the chunk's end so that the threads finish together. One stream
  // at a time, both threads wrote the shared counter and neighbouring result slots 20,000
  // times per 20,000-grasp plan, and each stream cost 11% more CPU than on one thread (7.3 us
  // against 6.6); handed out guided, 4% more. Returns the first stream, `count` of them (0:
  // none left).
  long Take(long* count) {
    const long threads = static_cast<long>(helpers_.size()) + 1;
    long k = next_.load(std::memory_order_relaxed);
    for (;;) {
      const long left = end_ - k;
      if (left <= 0) {
        *count = 0;
        return k;
      }
      const long n = std::max(1L, left / (kGuidedShare * threads));
      if (next_.compare_exchange_weak(k, k + n)) {
        *count = n;
        return k;
      }
    }
  }
  void Serve() {
    Scratch scratch(ctx_);
    long done = 0;  // the last chunk this helper worked on
    const auto next_chunk = [&] { return quit_ || chunk_ != done; };
    for (;;) {
      if (!PollBriefly(next_chunk)) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, next_chunk);
      }
      if (quit_) return;
      done = chunk_;
      Work(&scratch);
      const std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_ == 0) idle_.notify_one();
    }
  }

  // A thread takes 1 / (kGuidedShare threads) of the streams left in the chunk.
  static constexpr long kGuidedShare = 2;
  const SearchContext& ctx_;
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::atomic<bool> quit_{false};
  std::atomic<long> chunk_{0};   // chunks started
  std::atomic<size_t> busy_{0};  // helpers still working on the current chunk
  long begin_ = 0, end_ = 0;
  std::atomic<long> next_{0};
  std::vector<StreamResult>* results_ = nullptr;
};

// A necessary condition, for few contacts: every grasp's wrenches are a subset of the union of
// all contacts' wrenches, and a subset of a set that does not positively span R^6 does not
// either. Too many wrenches to check count as closing.
bool UnionCloses(const SearchContext& ctx) {
  const int m = ctx.m;
  const long count = static_cast<long>(ctx.region.size()) * m;
  if (count > kUnionCheckWrenches) return true;
  WrenchMatrix w(6, count);
  Eigen::Matrix3Xd edges;
  long col = 0;
  for (int i : ctx.region) {
    ctx.cone.Edges(ctx.object.normals().col(i), ctx.contact_mu[i], &edges);
    for (int j = 0; j < m; ++j) w.col(col++) = ctx.object.WrenchAt(i, edges.col(j));
  }
  return LpClosureTest(w).force_closure;
}

}  // namespace

SynthesisResult PlanGrasps(const ObjectModel& object, const SynthesisOptions& options) {
  const auto start = Clock::now();
  const SearchContext ctx(object, options, start);
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  // Grasp k is the first grasp of search stream k. Streams are independent and read in index
  // order, so the grasps depend on the seed only, never on the thread count. A stream whose grasp
  // repeats an earlier one is replaced by a further stream.
  SynthesisResult result;
  result.stats.excluded_normal_error = ctx.excluded_normal_error;
  result.stats.excluded_orientation = ctx.excluded_orientation;
  const bool finger_without_points =
      std::any_of(ctx.finger_region.begin(), ctx.finger_region.end(),
                  [](const std::vector<int>& own) { return own.empty(); });
  if (static_cast<int>(ctx.region.size()) < options.fingers || finger_without_points ||
      ctx.observed_in_region < options.fingers - ctx.max_predicted) {
    result.stop_reason = StopReason::kTooFewContacts;
    result.stats.elapsed_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return result;
  }
  if (options.check_one_sided) {
    // On the points that can be contacts, with the user's cones: one-sided there, one-sided with
    // every narrower cone the contacts plan with, and the verdict is about the true cones of mu
    // (not the narrowed ones, which would prove nothing about the object).
    result.one_sided = OneSidedForces(object, options.mu, options.cone_edges, ctx.region);
    if (result.one_sided.one_sided) {
      result.stop_reason = StopReason::kOneSidedForces;
      result.stats.elapsed_ms =
          std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      return result;
    }
    if (!UnionCloses(ctx)) {
      result.stop_reason = StopReason::kNoClosingSet;
      result.stats.elapsed_ms =
          std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      return result;
    }
  }
  result.grasps.reserve(std::min(options.grasps, 1 << 16));
  result.stop_reason = StopReason::kFoundAll;
  // Streams run in chunks, so a large K never holds more than two chunks of results at once.
  // With more than one thread, a chunk is merged on its own thread while the next one runs, the
  // next sized as if every stream of the first gave a new grasp: the merge's page faults and
  // allocations (a tenth of a 2-thread run's wall time when it ran between the chunks) then
  // overlap the search. On one thread each chunk is merged before the next is sized.
  constexpr long kChunk = 4096;
  const long max_streams = 4L * options.grasps + 64;
  const bool overlap = threads > 1;
  std::vector<StreamResult> ready, running;  // ready: streams [ready_first, launched), unmerged
  long launched = 0, ready_first = 0;
  StreamMerger merger(options, &result);
  StreamRunner runner(ctx, threads);  // after the results: its helpers end before they go
  while (!merger.done()) {
    const long pending = launched - ready_first;
    const long wanted = options.grasps - static_cast<long>(result.grasps.size()) - pending;
    const long end = std::min({launched + std::max(0L, wanted), launched + kChunk, max_streams});
    if (end == launched) {
      if (pending == 0) {
        result.stop_reason = StopReason::kIterationLimit;  // only repeats were found
        break;
      }
      merger.Merge(&ready);  // the last chunk (or one whose repeats left grasps to find)
      ready_first = launched;
      continue;
    }
    std::thread merging;
    const JoinOnExit join_merging{&merging};
    if (pending > 0) {  // only with overlap
      try {
        merging = std::thread([&] { merger.Merge(&ready); });
      } catch (const std::system_error&) {
        merger.Merge(&ready);  // no thread to be had: merged here, first
      }
    }
    runner.Run(launched, end, &running);
    if (merging.joinable()) merging.join();
    ready.swap(running);
    ready_first = launched;
    launched = end;
    if (!overlap) {
      merger.Merge(&ready);
      ready_first = launched;
    }
  }
  result.stats.elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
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
