#pragma once

// The fuzz targets as functions, so that the libFuzzer binaries (fuzzer_main.cc) and the
// regression test (test/fuzz/fuzz_regression_test.cc, which replays fuzz/regressions/) run the
// same code on the same bytes. Each returns 0; a violated invariant traps (fuzz_util.h).

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fcgrasp::fuzz {

/// The bytes of a file in `format` (pcd, ply, obj, stl, off, xyz) through its reader, the front
/// end and the ObjectModel (load_surface_target.cc).
int LoadSurfaceTarget(std::string_view format, const uint8_t* data, size_t size);

/// PointCloud2 fields and data through the nodelet's conversion and planning (cloud_target.cc).
/// Built only where Debian's sensor_msgs headers are (FCGRASP_FUZZ_CLOUD is then defined).
int CloudTarget(const uint8_t* data, size_t size);

/// Adversarial points, normals and options through PlanGrasps (planner_target.cc).
int PlannerTarget(const uint8_t* data, size_t size);

/// The target of a fuzzer's name ("fuzz_load_pcd", "fuzz_cloud", "fuzz_planner"); traps on an
/// unknown name.
int RunTarget(std::string_view target, const uint8_t* data, size_t size);

}  // namespace fcgrasp::fuzz
