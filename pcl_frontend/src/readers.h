#pragma once

// The file readers behind LoadSurface, and the parsing helpers they share. Every reader gets the
// whole file in memory and throws LoadError ("<path>: <problem>", one line) on anything it cannot
// read; none reads outside `data`, whatever the file claims about its own sizes.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::frontend::internal {

Surface ReadPcd(const std::string& path, std::string_view data);
Surface ReadPly(const std::string& path, std::string_view data);
Surface ReadObj(const std::string& path, std::string_view data);
Surface ReadStl(const std::string& path, std::string_view data);
Surface ReadOff(const std::string& path, std::string_view data);
Surface ReadXyz(const std::string& path, std::string_view data);

/// Decompresses liblzf data (the format of PCD binary_compressed) into exactly `size` bytes.
/// Throws LoadError naming the byte offset in `in` of a bad control byte or back reference, or
/// the actual size when the data does not decompress to `size` bytes.
std::string LzfDecompress(const std::string& path, std::string_view in, size_t size);

constexpr std::string_view kWhitespace = " \t\n\v\f\r";

[[noreturn]] void Fail(const std::string& path, const std::string& problem);

/// `text` cut to 40 characters with unprintable bytes as '?': names and tokens may come from
/// binary garbage, and messages must stay one short line.
std::string Printable(std::string_view text);
/// Printable(text) in single quotes.
std::string Quote(std::string_view text);
/// "line <number>".
std::string Line(size_t number);
/// A value as a message shows it ("1.5", "nan", "1e+20").
std::string Number(double value);

bool IsSpace(char c);
/// The next line from `*pos` without its '\n' and a trailing '\r', so CRLF files read like LF.
bool NextLine(std::string_view data, size_t* pos, std::string_view* line);
/// Splits on any character of `separators`; empty tokens are dropped.
void Split(std::string_view text, std::string_view separators,
           std::vector<std::string_view>* tokens);
std::string_view FirstToken(std::string_view line);

/// Locale-independent; accepts nan, inf and a leading '+'; the whole token must be a number.
bool ParseDouble(std::string_view token, double* value);
bool ParseUint(std::string_view token, uint64_t* value);
bool ParseInt(std::string_view token, int64_t* value);

/// A scalar of a binary format: kind 'i' signed integer, 'u' unsigned, 'f' IEEE float.
struct ScalarType {
  char kind = 'f';
  size_t size = 4;
};
bool HostIsBigEndian();
/// The scalar at `data` (type.size bytes), byte-swapped first when `swap`.
double Decode(const char* data, ScalarType type, bool swap);

/// Header lines up to and including the one whose first token is `terminator`.
struct Header {
  std::vector<std::string_view> lines;  ///< lines[i] is line i + 1 of the file
  size_t body = 0;                      ///< offset of the first byte after the header
};
Header SplitHeader(const std::string& path, std::string_view data, std::string_view terminator,
                   const std::string& missing_message);

/// Appends the fan triangulation (v0 v1 v2, v0 v2 v3, ...) of one polygon to `triangles`, after
/// checking that it has at least 3 vertices and that every index is in [0, vertex_count).
/// `face` names the polygon in messages ("face 12" or "line 40").
void AddPolygon(const std::string& path, const std::string& face, const int64_t* indices,
                size_t count, int64_t vertex_count, std::vector<Eigen::Vector3i>* triangles);

}  // namespace fcgrasp::frontend::internal
