// PCD, the Point Cloud Library's format (v0.7, and the older headers without VIEWPOINT or COUNT):
// https://pointclouds.org/documentation/tutorials/pcd_file_format.html

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "readers.h"

namespace fcgrasp::frontend::internal {
namespace {

constexpr std::array<std::string_view, 6> kNames = {"x",        "y",        "z",
                                                    "normal_x", "normal_y", "normal_z"};
// Bounds SIZE and COUNT so that the size of a point cannot overflow, whatever the header says.
constexpr uint64_t kMaxFieldBytes = 1 << 20;

struct Field {
  std::string name;
  ScalarType type;
  uint64_t count = 1;
  uint64_t offset = 0;  // of the field within a point (binary) or of its block (compressed)
  uint64_t index = 0;   // of its first value within an ascii row
};

std::vector<Field> ParseFields(const std::string& path, const std::vector<std::string_view>& names,
                               const std::vector<std::string_view>& sizes,
                               const std::vector<std::string_view>& types,
                               const std::optional<std::vector<std::string_view>>& counts) {
  if (names.empty()) Fail(path, "header has no FIELDS line");
  const auto check_length = [&](const std::vector<std::string_view>& values, const char* key) {
    if (values.size() != names.size()) {
      Fail(path, std::string(key) + " has " + std::to_string(values.size()) + " entries for " +
                     std::to_string(names.size()) + " FIELDS");
    }
  };
  check_length(sizes, "SIZE");
  check_length(types, "TYPE");
  if (counts) check_length(*counts, "COUNT");

  std::vector<Field> fields;
  for (size_t i = 0; i < names.size(); ++i) {
    Field field;
    field.name = Printable(names[i]);
    const std::string prefix = "field " + field.name;
    const bool wanted = std::find(kNames.begin(), kNames.end(), names[i]) != kNames.end();
    for (const Field& other : fields) {
      if (other.name == field.name && wanted) Fail(path, prefix + " appears twice in FIELDS");
    }
    const std::string_view type = types[i];
    if (type != "F" && type != "I" && type != "U") {
      Fail(path, prefix + " has unknown TYPE " + Quote(type) + " (expected F, I or U)");
    }
    uint64_t size = 0;
    if (!ParseUint(sizes[i], &size) || size == 0 || size > kMaxFieldBytes) {
      Fail(path, prefix + " has bad SIZE " + Quote(sizes[i]));
    }
    if (counts && (!ParseUint((*counts)[i], &field.count) || field.count == 0 ||
                   field.count > kMaxFieldBytes)) {
      Fail(path, prefix + " has bad COUNT " + Quote((*counts)[i]));
    }
    // Other fields (rgba, curvature, descriptors, padding) are only skipped, whatever their type.
    if (wanted) {
      if (type != "F") {
        Fail(path, prefix + " has TYPE " + std::string(type) + ", expected F");
      }
      if (size != 4 && size != 8) {
        Fail(path, prefix + " has " + std::to_string(size) + " bytes, expected 4 or 8");
      }
      if (field.count != 1) {
        Fail(path, prefix + " has COUNT " + std::to_string(field.count) + ", expected 1");
      }
    }
    field.type = {type == "F" ? 'f' : (type == "I" ? 'i' : 'u'), static_cast<size_t>(size)};
    fields.push_back(field);
  }
  return fields;
}

// The sensor origin; `is_default` when it is exactly PCL's default, origin and identity, which
// may mean a real sensor at the origin or nothing (the pipeline decides by the bounding box).
Eigen::Vector3d ParseViewpoint(const std::string& path, const std::string& where,
                               const std::vector<std::string_view>& args, bool* is_default) {
  if (args.size() != 7) {
    Fail(path, where + "VIEWPOINT has " + std::to_string(args.size()) +
                   " values, expected 7 (tx ty tz qw qx qy qz)");
  }
  std::array<double, 7> v{};
  for (size_t i = 0; i < 7; ++i) {
    if (!ParseDouble(args[i], &v[i]) || !std::isfinite(v[i])) {
      Fail(path, where + "VIEWPOINT value " + Quote(args[i]) + " is not a finite number");
    }
  }
  constexpr std::array<double, 7> kDefault = {0, 0, 0, 1, 0, 0, 0};
  *is_default = v == kDefault;
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::string Bytes(uint64_t count, uint64_t point_bytes) {
  const bool fits = count <= std::numeric_limits<uint64_t>::max() / point_bytes;
  return (fits ? std::to_string(count * point_bytes) : std::string("more than 2^64")) + " (" +
         std::to_string(count) + " points x " + std::to_string(point_bytes) + " bytes)";
}

}  // namespace

Surface ReadPcd(const std::string& path, std::string_view data) {
  const Header header = SplitHeader(path, data, "DATA", "no DATA line ending the header");
  std::vector<std::string_view> names, sizes, types;
  std::optional<std::vector<std::string_view>> counts;
  std::optional<uint64_t> width, height, points;
  std::string encoding;
  Surface out;
  // A PCD without VIEWPOINT (v0.6) has PCL's default one.
  out.viewpoint = Eigen::Vector3d::Zero();
  out.viewpoint_is_default = true;
  std::vector<std::string_view> tokens;
  for (size_t i = 0; i < header.lines.size(); ++i) {
    const std::string where = Line(i + 1) + ": ";
    Split(header.lines[i], kWhitespace, &tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string_view key = tokens[0];
    const std::vector<std::string_view> args(tokens.begin() + 1, tokens.end());
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      names = args;
    } else if (key == "SIZE") {
      sizes = args;
    } else if (key == "TYPE") {
      types = args;
    } else if (key == "COUNT") {
      counts = args;
    } else if (key == "VIEWPOINT") {
      out.viewpoint = ParseViewpoint(path, where, args, &out.viewpoint_is_default);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      uint64_t value = 0;
      if (args.size() != 1 || !ParseUint(args[0], &value)) {
        Fail(path, where + "bad " + std::string(key) + " value" +
                       (args.empty() ? std::string() : " " + Quote(args[0])));
      }
      (key == "WIDTH" ? width : (key == "HEIGHT" ? height : points)) = value;
    } else if (key == "DATA") {
      if (args.size() != 1) Fail(path, where + "malformed DATA line");
      encoding = args[0];
    } else {
      Fail(path, where + "unknown header keyword " + Quote(key));
    }
  }
  std::vector<Field> fields = ParseFields(path, names, sizes, types, counts);
  if (encoding != "ascii" && encoding != "binary" && encoding != "binary_compressed") {
    Fail(path, "unknown DATA encoding " + Quote(encoding) +
                   " (expected ascii, binary or binary_compressed)");
  }

  uint64_t count = 0;
  if (width) {
    const uint64_t rows = height.value_or(1);
    if (*width != 0 && rows > std::numeric_limits<uint64_t>::max() / *width) {
      Fail(path, "WIDTH*HEIGHT overflows");
    }
    count = *width * rows;
    if (points && *points != count) {
      Fail(path, "POINTS " + std::to_string(*points) + " does not match WIDTH*HEIGHT = " +
                     std::to_string(*width) + "*" + std::to_string(rows));
    }
    if (rows > 1) {
      if (*width > static_cast<uint64_t>(std::numeric_limits<int>::max()) ||
          rows > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
        Fail(path, "WIDTH " + std::to_string(*width) + " or HEIGHT " + std::to_string(rows) +
                       " too large");
      }
      out.width = static_cast<int>(*width);
      out.height = static_cast<int>(rows);
    }
  } else if (points) {
    count = *points;
  } else {
    Fail(path, "header has neither WIDTH nor POINTS");
  }
  if (count == 0) Fail(path, "zero points");

  // Offsets within a binary point and indices within an ascii row; a binary_compressed file
  // stores each field as one block of count * size * COUNT bytes instead, so its offsets are
  // the blocks' (the sum below cannot overflow once the data size is checked against it).
  uint64_t point_bytes = 0, row_values = 0;
  for (Field& field : fields) {
    field.offset = point_bytes;
    field.index = row_values;
    point_bytes += field.type.size * field.count;
    row_values += field.count;
  }
  std::array<const Field*, 6> wanted{};
  for (int c = 0; c < 6; ++c) {
    for (const Field& field : fields) {
      if (field.name == kNames[c]) wanted[c] = &field;
    }
  }
  std::string missing[2];
  for (int c = 0; c < 6; ++c) {
    if (!wanted[c]) missing[c / 3] += " " + std::string(kNames[c]);
  }
  if (!missing[0].empty()) Fail(path, "no positions (fields" + missing[0] + " missing)");
  const bool has_normals = missing[1].empty();
  if (!has_normals && (wanted[3] || wanted[4] || wanted[5])) {
    Fail(path, "incomplete normals (fields" + missing[1] + " missing)");
  }
  const int columns = has_normals ? 6 : 3;
  const auto store = [&](int c, Eigen::Index i, double value) {
    (c < 3 ? out.points : out.normals)(c % 3, i) = value;
  };
  const auto allocate = [&](Eigen::Index n) {
    out.points.resize(3, n);
    if (has_normals) out.normals.resize(3, n);
  };

  const std::string_view body = data.substr(header.body);
  if (encoding == "ascii") {
    // A row of n values takes at least 2n - 1 bytes, which caps what a lying POINTS allocates.
    const auto allocated =
        static_cast<Eigen::Index>(std::min<uint64_t>(count, (body.size() + 1) / (2 * row_values)));
    allocate(allocated);
    size_t pos = 0;
    size_t line_number = header.lines.size();
    uint64_t parsed = 0;
    std::string_view line;
    while (NextLine(body, &pos, &line)) {
      ++line_number;
      Split(line, kWhitespace, &tokens);
      if (tokens.empty()) continue;
      if (parsed == count) {
        Fail(path, Line(line_number) + ": more data than the " + std::to_string(count) +
                       " points the header declares");
      }
      if (tokens.size() != row_values || static_cast<Eigen::Index>(parsed) >= allocated) {
        Fail(path, Line(line_number) + " has " + std::to_string(tokens.size()) +
                       " values, expected " + std::to_string(row_values));
      }
      for (int c = 0; c < columns; ++c) {
        double value = 0;
        const std::string_view token = tokens[wanted[c]->index];
        if (!ParseDouble(token, &value)) {
          Fail(path, Line(line_number) + ": " + Quote(token) + " is not a number (field " +
                         std::string(kNames[c]) + ")");
        }
        store(c, static_cast<Eigen::Index>(parsed), value);
      }
      ++parsed;
    }
    if (parsed < count) {
      Fail(path, "truncated: only " + std::to_string(parsed) + " of " + std::to_string(count) +
                     " points present");
    }
    return out;
  }

  // PCL writes binary data in the host's order, little-endian on every machine it supports. Bytes
  // after the data are ignored as PCL does: its files carry them (milk.pcd has 3913).
  const bool swap = HostIsBigEndian();
  std::string decompressed;
  std::string_view values = body;
  if (encoding == "binary_compressed") {
    if (body.size() < 8) {
      Fail(path, "truncated: binary_compressed data needs 8 bytes of sizes, " +
                     std::to_string(body.size()) + " present");
    }
    const auto size_at = [&](size_t at) {
      return static_cast<uint64_t>(Decode(body.data() + at, {'u', 4}, swap));
    };
    const uint64_t compressed_size = size_at(0), uncompressed_size = size_at(4);
    if (compressed_size > body.size() - 8) {
      Fail(path, "compressed size " + std::to_string(compressed_size) + " is larger than the " +
                     std::to_string(body.size() - 8) + " bytes present after the sizes");
    }
    if (count > uncompressed_size / point_bytes || uncompressed_size != count * point_bytes) {
      Fail(path, "uncompressed size " + std::to_string(uncompressed_size) + " does not match " +
                     Bytes(count, point_bytes));
    }
    decompressed = LzfDecompress(path, body.substr(8, compressed_size), uncompressed_size);
    values = decompressed;
    // Structure of arrays: the block of field f holds all points' values of f.
    uint64_t block = 0;
    for (Field& field : fields) {
      field.offset = block;
      block += count * field.type.size * field.count;
    }
  } else if (count > body.size() / point_bytes) {
    Fail(path, "binary data has " + std::to_string(body.size()) + " bytes, expected " +
                   Bytes(count, point_bytes));
  }
  allocate(static_cast<Eigen::Index>(count));
  for (int c = 0; c < columns; ++c) {
    const Field& field = *wanted[c];
    const uint64_t stride = encoding == "binary" ? point_bytes : field.type.size;
    const char* first = values.data() + field.offset;
    for (uint64_t i = 0; i < count; ++i) {
      store(c, static_cast<Eigen::Index>(i), Decode(first + i * stride, field.type, swap));
    }
  }
  return out;
}

}  // namespace fcgrasp::frontend::internal
