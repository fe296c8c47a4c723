#include "io/json/json_reader.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "io/common/double_format.h"
#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"

namespace vsdm {

bool JsonValue::boolean() const {
  if (kind_ != Kind::Bool) throw std::logic_error("JsonValue: not a boolean");
  return bool_;
}
double JsonValue::number() const {
  if (kind_ != Kind::Number) throw std::logic_error("JsonValue: not a number");
  return number_;
}
const std::string& JsonValue::string() const {
  if (kind_ != Kind::String) throw std::logic_error("JsonValue: not a string");
  return string_;
}
const std::vector<JsonValue>& JsonValue::items() const {
  if (kind_ != Kind::Array) throw std::logic_error("JsonValue: not an array");
  return items_;
}
const std::vector<std::pair<std::string, JsonValue>>& JsonValue::members() const {
  if (kind_ != Kind::Object) throw std::logic_error("JsonValue: not an object");
  return members_;
}
const JsonValue* JsonValue::find(std::string_view key) const {
  for (const auto& m : members())
    if (m.first == key) return &m.second;
  return nullptr;
}

const char* to_string(JsonValue::Kind k) {
  switch (k) {
    case JsonValue::Kind::Null: return "null";
    case JsonValue::Kind::Bool: return "a boolean";
    case JsonValue::Kind::Number: return "a number";
    case JsonValue::Kind::String: return "a string";
    case JsonValue::Kind::Array: return "an array";
    case JsonValue::Kind::Object: return "an object";
  }
  return "?";
}

// A recursive-descent parser over the text, tracking the line. Recursion is
// bounded by limits.max_depth.
class JsonParser {
 public:
  JsonParser(std::string_view text, const std::string& source, const JsonLimits& limits)
      : t_(text), source_(source), limits_(limits) {}

  JsonValue parse_document() {
    if (t_.size() > limits_.max_bytes)
      throw ParseError(source_, 0,
                       "expected a JSON text of at most " + std::to_string(limits_.max_bytes) + " bytes, found " +
                           std::to_string(t_.size()) + " bytes");
    skip_ws();
    if (pos_ >= t_.size()) fail("a JSON value", "end of file");
    JsonValue v = value(0);
    skip_ws();
    if (pos_ < t_.size()) fail("end of file after the JSON value", describe_here());
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& expected, const std::string& found) const {
    throw ParseError(source_, line_, "expected " + expected + ", found " + found);
  }

  std::string describe_here() const {
    if (pos_ >= t_.size()) return "end of file";
    const char c = t_[pos_];
    if (c == '\n') return "end of line";
    // A bounded, printable token of what follows.
    std::size_t end = pos_;
    while (end < t_.size() && end - pos_ < 20 && t_[end] != ' ' && t_[end] != '\n' && t_[end] != '\t' &&
           t_[end] != '\r')
      ++end;
    if (end == pos_) end = pos_ + 1;
    return TextScanner::quote(t_.substr(pos_, end - pos_));
  }

  void skip_ws() {
    while (pos_ < t_.size()) {
      const char c = t_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++pos_;
      } else {
        return;
      }
    }
  }

  JsonValue value(std::size_t depth) {
    JsonValue v;
    v.line_ = line_;
    const char c = t_[pos_];
    if (c == '{') {
      if (depth >= limits_.max_depth) fail("nesting at most " + std::to_string(limits_.max_depth) + " deep", "deeper nesting");
      object(v, depth + 1);
    } else if (c == '[') {
      if (depth >= limits_.max_depth) fail("nesting at most " + std::to_string(limits_.max_depth) + " deep", "deeper nesting");
      array(v, depth + 1);
    } else if (c == '"') {
      v.kind_ = JsonValue::Kind::String;
      v.string_ = string();
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v.kind_ = JsonValue::Kind::Number;
      v.number_ = number();
    } else if (literal("true")) {
      v.kind_ = JsonValue::Kind::Bool;
      v.bool_ = true;
    } else if (literal("false")) {
      v.kind_ = JsonValue::Kind::Bool;
    } else if (literal("null")) {
      v.kind_ = JsonValue::Kind::Null;
    } else {
      fail("a JSON value", describe_here());
    }
    return v;
  }

  bool literal(std::string_view word) {
    if (t_.substr(pos_, word.size()) != word) return false;
    // "trueish" is not "true".
    const std::size_t end = pos_ + word.size();
    if (end < t_.size() && ((t_[end] >= 'a' && t_[end] <= 'z') || (t_[end] >= '0' && t_[end] <= '9'))) return false;
    pos_ = end;
    return true;
  }

