#pragma once

// The nth-finger candidate tests on blocks of candidates, vectorised with Google Highway and
// dispatched at run time to the best instruction set this CPU has (AVX-512, AVX2 or SSE4).
// The scalar tests (SufficientClosureTest::Accepts, ConeClosureTest::Accepts) stay the
// reference: the same rule, decided one candidate at a time.

#include <cstdint>
#include <string>
#include <vector>

#include "fcgrasp/tolerances.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// Instruction sets of the candidate kernels, best last.
enum class SimdTarget {
  kScalar,  ///< The scalar reference tests, one candidate at a time (no Highway).
  kSse4,    ///< Highway's SSE4 target: 128-bit vectors, two doubles per vector.
  kAvx2,    ///< Highway's AVX2 target (AVX2 and FMA): 256-bit vectors, four doubles.
  kAvx512,  ///< Highway's AVX3 target (AVX-512 F, VL, DQ, BW): 512-bit vectors, eight doubles.
};

/// "scalar", "sse4", "avx2", "avx512".
const char* ToString(SimdTarget target);
/// The target named `name` (as ToString writes it); false when none has that name.
bool ParseSimdTarget(const std::string& name, SimdTarget* target);

/// The targets this CPU and this build can run, scalar first.
std::vector<SimdTarget> SupportedSimdTargets();
/// The target the kernels use now: the best supported one, capped by CapSimdTarget or, until it
/// is called, by the environment variable FCGRASP_SIMD (a name of ParseSimdTarget; an unknown
/// name is ignored with a warning on standard error).
SimdTarget ActiveSimdTarget();
/// Caps the kernels' target for the whole process (a cap above what the CPU runs gives the best
/// it runs). Not meant to be called while other threads run kernels.
void CapSimdTarget(SimdTarget cap);

/// The normal-force wrench w(-n_i) of every point of an object, scaled to unit length, stored as
/// structure of arrays (row r of every wrench contiguous) so that blocks of candidates load as
/// vectors. Built once per object (ObjectModel::candidate_wrenches).
class CandidateWrenches {
 public:
  CandidateWrenches() = default;
  /// From wrenches, one per column (normalised here).
  explicit CandidateWrenches(const WrenchMatrix& wrenches);

  /// Number of wrenches (candidates), one per column given.
  int size() const { return size_; }
  /// Component r (0..5) of every wrench; readable up to a multiple of 8 entries (zero padding).
  const double* row(int r) const { return rows_[r].data(); }
  /// Wrench i as a column.
  Wrench col(int i) const;

 private:
  int size_ = 0;
  std::vector<double> rows_[6];
};

/// Most candidates one block call takes.
inline constexpr int kCandidateBlock = 64;

/// The sufficient test (prop. 7) on candidates `index[0..count)` (count <= kCandidateBlock) of
/// `wrenches`: bit k of the result is set when candidate index[k] passes
/// SufficientClosureTest::Accepts with B^-1 = `inverse`. The same rule as the scalar test; the
/// vector targets use fused multiply-adds, so a candidate within about 1e-15 relative of the
/// acceptance margin can be decided the other way.
std::uint64_t SufficientAcceptsBlock(const Matrix6d& inverse, const CandidateWrenches& wrenches,
                                     const int* index, int count);
/// The same on the contiguous candidates first .. first + count - 1.
std::uint64_t SufficientAcceptsRange(const Matrix6d& inverse, const CandidateWrenches& wrenches,
                                     int first, int count);

/// The cone test's facet scan (ConeClosureTest::Accepts) on candidates `index[0..count)`: bit k
/// is set when h . g < `threshold` (by default -kConeAcceptMargin) for every facet normal h (a
/// column of `facet_normals`) and the unit wrench g of candidate index[k]. A block stops at the
/// first facet that every one of its candidates violates. With no facets every candidate
/// passes. The planner's whole-cone test (cone-full) uses a positive threshold as a filter: a
/// candidate that some facet rejects by more than its cone's width cannot pass.
std::uint64_t ConeAcceptsBlock(const WrenchMatrix& facet_normals,
                               const CandidateWrenches& wrenches, const int* index, int count,
                               double threshold = -kConeAcceptMargin);
/// The same on the contiguous candidates first .. first + count - 1.
std::uint64_t ConeAcceptsRange(const WrenchMatrix& facet_normals,
                               const CandidateWrenches& wrenches, int first, int count,
                               double threshold = -kConeAcceptMargin);

}  // namespace fcgrasp
