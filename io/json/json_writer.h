#pragma once
// A small streaming JSON writer for reports. Doubles are written as the
// shortest round-trip decimal; non-finite doubles become null. Misuse (a
// value where a key is expected, unbalanced nesting, str() on an unfinished
// document) throws std::logic_error.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vsdm {

class JsonWriter {
 public:
  /// indent 0 writes everything on one line.
  explicit JsonWriter(int indent = 2);

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  /// The key of the next member (objects only); escaped as a JSON string.
  JsonWriter& key(std::string_view k);

  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(bool b);
  JsonWriter& value(std::int64_t i);
  JsonWriter& value(std::uint64_t u);
  JsonWriter& value(int i) { return value(static_cast<std::int64_t>(i)); }
  JsonWriter& value(double d);
  JsonWriter& null();

  /// The document; std::logic_error unless exactly one complete value was written.
  const std::string& str() const;

 private:
  void before_value();
  void newline();
  int indent_;
  std::string out_;
  // One entry per open container: true for an object. expecting_key_ and
  // count_ are parallel stacks.
  std::vector<bool> is_object_;
  std::vector<std::size_t> count_;
  bool have_key_ = false;
  bool done_ = false;
};

/// s as a JSON string literal, with quotes ("\"a\\nb\""); control characters
/// and invalid UTF-8 bytes are escaped (\u00XX), so the output is always valid.
std::string json_quote(std::string_view s);

}  // namespace vsdm
