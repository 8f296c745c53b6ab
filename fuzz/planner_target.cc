// Fuzz target: PlanGrasps on adversarial geometry and options. The bytes are decoded
// (layout below, fuzz/make_seeds.py writes seeds in it) into points and normals that may be
// duplicated, collinear, coplanar, tiny or huge (1e-9 to 1e9, offsets up to 1e9), NaN or Inf, with
// zero or non-finite normals, and into options at and past their limits (mu from 5e-324 to beyond
// 1000, NaN, cone edges 2 to 129, fingers 3 to 33, bad regions and distances), with small
// iteration and time limits so that no input runs long.
//
// Allowed: std::invalid_argument from ObjectModel or PlanGrasps (bad input), or a result. Every
// grasp of a result must be force closure by the exact checker; anything else traps.
//
// Layout (missing bytes read as 0):
//   0 fingers = 3 + b % 31          1 cone edges: b < 128: 3 + b % 6, else 2 + (b - 128) (2 to
//     129; fingers x edges capped at 1024, at 64 for the classic test; above 64 one grasp is
//     asked: the exact check costs seconds there, fuzz_util.h)
//   2 mu: b < 18 a table entry (limits, 0, NaN, Inf, denormal), else 10^((b - 146) / 16)
//   3 flags: 1 classic test, 2 allow closing first, 4 no one-sided check, 8 region of the even
//     points, 16 plus an index out of range, 32 min distance, 64 bad time limit, 128 NaN alpha
//   4 grasps = 1 + b % 4            5 max iterations = 1 + b % 64
//   6 alpha = b / 255               7 threshold = b < 192 ? 0 : (b - 192) / 64
//   8 nbpoints = 1 + b % 128        9 seed
//  10 scale = 10^(b % 19 - 9)      11 offset = +-10^(b % 19 - 9) along (1, 1, 1) when b >= 128,
//                                     else none
//  12 min distance = b / 255 x scale
//  13.. points, each a tag byte then its payload:
//     tag & 3 = 0: 6 signed bytes, position / 127 and normal (all 0: a zero normal)
//             = 1: 1 byte, a copy of point b % count (a duplicate)
//             = 2: 48 bytes, raw doubles: position then normal (NaN, Inf, anything)
//             = 3: 2 bytes, a point of the unit sphere (angles) with its outward normal
//     then tag bit 2: z = 0 (coplanar), bit 3: y = z = 0 (collinear), bit 4: zero normal,
//     bit 5: NaN normal, bit 6: flipped normal, bit 7: position x = +Inf
//   at most 96 points.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"
#include "fuzz_util.h"
#include "targets.h"