  void object(JsonValue& v, std::size_t depth) {
    v.kind_ = JsonValue::Kind::Object;
    std::unordered_set<std::string> seen;
    ++pos_;  // '{'
    skip_ws();
    if (pos_ < t_.size() && t_[pos_] == '}') {
      ++pos_;
      return;
    }
    while (true) {
      skip_ws();
      if (pos_ >= t_.size() || t_[pos_] != '"') fail("a member name (a string)", describe_here());
      const std::size_t key_line = line_;
      std::string key = string();
      if (!seen.insert(key).second) throw ParseError(source_, key_line, "expected unique member names, found \"" + key + "\" twice");
      skip_ws();
      if (pos_ >= t_.size() || t_[pos_] != ':') fail("':' after a member name", describe_here());
      ++pos_;
      skip_ws();
      if (pos_ >= t_.size()) fail("a JSON value", "end of file");
      JsonValue member = value(depth);
      v.members_.emplace_back(std::move(key), std::move(member));
      skip_ws();
      if (pos_ >= t_.size()) fail("',' or '}'", "end of file");
      if (t_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (t_[pos_] == '}') {
        ++pos_;
        return;
      }
      fail("',' or '}'", describe_here());
    }
  }

  void array(JsonValue& v, std::size_t depth) {
    v.kind_ = JsonValue::Kind::Array;
    ++pos_;  // '['
    skip_ws();
    if (pos_ < t_.size() && t_[pos_] == ']') {
      ++pos_;
      return;
    }
    while (true) {
      skip_ws();
      if (pos_ >= t_.size()) fail("a JSON value", "end of file");
      v.items_.push_back(value(depth));
      skip_ws();
      if (pos_ >= t_.size()) fail("',' or ']'", "end of file");
      if (t_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (t_[pos_] == ']') {
        ++pos_;
        return;
      }
      fail("',' or ']'", describe_here());
    }
  }

  double number() {
    // The JSON grammar: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
    const std::size_t start = pos_;
    auto digits = [&] {
      const std::size_t d = pos_;
      while (pos_ < t_.size() && t_[pos_] >= '0' && t_[pos_] <= '9') ++pos_;
      return pos_ - d;
    };
    if (t_[pos_] == '-') ++pos_;
    if (pos_ < t_.size() && t_[pos_] == '0') {
      ++pos_;
      if (pos_ < t_.size() && t_[pos_] >= '0' && t_[pos_] <= '9') {
        pos_ = start;
        fail("a number without leading zeros", describe_here());
      }
    } else if (digits() == 0) {
      pos_ = start;
      fail("a number", describe_here());
    }
    if (pos_ < t_.size() && t_[pos_] == '.') {
      ++pos_;
      if (digits() == 0) {
        pos_ = start;
        fail("digits after the decimal point", describe_here());
      }
    }
    if (pos_ < t_.size() && (t_[pos_] == 'e' || t_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < t_.size() && (t_[pos_] == '+' || t_[pos_] == '-')) ++pos_;
      if (digits() == 0) {
        pos_ = start;
        fail("digits in the exponent", describe_here());
      }
    }
    const std::string_view tok = t_.substr(start, pos_ - start);
    // The grammar matched, so a failure here is a magnitude beyond binary64.
    const std::optional<double> x = parse_double(tok);
    if (!x || !std::isfinite(*x)) {
      pos_ = start;
      fail("a number within binary64 range", TextScanner::quote(tok));
    }
    return *x;
  }

  unsigned hex4() {
    if (t_.size() - pos_ < 4) fail("four hex digits after \\u", describe_here());
    unsigned u = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = t_[pos_ + i];
      u <<= 4;
      if (c >= '0' && c <= '9') u |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f') u |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') u |= static_cast<unsigned>(c - 'A' + 10);
      else fail("four hex digits after \\u", describe_here());
    }
    pos_ += 4;
    return u;
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xc0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xe0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    } else {
      out += static_cast<char>(0xf0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    }
  }

