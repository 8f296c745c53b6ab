// The candidate kernels (candidate_kernel.h). Highway compiles the HWY_NAMESPACE part once per
// x86 target (foreach_target.h re-includes this file); HWY_DYNAMIC_DISPATCH then calls the
// best one the CPU runs, among those CapSimdTarget leaves.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "candidate_kernel.cc"
#include "hwy/foreach_target.h"  // must come before highway.h
#include "hwy/highway.h"

#include <cstdint>

#include "fcgrasp/candidate_kernel.h"
#include "fcgrasp/tolerances.h"

HWY_BEFORE_NAMESPACE();
namespace fcgrasp {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;

// Lanes [b, b + N) of the candidates: contiguous from `first`, or gathered through `index`.
struct Contiguous {
  int first;
  V Load(D d, const double* row, int b) const { return hn::LoadU(d, row + first + b); }
};
struct Gathered {
  const std::int64_t* index;
  V Load(D d, const double* row, int b) const {
    const hn::RebindToSigned<D> di;
    return hn::GatherIndex(d, row, hn::LoadU(di, index + b));
  }
};

// The lanes of `mask` as bits, lane 0 lowest.
std::uint64_t MaskBits(D d, hn::Mask<D> mask) {
  std::uint8_t bytes[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  hn::StoreMaskBits(d, mask, bytes);
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(bytes[i]) << (8 * i);
  return bits;
}

// beta = B^-1 g lane by lane (columns accumulated in order, as Eigen's product does), then the
// rule of SufficientClosureTest, max beta < -margin * max |beta|, as max beta < margin * min beta:
// the same decision (when every beta_i < 0, max |beta| = -min beta exactly; otherwise both
// sides reject), one operation fewer per coordinate.
template <class Loader>
std::uint64_t Sufficient(const double* inverse, const double* const* rows, int count,
                         const Loader& loader) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const V margin = hn::Set(d, kSufficientTestMarginRelative);
  std::uint64_t bits = 0;
  for (int b = 0; b < count; b += n) {
    V g[6];
    for (int c = 0; c < 6; ++c) g[c] = loader.Load(d, rows[c], b);
    V least = hn::Zero(d), most = hn::Zero(d);
    for (int r = 0; r < 6; ++r) {
      // inverse is column-major: entry (r, c) at 6 c + r.
      V beta = hn::Mul(hn::Set(d, inverse[r]), g[0]);
      for (int c = 1; c < 6; ++c) beta = hn::MulAdd(hn::Set(d, inverse[6 * c + r]), g[c], beta);
      most = r == 0 ? beta : hn::Max(most, beta);
      least = r == 0 ? beta : hn::Min(least, beta);
    }
    const auto accept = hn::And(hn::Lt(most, hn::Mul(margin, least)), hn::FirstN(d, count - b));
    bits |= MaskBits(d, accept) << b;
  }
  return bits;
}

// Every facet normal h (6 consecutive doubles each) has h . g < threshold; a vector of lanes
// stops at the first facet all of its live lanes violate.
template <class Loader>
std::uint64_t Cone(const double* facets, int facet_count, double threshold,
                   const double* const* rows, int count, const Loader& loader) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const V margin = hn::Set(d, threshold);
  std::uint64_t bits = 0;
  for (int b = 0; b < count; b += n) {
    V g[6];
    for (int c = 0; c < 6; ++c) g[c] = loader.Load(d, rows[c], b);
    auto alive = hn::FirstN(d, count - b);
    for (int f = 0; f < facet_count; ++f) {
      const double* h = facets + 6 * f;
      V dot = hn::Mul(hn::Set(d, h[0]), g[0]);
      for (int c = 1; c < 6; ++c) dot = hn::MulAdd(hn::Set(d, h[c]), g[c], dot);
      alive = hn::And(alive, hn::Lt(dot, margin));
      if (hn::AllFalse(d, alive)) break;
    }
    bits |= MaskBits(d, alive) << b;
  }
  return bits;
}

std::uint64_t SufficientGathered(const double* inverse, const double* const* rows,
                                 const std::int64_t* index, int count) {
  return Sufficient(inverse, rows, count, Gathered{index});
}
std::uint64_t SufficientContiguous(const double* inverse, const double* const* rows, int first,
                                   int count) {
  return Sufficient(inverse, rows, count, Contiguous{first});
}
std::uint64_t ConeGathered(const double* facets, int facet_count, double threshold,
                           const double* const* rows, const std::int64_t* index, int count) {
  return Cone(facets, facet_count, threshold, rows, count, Gathered{index});
}
std::uint64_t ConeContiguous(const double* facets, int facet_count, double threshold,
                             const double* const* rows, int first, int count) {
  return Cone(facets, facet_count, threshold, rows, count, Contiguous{first});
}

}  // namespace HWY_NAMESPACE
}  // namespace fcgrasp
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <atomic>
#include <cstdlib>
#include <iostream>

