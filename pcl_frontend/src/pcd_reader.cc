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

// The header's values, each keyword's as its line gives them, not yet checked against each other.
struct PcdHeader {
  std::vector<std::string_view> names, sizes, types;
  std::optional<std::vector<std::string_view>> counts;
  std::optional<uint64_t> width, height, points;
  std::string encoding;
  // A PCD without VIEWPOINT (v0.6) has PCL's default one.
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
  bool viewpoint_is_default = true;
};

// Reads the header's lines; VIEWPOINT, WIDTH, HEIGHT, POINTS and DATA are parsed and checked
// here, the field lines (FIELDS, SIZE, TYPE, COUNT) by ParseFields.
PcdHeader ParseHeaderLines(const std::string& path, const Header& header) {
  PcdHeader pcd;
  std::vector<std::string_view> tokens;
  for (size_t i = 0; i < header.lines.size(); ++i) {
    const std::string where = Line(i + 1) + ": ";
    Split(header.lines[i], kWhitespace, &tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string_view key = tokens[0];
    const std::vector<std::string_view> args(tokens.begin() + 1, tokens.end());
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      pcd.names = args;
    } else if (key == "SIZE") {
      pcd.sizes = args;
    } else if (key == "TYPE") {
      pcd.types = args;
    } else if (key == "COUNT") {
      pcd.counts = args;
    } else if (key == "VIEWPOINT") {
      pcd.viewpoint = ParseViewpoint(path, where, args, &pcd.viewpoint_is_default);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      uint64_t value = 0;
      if (args.size() != 1 || !ParseUint(args[0], &value)) {
        Fail(path, where + "bad " + std::string(key) + " value" +
                       (args.empty() ? std::string() : " " + Quote(args[0])));
      }
      (key == "WIDTH" ? pcd.width : (key == "HEIGHT" ? pcd.height : pcd.points)) = value;
    } else if (key == "DATA") {
      if (args.size() != 1) Fail(path, where + "malformed DATA line");
      pcd.encoding = args[0];
    } else {
      Fail(path, where + "unknown header keyword " + Quote(key));
    }
  }
  return pcd;
}

// The number of points: WIDTH * HEIGHT (HEIGHT 1 when absent), which POINTS must match, or
// POINTS alone. An organised cloud's (HEIGHT > 1) width and height go to `out`.
uint64_t CountPoints(const std::string& path, const std::optional<uint64_t>& width,
                     const std::optional<uint64_t>& height, const std::optional<uint64_t>& points,
                     Surface* out) {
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
      out->width = static_cast<int>(*width);
      out->height = static_cast<int>(rows);
    }
  } else if (points) {
    count = *points;
  } else {
    Fail(path, "header has neither WIDTH nor POINTS");
  }
  if (count == 0) Fail(path, "zero points");
  return count;
}

// The sizes of a binary point and of an ascii row.
struct Layout {
  uint64_t point_bytes = 0;
  uint64_t row_values = 0;
};

// Offsets within a binary point and indices within an ascii row; a binary_compressed file
// stores each field as one block of count * size * COUNT bytes instead, so its offsets are
// the blocks' (set by DecompressBlocks, whose sum cannot overflow once the data size is checked
// against it).
Layout LayOutFields(std::vector<Field>* fields) {
  uint64_t point_bytes = 0, row_values = 0;
  for (Field& field : *fields) {
    field.offset = point_bytes;
    field.index = row_values;
    point_bytes += field.type.size * field.count;
    row_values += field.count;
  }
  return {point_bytes, row_values};
}

// The fields read, in the order of kNames: positions, then normals when the file has all three.
struct Wanted {
  std::array<const Field*, 6> field;  // into the fields searched; null when absent
  bool has_normals;
  int columns;  // of `field` that are read: 6 with normals, else 3
};

// Finds the fields of kNames; fails when a position or only some of the normals are missing.
Wanted FindWantedFields(const std::string& path, const std::vector<Field>& fields) {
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
  return {wanted, has_normals, columns};
}

// Stores the value of wanted column `c` (kNames[c]) of point `i`.
void Store(int c, Eigen::Index i, double value, Surface* out) {
  (c < 3 ? out->points : out->normals)(c % 3, i) = value;
}

void Allocate(Eigen::Index n, bool has_normals, Surface* out) {
  out->points.resize(3, n);
  if (has_normals) out->normals.resize(3, n);
}