  // Length of the valid UTF-8 sequence at pos_ (0 when invalid): no
  // overlong forms, no surrogates, nothing above U+10FFFF.
  std::size_t utf8_length() const {
    const auto b = [&](std::size_t i) { return static_cast<unsigned char>(t_[pos_ + i]); };
    const std::size_t left = t_.size() - pos_;
    const unsigned c = b(0);
    auto cont = [&](std::size_t i) { return i < left && (b(i) & 0xc0) == 0x80; };
    if (c >= 0xc2 && c <= 0xdf) return cont(1) ? 2 : 0;
    if (c >= 0xe0 && c <= 0xef) {
      if (!cont(1) || !cont(2)) return 0;
      if (c == 0xe0 && b(1) < 0xa0) return 0;  // overlong
      if (c == 0xed && b(1) >= 0xa0) return 0;  // surrogate
      return 3;
    }
    if (c >= 0xf0 && c <= 0xf4) {
      if (!cont(1) || !cont(2) || !cont(3)) return 0;
      if (c == 0xf0 && b(1) < 0x90) return 0;   // overlong
      if (c == 0xf4 && b(1) >= 0x90) return 0;  // above U+10FFFF
      return 4;
    }
    return 0;
  }

  std::string string() {
    ++pos_;  // '"'
    std::string out;
    while (true) {
      if (pos_ >= t_.size()) fail("'\"' closing the string", "end of file");
      const unsigned char c = static_cast<unsigned char>(t_[pos_]);
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c < 0x20) fail("a string character (control characters must be escaped)", c == '\n' ? "end of line" : describe_here());
      if (c == '\\') {
        ++pos_;
        if (pos_ >= t_.size()) fail("an escape sequence", "end of file");
        const char e = t_[pos_++];
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'u': {
            unsigned cp = hex4();
            if (cp >= 0xd800 && cp <= 0xdbff) {
              if (t_.substr(pos_, 2) != "\\u") fail("a low surrogate \\uDC00-\\uDFFF after a high surrogate", describe_here());
              pos_ += 2;
              const unsigned lo = hex4();
              if (lo < 0xdc00 || lo > 0xdfff) fail("a low surrogate \\uDC00-\\uDFFF after a high surrogate", "another escape");
              cp = 0x10000 + ((cp - 0xd800) << 10) + (lo - 0xdc00);
            } else if (cp >= 0xdc00 && cp <= 0xdfff) {
              fail("a \\u escape that is not a lone low surrogate", "a lone low surrogate");
            }
            append_utf8(out, cp);
            break;
          }
          default:
            --pos_;
            fail("an escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)", describe_here());
        }
        continue;
      }
      if (c < 0x80) {
        out += static_cast<char>(c);
        ++pos_;
        continue;
      }
      const std::size_t n = utf8_length();
      if (n == 0) fail("valid UTF-8 in a string", describe_here());
      out.append(t_.substr(pos_, n));
      pos_ += n;
    }
  }

  std::string_view t_;
  const std::string& source_;
  JsonLimits limits_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

JsonValue parse_json(std::string_view text, const std::string& source_name, const JsonLimits& limits) {
  return JsonParser(text, source_name, limits).parse_document();
}

const JsonValue& json_member(const JsonValue& object, std::string_view key, const std::string& source_name) {
  if (!object.is_object())
    throw ParseError(source_name, object.line(), std::string("expected an object, found ") + to_string(object.kind()));
  const JsonValue* v = object.find(key);
  if (!v)
    throw ParseError(source_name, object.line(),
                     "expected a member \"" + std::string(key) + "\" in the object, found none");
  return *v;
}

double json_number(const JsonValue& v, std::string_view what, const std::string& source_name) {
  if (!v.is_number())
    throw ParseError(source_name, v.line(),
                     "expected a number for " + std::string(what) + ", found " + to_string(v.kind()));
  return v.number();
}

const std::string& json_string(const JsonValue& v, std::string_view what, const std::string& source_name) {
  if (!v.is_string())
    throw ParseError(source_name, v.line(),
                     "expected a string for " + std::string(what) + ", found " + to_string(v.kind()));
  return v.string();
}

std::vector<double> json_numbers(const JsonValue& v, std::size_t n, std::string_view what,
                                 const std::string& source_name) {
  if (!v.is_array() || v.items().size() != n)
    throw ParseError(source_name, v.line(),
                     "expected an array of " + std::to_string(n) + " numbers for " + std::string(what) + ", found " +
                         (v.is_array() ? "an array of " + std::to_string(v.items().size()) + " values"
                                       : std::string(to_string(v.kind()))));
  std::vector<double> out;
  out.reserve(n);
  for (const JsonValue& x : v.items()) out.push_back(json_number(x, what, source_name));
  return out;
}

void json_only_members(const JsonValue& object, const std::vector<std::string>& allowed,
                       const std::string& source_name) {
  for (const auto& m : object.members()) {
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || a == m.first;
    if (!ok) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
      throw ParseError(source_name, m.second.line(), "expected one of the members " + list + ", found \"" + m.first + "\"");
    }
  }
}

}  // namespace vsdm
