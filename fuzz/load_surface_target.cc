// Fuzz target: the bytes of one file of a format (pcd, ply, obj, stl, off or xyz; one fuzzer per
// format) through the reader LoadSurface picks for its extension, then
// what `fcgrasp plan FILE` does next: PrepareViews and the ObjectModel, once with the tool's
// defaults and once with the cloud steps switched on (estimated normals, plane removal,
// clustering, flat fraction, downsampling; mesh sampling for meshes).
//
// The input is the file exactly, so a crash artifact reproduces with `fcgrasp plan crash.EXT`.
// Allowed outcomes: a Surface, LoadError (the readers' contract), std::invalid_argument (the
// pipeline's and the object model's). Anything else, and any broken promise of PrepareObject,
// is a crash.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/frontend/surface.h"
#include "fcgrasp/object_model.h"
#include "frontend_checks.h"
#include "fuzz_util.h"
#include "readers.h"
#include "targets.h"

namespace fcgrasp::fuzz {
namespace {

frontend::Surface Read(std::string_view format, const std::string& path, std::string_view data) {
  namespace in = frontend::internal;
  if (format == "pcd") return in::ReadPcd(path, data);
  if (format == "ply") return in::ReadPly(path, data);
  if (format == "obj") return in::ReadObj(path, data);
  if (format == "stl") return in::ReadStl(path, data);
  if (format == "off") return in::ReadOff(path, data);
  if (format == "xyz") return in::ReadXyz(path, data);
  Violated("unknown format " + std::string(format));
}

// PrepareViews of one view and the ObjectModel, as plan_command.cc builds them.
void Prepare(const frontend::Surface& surface, const frontend::PipelineOptions& options) {
  frontend::PreparedObject prepared;
  try {
    prepared = frontend::PrepareViews({surface}, options);
  } catch (const std::invalid_argument&) {
    return;
  } catch (const frontend::UngraspableObject&) {
    return;  // a valid input with nothing to grasp (too flat, no completion explains it)
  } catch (const std::exception& e) {
    Unexpected("PrepareViews", e);
  }
  CheckPrepared(prepared);
  // A point of the file, or -1 for a point sampled on a mesh's faces.
  for (int i : prepared.source_index) {
    if (i < -1 || i >= surface.points.cols()) {
      Violated("source index " + std::to_string(i) + " outside the file's " +
               std::to_string(surface.points.cols()) + " points");
    }
  }
  ObjectModelOptions mo;
  mo.torque_reference = prepared.torque_reference;
  mo.torque_scale = prepared.torque_scale;
  try {
    const ObjectModel object(prepared.points, prepared.normals, mo);
    (void)object;
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    Unexpected("ObjectModel", e);
  }
}

}  // namespace

int LoadSurfaceTarget(std::string_view format, const uint8_t* data, size_t size) {
  // LoadSurface refuses an empty file before any reader sees it.
  if (size == 0) return 0;
  const std::string path = "fuzz." + std::string(format);
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  frontend::Surface surface;
  try {
    surface = Read(format, path, bytes);
  } catch (const frontend::LoadError& e) {
    // One line naming the file.
    const std::string what = e.what();
    if (what.rfind(path + ": ", 0) != 0 || what.find('\n') != std::string::npos) {
      Violated("LoadError is not one line naming the file: " + what);
    }
    return 0;
  } catch (const std::exception& e) {
    Unexpected("the reader", e);
  }
  if (surface.normals.cols() != 0 && surface.normals.cols() != surface.points.cols()) {
    Violated("surface with " + std::to_string(surface.points.cols()) + " points and " +
             std::to_string(surface.normals.cols()) + " normals");
  }
  for (const Eigen::Vector3i& t : surface.triangles) {
    if ((t.array() < 0).any() || (t.array() >= surface.points.cols()).any()) {
      Violated("triangle index out of range");
    }
  }

  // `fcgrasp plan FILE` (one thread: libFuzzer wants the same run for the same input).
  frontend::PipelineOptions defaults;
  defaults.threads = 1;
  Prepare(surface, defaults);

  // The cloud steps, small: `--normals estimate --normal-k 8 --remove-plane --cluster largest
  // --flat-fraction 0.5 --points 40`, or `--mesh-samples 200` for a mesh.
  frontend::PipelineOptions steps = defaults;
  steps.normal_neighbours = 8;
  steps.flat_fraction = 0.5;
  steps.target_points = 40;
  if (surface.triangles.empty()) {
    steps.normals = frontend::NormalSource::kEstimate;
    steps.remove_plane = true;
    steps.cluster = frontend::ClusterChoice::kLargest;
    steps.min_cluster_points = 5;
  } else {
    steps.mesh_samples = 200;
  }
  Prepare(surface, steps);
  return 0;
}

}  // namespace fcgrasp::fuzz