// Reads an ascii body, one point a row; the body starts after line `header_lines` of the file.
void ReadAscii(const std::string& path, std::string_view body, size_t header_lines, uint64_t count,
               uint64_t row_values, const Wanted& wanted, Surface* out) {
  // A row of n values takes at least 2n - 1 bytes, which caps what a lying POINTS allocates.
  const auto allocated =
      static_cast<Eigen::Index>(std::min<uint64_t>(count, (body.size() + 1) / (2 * row_values)));
  Allocate(allocated, wanted.has_normals, out);
  size_t pos = 0;
  size_t line_number = header_lines;
  uint64_t parsed = 0;
  std::string_view line;
  std::vector<std::string_view> tokens;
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
    for (int c = 0; c < wanted.columns; ++c) {
      double value = 0;
      const std::string_view token = tokens[wanted.field[c]->index];
      if (!ParseDouble(token, &value)) {
        Fail(path, Line(line_number) + ": " + Quote(token) + " is not a number (field " +
                       std::string(kNames[c]) + ")");
      }
      Store(c, static_cast<Eigen::Index>(parsed), value, out);
    }
    ++parsed;
  }
  if (parsed < count) {
    Fail(path, "truncated: only " + std::to_string(parsed) + " of " + std::to_string(count) +
                   " points present");
  }
}

// Decompresses a binary_compressed body (its compressed and uncompressed sizes, 4 bytes each,
// then the LZF data) and sets the fields' offsets to their blocks'.
std::string DecompressBlocks(const std::string& path, std::string_view body, uint64_t count,
                             uint64_t point_bytes, bool swap, std::vector<Field>* fields) {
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
  std::string decompressed =
      LzfDecompress(path, body.substr(8, compressed_size), uncompressed_size);
  // Structure of arrays: the block of field f holds all points' values of f.
  uint64_t block = 0;
  for (Field& field : *fields) {
    field.offset = block;
    block += count * field.type.size * field.count;
  }
  return decompressed;
}

// Reads a binary or binary_compressed body. PCL writes binary data in the host's order,
// little-endian on every machine it supports. Bytes after the data are ignored as PCL does: its
// files carry them (milk.pcd has 3913).
void ReadBinary(const std::string& path, std::string_view body, const std::string& encoding,
                uint64_t count, uint64_t point_bytes, const Wanted& wanted,
                std::vector<Field>* fields, Surface* out) {
  const bool swap = HostIsBigEndian();
  std::string decompressed;
  std::string_view values = body;
  if (encoding == "binary_compressed") {
    decompressed = DecompressBlocks(path, body, count, point_bytes, swap, fields);
    values = decompressed;
  } else if (count > body.size() / point_bytes) {
    Fail(path, "binary data has " + std::to_string(body.size()) + " bytes, expected " +
                   Bytes(count, point_bytes));
  }
  Allocate(static_cast<Eigen::Index>(count), wanted.has_normals, out);
  for (int c = 0; c < wanted.columns; ++c) {
    const Field& field = *wanted.field[c];
    const uint64_t stride = encoding == "binary" ? point_bytes : field.type.size;
    const char* first = values.data() + field.offset;
    for (uint64_t i = 0; i < count; ++i) {
      Store(c, static_cast<Eigen::Index>(i), Decode(first + i * stride, field.type, swap), out);
    }
  }
}

}  // namespace

Surface ReadPcd(const std::string& path, std::string_view data) {
  const Header header = SplitHeader(path, data, "DATA", "no DATA line ending the header");
  const PcdHeader pcd = ParseHeaderLines(path, header);
  std::vector<Field> fields = ParseFields(path, pcd.names, pcd.sizes, pcd.types, pcd.counts);
  if (pcd.encoding != "ascii" && pcd.encoding != "binary" && pcd.encoding != "binary_compressed") {
    Fail(path, "unknown DATA encoding " + Quote(pcd.encoding) +
                   " (expected ascii, binary or binary_compressed)");
  }
  Surface out;
  out.viewpoint = pcd.viewpoint;
  out.viewpoint_is_default = pcd.viewpoint_is_default;
  const uint64_t count = CountPoints(path, pcd.width, pcd.height, pcd.points, &out);
  const Layout layout = LayOutFields(&fields);
  const Wanted wanted = FindWantedFields(path, fields);

  const std::string_view body = data.substr(header.body);
  if (pcd.encoding == "ascii") {
    ReadAscii(path, body, header.lines.size(), count, layout.row_values, wanted, &out);
  } else {
    ReadBinary(path, body, pcd.encoding, count, layout.point_bytes, wanted, &fields, &out);
  }
  return out;
}

}  // namespace fcgrasp::frontend::internal
