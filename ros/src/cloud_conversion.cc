// sensor_msgs/PointCloud2 layout: http://docs.ros.org/api/sensor_msgs/html/msg/PointCloud2.html
// Point (r, c) starts at byte r * row_step + c * point_step; a field at `offset` within it.

#include "cloud_conversion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace fcgrasp::ros1 {
namespace {

using sensor_msgs::PointField;

constexpr std::array<const char*, 6> kNames = {"x", "y", "z", "normal_x", "normal_y", "normal_z"};
// Bound the length of what() whatever the message holds (characters shown, escapes included).
constexpr size_t kMaxNameChars = 64;
constexpr size_t kMaxListedFields = 16;
constexpr size_t kMaxListChars = 160;

[[noreturn]] void Fail(const std::string& message) { throw CloudError(message); }

bool HostIsBigEndian() {
  const uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

// A field name as one line of bounded length: bytes outside printable ASCII become \xNN.
std::string Printable(const std::string& name) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  for (size_t i = 0; i < name.size(); ++i) {
    if (out.size() >= kMaxNameChars) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(name[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  return out;
}

std::string DatatypeName(uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
      return "INT8";
    case PointField::UINT8:
      return "UINT8";
    case PointField::INT16:
      return "INT16";
    case PointField::UINT16:
      return "UINT16";
    case PointField::INT32:
      return "INT32";
    case PointField::UINT32:
      return "UINT32";
    case PointField::FLOAT32:
      return "FLOAT32";
    case PointField::FLOAT64:
      return "FLOAT64";
    default:
      return "unknown";
  }
}

std::string FieldList(const sensor_msgs::PointCloud2& cloud) {
  if (cloud.fields.empty()) return "none";
  std::string list;
  for (size_t i = 0; i < cloud.fields.size(); ++i) {
    // Found by fuzz_cloud: 16 names of unprintable bytes made a message of 4 KB.
    if (i == kMaxListedFields || list.size() > kMaxListChars) {
      list += " ... (" + std::to_string(cloud.fields.size()) + " in all)";
      break;
    }
    if (i > 0) list += ' ';
    list += Printable(cloud.fields[i].name);
  }
  return list;
}

// Where and how one value of a point is stored.
struct Reader {
  uint64_t offset = 0;
  bool is_double = false;
};

template <typename Bits, typename Value>
Value ReadAs(const uint8_t* at, bool swap) {
  std::array<uint8_t, sizeof(Bits)> bytes;
  std::memcpy(bytes.data(), at, sizeof(Bits));
  if (swap) std::reverse(bytes.begin(), bytes.end());
  Value value;
  std::memcpy(&value, bytes.data(), sizeof(Value));
  return value;
}

double Read(const uint8_t* point, const Reader& reader, bool swap) {
  const uint8_t* at = point + reader.offset;
  if (reader.is_double) return ReadAs<uint64_t, double>(at, swap);
  return ReadAs<uint32_t, float>(at, swap);
}

// Little-endian on every host: the bytes are taken from the value, not from memory.
void WriteLittleEndian(float value, uint8_t* at) {
  uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  for (int i = 0; i < 4; ++i) at[i] = static_cast<uint8_t>(bits >> (8 * i));
}

}  // namespace

frontend::Surface SurfaceFromCloud(const sensor_msgs::PointCloud2& cloud) {
  static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE float and double expected");
  const uint64_t width = cloud.width;
  const uint64_t height = cloud.height;
  const uint64_t point_step = cloud.point_step;
  const uint64_t row_step = cloud.row_step;
  if (width == 0 || height == 0) {
    Fail("the cloud is empty (width " + std::to_string(width) + ", height " +
         std::to_string(height) + ")");
  }

  std::array<const PointField*, kNames.size()> found{};
  for (const PointField& field : cloud.fields) {
    for (size_t k = 0; k < kNames.size(); ++k) {
      if (field.name != kNames[k]) continue;
      if (found[k] != nullptr) {
        Fail("field " + field.name + " appears twice (offsets " + std::to_string(found[k]->offset) +
             " and " + std::to_string(field.offset) + ")");
      }
      found[k] = &field;
    }
  }
  for (size_t k = 0; k < 3; ++k) {
    if (found[k] == nullptr) {
      Fail(std::string("no field '") + kNames[k] + "' (fields: " + FieldList(cloud) + ")");
    }
  }
  const size_t normal_fields = std::count_if(found.begin() + 3, found.end(),
                                             [](const PointField* f) { return f != nullptr; });
  if (normal_fields != 0 && normal_fields != 3) {
    std::string present;
    for (size_t k = 3; k < kNames.size(); ++k) {
      if (found[k] != nullptr) present += std::string(present.empty() ? "" : " ") + kNames[k];
    }
    Fail("normals need all of normal_x normal_y normal_z or none, the cloud has only " + present);
  }
  const size_t value_count = normal_fields == 3 ? 6 : 3;

  std::array<Reader, kNames.size()> readers;
  for (size_t k = 0; k < value_count; ++k) {
    const PointField& field = *found[k];
    const std::string name = kNames[k];
    if (field.datatype != PointField::FLOAT32 && field.datatype != PointField::FLOAT64) {
      Fail("field " + name + " has datatype " + DatatypeName(field.datatype) + " (" +
           std::to_string(field.datatype) + "), expected FLOAT32 (7) or FLOAT64 (8)");
    }
    // PCL reads count 0 as 1 (old writers leave it unset).
    if (field.count > 1) {
      Fail("field " + name + " has count " + std::to_string(field.count) + ", expected 1");
    }
    readers[k].is_double = field.datatype == PointField::FLOAT64;
    readers[k].offset = field.offset;
    const uint64_t bytes = readers[k].is_double ? 8 : 4;
    if (readers[k].offset + bytes > point_step) {
      Fail("point_step " + std::to_string(point_step) + " is too small for field " + name +
           " at offset " + std::to_string(field.offset) + " with " + std::to_string(bytes) +
           " bytes");
    }
  }

  // Each product of two 32-bit sizes fits in 64 bits. With every value inside point_step, every
  // point inside row_step and every row inside data, no read below leaves the buffer.
  if (row_step < width * point_step) {
    Fail("row_step " + std::to_string(row_step) + " is less than width " + std::to_string(width) +
         " x point_step " + std::to_string(point_step) + " = " +
         std::to_string(width * point_step));
  }
  if (static_cast<uint64_t>(cloud.data.size()) < height * row_step) {
    Fail("data has " + std::to_string(cloud.data.size()) + " bytes, expected height " +
         std::to_string(height) + " x row_step " + std::to_string(row_step) + " = " +
         std::to_string(height * row_step));
  }
  constexpr uint64_t kMaxInt = std::numeric_limits<int>::max();
  if (height > 1 && (width > kMaxInt || height > kMaxInt)) {
    Fail("organised cloud of width " + std::to_string(width) + " x height " +
         std::to_string(height) + " exceeds the int sizes of a Surface");
  }

  frontend::Surface surface;
  const auto count = static_cast<Eigen::Index>(width * height);
  surface.points.resize(3, count);
  if (value_count == 6) surface.normals.resize(3, count);
  if (height > 1) {
    surface.width = static_cast<int>(width);
    surface.height = static_cast<int>(height);
  }
  const bool swap = (cloud.is_bigendian != 0) != HostIsBigEndian();
  const uint8_t* const data = cloud.data.data();
  Eigen::Index index = 0;
  for (uint64_t r = 0; r < height; ++r) {
    const uint8_t* const row = data + static_cast<size_t>(r * row_step);
    for (uint64_t c = 0; c < width; ++c, ++index) {
      const uint8_t* const point = row + static_cast<size_t>(c * point_step);
      for (int k = 0; k < 3; ++k) surface.points(k, index) = Read(point, readers[k], swap);
      if (value_count == 6) {
        for (int k = 0; k < 3; ++k) surface.normals(k, index) = Read(point, readers[3 + k], swap);
      }
    }
  }
  return surface;
}

sensor_msgs::PointCloud2 CloudFromSurface(const frontend::Surface& surface,
                                          const std::string& frame_id) {
  const Eigen::Index count = surface.points.cols();
  if (surface.normals.cols() != 0 && surface.normals.cols() != count) {
    throw std::invalid_argument("CloudFromSurface: " + std::to_string(surface.normals.cols()) +
                                " normals for " + std::to_string(count) + " points");
  }
  const bool with_normals = count > 0 && surface.normals.cols() == count;
  uint64_t width = static_cast<uint64_t>(count);
  uint64_t height = 1;
  if (surface.height > 1) {
    if (surface.width <= 0 ||
        static_cast<int64_t>(surface.width) * surface.height != static_cast<int64_t>(count)) {
      throw std::invalid_argument(
          "CloudFromSurface: organised size width " + std::to_string(surface.width) + " x height " +
          std::to_string(surface.height) + " does not match " + std::to_string(count) + " points");
    }
    width = static_cast<uint64_t>(surface.width);
    height = static_cast<uint64_t>(surface.height);
  }
  const uint32_t point_step = with_normals ? 24 : 12;
  if (width * point_step > std::numeric_limits<uint32_t>::max()) {
    throw std::invalid_argument("CloudFromSurface: a row of " + std::to_string(width) +
                                " points exceeds the 32-bit row_step of a PointCloud2");
  }

  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame_id;
  cloud.width = static_cast<uint32_t>(width);
  cloud.height = static_cast<uint32_t>(height);
  const size_t value_count = with_normals ? 6 : 3;
  for (size_t k = 0; k < value_count; ++k) {
    PointField field;
    field.name = kNames[k];
    field.offset = static_cast<uint32_t>(4 * k);
    field.datatype = PointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.is_bigendian = false;
  cloud.point_step = point_step;
  cloud.row_step = static_cast<uint32_t>(width * point_step);
  cloud.data.resize(static_cast<size_t>(count) * point_step);
  bool all_finite = true;
  uint8_t* at = cloud.data.data();
  for (Eigen::Index i = 0; i < count; ++i) {
    for (size_t k = 0; k < value_count; ++k, at += 4) {
      const auto value =
          static_cast<float>(k < 3 ? surface.points(k, i) : surface.normals(k - 3, i));
      all_finite = all_finite && std::isfinite(value);
      WriteLittleEndian(value, at);
    }
  }
  cloud.is_dense = all_finite;
  return cloud;
}

}  // namespace fcgrasp::ros1
