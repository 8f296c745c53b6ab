#pragma once

// The front end's promises, checked by the fuzz targets that run it.

#include <cmath>
#include <string>

#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fuzz_util.h"

namespace fcgrasp::fuzz {

/// What PrepareObject promises: matching columns, finite points, unit finite normals.
inline void CheckPrepared(const frontend::PreparedObject& p) {
  const Eigen::Index n = p.points.cols();
  if (p.normals.cols() != n || static_cast<Eigen::Index>(p.source_index.size()) != n) {
    Violated("prepared object: " + std::to_string(n) + " points, " +
             std::to_string(p.normals.cols()) + " normals, " +
             std::to_string(p.source_index.size()) + " source indices");
  }
  if (!p.points.allFinite() || !p.normals.allFinite()) Violated("prepared object not finite");
  for (Eigen::Index i = 0; i < n; ++i) {
    const double norm = p.normals.col(i).norm();
    if (!(std::abs(norm - 1.0) < 1e-6)) {
      Violated("prepared normal " + std::to_string(i) + " has length " + std::to_string(norm));
    }
  }
}

}  // namespace fcgrasp::fuzz