#include "fcgrasp/closure_test.h"
#include "format.h"

namespace fcgrasp {

HWY_EXPORT(SufficientGathered);
HWY_EXPORT(SufficientContiguous);
HWY_EXPORT(ConeGathered);
HWY_EXPORT(ConeContiguous);

namespace {

// Highway's bit for each vector target.
std::int64_t HighwayBit(SimdTarget t) {
  switch (t) {
    case SimdTarget::kAvx512:
      return HWY_AVX3;
    case SimdTarget::kAvx2:
      return HWY_AVX2;
    case SimdTarget::kSse4:
      return HWY_SSE4;
    case SimdTarget::kScalar:
      break;
  }
  return 0;
}

// What SupportedTargets said before any cap, and the target in use now.
struct Dispatch {
  std::int64_t cpu = 0;
  std::atomic<int> active{0};
};

SimdTarget BestOf(std::int64_t targets) {
  // Highway's bits: a lower bit is a better target (AVX3_DL and AVX3 below AVX2 below SSE4).
  for (SimdTarget t : {SimdTarget::kAvx512, SimdTarget::kAvx2, SimdTarget::kSse4}) {
    const std::int64_t bit = HighwayBit(t);
    const std::int64_t better_or_equal = bit | (bit - 1);
    if (targets & better_or_equal & HWY_TARGETS) return t;
  }
  return SimdTarget::kScalar;
}

void Apply(Dispatch* d, SimdTarget cap) {
  const SimdTarget best = BestOf(d->cpu);
  const SimdTarget chosen = static_cast<int>(cap) < static_cast<int>(best) ? cap : best;
  // Disable every Highway target better than the chosen one (none for the scalar path, which
  // does not call Highway).
  hwy::DisableTargets(chosen == SimdTarget::kScalar ? 0 : HighwayBit(chosen) - 1);
  d->active.store(static_cast<int>(chosen));
}

Dispatch& State() {
  static Dispatch* state = [] {
    auto* d = new Dispatch;
    d->cpu = hwy::SupportedTargets();
    SimdTarget cap = SimdTarget::kAvx512;
    if (const char* env = std::getenv("FCGRASP_SIMD")) {
      if (*env && !ParseSimdTarget(env, &cap)) {
        std::cerr << "fcgrasp: FCGRASP_SIMD='" << env
                  << "' is not one of scalar, sse4, avx2, avx512: ignored\n";
        cap = SimdTarget::kAvx512;
      }
    }
    Apply(d, cap);
    return d;
  }();
  return *state;
}

bool UseScalar() { return State().active.load(std::memory_order_relaxed) == 0; }

void CheckCount(int count) {
  if (count < 0 || count > kCandidateBlock) {
    internal::ThrowInvalid("a candidate block holds 0 to ", kCandidateBlock,
                           " candidates, got ", count);
  }
}

bool SufficientRule(const Matrix6d& inverse, const Wrench& g) {
  return SufficientClosureTest::AcceptsCoordinates(inverse * g);
}

// Summed in ConeClosureTest::Accepts's order.
bool ConeRule(const WrenchMatrix& facets, const Wrench& g, double threshold) {
  for (Eigen::Index f = 0; f < facets.cols(); ++f) {
    const double* h = facets.data() + 6 * f;
    const double dot =
        h[0] * g[0] + h[1] * g[1] + h[2] * g[2] + h[3] * g[3] + h[4] * g[4] + h[5] * g[5];
    if (!(dot < threshold)) return false;
  }
  return true;
}

}  // namespace

const char* ToString(SimdTarget target) {
  switch (target) {
    case SimdTarget::kScalar:
      return "scalar";
    case SimdTarget::kSse4:
      return "sse4";
    case SimdTarget::kAvx2:
      return "avx2";
    case SimdTarget::kAvx512:
      return "avx512";
  }
  return "unknown";
}

bool ParseSimdTarget(const std::string& name, SimdTarget* target) {
  for (SimdTarget t :
       {SimdTarget::kScalar, SimdTarget::kSse4, SimdTarget::kAvx2, SimdTarget::kAvx512}) {
    if (name == ToString(t)) {
      *target = t;
      return true;
    }
  }
  return false;
}

std::vector<SimdTarget> SupportedSimdTargets() {
  const std::int64_t cpu = State().cpu & HWY_TARGETS;
  std::vector<SimdTarget> out{SimdTarget::kScalar};
  for (SimdTarget t : {SimdTarget::kSse4, SimdTarget::kAvx2, SimdTarget::kAvx512}) {
    if (cpu & HighwayBit(t)) out.push_back(t);
  }
  return out;
}

SimdTarget ActiveSimdTarget() { return static_cast<SimdTarget>(State().active.load()); }

void CapSimdTarget(SimdTarget cap) { Apply(&State(), cap); }

CandidateWrenches::CandidateWrenches(const WrenchMatrix& wrenches)
    : size_(static_cast<int>(wrenches.cols())) {
  // Padded to a multiple of 8 and 8 more, so that a vector load at any candidate stays inside.
  const size_t padded = (static_cast<size_t>(size_) + 7) / 8 * 8 + 8;
  for (int r = 0; r < 6; ++r) rows_[r].assign(padded, 0.0);
  for (int i = 0; i < size_; ++i) {
    const double norm = wrenches.col(i).norm();
    const double scale = norm > 0.0 ? 1.0 / norm : 0.0;
    for (int r = 0; r < 6; ++r) rows_[r][i] = wrenches(r, i) * scale;
  }
}

Wrench CandidateWrenches::col(int i) const {
  Wrench w;
  for (int r = 0; r < 6; ++r) w(r) = rows_[r][i];
  return w;
}

namespace {

// The component rows of `wrenches`, as the vector kernels take them.
struct Rows {
  const double* row[6];
  explicit Rows(const CandidateWrenches& w) {
    for (int r = 0; r < 6; ++r) row[r] = w.row(r);
  }
};

// Block indices widened for the gathers, padded with a valid one to a whole vector.
struct WideIndex {
  std::int64_t value[kCandidateBlock + 8];
  WideIndex(const int* index, int count) {
    for (int k = 0; k < kCandidateBlock + 8; ++k) value[k] = index[k < count ? k : 0];
  }
};

// The scalar reference: bit k set when `rule` holds for the kth candidate.
template <class Rule>
std::uint64_t ScalarBits(int count, const Rule& rule) {
  std::uint64_t bits = 0;
  for (int k = 0; k < count; ++k) bits |= static_cast<std::uint64_t>(rule(k)) << k;
  return bits;
}

void CheckRange(const CandidateWrenches& wrenches, int first, int count) {
  CheckCount(count);
  if (first < 0 || first + count > wrenches.size()) {
    internal::ThrowInvalid("candidates ", first, " .. ", first + count - 1, " are outside the ",
                           wrenches.size(), " candidates");
  }
}

}  // namespace

std::uint64_t SufficientAcceptsBlock(const Matrix6d& inverse, const CandidateWrenches& wrenches,
                                     const int* index, int count) {
  CheckCount(count);
  if (count == 0) return 0;
  if (UseScalar()) {
    return ScalarBits(count,
                      [&](int k) { return SufficientRule(inverse, wrenches.col(index[k])); });
  }
  const WideIndex wide(index, count);
  return HWY_DYNAMIC_DISPATCH(SufficientGathered)(inverse.data(), Rows(wrenches).row, wide.value,
                                                  count);
}

std::uint64_t SufficientAcceptsRange(const Matrix6d& inverse, const CandidateWrenches& wrenches,
                                     int first, int count) {
  CheckRange(wrenches, first, count);
  if (count == 0) return 0;
  if (UseScalar()) {
    return ScalarBits(count,
                      [&](int k) { return SufficientRule(inverse, wrenches.col(first + k)); });
  }
  return HWY_DYNAMIC_DISPATCH(SufficientContiguous)(inverse.data(), Rows(wrenches).row, first,
                                                    count);
}

std::uint64_t ConeAcceptsBlock(const WrenchMatrix& facet_normals,
                               const CandidateWrenches& wrenches, const int* index, int count,
                               double threshold) {
  CheckCount(count);
  if (count == 0) return 0;
  if (UseScalar()) {
    return ScalarBits(count, [&](int k) {
      return ConeRule(facet_normals, wrenches.col(index[k]), threshold);
    });
  }
  const WideIndex wide(index, count);
  return HWY_DYNAMIC_DISPATCH(ConeGathered)(facet_normals.data(),
                                            static_cast<int>(facet_normals.cols()), threshold,
                                            Rows(wrenches).row, wide.value, count);
}

std::uint64_t ConeAcceptsRange(const WrenchMatrix& facet_normals,
                               const CandidateWrenches& wrenches, int first, int count,
                               double threshold) {
  CheckRange(wrenches, first, count);
  if (count == 0) return 0;
  if (UseScalar()) {
    return ScalarBits(count, [&](int k) {
      return ConeRule(facet_normals, wrenches.col(first + k), threshold);
    });
  }
  return HWY_DYNAMIC_DISPATCH(ConeContiguous)(facet_normals.data(),
                                              static_cast<int>(facet_normals.cols()), threshold,
                                              Rows(wrenches).row, first, count);
}

}  // namespace fcgrasp
#endif  // HWY_ONCE
