#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

#include "fcgrasp/frontend/surface.h"
#include "readers.h"

namespace fcgrasp::frontend {
namespace internal {

void Fail(const std::string& path, const std::string& problem) {
  throw LoadError(path + ": " + problem);
}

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

// from_chars accepts nan/inf but not a leading '+'.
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

bool ParseInt(std::string_view token, int64_t* value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end && !token.empty();
}

bool HostIsBigEndian() {
  const uint16_t one = 1;
  unsigned char first_byte = 0;
  std::memcpy(&first_byte, &one, 1);
  return first_byte == 0;
}

namespace {

template <typename T>
double Load(const unsigned char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return static_cast<double>(value);
}

}  // namespace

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

void AddPolygon(const std::string& path, const std::string& face, const int64_t* indices,
                size_t count, int64_t vertex_count, std::vector<Eigen::Vector3i>* triangles) {
  if (count < 3) {
    Fail(path, face + " has " + std::to_string(count) + " vertices, expected at least 3");
  }
  // Eigen::Vector3i holds the indices; a file with more vertices would be tens of gigabytes.
  if (vertex_count > std::numeric_limits<int>::max()) {
    Fail(path, std::to_string(vertex_count) + " vertices, too many to index with int");
  }
  for (size_t k = 0; k < count; ++k) {
    if (indices[k] < 0 || indices[k] >= vertex_count) {
      Fail(path, face + ": vertex index " + std::to_string(indices[k]) + " out of range (" +
                     std::to_string(vertex_count) + " vertices)");
    }
  }
  for (size_t k = 1; k + 1 < count; ++k) {
    triangles->emplace_back(static_cast<int>(indices[0]), static_cast<int>(indices[k]),
                            static_cast<int>(indices[k + 1]));
  }
}

std::string LzfDecompress(const std::string& path, std::string_view in, size_t size) {
  std::string out(size, '\0');
  size_t ip = 0, op = 0;
  const auto bad = [&](size_t at, const std::string& problem) {
    Fail(path,
         "corrupt LZF data at byte " + std::to_string(at) + " of the compressed block: " + problem);
  };
  while (ip < in.size()) {
    const size_t at = ip;
    const auto ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {
      const size_t run = ctrl + 1u;
      if (run > in.size() - ip) {
        bad(at, "literal run of " + std::to_string(run) + " bytes passes the end of the input");
      }
      if (run > size - op) {
        bad(at, "output exceeds the declared " + std::to_string(size) + " bytes");
      }
      std::memcpy(&out[op], in.data() + ip, run);
      ip += run;
      op += run;
      continue;
    }
    // liblzf: 3 length bits (7: one more length byte follows), 13 offset bits; length + 2.
    size_t length = ctrl >> 5;
    if (length == 7) {
      if (ip == in.size()) bad(at, "back reference passes the end of the input");
      length += static_cast<unsigned char>(in[ip++]);
    }
    if (ip == in.size()) bad(at, "back reference passes the end of the input");
    const size_t offset = ((ctrl & 0x1fu) << 8) + static_cast<unsigned char>(in[ip++]) + 1;
    length += 2;
    if (offset > op) {
      bad(at, "back reference " + std::to_string(offset) + " bytes back, only " +
                  std::to_string(op) + " written");
    }
    if (length > size - op) {
      bad(at, "output exceeds the declared " + std::to_string(size) + " bytes");
    }
    // Byte by byte: a reference may overlap the bytes it produces (a run).
    for (size_t k = 0; k < length; ++k, ++op) out[op] = out[op - offset];
  }
  if (op != size) {
    Fail(path, "LZF data decompresses to " + std::to_string(op) + " bytes, the header declares " +
                   std::to_string(size));
  }
  return out;
}

}  // namespace internal

namespace {

constexpr const char* kKnownExtensions = "(known: .pcd .ply .obj .stl .off .xyz .txt .pts)";

std::string ReadWholeFile(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    internal::Fail(path, "is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) internal::Fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  std::ostringstream contents;
  if (in.peek() != std::ifstream::traits_type::eof()) contents << in.rdbuf();
  if (in.bad()) internal::Fail(path, "read error");
  return contents.str();
}

}  // namespace

Surface LoadSurface(const std::string& path) {
  using internal::Fail;
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  Surface (*reader)(const std::string&, std::string_view) = nullptr;
  if (extension == ".pcd") {
    reader = internal::ReadPcd;
  } else if (extension == ".ply") {
    reader = internal::ReadPly;
  } else if (extension == ".obj") {
    reader = internal::ReadObj;
  } else if (extension == ".stl") {
    reader = internal::ReadStl;
  } else if (extension == ".off") {
    reader = internal::ReadOff;
  } else if (extension == ".xyz" || extension == ".txt" || extension == ".pts") {
    reader = internal::ReadXyz;
  } else if (extension.empty()) {
    Fail(path, std::string("no file extension ") + kKnownExtensions);
  } else {
    Fail(path, "unsupported extension " + internal::Quote(extension) + " " + kKnownExtensions);
  }
  const std::string data = ReadWholeFile(path);
  if (data.empty()) Fail(path, "file is empty");
  return reader(path, data);
}

}  // namespace fcgrasp::frontend
