#pragma once
// A small strict JSON reader (RFC 8259) for the inputs vsdm takes as JSON:
// the target description of `vsdm map-surface` and landmark lists.
//
// Strict: one value and nothing after it but white space; no comments, no
// trailing commas, no duplicate keys in an object, no leading zeros, no NaN
// or infinities (a number must be finite as a binary64: 1e999 is refused),
// strings valid UTF-8 with no raw control characters. Errors are ParseError
// "file:line: expected X, found Y". Nesting deeper than max_depth is an
// error (no recursion blow-up), and every value takes at least one byte of
// the input, so memory stays proportional to the input size.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vsdm {

class JsonValue {
 public:
  enum class Kind { Null, Bool, Number, String, Array, Object };

  Kind kind() const { return kind_; }
  /// The line of the value's first character (1-based), for error messages.
  std::size_t line() const { return line_; }
  bool is_null() const { return kind_ == Kind::Null; }
  bool is_number() const { return kind_ == Kind::Number; }
  bool is_string() const { return kind_ == Kind::String; }
  bool is_array() const { return kind_ == Kind::Array; }
  bool is_object() const { return kind_ == Kind::Object; }

  /// Typed access; std::logic_error when the kind differs (check first, or
  /// use the json_* helpers below, which throw ParseError).
  bool boolean() const;
  double number() const;
  const std::string& string() const;
  const std::vector<JsonValue>& items() const;
  const std::vector<std::pair<std::string, JsonValue>>& members() const;
  /// The member named key, or nullptr (objects only).
  const JsonValue* find(std::string_view key) const;

 private:
  friend class JsonParser;
  Kind kind_ = Kind::Null;
  std::size_t line_ = 0;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<JsonValue> items_;
  std::vector<std::pair<std::string, JsonValue>> members_;
};

const char* to_string(JsonValue::Kind k);

struct JsonLimits {
  std::size_t max_depth = 64;            ///< nested arrays/objects
  std::size_t max_bytes = 64u << 20;     ///< the whole text
};

/// Parses text as one JSON value. ParseError(source_name, line, ...) on bad
/// input.
JsonValue parse_json(std::string_view text, const std::string& source_name, const JsonLimits& limits = {});

/// Helpers for readers of a JSON document: each throws ParseError at the
/// value's line ("expected a number for \"radius\", found a string").
const JsonValue& json_member(const JsonValue& object, std::string_view key, const std::string& source_name);
double json_number(const JsonValue& v, std::string_view what, const std::string& source_name);
const std::string& json_string(const JsonValue& v, std::string_view what, const std::string& source_name);
/// An array of exactly n numbers.
std::vector<double> json_numbers(const JsonValue& v, std::size_t n, std::string_view what,
                                 const std::string& source_name);
/// Refuses members other than the allowed ones (typos must not pass silently).
void json_only_members(const JsonValue& object, const std::vector<std::string>& allowed,
                       const std::string& source_name);

}  // namespace vsdm
