#pragma once

// Checks of a planner's answer that the rostests share.

#include <fcgrasp/ForceClosureGraspArray.h>
#include <gtest/gtest.h>

#include <cmath>

#include "fcgrasp/exact_checker.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp::ros1 {

// Every grasp of the array is force closure by the exact checker, from the message's own numbers.
inline ::testing::AssertionResult AllForceClosure(const fcgrasp::ForceClosureGraspArray& a) {
  const ExactClosureChecker checker;
  const Eigen::Vector3d c(a.torque_reference.x, a.torque_reference.y, a.torque_reference.z);
  for (size_t g = 0; g < a.grasps.size(); ++g) {
    int columns = 0;
    for (const auto& contact : a.grasps[g].contacts) columns += contact.force_edges.size();
    WrenchMatrix w(6, columns);
    int col = 0;
    for (const auto& contact : a.grasps[g].contacts) {
      const Eigen::Vector3d p(contact.position.x, contact.position.y, contact.position.z);
      for (const auto& f : contact.force_edges) {
        w.col(col++) = PrimitiveWrench(p, Eigen::Vector3d(f.x, f.y, f.z), c, a.torque_scale);
      }
    }
    const ExactCheckResult r = checker.Check(w);
    if (!r.force_closure) return ::testing::AssertionFailure() << "grasp " << g << " is not";
    if (std::isfinite(a.grasps[g].epsilon) && std::abs(r.epsilon - a.grasps[g].epsilon) > 1e-9) {
      return ::testing::AssertionFailure() << "grasp " << g << " epsilon " << a.grasps[g].epsilon
                                           << " but the checker says " << r.epsilon;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace fcgrasp::ros1
