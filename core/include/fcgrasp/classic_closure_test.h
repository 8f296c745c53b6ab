#pragma once

#include <string>

#include "fcgrasp/wrench.h"

namespace fcgrasp {

/// How qhull fared on one wrench set.
enum class QhullStatus {
  kOk,         ///< The hull was built.
  kFlat,       ///< The wrenches do not span R^6 (QH6154 flat simplex, QH6214 too few points).
  kPrecision,  ///< qhull reported a precision problem, or the origin lies within qhull's own
               ///< round-off bound (qh DISTround) of a facet: no verdict.
  kError,      ///< Any other qhull error.
};

/// Verdict of the classic convex-hull method on one wrench set.
struct ClassicTestResult {
  /// Origin strictly inside the hull (every facet offset < 0). False unless status is kOk.
  bool force_closure = false;
  /// min over facets of -offset: qhull's largest-ball radius (its "Qt" value); 0 unless force
  /// closure.
  double epsilon = 0.0;
  /// Outcome of the qhull call.
  QhullStatus status = QhullStatus::kError;
  /// qhull's error code (6154, 6297, ...), 0 when none.
  int qhull_code = 0;
  /// First line of qhull's message, empty when none.
  std::string message;
};

/// The classic complete method of the paper's section VI (and of GraspIt!, Simox, OpenRAVE,
/// Dex-Net): the 6D convex hull of the primitive wrenches with qhull ("qhull Qt"), force closure
/// when the origin is strictly inside. Uses the reentrant libqhull_r: no global state, no files
/// written, safe from several threads. qhull's errors become results; more than
/// kMaxHullWrenches wrenches give kError without a hull.
ClassicTestResult ClassicClosureTest(const WrenchMatrix& wrenches);

}  // namespace fcgrasp
