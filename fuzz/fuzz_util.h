#pragma once

// What every fuzz target checks after the code under test returned: the invariants whose
// violation is a bug even when nothing crashed. A violation prints one line and traps, so
// libFuzzer saves the input as a crash.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::fuzz {

[[noreturn]] inline void Violated(const std::string& what) {
  std::fprintf(stderr, "fcgrasp fuzz: invariant violated: %s\n", what.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

/// An exception the code under test may not throw: its contract names another type.
[[noreturn]] inline void Unexpected(const char* where, const std::exception& e) {
  Violated(std::string(where) + " threw an undocumented exception: " + e.what());
}

/// Wrenches up to which a grasp is checked whole; the exact LP takes seconds under the sanitizers
/// beyond (264 wrenches: 5 s).
constexpr int kFullCheckWrenches = 64;

/// Every grasp has `fingers` distinct contacts inside the object with m edges each, and is force
/// closure by the exact checker (the planner's soundness claim, synthesis.h). A larger grasp of
/// the basis test is checked on a subset of its own wrenches, the 6 edges of its basis and the m
/// edges of its nth finger: the sufficient test accepted the basis with the nth finger's normal
/// force, the mean of those m edges, and a subset that positively spans R^6 proves the whole set
/// does, exactly (the same doubles).
inline void CheckGrasps(const ObjectModel& object, const SynthesisOptions& options,
                        const SynthesisResult& result) {
  if (static_cast<int>(result.grasps.size()) > options.grasps) Violated("more grasps than asked");
  if (static_cast<int>(result.grasps.size()) < options.grasps &&
      result.stop_reason == StopReason::kFoundAll) {
    Violated("fewer grasps than asked, but the stop reason says all were found");
  }
  if (!result.grasps.empty() && result.stop_reason == StopReason::kOneSidedForces) {
    Violated("grasps reported with the one-sided verdict");
  }
  if (!result.grasps.empty() && result.stop_reason == StopReason::kNoClosingSet) {
    Violated("grasps reported with the no-closing-set verdict");
  }
  ExactCheckOptions exact;
  exact.compute_epsilon = false;  // the verdict is the invariant; epsilon costs a full hull
  const ExactClosureChecker checker(exact);
  for (size_t g = 0; g < result.grasps.size(); ++g) {
    const Grasp& grasp = result.grasps[g];
    const std::string name = "grasp " + std::to_string(g);
    if (static_cast<int>(grasp.contacts.size()) != options.fingers ||
        grasp.edges.size() != grasp.contacts.size()) {
      Violated(name + " has " + std::to_string(grasp.contacts.size()) + " contacts");
    }
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      const int i = grasp.contacts[c];
      if (i < 0 || i >= object.size()) Violated(name + ": contact index out of range");
      if (grasp.edges[c].cols() != options.cone_edges) Violated(name + ": wrong edge count");
      for (size_t d = 0; d < c; ++d) {
        if (grasp.contacts[d] == i) Violated(name + ": repeated contact");
      }
      // An uncertain point is never a contact, and a contact's edges stay in its own narrowed
      // cone (the per-contact rule of SynthesisOptions::normal_margin).
      if (object.orientation_confidence()(i) < options.min_orientation_confidence) {
        Violated(name + ": a contact whose orientation is unsure");
      }
      const double narrowed =
          NarrowedMu(options.mu, object.normal_error()(i) + options.normal_margin);
      if (!(narrowed > 0)) Violated(name + ": a contact whose error bound reaches atan(mu)");
      const Eigen::Vector3d normal = object.normals().col(i);
      for (Eigen::Index e = 0; e < grasp.edges[c].cols(); ++e) {
        const Eigen::Vector3d f = grasp.edges[c].col(e);
        const double along = -f.dot(normal);
        if (!(along > 0) || (f + along * normal).norm() > narrowed * along * (1 + 1e-9) + 1e-12) {
          Violated(name + ": an edge outside its contact's narrowed cone");
        }
      }
    }
    // The robustness figures, when measured: the grasp closes at mu, so min_mu <= mu and the
    // tolerance is its angle to atan(mu).
    if (options.measure_robustness &&
        (!(grasp.min_mu <= options.mu * (1 + 1e-12)) ||
         !(std::abs(grasp.normal_tolerance - (std::atan(options.mu) - std::atan(grasp.min_mu))) <=
           1e-9))) {
      Violated(name + ": robustness figures that disagree (min_mu " + std::to_string(grasp.min_mu) +
               ", tolerance " + std::to_string(grasp.normal_tolerance) + ")");
    }
    WrenchMatrix wrenches = GraspWrenches(object, grasp);
    const int m = options.cone_edges;
    if (wrenches.cols() > kFullCheckWrenches && grasp.test == ClosureTestKind::kBasis) {
      WrenchMatrix subset(6, 6 + m);
      for (int k = 0; k < 6; ++k) {
        const int column = grasp.basis_columns[k];
        if (column < 0 || column >= (options.fingers - 1) * m) {
          Violated(name + ": basis column " + std::to_string(column) + " out of range");
        }
        subset.col(k) = wrenches.col(column);
      }
      subset.rightCols(m) = wrenches.rightCols(m);
      wrenches = subset;
    }
    const ExactCheckResult verdict = checker.Check(wrenches);
    if (!verdict.force_closure) {
      Violated(name + " is not force closure by the exact checker (" + verdict.degeneracy +
               "), basis quality " + std::to_string(grasp.basis_quality) + ", margin " +
               std::to_string(grasp.test_margin));
    }
  }
}

}  // namespace fcgrasp::fuzz
