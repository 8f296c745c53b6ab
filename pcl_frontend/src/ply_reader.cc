// PLY (Stanford polygon format), ascii and both binary byte orders:
// http://paulbourke.net/dataformats/ply/

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "readers.h"

namespace fcgrasp::frontend::internal {
namespace {

constexpr std::array<std::string_view, 6> kNames = {"x", "y", "z", "nx", "ny", "nz"};
constexpr double kMaxListLength = 1e15;
// Indices beyond this cannot be a vertex of any file; keeps the conversion to int64 defined.
constexpr double kMaxIndex = 9e15;

struct Property {
  std::string name;
  ScalarType type;
  bool is_list = false;
  ScalarType count_type;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

bool ParseType(std::string_view name, ScalarType* type) {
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

// Where the parts of the surface are in the file.
struct Layout {
  size_t vertex = 0;         // index of the vertex element
  std::vector<int> columns;  // per vertex property: 0..5 (x .. nz) or -1
  bool has_normals = false;
  std::optional<size_t> face;  // index of the face element, if any
  size_t face_list = 0;        // index of its vertex_indices property
};

// Elements after the vertex and face elements are never read: they cannot change the surface.
template <typename Source>
Surface ReadBody(const std::string& path, const std::vector<Element>& elements,
                 const Layout& layout, Source* source) {
  Surface out;
  std::vector<int64_t> indices;      // all polygons' indices, one after the other
  std::vector<size_t> polygon_ends;  // end of each polygon in `indices`
  const size_t last = std::max(layout.vertex, layout.face.value_or(0));
  for (size_t e = 0; e <= last; ++e) {
    const Element& element = elements[e];
    if (element.properties.empty()) continue;
    uint64_t min_bytes = 0;
    for (const Property& property : element.properties) {
      min_bytes += Source::MinBytes(property.is_list ? property.count_type : property.type);
    }
    const uint64_t max_count = source->Capacity() / min_bytes;
    if (Source::kSizesAreExact && element.count > max_count) {
      Fail(path, "truncated: element '" + element.name + "' declares " +
                     std::to_string(element.count) + " entries of at least " +
                     std::to_string(min_bytes) + " bytes, but only " +
                     std::to_string(source->Capacity()) + " bytes remain");
    }
    const bool is_vertex = e == layout.vertex;
    const bool is_face = e == layout.face;
    const auto allocated = static_cast<Eigen::Index>(std::min(element.count, max_count));
    if (is_vertex) {
      out.points.resize(3, allocated);
      if (layout.has_normals) out.normals.resize(3, allocated);
    }
    if (is_face) polygon_ends.reserve(static_cast<size_t>(allocated));
    const auto truncated = [&](uint64_t i) {
      Fail(path, "truncated: data ends in element '" + element.name + "' entry " +
                     std::to_string(i) + " of " + std::to_string(element.count));
    };
    for (uint64_t i = 0; i < element.count; ++i) {
      for (size_t k = 0; k < element.properties.size(); ++k) {
        const Property& property = element.properties[k];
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
          const auto length = static_cast<uint64_t>(value);
          if (!(is_face && k == layout.face_list)) {
            if (!source->Skip(property.type, length)) truncated(i);
            continue;
          }
          // Each index takes at least MinBytes, so a lying length fails before it allocates.
          if (length > source->Capacity() / Source::MinBytes(property.type) + 1) truncated(i);
          for (uint64_t j = 0; j < length; ++j) {
            if (!source->Read(property.type, &value)) truncated(i);
            if (!(std::abs(value) <= kMaxIndex && value == std::floor(value))) {
              Fail(path, "face " + std::to_string(i) + ": vertex index " + Number(value) +
                             " is not an integer");
            }
            indices.push_back(static_cast<int64_t>(value));
          }
          polygon_ends.push_back(indices.size());
        } else if (is_vertex && layout.columns[k] >= 0) {
          if (static_cast<Eigen::Index>(i) >= allocated) truncated(i);
          const int c = layout.columns[k];
          (c < 3 ? out.points : out.normals)(c % 3, static_cast<Eigen::Index>(i)) = value;
        }
      }
    }
  }
  size_t begin = 0;
  for (size_t f = 0; f < polygon_ends.size(); ++f) {
    AddPolygon(path, "face " + std::to_string(f), indices.data() + begin, polygon_ends[f] - begin,
               out.points.cols(), &out.triangles);
    begin = polygon_ends[f];
  }
  return out;
}

}  // namespace

Surface ReadPly(const std::string& path, std::string_view data) {
  size_t pos = 0;
  std::string_view first_line;
  NextLine(data, &pos, &first_line);
  if (FirstToken(first_line) != "ply") Fail(path, "not a PLY file (first line is not 'ply')");
  const Header header =
      SplitHeader(path, data, "end_header", "no end_header line (header truncated?)");

  std::string format;
  std::vector<Element> elements;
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
      Element element;
      element.name = Printable(tokens[1]);
      if (!ParseUint(tokens[2], &element.count)) {
        Fail(path, where + "bad count " + Quote(tokens[2]) + " for element '" + element.name + "'");
      }
      elements.push_back(element);
    } else if (tokens[0] == "property") {
      if (elements.empty()) Fail(path, where + "property before any element");
      Property property;
      property.is_list = tokens.size() > 1 && tokens[1] == "list";
      if (tokens.size() != (property.is_list ? 5u : 3u)) {
        Fail(path, where + "malformed property line");
      }
      const auto unknown_type = [&](std::string_view name) {
        Fail(path, where + "unknown property type " + Quote(name) +
                       " (expected char, uchar, short, ushort, int, uint, float, double or "
                       "int8 .. float64)");
      };
      if (property.is_list && !ParseType(tokens[2], &property.count_type)) {
        unknown_type(tokens[2]);
      }
      if (!ParseType(tokens[tokens.size() - 2], &property.type)) {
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

  const auto named = [&](std::string_view name) {
    return std::find_if(elements.begin(), elements.end(),
                        [&](const Element& e) { return e.name == name; });
  };
  const auto vertex = named("vertex");
  if (vertex == elements.end()) Fail(path, "no vertex element in header");
  Layout layout;
  layout.vertex = static_cast<size_t>(vertex - elements.begin());
  layout.columns.assign(vertex->properties.size(), -1);
  std::string missing[2];
  int normals_found = 0;
  for (int c = 0; c < 6; ++c) {
    const auto& props = vertex->properties;
    const auto found = std::find_if(props.begin(), props.end(),
                                    [&](const Property& p) { return p.name == kNames[c]; });
    if (found == props.end()) {
      missing[c / 3] += " " + std::string(kNames[c]);
      continue;
    }
    if (found->is_list) Fail(path, "vertex property " + found->name + " is a list, not a scalar");
    layout.columns[found - props.begin()] = c;
    if (c >= 3) ++normals_found;
  }
  if (!missing[0].empty()) Fail(path, "no positions (vertex properties" + missing[0] + " missing)");
  if (normals_found == 1 || normals_found == 2) {
    Fail(path, "incomplete normals (vertex properties" + missing[1] + " missing)");
  }
  layout.has_normals = normals_found == 3;
  if (vertex->count == 0) Fail(path, "vertex element has zero points");

  const auto face = named("face");
  if (face != elements.end()) {
    const auto& props = face->properties;
    const auto list = std::find_if(props.begin(), props.end(), [](const Property& p) {
      return p.name == "vertex_indices" || p.name == "vertex_index";
    });
    if (list == props.end() || !list->is_list) {
      Fail(path, "element 'face' has no list property vertex_indices or vertex_index");
    }
    layout.face = static_cast<size_t>(face - elements.begin());
    layout.face_list = static_cast<size_t>(list - props.begin());
  }

  const std::string_view body = data.substr(header.body);
  if (format == "ascii") {
    AsciiSource source(path, body, header.lines.size() + 1);
    return ReadBody(path, elements, layout, &source);
  }
  BinarySource source(body, (format == "binary_big_endian") != HostIsBigEndian());
  return ReadBody(path, elements, layout, &source);
}

}  // namespace fcgrasp::frontend::internal
