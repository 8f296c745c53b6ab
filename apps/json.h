#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fcgrasp::apps {

/// A parsed JSON value (RFC 8259). Small and strict: enough to read fcgrasp's own files back.
class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  JsonValue() = default;
  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }
  bool is_number() const { return type_ == Type::kNumber; }

  /// Accessors throw std::runtime_error naming the expected and the actual type.
  bool AsBool() const;
  double AsNumber() const;
  const std::string& AsString() const;
  const std::vector<JsonValue>& AsArray() const;
  const std::map<std::string, JsonValue>& AsObject() const;
  /// Member `key` of an object; throws std::runtime_error naming a missing key.
  const JsonValue& At(const std::string& key) const;
  /// True when this is an object with member `key`.
  bool Has(const std::string& key) const;

  /// Parses a whole document; throws std::runtime_error "line L, column C: problem".
  static JsonValue Parse(const std::string& text);

 private:
  friend class JsonParser;
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<JsonValue> array_;
  std::map<std::string, JsonValue> object_;
};

/// Shortest text that reads back as exactly `value`; "null" for NaN and infinities, which JSON
/// cannot represent.
std::string JsonNumber(double value);

/// `text` as a JSON string literal, quotes and escapes included.
std::string JsonString(const std::string& text);

}  // namespace fcgrasp::apps
