#pragma once

// What every fuzz target checks after the code under test returned: the invariants whose
// violation is a bug even when nothing crashed. A violation prints one line and traps, so
// libFuzzer saves the input as a crash.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fcgrasp/exact_checker.h"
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

/// Every grasp has `fingers` distinct contacts inside the object with m edges each, and is force
/// closure by the exact checker (the planner's soundness claim, synthesis.h).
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
    }
    const ExactCheckResult verdict = checker.Check(GraspWrenches(object, grasp));
    if (!verdict.force_closure) {
      Violated(name + " is not force closure by the exact checker (" + verdict.degeneracy +
               "), basis quality " + std::to_string(grasp.basis_quality) + ", margin " +
               std::to_string(grasp.test_margin));
    }
  }
}

}  // namespace fcgrasp::fuzz
