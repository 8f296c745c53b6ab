#pragma once

// JSON in and out of the tool and the benchmarks, with nlohmann-json: reading with messages that
// say where a document is broken, writing in a layout that people can read and diff.

#include <Eigen/Core>
#include <cstddef>
#include <iosfwd>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace fcgrasp::cli {

/// Parses a whole document (RFC 8259). A malformed one throws std::runtime_error with one line
/// "line L, column C: problem", e.g. "line 1, column 13: unexpected end of input".
nlohmann::json ParseJson(const std::string& text);

/// [x, y, z] as a JSON array of three numbers.
nlohmann::ordered_json Vector3Json(const Eigen::Vector3d& v);

/// `value` as JSON text ending in a newline. Objects and arrays nested less than `expand_depth`
/// deep (the document itself is depth 0) have one member per line, indented by two spaces per
/// level; deeper ones, and those holding only numbers, strings, booleans and nulls, are written
/// on one line by nlohmann's dump(). Doubles are written with the shortest digits that read back
/// to the same value (nlohmann's Grisu2: all but about 1 in 1,100 doubles; those get up to 17
/// digits), NaN and infinities as null; bytes that are not UTF-8 as U+FFFD.
std::string DumpJson(const nlohmann::ordered_json& value, int expand_depth);

/// Appends `value` to `out` as a JSON number: the shortest digits that read back to the same double
/// (std::to_chars), with ".0" added to an integral value as nlohmann writes it; NaN and
/// infinities as null, as DumpJson writes them.
void AppendJsonNumber(std::string* out, double value);
/// Appends an integer.
void AppendJsonNumber(std::string* out, long long value);
/// Appends [x, y, z] in compact form.
void AppendJsonVector3(std::string* out, const Eigen::Vector3d& v);

/// Writes a JSON object to a stream member by member in DumpJson's layout, for documents too big
/// to build whole: a plan's 20,000 grasps are 70 MB of nlohmann values, and building, writing
/// and freeing them one grasp at a time needs no more memory than one grasp and is faster (fresh
/// memory is slow to touch on a small VM). The elements of an array member are given one by one
/// (BeginArray, Element..., EndArray); that array has one element per line (DumpJson would write
/// an array of scalars on one line). Finish() closes the object.
class JsonObjectWriter {
 public:
  /// `expand_depth` as for DumpJson; the object itself is always broken over lines.
  JsonObjectWriter(std::ostream& out, int expand_depth);
  void Member(const std::string& key, const nlohmann::ordered_json& value);
  void BeginArray(const std::string& key);
  void Element(const nlohmann::ordered_json& value);
  /// An element already written as JSON text (for the hot loops that format their own, with
  /// AppendJsonNumber); its lines after the first must already carry their indentation.
  void RawElement(const std::string& text);
  void EndArray();
  void Finish();

 private:
  void Key(const std::string& key);

  std::ostream& out_;
  int expand_depth_;
  size_t members_ = 0;
  size_t elements_ = 0;
};

}  // namespace fcgrasp::cli
