// Triangle-mesh formats without a header of sizes worth the name: Wavefront OBJ, STL and OFF.

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "readers.h"

namespace fcgrasp::frontend::internal {
namespace {

std::string_view StripComment(std::string_view line) {
  return line.substr(0, std::min(line.find('#'), line.size()));
}

// ---------------------------------------------------------------------------------------------
// OBJ: http://paulbourke.net/dataformats/obj/

constexpr int64_t kNoNormal = -1;

// An OBJ index is 1-based, or negative relative to the elements defined so far (-1: the last).
// Returns it 0-based; a positive index is checked at the end (a face may precede its vertices).
int64_t ResolveObjIndex(const std::string& path, const std::string& where, const char* kind,
                        std::string_view token, int64_t defined) {
  int64_t index = 0;
  if (!ParseInt(token, &index)) Fail(path, where + Quote(token) + " is not an index");
  if (index == 0) Fail(path, where + kind + " index 0 (OBJ indices start at 1)");
  if (index > 0) return index - 1;
  if (-index > defined) {
    Fail(path, where + kind + " index " + std::to_string(index) + " out of range (" +
                   std::to_string(defined) + " defined before this line)");
  }
  return defined + index;
}

}  // namespace

Surface ReadObj(const std::string& path, std::string_view data) {
  std::vector<double> positions, normals;  // xyz triples
  std::vector<int64_t> indices;            // all polygons' vertex indices, one after the other
  std::vector<int64_t> normal_indices;     // alongside `indices`; kNoNormal for a corner without
  std::vector<size_t> polygon_ends;        // end of each polygon in `indices`
  std::vector<size_t> polygon_lines;
  std::vector<std::string_view> tokens;
  size_t pos = 0, line_number = 0;
  std::string_view line;
  const auto read_triple = [&](std::vector<double>* out, const std::string& where) {
    if (tokens.size() < 4) {
      Fail(path, where + Quote(tokens[0]) + " has " + std::to_string(tokens.size() - 1) +
                     " values, expected 3");
    }
    // Values after x y z (w, or a colour) are not needed.
    for (size_t k = 1; k <= 3; ++k) {
      double value = 0;
      if (!ParseDouble(tokens[k], &value)) {
        Fail(path, where + Quote(tokens[k]) + " is not a number");
      }
      out->push_back(value);
    }
  };
  while (NextLine(data, &pos, &line)) {
    ++line_number;
    Split(StripComment(line), kWhitespace, &tokens);
    if (tokens.empty()) continue;
    const std::string where = Line(line_number) + ": ";
    if (tokens[0] == "v") {
      read_triple(&positions, where);
    } else if (tokens[0] == "vn") {
      read_triple(&normals, where);
    } else if (tokens[0] == "f") {
      const auto defined_vertices = static_cast<int64_t>(positions.size() / 3);
      const auto defined_normals = static_cast<int64_t>(normals.size() / 3);
      for (size_t k = 1; k < tokens.size(); ++k) {
        // v, v/vt, v//vn or v/vt/vn; the texture coordinate is not needed.
        const std::string_view corner = tokens[k];
        const size_t slash = corner.find('/');
        const size_t second = slash == std::string_view::npos ? slash : corner.find('/', slash + 1);
        if (second != std::string_view::npos &&
            corner.find('/', second + 1) != std::string_view::npos) {
          Fail(path, where + "bad face vertex " + Quote(corner));
        }
        indices.push_back(
            ResolveObjIndex(path, where, "vertex", corner.substr(0, slash), defined_vertices));
        normal_indices.push_back(second == std::string_view::npos
                                     ? kNoNormal
                                     : ResolveObjIndex(path, where, "normal",
                                                       corner.substr(second + 1), defined_normals));
      }
      polygon_ends.push_back(indices.size());
      polygon_lines.push_back(line_number);
    }
  }
  const auto vertex_count = static_cast<int64_t>(positions.size() / 3);
  const auto normal_count = static_cast<int64_t>(normals.size() / 3);
  if (vertex_count == 0) Fail(path, "no vertices ('v' lines)");
  Surface out;
  out.points = Eigen::Map<const Eigen::Matrix3Xd>(positions.data(), 3, vertex_count);
  size_t begin = 0;
  for (size_t f = 0; f < polygon_ends.size(); ++f) {
    const std::string face = Line(polygon_lines[f]) + " (face " + std::to_string(f) + ")";
    for (size_t k = begin; k < polygon_ends[f]; ++k) {
      const auto out_of_range = [&](const char* kind, int64_t index, int64_t count,
                                    const char* plural) {
        Fail(path, face + ": " + kind + " index " + std::to_string(index + 1) + " out of range (" +
                       std::to_string(count) + " " + plural + ")");
      };
      if (indices[k] >= vertex_count) {
        out_of_range("vertex", indices[k], vertex_count, "vertices");
      }
      if (normal_indices[k] >= normal_count) {
        out_of_range("normal", normal_indices[k], normal_count, "normals");
      }
    }
    AddPolygon(path, face, indices.data() + begin, polygon_ends[f] - begin, vertex_count,
               &out.triangles);
    begin = polygon_ends[f];
  }

  // Per-vertex normals only when the faces give every vertex one normal (by index or by value);
  // otherwise the front end computes them from the faces. Without faces, one vn per v.
  const Eigen::Map<const Eigen::Matrix3Xd> vn(normals.data(), 3, normal_count);
  if (polygon_ends.empty()) {
    if (normal_count == vertex_count) out.normals = vn;
    return out;
  }
  std::vector<int64_t> vertex_normal(static_cast<size_t>(vertex_count), kNoNormal);
  for (size_t k = 0; k < indices.size(); ++k) {
    const int64_t n = normal_indices[k];
    if (n == kNoNormal) return out;
    int64_t& assigned = vertex_normal[static_cast<size_t>(indices[k])];
    if (assigned == kNoNormal) {
      assigned = n;
    } else if (assigned != n && vn.col(assigned) != vn.col(n)) {
      return out;
    }
  }
  for (const int64_t n : vertex_normal) {
    if (n == kNoNormal) return out;
  }
  out.normals.resize(3, vertex_count);
  for (int64_t v = 0; v < vertex_count; ++v) {
    out.normals.col(v) = vn.col(vertex_normal[static_cast<size_t>(v)]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// STL: https://en.wikipedia.org/wiki/STL_(file_format)

namespace {

constexpr size_t kStlHeaderBytes = 84;  // 80 bytes of text and the uint32 triangle count
constexpr size_t kStlTriangleBytes = 50;

// STL stores each triangle's corners separately; corners that are bitwise equal are one vertex.
class VertexMerger {
 public:
  int Add(double x, double y, double z) {
    Key key;
    const double xyz[3] = {x, y, z};
    std::memcpy(key.data(), xyz, sizeof(xyz));
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(points_.size() / 3));
    if (inserted) points_.insert(points_.end(), xyz, xyz + 3);
    return it->second;
  }
  Eigen::Matrix3Xd Points() const {
    return Eigen::Map<const Eigen::Matrix3Xd>(points_.data(), 3,
                                              static_cast<Eigen::Index>(points_.size() / 3));
  }

 private:
  using Key = std::array<uint64_t, 3>;
  struct Hash {
    size_t operator()(const Key& key) const {
      uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const uint64_t word : key) {
        h ^= word + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      }
      return static_cast<size_t>(h);
    }
  };
  std::unordered_map<Key, int, Hash> index_;
  std::vector<double> points_;
};

Surface ReadBinaryStl(const std::string& path, std::string_view data) {
  const bool swap = HostIsBigEndian();
  const auto count = static_cast<uint64_t>(Decode(data.data() + 80, {'u', 4}, swap));
  const uint64_t expected = count * kStlTriangleBytes, present = data.size() - kStlHeaderBytes;
  if (expected != present) {
    Fail(path, std::string(expected > present ? "truncated: " : "binary STL: ") +
                   std::to_string(count) + " triangles declared, " + std::to_string(expected) +
                   " bytes expected after the header, " + std::to_string(present) + " present");
  }
  if (count == 0) Fail(path, "binary STL with 0 triangles");
  VertexMerger merger;
  Surface out;
  out.triangles.reserve(count);
  for (uint64_t t = 0; t < count; ++t) {
    // 12 bytes of normal (ignored: the front end computes normals from the faces), 3 corners.
    const char* corner = data.data() + kStlHeaderBytes + t * kStlTriangleBytes + 12;
    Eigen::Vector3i triangle;
    for (int k = 0; k < 3; ++k, corner += 12) {
      triangle[k] = merger.Add(Decode(corner, {'f', 4}, swap), Decode(corner + 4, {'f', 4}, swap),
                               Decode(corner + 8, {'f', 4}, swap));
    }
    out.triangles.push_back(triangle);
  }
  out.points = merger.Points();
  return out;
}

Surface ReadAsciiStl(const std::string& path, std::string_view data) {
  enum class State { kOutside, kSolid, kFacet, kLoop, kEndLoop };
  State state = State::kOutside;
  VertexMerger merger;
  Surface out;
  std::vector<int64_t> corners;
  std::vector<std::string_view> tokens;
  size_t pos = 0, line_number = 0, facets = 0;
  std::string_view line;
  while (NextLine(data, &pos, &line)) {
    ++line_number;
    Split(line, kWhitespace, &tokens);
    if (tokens.empty()) continue;
    const std::string where = Line(line_number) + ": ";
    const std::string_view keyword = tokens[0];
    const auto expect = [&](const char* wanted) {
      Fail(path, where + "expected " + wanted + ", found " + Quote(keyword));
    };
    switch (state) {
      case State::kOutside:
        if (keyword != "solid") expect("'solid'");
        state = State::kSolid;
        break;
      case State::kSolid:
        if (keyword == "endsolid") {
          state = State::kOutside;
        } else if (keyword == "facet") {
          state = State::kFacet;
          corners.clear();
        } else {
          expect("'facet' or 'endsolid'");
        }
        break;
      case State::kFacet:
        if (keyword != "outer" || tokens.size() != 2 || tokens[1] != "loop") expect("'outer loop'");
        state = State::kLoop;
        break;
      case State::kLoop:
        if (keyword == "endloop") {
          AddPolygon(path, Line(line_number) + " (facet " + std::to_string(facets) + ")",
                     corners.data(), corners.size(), std::numeric_limits<int>::max(),
                     &out.triangles);
          ++facets;
          state = State::kEndLoop;
        } else if (keyword == "vertex") {
          if (tokens.size() != 4) {
            Fail(path, where + "'vertex' has " + std::to_string(tokens.size() - 1) +
                           " values, expected 3");
          }
          double xyz[3];
          for (int k = 0; k < 3; ++k) {
            if (!ParseDouble(tokens[k + 1], &xyz[k])) {
              Fail(path, where + Quote(tokens[k + 1]) + " is not a number");
            }
          }
          corners.push_back(merger.Add(xyz[0], xyz[1], xyz[2]));
        } else {
          expect("'vertex' or 'endloop'");
        }
        break;
      case State::kEndLoop:
        if (keyword != "endfacet") expect("'endfacet'");
        state = State::kSolid;
        break;
    }
  }
  if (state != State::kOutside) {
    Fail(path, "truncated: file ends " +
                   std::string(state == State::kSolid ? "before 'endsolid'" : "inside a facet") +
                   " (" + Line(line_number) + ")");
  }
  if (facets == 0) Fail(path, "ASCII STL with no facets");
  out.points = merger.Points();
  return out;
}

}  // namespace

// Many binary files begin with "solid" too, so the size decides: a binary STL is exactly its
// header plus 50 bytes per declared triangle. Text never holds a NUL byte, binary data nearly
// always does, which tells a truncated binary file that starts with "solid" from an ASCII one.
Surface ReadStl(const std::string& path, std::string_view data) {
  const bool has_header = data.size() >= kStlHeaderBytes;
  if (has_header) {
    const auto count = static_cast<uint64_t>(Decode(data.data() + 80, {'u', 4}, HostIsBigEndian()));
    if (data.size() == kStlHeaderBytes + kStlTriangleBytes * count) {
      return ReadBinaryStl(path, data);
    }
  }
  if (FirstToken(data.substr(0, data.find('\n'))) == "solid" &&
      data.find('\0') == std::string_view::npos) {
    return ReadAsciiStl(path, data);
  }
  if (!has_header) {
    Fail(path, "neither ASCII nor binary STL: " + std::to_string(data.size()) +
                   " bytes, a binary STL has at least 84");
  }
  return ReadBinaryStl(path, data);
}

// ---------------------------------------------------------------------------------------------
// OFF: https://segeval.cs.princeton.edu/public/off_format.html (Geomview's Object File Format)

Surface ReadOff(const std::string& path, std::string_view data) {
  std::vector<std::string_view> tokens;
  size_t pos = 0, line_number = 0;
  std::string_view line;
  // The next line that is not blank or a comment, split; false at the end of the file.
  const auto next = [&] {
    while (NextLine(data, &pos, &line)) {
      ++line_number;
      Split(StripComment(line), kWhitespace, &tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  };
  if (!next()) Fail(path, "no OFF header");
  // Some writers (ModelNet's, notably) glue the counts to the keyword: "OFF490 518 0".
  std::string_view keyword = tokens[0];
  std::vector<std::string_view> counts(tokens.begin() + 1, tokens.end());
  const size_t digits = keyword.find_first_of("0123456789");
  if (digits != std::string_view::npos && digits > 0) {
    counts.insert(counts.begin(), keyword.substr(digits));
    keyword = keyword.substr(0, digits);
  }
  if (keyword != "OFF" && keyword != "NOFF") {
    if (keyword.size() > 3 && keyword.substr(keyword.size() - 3) == "OFF") {
      Fail(path, "unsupported OFF variant " + Quote(keyword) + " (expected OFF or NOFF)");
    }
    Fail(path, "not an OFF file (first line is not 'OFF' or 'NOFF')");
  }
  const bool has_normals = keyword == "NOFF";
  if (counts.empty()) {
    if (!next()) Fail(path, "truncated: no 'nv nf ne' line after the header");
    counts = tokens;
  }
  uint64_t nv = 0, nf = 0, ne = 0;
  if (counts.size() != 3 || !ParseUint(counts[0], &nv) || !ParseUint(counts[1], &nf) ||
      !ParseUint(counts[2], &ne)) {
    Fail(path, Line(line_number) + ": expected the counts 'nv nf ne', found " +
                   Quote(line.substr(line.find_first_not_of(kWhitespace))));
  }
  if (nv == 0) Fail(path, "no vertices (nv is 0)");

  // A vertex takes at least 6 bytes ("0 0 0\n"), which caps what a lying nv allocates.
  const auto allocated = static_cast<Eigen::Index>(std::min<uint64_t>(nv, data.size() / 6 + 1));
  const int columns = has_normals ? 6 : 3;
  Surface out;
  out.points.resize(3, allocated);
  if (has_normals) out.normals.resize(3, allocated);
  for (Eigen::Index v = 0; v < static_cast<Eigen::Index>(nv); ++v) {
    if (v == allocated || !next()) {
      Fail(path, "truncated: only " + std::to_string(v) + " of " + std::to_string(nv) +
                     " vertices present");
    }
    // Values after x y z (nx ny nz) are colours or texture coordinates, not needed.
    if (tokens.size() < static_cast<size_t>(columns)) {
      Fail(path, Line(line_number) + " has " + std::to_string(tokens.size()) +
                     " values, expected " + (has_normals ? "6 (x y z nx ny nz)" : "3 (x y z)"));
    }
    for (int c = 0; c < columns; ++c) {
      double value = 0;
      if (!ParseDouble(tokens[c], &value)) {
        Fail(path, Line(line_number) + ": " + Quote(tokens[c]) + " is not a number");
      }
      (c < 3 ? out.points : out.normals)(c % 3, v) = value;
    }
  }
  std::vector<int64_t> indices;
  for (uint64_t f = 0; f < nf; ++f) {
    if (!next()) {
      Fail(path,
           "truncated: only " + std::to_string(f) + " of " + std::to_string(nf) + " faces present");
    }
    const std::string face = Line(line_number) + " (face " + std::to_string(f) + ")";
    uint64_t k = 0;
    if (!ParseUint(tokens[0], &k)) {
      Fail(path, face + ": vertex count " + Quote(tokens[0]) + " is not a number");
    }
    // Values after the k indices are the face's colour.
    if (k > tokens.size() - 1) {
      Fail(path, face + " declares " + std::to_string(k) + " vertices, lists " +
                     std::to_string(tokens.size() - 1) + " values");
    }
    indices.resize(k);
    for (uint64_t i = 0; i < k; ++i) {
      if (!ParseInt(tokens[i + 1], &indices[i])) {
        Fail(path, face + ": " + Quote(tokens[i + 1]) + " is not an index");
      }
    }
    AddPolygon(path, face, indices.data(), indices.size(), static_cast<int64_t>(nv),
               &out.triangles);
  }
  return out;
}

}  // namespace fcgrasp::frontend::internal
