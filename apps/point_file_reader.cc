#include "apps/point_file_reader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

namespace fcgrasp::apps {
namespace {

constexpr std::string_view kWhitespace = " \t\n\v\f\r";
constexpr std::string_view kXyzSeparators = " \t\v\f\r,";
constexpr std::array<std::string_view, 6> kPlyNames = {"x", "y", "z", "nx", "ny", "nz"};
constexpr std::array<std::string_view, 6> kPcdNames = {"x",        "y",        "z",
                                                       "normal_x", "normal_y", "normal_z"};
constexpr uint64_t kMaxPcdCount = 1 << 20;  // keeps the row size far from overflowing
constexpr double kMaxListLength = 1e15;

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw std::runtime_error(path + ": " + problem);
}

// Names and tokens may come from binary garbage; messages must stay one short printable line.
std::string Printable(std::string_view text) {
  constexpr size_t kMaxShown = 40;
  std::string out;
  for (size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += std::isprint(c) ? static_cast<char>(c) : '?';
  }
  if (text.size() > kMaxShown) out += "...";
  return out;
}

std::string Quote(std::string_view text) { return "'" + Printable(text) + "'"; }

std::string Line(size_t number) { return "line " + std::to_string(number); }

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

bool IsSpace(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

// Strips the '\n' and a trailing '\r', so CRLF files read like LF files.
bool NextLine(std::string_view data, size_t* pos, std::string_view* line) {
  if (*pos >= data.size()) return false;
  size_t end = data.find('\n', *pos);
  if (end == std::string_view::npos) end = data.size();
  *line = data.substr(*pos, end - *pos);
  if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
  *pos = end + 1;
  return true;
}

void Split(std::string_view text, std::string_view separators,
           std::vector<std::string_view>* tokens) {
  tokens->clear();
  size_t pos = text.find_first_not_of(separators);
  while (pos != std::string_view::npos) {
    const size_t end = std::min(text.find_first_of(separators, pos), text.size());
    tokens->push_back(text.substr(pos, end - pos));
    pos = text.find_first_not_of(separators, end);
  }
}

std::string_view FirstToken(std::string_view line) {
  const size_t begin = line.find_first_not_of(kWhitespace);
  if (begin == std::string_view::npos) return {};
  line.remove_prefix(begin);
  return line.substr(0, line.find_first_of(kWhitespace));
}

// from_chars is locale-independent and accepts nan/inf, but not a leading '+'.
bool ParseDouble(std::string_view token, double* value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end && !token.empty();
}

bool ParseUint(std::string_view token, uint64_t* value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end && !token.empty();
}

struct ScalarType {
  char kind = 'f';  // 'i' signed integer, 'u' unsigned integer, 'f' floating point
  size_t size = 4;
};

bool HostIsBigEndian() {
  const uint16_t one = 1;
  unsigned char first_byte = 0;
  std::memcpy(&first_byte, &one, 1);
  return first_byte == 0;
}

template <typename T>
double Load(const unsigned char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return static_cast<double>(value);
}

double Decode(const char* data, ScalarType type, bool swap) {
  unsigned char bytes[8];
  std::memcpy(bytes, data, type.size);
  if (swap) std::reverse(bytes, bytes + type.size);
  if (type.kind == 'f') return type.size == 4 ? Load<float>(bytes) : Load<double>(bytes);
  const bool is_signed = type.kind == 'i';
  switch (type.size) {
    case 1:
      return is_signed ? Load<int8_t>(bytes) : Load<uint8_t>(bytes);
    case 2:
      return is_signed ? Load<int16_t>(bytes) : Load<uint16_t>(bytes);
    case 4:
      return is_signed ? Load<int32_t>(bytes) : Load<uint32_t>(bytes);
    default:
      return is_signed ? Load<int64_t>(bytes) : Load<uint64_t>(bytes);
  }
}

void Store(PointSet* out, int column, Eigen::Index point, double value) {
  (column < 3 ? out->points : out->normals)(column % 3, point) = value;
}

// Missing normals get their own message: it is the common case and needs a different fix.
void RequireColumns(const std::string& path, const std::array<std::string_view, 6>& names,
                    const std::array<bool, 6>& found, const std::string& kind,
                    const std::string& hint) {
  std::string missing[2];
  for (int c = 0; c < 6; ++c) {
    if (!found[c]) missing[c / 3] += " " + std::string(names[c]);
  }
  if (!missing[0].empty()) Fail(path, "no positions (" + kind + missing[0] + " missing)");
  if (!found[3] && !found[4] && !found[5]) {
    Fail(path, "no normals (" + kind + missing[1] + " missing); " + hint);
  }
  if (!missing[1].empty()) Fail(path, "incomplete normals (" + kind + missing[1] + " missing)");
}

struct Header {
  std::vector<std::string_view> lines;  // lines[i] is line i + 1 of the file
  size_t body = 0;                      // offset of the first byte after the header
};

// Finds the terminator first, so a file without one gets that error rather than a complaint
// about whatever data line follows the real header.
Header SplitHeader(const std::string& path, std::string_view data, std::string_view terminator,
                   const std::string& missing_message) {
  Header header;
  size_t pos = 0;
  std::string_view line;
  while (NextLine(data, &pos, &line)) {
    header.lines.push_back(line);
    if (FirstToken(line) == terminator) {
      header.body = std::min(pos, data.size());
      return header;
    }
  }
  Fail(path, missing_message);
}

// ---------------------------------------------------------------------------------------------
// PLY

struct PlyProperty {
  std::string name;
  ScalarType type;
  bool is_list = false;
  ScalarType count_type;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

bool ParsePlyType(std::string_view name, ScalarType* type) {
  static const std::pair<std::string_view, ScalarType> kTypes[] = {
      {"char", {'i', 1}},  {"int8", {'i', 1}},    {"uchar", {'u', 1}},  {"uint8", {'u', 1}},
      {"short", {'i', 2}}, {"int16", {'i', 2}},   {"ushort", {'u', 2}}, {"uint16", {'u', 2}},
      {"int", {'i', 4}},   {"int32", {'i', 4}},   {"uint", {'u', 4}},   {"uint32", {'u', 4}},
      {"float", {'f', 4}}, {"float32", {'f', 4}}, {"double", {'f', 8}}, {"float64", {'f', 8}}};
  for (const auto& [type_name, scalar] : kTypes) {
    if (type_name == name) {
      *type = scalar;
      return true;
    }
  }
  return false;
}

class BinarySource {
 public:
  BinarySource(std::string_view data, bool swap) : data_(data), swap_(swap) {}

  static constexpr bool kSizesAreExact = true;
  uint64_t Capacity() const { return data_.size() - pos_; }
  static uint64_t MinBytes(ScalarType type) { return type.size; }

  bool Read(ScalarType type, double* value) {
    if (data_.size() - pos_ < type.size) return false;
    *value = Decode(data_.data() + pos_, type, swap_);
    pos_ += type.size;
    return true;
  }

  bool Skip(ScalarType type, uint64_t count) {
    if (count > (data_.size() - pos_) / type.size) return false;
    pos_ += count * type.size;
    return true;
  }

 private:
  std::string_view data_;
  size_t pos_ = 0;
  bool swap_;
};

class AsciiSource {
 public:
  AsciiSource(const std::string& path, std::string_view data, size_t first_line)
      : path_(path), data_(data), line_(first_line) {}

  // Every value needs a character and a separator, except possibly the very last one. That only
  // bounds the entry count, so parsing is left to report exactly where the data goes wrong.
  static constexpr bool kSizesAreExact = false;
  uint64_t Capacity() const { return data_.size() - pos_ + 1; }
  static uint64_t MinBytes(ScalarType) { return 2; }

  bool Read(ScalarType, double* value) {
    std::string_view token;
    if (!NextToken(&token)) return false;
    if (!ParseDouble(token, value)) {
      Fail(path_, Line(line_) + ": " + Quote(token) + " is not a number");
    }
    return true;
  }

  bool Skip(ScalarType, uint64_t count) {
    std::string_view token;
    for (uint64_t i = 0; i < count; ++i) {
      if (!NextToken(&token)) return false;
    }
    return true;
  }

 private:
  bool NextToken(std::string_view* token) {
    for (; pos_ < data_.size() && IsSpace(data_[pos_]); ++pos_) {
      if (data_[pos_] == '\n') ++line_;
    }
    if (pos_ == data_.size()) return false;
    const size_t begin = pos_;
    while (pos_ < data_.size() && !IsSpace(data_[pos_])) ++pos_;
    *token = data_.substr(begin, pos_ - begin);
    return true;
  }

  const std::string& path_;
  std::string_view data_;
  size_t pos_ = 0;
  size_t line_;
};

// Elements after the vertex element are never read: they cannot change the points.
template <typename Source>
PointSet ReadPlyBody(const std::string& path, const std::vector<PlyElement>& elements,
                     size_t vertex_index, const std::vector<int>& columns, Source* source) {
  PointSet out;
  for (size_t e = 0; e <= vertex_index; ++e) {
    const PlyElement& element = elements[e];
    if (element.properties.empty()) continue;
    uint64_t min_bytes = 0;
    for (const PlyProperty& property : element.properties) {
      min_bytes += Source::MinBytes(property.is_list ? property.count_type : property.type);
    }
    const uint64_t max_count = source->Capacity() / min_bytes;
    if (Source::kSizesAreExact && element.count > max_count) {
      Fail(path, "truncated: element '" + element.name + "' declares " +
                     std::to_string(element.count) + " entries of at least " +
                     std::to_string(min_bytes) + " bytes, but only " +
                     std::to_string(source->Capacity()) + " bytes remain");
    }
    const bool is_vertex = e == vertex_index;
    const auto allocated = static_cast<Eigen::Index>(std::min(element.count, max_count));
    if (is_vertex) {
      out.points.resize(3, allocated);
      out.normals.resize(3, allocated);
    }
    const auto truncated = [&](uint64_t i) {
      Fail(path, "truncated: data ends in element '" + element.name + "' entry " +
                     std::to_string(i) + " of " + std::to_string(element.count));
    };
    for (uint64_t i = 0; i < element.count; ++i) {
      for (size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& property = element.properties[k];
        double value = 0;
        if (!source->Read(property.is_list ? property.count_type : property.type, &value)) {
          truncated(i);
        }
        if (property.is_list) {
          if (!(value >= 0 && value <= kMaxListLength && value == std::floor(value))) {
            Fail(path, "element '" + element.name + "' entry " + std::to_string(i) +
                           ": invalid length " + Number(value) + " of list '" + property.name +
                           "'");
          }
          if (!source->Skip(property.type, static_cast<uint64_t>(value))) truncated(i);
        } else if (is_vertex && columns[k] >= 0) {
          if (static_cast<Eigen::Index>(i) >= allocated) truncated(i);
          Store(&out, columns[k], static_cast<Eigen::Index>(i), value);
        }
      }
    }
  }
  return out;
}

PointSet ReadPly(const std::string& path, std::string_view data) {
  size_t pos = 0;
  std::string_view first_line;
  NextLine(data, &pos, &first_line);
  if (FirstToken(first_line) != "ply") Fail(path, "not a PLY file (first line is not 'ply')");
  const Header header =
      SplitHeader(path, data, "end_header", "no end_header line (header truncated?)");

  std::string format;
  std::vector<PlyElement> elements;
  std::vector<std::string_view> tokens;
  for (size_t i = 1; i < header.lines.size(); ++i) {
    const std::string where = Line(i + 1) + ": ";
    Split(header.lines[i], kWhitespace, &tokens);
    if (tokens.empty() || tokens[0] == "comment" || tokens[0] == "obj_info" ||
        tokens[0] == "end_header") {
      continue;
    }
    if (tokens[0] == "format") {
      if (tokens.size() != 3) Fail(path, where + "malformed format line");
      format = tokens[1];
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        Fail(path, where + "unknown PLY format " + Quote(format) +
                       " (expected ascii, binary_little_endian or binary_big_endian)");
      }
    } else if (tokens[0] == "element") {
      if (tokens.size() != 3) Fail(path, where + "malformed element line");
      PlyElement element;
      element.name = Printable(tokens[1]);
      if (!ParseUint(tokens[2], &element.count)) {
        Fail(path, where + "bad count " + Quote(tokens[2]) + " for element '" + element.name + "'");
      }
      elements.push_back(element);
    } else if (tokens[0] == "property") {
      if (elements.empty()) Fail(path, where + "property before any element");
      PlyProperty property;
      property.is_list = tokens.size() > 1 && tokens[1] == "list";
      if (tokens.size() != (property.is_list ? 5u : 3u)) {
        Fail(path, where + "malformed property line");
      }
      const auto unknown_type = [&](std::string_view name) {
        Fail(path, where + "unknown property type " + Quote(name) +
                       " (expected char, uchar, short, ushort, int, uint, float, double or "
                       "int8 .. float64)");
      };
      if (property.is_list && !ParsePlyType(tokens[2], &property.count_type)) {
        unknown_type(tokens[2]);
      }
      if (!ParsePlyType(tokens[tokens.size() - 2], &property.type)) {
        unknown_type(tokens[tokens.size() - 2]);
      }
      if (property.is_list && property.count_type.kind == 'f') {
        Fail(path, where + "list length type " + Quote(tokens[2]) + " is not an integer type");
      }
      property.name = Printable(tokens.back());
      elements.back().properties.push_back(property);
    } else {
      Fail(path, where + "unknown header keyword " + Quote(tokens[0]));
    }
  }
  if (format.empty()) Fail(path, "header has no format line");

  const auto vertex = std::find_if(elements.begin(), elements.end(),
                                   [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) Fail(path, "no vertex element in header");
  std::vector<int> columns(vertex->properties.size(), -1);
  std::array<bool, 6> found_columns{};
  for (int c = 0; c < 6; ++c) {
    const auto& props = vertex->properties;
    const auto found = std::find_if(props.begin(), props.end(),
                                    [&](const PlyProperty& p) { return p.name == kPlyNames[c]; });
    if (found == props.end()) continue;
    if (found->is_list) Fail(path, "vertex property " + found->name + " is a list, not a scalar");
    columns[found - props.begin()] = c;
    found_columns[c] = true;
  }
  RequireColumns(path, kPlyNames, found_columns, "vertex properties",
                 "export the file with per-vertex normals or estimate them first");
  if (vertex->count == 0) Fail(path, "vertex element has zero points");

  const std::string_view body = data.substr(header.body);
  const auto vertex_index = static_cast<size_t>(vertex - elements.begin());
  if (format == "ascii") {
    AsciiSource source(path, body, header.lines.size() + 1);
    return ReadPlyBody(path, elements, vertex_index, columns, &source);
  }
  BinarySource source(body, (format == "binary_big_endian") != HostIsBigEndian());
  return ReadPlyBody(path, elements, vertex_index, columns, &source);
}

// ---------------------------------------------------------------------------------------------
// PCD

struct PcdField {
  std::string name;
  ScalarType type;
  uint64_t count = 1;
};

std::vector<PcdField> ParsePcdFields(const std::string& path,
                                     const std::vector<std::string_view>& names,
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

  std::vector<PcdField> fields;
  for (size_t i = 0; i < names.size(); ++i) {
    PcdField field;
    field.name = Printable(names[i]);
    const std::string prefix = "field " + field.name;
    const std::string_view type = types[i];
    if (type != "F" && type != "I" && type != "U") {
      Fail(path, prefix + " has unknown TYPE " + Quote(type) + " (expected F, I or U)");
    }
    uint64_t size = 0;
    if (!ParseUint(sizes[i], &size)) Fail(path, prefix + " has bad SIZE " + Quote(sizes[i]));
    const bool valid =
        type == "F" ? (size == 4 || size == 8) : (size == 1 || size == 2 || size == 4 || size == 8);
    if (!valid) {
      Fail(path, prefix + " has " + std::to_string(size) + " bytes, expected " +
                     (type == "F" ? "4 or 8" : "1, 2, 4 or 8") + " for TYPE " + std::string(type));
    }
    field.type = {type == "F" ? 'f' : (type == "I" ? 'i' : 'u'), static_cast<size_t>(size)};
    if (counts && (!ParseUint((*counts)[i], &field.count) || field.count == 0 ||
                   field.count > kMaxPcdCount)) {
      Fail(path, prefix + " has bad COUNT " + Quote((*counts)[i]));
    }
    fields.push_back(field);
  }
  return fields;
}

PointSet ReadPcd(const std::string& path, std::string_view data) {
  const Header header = SplitHeader(path, data, "DATA", "no DATA line ending the header");
  std::vector<std::string_view> names, sizes, types;
  std::optional<std::vector<std::string_view>> counts;
  std::optional<uint64_t> width, height, points;
  std::string encoding;
  std::vector<std::string_view> tokens;
  for (size_t i = 0; i < header.lines.size(); ++i) {
    const std::string where = Line(i + 1) + ": ";
    Split(header.lines[i], kWhitespace, &tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string_view key = tokens[0];
    const std::vector<std::string_view> args(tokens.begin() + 1, tokens.end());
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      names = args;
    } else if (key == "SIZE") {
      sizes = args;
    } else if (key == "TYPE") {
      types = args;
    } else if (key == "COUNT") {
      counts = args;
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
  const std::vector<PcdField> fields = ParsePcdFields(path, names, sizes, types, counts);

  // Byte offset within a binary row and value index within an ascii row of each wanted field.
  std::array<uint64_t, 6> offsets{}, indices{};
  std::array<ScalarType, 6> scalar_types{};
  std::array<bool, 6> found_columns{};
  for (int c = 0; c < 6; ++c) {
    uint64_t offset = 0, index = 0;
    size_t f = 0;
    for (; f < fields.size() && fields[f].name != kPcdNames[c]; ++f) {
      offset += fields[f].type.size * fields[f].count;
      index += fields[f].count;
    }
    if (f == fields.size()) continue;
    if (fields[f].count != 1) {
      Fail(path, "field " + fields[f].name + " has COUNT " + std::to_string(fields[f].count) +
                     ", expected 1");
    }
    offsets[c] = offset;
    indices[c] = index;
    scalar_types[c] = fields[f].type;
    found_columns[c] = true;
  }
  RequireColumns(path, kPcdNames, found_columns, "fields", "estimate normals first");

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
  } else if (points) {
    count = *points;
  } else {
    Fail(path, "header has neither WIDTH nor POINTS");
  }
  if (count == 0) Fail(path, "zero points");

  uint64_t row_bytes = 0, row_values = 0;
  for (const PcdField& field : fields) {
    row_bytes += field.type.size * field.count;
    row_values += field.count;
  }
  const std::string_view body = data.substr(header.body);
  PointSet out;
  if (encoding == "binary") {
    if (count > body.size() / row_bytes) {
      const bool fits = count <= std::numeric_limits<uint64_t>::max() / row_bytes;
      Fail(path, "binary data has " + std::to_string(body.size()) + " bytes, expected " +
                     (fits ? std::to_string(count * row_bytes) : "more than 2^64") + " (" +
                     std::to_string(count) + " points x " + std::to_string(row_bytes) + " bytes)");
    }
    out.points.resize(3, static_cast<Eigen::Index>(count));
    out.normals.resize(3, static_cast<Eigen::Index>(count));
    const bool swap = HostIsBigEndian();  // PCL writes binary data little-endian in practice
    for (uint64_t i = 0; i < count; ++i) {
      const char* row = body.data() + i * row_bytes;
      for (int c = 0; c < 6; ++c) {
        const double value = Decode(row + offsets[c], scalar_types[c], swap);
        Store(&out, c, static_cast<Eigen::Index>(i), value);
      }
    }
    return out;
  }
  if (encoding == "binary_compressed") {
    Fail(path,
         "DATA binary_compressed is not supported by this reader yet; convert the file "
         "first, e.g. pcl_convert_pcd_ascii_binary in.pcd out.pcd 1");
  }
  if (encoding != "ascii") {
    Fail(path, "unknown DATA encoding " + Quote(encoding) +
                   " (expected ascii, binary or binary_compressed)");
  }
  // A row of n values takes at least 2n - 1 bytes, which caps what a lying POINTS can allocate.
  const auto allocated =
      static_cast<Eigen::Index>(std::min<uint64_t>(count, (body.size() + 1) / (2 * row_values)));
  out.points.resize(3, allocated);
  out.normals.resize(3, allocated);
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
    for (int c = 0; c < 6; ++c) {
      double value = 0;
      const std::string_view token = tokens[indices[c]];
      if (!ParseDouble(token, &value)) {
        Fail(path, Line(line_number) + ": " + Quote(token) + " is not a number (field " +
                       std::string(kPcdNames[c]) + ")");
      }
      Store(&out, c, static_cast<Eigen::Index>(parsed), value);
    }
    ++parsed;
  }
  if (parsed < count) {
    Fail(path, "truncated: only " + std::to_string(parsed) + " of " + std::to_string(count) +
                   " points present");
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// XYZ

PointSet ReadXyz(const std::string& path, std::string_view data) {
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  if (data.substr(0, kByteOrderMark.size()) == kByteOrderMark) {
    data.remove_prefix(kByteOrderMark.size());
  }
  std::vector<double> values;
  std::vector<std::string_view> tokens;
  size_t pos = 0;
  size_t line_number = 0;
  std::string_view line;
  while (NextLine(data, &pos, &line)) {
    ++line_number;
    Split(line, kXyzSeparators, &tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    if (tokens.size() != 6) {
      Fail(path, Line(line_number) + " has " + std::to_string(tokens.size()) +
                     " columns, expected 6 (x y z nx ny nz)");
    }
    for (const std::string_view token : tokens) {
      double value = 0;
      if (!ParseDouble(token, &value)) {
        Fail(path, Line(line_number) + ": " + Quote(token) + " is not a number");
      }
      values.push_back(value);
    }
  }
  if (values.empty()) Fail(path, "no points (only blank or comment lines)");
  const auto count = static_cast<Eigen::Index>(values.size() / 6);
  const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> rows(values.data(), 6, count);
  PointSet out;
  out.points = rows.topRows<3>();
  out.normals = rows.bottomRows<3>();
  return out;
}

std::string ReadWholeFile(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) Fail(path, "is a directory, not a point file");
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  std::ostringstream contents;
  if (in.peek() != std::ifstream::traits_type::eof()) contents << in.rdbuf();
  if (in.bad()) Fail(path, "read error");
  return contents.str();
}

}  // namespace

PointSet ReadPointFile(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool is_xyz = extension == ".xyz" || extension == ".txt" || extension == ".pts";
  if (extension != ".ply" && extension != ".pcd" && !is_xyz) {
    Fail(path, (extension.empty() ? std::string("no file extension")
                                  : "unsupported extension " + Quote(extension)) +
                   " (expected .ply, .pcd, .xyz, .txt or .pts)");
  }
  const std::string data = ReadWholeFile(path);
  if (data.empty()) Fail(path, "file is empty");
  if (extension == ".ply") return ReadPly(path, data);
  if (extension == ".pcd") return ReadPcd(path, data);
  return ReadXyz(path, data);
}

}  // namespace fcgrasp::apps