namespace fcgrasp::fuzz {
namespace {

class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  uint8_t Byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  int8_t Signed() { return static_cast<int8_t>(Byte()); }
  double Double() {
    uint8_t bytes[8] = {};
    for (uint8_t& b : bytes) b = Byte();
    double value;
    std::memcpy(&value, bytes, 8);
    return value;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

double Mu(uint8_t b) {
  static const double kTable[] = {0.5,
                                  1e-300,
                                  std::numeric_limits<double>::denorm_min(),
                                  1e-12,
                                  1e-6,
                                  1e-3,
                                  0.1,
                                  1.0,
                                  10.0,
                                  999.999,
                                  1000.0,
                                  std::nextafter(1000.0, 2000.0),
                                  1e300,
                                  0.0,
                                  -0.5,
                                  std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::infinity(),
                                  2.0};
  const size_t kSize = sizeof(kTable) / sizeof(kTable[0]);
  if (b < kSize) return kTable[b];
  return std::pow(10.0, (static_cast<int>(b) - 146) / 16.0);
}

}  // namespace

int PlannerTarget(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  SynthesisOptions o;
  o.fingers = 3 + in.Byte() % 31;
  const uint8_t edges = in.Byte();
  o.cone_edges = edges < 128 ? 3 + edges % 6 : 2 + (edges - 128);
  // 1024 wrenches still is "large m" (128 edges at 8 fingers); a classic hull is checked whole.
  if (o.fingers * o.cone_edges > 1024) o.cone_edges = 1024 / o.fingers;
  o.mu = Mu(in.Byte());
  const uint8_t flags = in.Byte();
  if (flags & 1) o.test = ClosureTestKind::kClassic;
  if (flags & 2) o.reject_closing_first_contacts = false;
  if (flags & 4) o.check_one_sided = false;
  o.grasps = 1 + in.Byte() % 4;
  if (o.fingers * o.cone_edges > kFullCheckWrenches) o.grasps = 1;
  o.max_iterations = 1 + in.Byte() % 64;
  o.alpha = in.Byte() / 255.0;
  if (flags & 128) o.alpha = std::numeric_limits<double>::quiet_NaN();
  const uint8_t threshold = in.Byte();
  o.quality_threshold = threshold < 192 ? 0.0 : (threshold - 192) / 64.0;
  // Below 192 the threshold byte's low bits pick a complete cone test instead of basis.
  if (!(flags & 1) && threshold < 192 && threshold % 4 == 1) o.test = ClosureTestKind::kCone;
  if (!(flags & 1) && threshold < 192 && threshold % 4 == 2) o.test = ClosureTestKind::kConeFull;
  // The complete tests' grasps are checked on all their wrenches: keep to kFullCheckWrenches.
  if (o.test != ClosureTestKind::kBasis && o.fingers * o.cone_edges > kFullCheckWrenches) {
    o.cone_edges = std::max(3, kFullCheckWrenches / o.fingers);
  }
  const uint8_t scan = in.Byte();
  o.nbpoints = 1 + scan % 128;
  o.deepest_completion = scan & 128;
  o.seed = in.Byte();
  o.threads = 1;
  // Each grasp's robustness figures take about 20 complete LPs over all n m wrenches, the cost
  // of the full check: kept to the same size (32 fingers x 32 edges took 10 s with ASan).
  o.measure_robustness = o.fingers * o.cone_edges <= kFullCheckWrenches;
  o.time_limit_s = (flags & 64) ? -1.0 : 0.1;
  const double scale = std::pow(10.0, in.Byte() % 19 - 9);
  const uint8_t offset_byte = in.Byte();
  const double offset =
      offset_byte >= 128 ? (offset_byte & 1 ? -1 : 1) * std::pow(10.0, offset_byte % 19 - 9) : 0.0;
  const double distance = in.Byte() / 255.0 * scale;
  if (flags & 32) o.min_contact_distance = distance;

  constexpr int kMaxPoints = 96;
  std::vector<Eigen::Vector3d> points, normals;
  while (!in.empty() && static_cast<int>(points.size()) < kMaxPoints) {
    const uint8_t tag = in.Byte();
    Eigen::Vector3d p, n;
    switch (tag & 3) {
      case 0:
        for (int k = 0; k < 3; ++k) p(k) = in.Signed() / 127.0;
        for (int k = 0; k < 3; ++k) n(k) = in.Signed();
        p = p * scale + Eigen::Vector3d::Constant(offset);
        break;
      case 1:
        if (points.empty()) continue;
        p = points[in.Byte() % points.size()];
        n = normals[in.Byte() % points.size()];
        break;
      case 2:
        for (int k = 0; k < 3; ++k) p(k) = in.Double();
        for (int k = 0; k < 3; ++k) n(k) = in.Double();
        break;
      default: {
        constexpr double kPi = 3.14159265358979323846;
        const double theta = in.Byte() / 256.0 * 2 * kPi;
        const double z = in.Byte() / 127.5 - 1.0;
        const double r = std::sqrt(std::max(0.0, 1 - z * z));
        n = Eigen::Vector3d(r * std::cos(theta), r * std::sin(theta), z);
        p = n * scale + Eigen::Vector3d::Constant(offset);
      }
    }
    if (tag & 4) p.z() = offset;
    if (tag & 8) p.y() = p.z() = offset;
    if (tag & 16) n.setZero();
    if (tag & 32) n.x() = std::numeric_limits<double>::quiet_NaN();
    if (tag & 64) n = -n;
    if (tag & 128) p.x() = std::numeric_limits<double>::infinity();
    points.push_back(p);
    normals.push_back(n);
  }
  Eigen::Matrix3Xd p(3, points.size()), n(3, points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    p.col(i) = points[i];
    n.col(i) = normals[i];
  }
  if (flags & 8) {
    for (int i = 0; i < static_cast<int>(points.size()); i += 2) o.region.push_back(i);
    if (flags & 16) o.region.push_back(static_cast<int>(points.size()));
  }

  // Every other seed plans with uncertain normals: bounds of 0 to 39 degrees (some past
  // atan(mu)), every fourth point unsure of its side, and a global margin every fourth seed.
  NormalUncertainty uncertainty;
  if (o.seed & 1) {
    constexpr double kDeg = 3.14159265358979323846 / 180;
    const Eigen::Index count = p.cols();
    uncertainty.error.resize(count);
    uncertainty.orientation_confidence.resize(count);
    for (Eigen::Index i = 0; i < count; ++i) {
      uncertainty.error(i) = static_cast<double>((i * 37 + o.seed) % 40) * kDeg;
      uncertainty.orientation_confidence(i) = (i * 11 + o.seed) % 4 == 0 ? 0.5 : 1.0;
    }
    if (o.seed & 2) o.normal_margin = 2 * kDeg;
  }

  try {
    const ObjectModel object(p, n, {}, uncertainty);
    const SynthesisResult result = PlanGrasps(object, o);
    CheckGrasps(object, o, result);
  } catch (const std::invalid_argument&) {
    // Bad input, named: the documented answer.
  } catch (const std::exception& e) {
    Unexpected("ObjectModel or PlanGrasps", e);
  }
  return 0;
}

}  // namespace fcgrasp::fuzz
