#include "io/json/json_writer.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "io/common/double_format.h"

namespace vsdm {

namespace {

void append_hex_escape(std::string& out, unsigned byte) {
  static constexpr char kHex[] = "0123456789abcdef";
  out += "\\u00";
  out.push_back(kHex[(byte >> 4) & 0xf]);
  out.push_back(kHex[byte & 0xf]);
}

/// Length of the well-formed UTF-8 sequence starting at s[i] (RFC 3629:
/// no overlong forms, no surrogates, nothing above U+10FFFF), 0 if the
/// bytes there are not one.
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned b0 = byte(i);
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xbf;  // allowed range of the second byte
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    n = 2;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    n = 3;
    if (b0 == 0xe0) lo = 0xa0;  // overlong below U+0800
    if (b0 == 0xed) hi = 0x9f;  // surrogates U+D800..U+DFFF
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    n = 4;
    if (b0 == 0xf0) lo = 0x90;  // overlong below U+10000
    if (b0 == 0xf4) hi = 0x8f;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) return 0;
  }
  return n;
}

void append_quoted(std::string& out, std::string_view s) {
  out.push_back('"');
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\b': out += "\\b"; break;
        case '\f': out += "\\f"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
          if (c < 0x20 || c == 0x7f) {
            append_hex_escape(out, c);
          } else {
            out.push_back(static_cast<char>(c));
          }
      }
      ++i;
      continue;
    }
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0) {
      // Not UTF-8: keep the byte visible as the code point of the same value
      // (Latin-1 reading), so the output stays valid JSON.
      append_hex_escape(out, c);
      ++i;
    } else {
      out.append(s.data() + i, n);
      i += n;
    }
  }
  out.push_back('"');
}

template <typename Int>
void append_integer(std::string& out, Int v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

std::string json_quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  append_quoted(out, s);
  return out;
}

JsonWriter::JsonWriter(int indent) : indent_(indent) {
  if (indent < 0) throw std::logic_error("JsonWriter: negative indent");
}

void JsonWriter::newline() {
  if (indent_ == 0) return;
  out_.push_back('\n');
  out_.append(is_object_.size() * static_cast<std::size_t>(indent_), ' ');
}

// Called before every value (scalar or container). Writes the separator and
// line break for array elements; in an object the key already did that.
void JsonWriter::before_value() {
  if (done_) throw std::logic_error("JsonWriter: a second top-level value");
  if (is_object_.empty()) return;
  if (is_object_.back()) {
    if (!have_key_) throw std::logic_error("JsonWriter: a value in an object needs a key first");
    have_key_ = false;
  } else {
    if (count_.back() > 0) out_.push_back(',');
    newline();
  }
  ++count_.back();
}

JsonWriter& JsonWriter::key(std::string_view k) {
  if (is_object_.empty() || !is_object_.back())
    throw std::logic_error("JsonWriter: key outside an object");
  if (have_key_) throw std::logic_error("JsonWriter: two keys without a value");
  if (count_.back() > 0) out_.push_back(',');
  newline();
  append_quoted(out_, k);
  out_ += indent_ == 0 ? ":" : ": ";
  have_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_.push_back('{');
  is_object_.push_back(true);
  count_.push_back(0);
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_.push_back('[');
  is_object_.push_back(false);
  count_.push_back(0);
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  if (is_object_.empty() || !is_object_.back())
    throw std::logic_error("JsonWriter: end_object without an open object");
  if (have_key_) throw std::logic_error("JsonWriter: end_object after a key without a value");
  const bool empty = count_.back() == 0;
  is_object_.pop_back();
  count_.pop_back();
  if (!empty) newline();
  out_.push_back('}');
  if (is_object_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  if (is_object_.empty() || is_object_.back())
    throw std::logic_error("JsonWriter: end_array without an open array");
  const bool empty = count_.back() == 0;
  is_object_.pop_back();
  count_.pop_back();
  if (!empty) newline();
  out_.push_back(']');
  if (is_object_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  before_value();
  append_quoted(out_, s);
  if (is_object_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(bool b) {
  before_value();
  out_ += b ? "true" : "false";
  if (is_object_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(std::int64_t i) {
  before_value();
  append_integer(out_, i);
  if (is_object_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(std::uint64_t u) {
  before_value();
  append_integer(out_, u);
  if (is_object_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(double d) {
  before_value();
  // JSON has no NaN or infinity; null says "no number" without lying.
  if (std::isfinite(d)) {
    append_double(out_, d);
  } else {
    out_ += "null";
  }
  if (is_object_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  out_ += "null";
  if (is_object_.empty()) done_ = true;
  return *this;
}

const std::string& JsonWriter::str() const {
  if (!done_ || !is_object_.empty())
    throw std::logic_error("JsonWriter: str() before the document is complete");
  return out_;
}

}  // namespace vsdm
