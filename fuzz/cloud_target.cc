// Fuzz target: sensor_msgs/PointCloud2 messages through what the nodelet does with one
// (grasp_planning.cc, PlanForCloud): SurfaceFromCloud, the sensor at the frame's origin,
// PrepareObject with the nodelet's default parameters, the ObjectModel, and a short PlanGrasps
// whose grasps must pass the exact checker.
//
// The bytes are the message's fields, so every size can lie (missing bytes read as 0;
// fuzz/make_seeds.py writes seeds in this layout):
//   u8 flags (1 is_bigendian, 2 is_dense), u32 height, u32 width, u32 point_step, u32 row_step
//   (little-endian), u8 field count (% 17), per field: u8 name length (% 32), the name, u32
//   offset, u8 datatype, u32 count; the rest is `data`, of whatever length.
//
// Allowed: a Surface or CloudError (one line) from the conversion; std::invalid_argument from
// the pipeline, the model or the planner. Anything else traps.

#include <sensor_msgs/PointCloud2.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "cloud_conversion.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"
#include "frontend_checks.h"
#include "fuzz_util.h"
#include "targets.h"

namespace fcgrasp::fuzz {
namespace {

class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t U8() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t{U8()} << (8 * i);
    return v;
  }
  size_t pos() const { return pos_ < size_ ? pos_ : size_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace

int CloudTarget(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  sensor_msgs::PointCloud2 cloud;
  const uint8_t flags = in.U8();
  cloud.is_bigendian = (flags & 1) != 0;
  cloud.is_dense = (flags & 2) != 0;
  cloud.height = in.U32();
  cloud.width = in.U32();
  cloud.point_step = in.U32();
  cloud.row_step = in.U32();
  const int fields = in.U8() % 17;
  for (int f = 0; f < fields; ++f) {
    sensor_msgs::PointField field;
    const int length = in.U8() % 32;
    for (int c = 0; c < length; ++c) field.name += static_cast<char>(in.U8());
    field.offset = in.U32();
    field.datatype = in.U8();
    field.count = in.U32();
    cloud.fields.push_back(field);
  }
  // Exactly the remaining bytes, so ASan sees the buffer's end.
  cloud.data.assign(data + in.pos(), data + size);

  frontend::Surface surface;
  try {
    surface = ros1::SurfaceFromCloud(cloud);
  } catch (const ros1::CloudError& e) {
    const std::string what = e.what();
    if (what.empty() || what.find('\n') != std::string::npos || what.size() > 400) {
      Violated("CloudError is not one short line: " + what);
    }
    return 0;
  } catch (const std::exception& e) {
    Unexpected("SurfaceFromCloud", e);
  }
  const uint64_t count = uint64_t{cloud.width} * cloud.height;
  if (static_cast<uint64_t>(surface.points.cols()) != count ||
      (surface.normals.cols() != 0 && surface.normals.cols() != surface.points.cols())) {
    Violated("surface size does not match width x height");
  }

  // PlanForCloud, with the nodelet's default parameters (ReadParams) on one thread.
  surface.viewpoint = Eigen::Vector3d::Zero();
  surface.viewpoint_is_default = true;
  frontend::PipelineOptions pipeline;
  pipeline.threads = 1;
  SynthesisOptions synthesis;
  synthesis.grasps = 2;
  synthesis.threads = 1;
  synthesis.max_iterations = 50;
  synthesis.time_limit_s = 0.1;
  try {
    const frontend::PreparedObject prepared = frontend::PrepareObject(surface, pipeline);
    CheckPrepared(prepared);
    if (prepared.points.cols() < synthesis.fingers) return 0;  // BAD_INPUT, named
    ObjectModelOptions mo;
    mo.torque_reference = prepared.torque_reference;
    mo.torque_scale = prepared.torque_scale;
    const ObjectModel object(prepared.points, prepared.normals, mo);
    const SynthesisResult result = PlanGrasps(object, synthesis);
    CheckGrasps(object, synthesis, result);
  } catch (const std::invalid_argument&) {
  } catch (const frontend::UngraspableObject&) {
  } catch (const std::exception& e) {
    Unexpected("the planning of a cloud", e);
  }
  return 0;
}

}  // namespace fcgrasp::fuzz
