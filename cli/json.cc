#include "cli/json.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace fcgrasp::cli {
namespace {

using Json = nlohmann::ordered_json;

// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 13: syntax error
// while parsing value - unexpected end of input; expected '[', '{', or a literal" as "line 1,
// column 13: unexpected end of input".
std::string ParseProblem(std::string what) {
  if (what.rfind("[json.exception.", 0) == 0) {
    const size_t close = what.find("] ");
    if (close != std::string::npos) what.erase(0, close + 2);
  }
  const std::string at = "parse error at ";
  if (what.rfind(at, 0) == 0) what.erase(0, at.size());
  const size_t syntax = what.find("syntax error ");
  const size_t dash = what.find(" - ", syntax);
  if (syntax != std::string::npos && dash != std::string::npos) {
    what.erase(syntax, dash + 3 - syntax);
  }
  // At the end of the input the document was cut short: what else could have come is no help.
  const std::string end = "unexpected end of input";
  const size_t cut = what.find(end + "; expected ");
  if (cut != std::string::npos) what.erase(cut + end.size());
  return what;
}

void Indent(std::ostream& out, int depth) {
  for (int i = 0; i < depth; ++i) out.write("  ", 2);
}

// nlohmann's compact dump() of `value`.
void Compact(std::ostream& out, const Json& value) {
  out << value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool OnlyScalars(const Json& value) {
  for (const Json& item : value) {
    if (item.is_structured()) return false;
  }
  return true;
}

void Write(std::ostream& out, const Json& value, int depth, int expand_depth) {
  if (!value.is_structured() || value.empty() || depth >= expand_depth || OnlyScalars(value)) {
    Compact(out, value);
    return;
  }
  const bool object = value.is_object();
  out.put(object ? '{' : '[');
  const char* separator = "\n";
  for (auto it = value.begin(); it != value.end(); ++it) {
    out << separator;
    separator = ",\n";
    Indent(out, depth + 1);
    if (object) {
      Compact(out, Json(it.key()));
      out << ": ";
    }
    Write(out, it.value(), depth + 1, expand_depth);
  }
  out.put('\n');
  Indent(out, depth);
  out.put(object ? '}' : ']');
}

}  // namespace

nlohmann::json ParseJson(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(ParseProblem(e.what()));
  }
}

nlohmann::ordered_json Vector3Json(const Eigen::Vector3d& v) {
  return nlohmann::ordered_json::array({v.x(), v.y(), v.z()});
}

std::string DumpJson(const nlohmann::ordered_json& value, int expand_depth) {
  std::ostringstream out;
  Write(out, value, 0, expand_depth);
  out.put('\n');
  return out.str();
}

void AppendJsonNumber(std::string* out, double value) {
  if (!std::isfinite(value)) {
    out->append("null");
    return;
  }
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  out->append(buffer, r.ptr);
  // "1" -> "1.0" and "1e+20" stays: a number without '.' or an exponent reads back as an integer
  // in some readers.
  for (const char* c = buffer; c != r.ptr; ++c) {
    if (*c == '.' || *c == 'e') return;
  }
  out->append(".0");
}

void AppendJsonNumber(std::string* out, long long value) {
  char buffer[24];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  out->append(buffer, r.ptr);
}

void AppendJsonVector3(std::string* out, const Eigen::Vector3d& v) {
  out->push_back('[');
  AppendJsonNumber(out, v.x());
  out->push_back(',');
  AppendJsonNumber(out, v.y());
  out->push_back(',');
  AppendJsonNumber(out, v.z());
  out->push_back(']');
}

JsonObjectWriter::JsonObjectWriter(std::ostream& out, int expand_depth)
    : out_(out), expand_depth_(expand_depth) {
  out_.put('{');
}

void JsonObjectWriter::Key(const std::string& key) {
  out_ << (members_++ ? ",\n" : "\n");
  Indent(out_, 1);
  Compact(out_, Json(key));
  out_ << ": ";
}

void JsonObjectWriter::Member(const std::string& key, const nlohmann::ordered_json& value) {
  Key(key);
  Write(out_, value, 1, expand_depth_);
}

void JsonObjectWriter::BeginArray(const std::string& key) {
  Key(key);
  out_.put('[');
  elements_ = 0;
}

void JsonObjectWriter::Element(const nlohmann::ordered_json& value) {
  out_ << (elements_++ ? ",\n" : "\n");
  Indent(out_, 2);
  Write(out_, value, 2, expand_depth_);
}

void JsonObjectWriter::RawElement(const std::string& text) {
  out_ << (elements_++ ? ",\n" : "\n");
  Indent(out_, 2);
  out_.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void JsonObjectWriter::EndArray() {
  if (elements_) {
    out_.put('\n');
    Indent(out_, 1);
  }
  out_.put(']');
}

void JsonObjectWriter::Finish() { out_ << (members_ ? "\n}\n" : "}\n"); }

}  // namespace fcgrasp::cli
