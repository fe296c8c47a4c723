// io/json/json_reader.h: the strict JSON reader: values, escapes and UTF-8,
// line numbers in errors, every grammar violation refused, the depth limit,
// and the helpers' messages.
#include <catch2/catch.hpp>

#include "io/json/json_reader.h"
#include "io/json/json_writer.h"
#include "io/common/parse_error.h"

using vsdm::JsonValue;
using vsdm::ParseError;

namespace {

ParseError error_of(const std::string& text, const vsdm::JsonLimits& limits = {}) {
  try {
    vsdm::parse_json(text, "bad.json", limits);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("no ParseError for: " << text);
  return ParseError("", 0, "");
}

}  // namespace

TEST_CASE("JSON: a target description", "[json_reader]") {
  const JsonValue v = vsdm::parse_json(
      "{\n  \"type\": \"ellipsoid\",\n  \"center\": [1, -2.5e0, 3],\n  \"axes\": [3, 1, 0.6],\n"
      "  \"rotation\": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],\n  \"flag\": true, \"none\": null, \"off\": false\n}\n",
      "t.json");
  REQUIRE(v.is_object());
  CHECK(v.members().size() == 7);
  CHECK(v.line() == 1);
  CHECK(vsdm::json_string(vsdm::json_member(v, "type", "t.json"), "type", "t.json") == "ellipsoid");
  const std::vector<double> c = vsdm::json_numbers(vsdm::json_member(v, "center", "t.json"), 3, "center", "t.json");
  CHECK(c == std::vector<double>{1, -2.5, 3});
  CHECK(v.find("center")->line() == 3);
  CHECK(v.find("rotation")->items()[2].items()[2].number() == 1.0);
  CHECK(v.find("flag")->boolean());
  CHECK_FALSE(v.find("off")->boolean());
  CHECK(v.find("none")->is_null());
  CHECK(v.find("missing") == nullptr);
  CHECK_THROWS_AS(v.find("type")->number(), std::logic_error);
}

TEST_CASE("JSON: numbers, strings, escapes, UTF-8", "[json_reader]") {
  CHECK(vsdm::parse_json("0.1", "n").number() == 0.1);
  CHECK(vsdm::parse_json("-0", "n").number() == 0.0);
  CHECK(vsdm::parse_json("1e-400", "n").number() == 0.0);  // underflow rounds to zero
  CHECK(vsdm::parse_json("4.9406564584124654e-324", "n").number() == 5e-324);
  CHECK(vsdm::parse_json("  \t\r\n 12 \n", "n").number() == 12.0);
  CHECK(vsdm::parse_json("\"a\\\"b\\\\c\\/d\\b\\f\\n\\r\\t\"", "s").string() == "a\"b\\c/d\b\f\n\r\t");
  CHECK(vsdm::parse_json("\"\\u00e9\\u20ac\\ud83d\\ude00\"", "s").string() == "\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80");
  CHECK(vsdm::parse_json("\"caf\xc3\xa9\"", "s").string() == "caf\xc3\xa9");
  CHECK(vsdm::parse_json("[]", "a").items().empty());
  CHECK(vsdm::parse_json("{}", "o").members().empty());
  // Whatever the project's JSON writer writes, the reader reads.
  vsdm::JsonWriter w;
  w.begin_object().key("x\n\"y").value(0.30000000000000004).key("s").value("\x01\xff").end_object();
  const JsonValue back = vsdm::parse_json(w.str(), "w");
  CHECK(back.find("x\n\"y")->number() == 0.30000000000000004);
  // The writer escapes the control byte and the invalid UTF-8 byte as \u00XX.
  CHECK(back.find("s")->string() == "\x01\xc3\xbf");
}

TEST_CASE("JSON: every violation is an error at its line", "[json_reader]") {
  struct Case {
    std::string text;
    std::size_t line;
    std::string contains;
  };
  const std::vector<Case> cases = {
      {"", 1, "expected a JSON value, found end of file"},
      {"\n\n", 3, "expected a JSON value, found end of file"},
      {"{\"a\": 1,}", 1, "expected a member name (a string), found '}'"},
      {"[1, 2,]", 1, "expected a JSON value, found ']'"},
      {"[1 2]", 1, "expected ',' or ']', found '2]'"},
      {"{\"a\" 1}", 1, "expected ':' after a member name, found '1}'"},
      {"{\"a\": 1, \"a\": 2}", 1, "expected unique member names, found \"a\" twice"},
      {"{\n\"a\": 1\n\n", 4, "expected ',' or '}', found end of file"},
      {"// comment\n1", 1, "expected a JSON value, found '//'"},
      {"01", 1, "expected a number without leading zeros"},
      {"1.", 1, "expected digits after the decimal point"},
      {".5", 1, "expected a JSON value, found '.5'"},
      {"1e", 1, "expected digits in the exponent"},
      {"+1", 1, "expected a JSON value, found '+1'"},
      {"1e999", 1, "expected a number within binary64 range, found '1e999'"},
      {"-1e400", 1, "within binary64 range"},
      {"NaN", 1, "expected a JSON value, found 'NaN'"},
      {"Infinity", 1, "expected a JSON value"},
      {"tru", 1, "expected a JSON value, found 'tru'"},
      {"trueish", 1, "expected a JSON value"},
      {"nulll", 1, "expected a JSON value"},
      {"\"abc", 1, "expected '\"' closing the string, found end of file"},
      {"\"a\nb\"", 1, "control characters must be escaped"},
      {"\"\\x\"", 1, "expected an escape"},
      {"\"\\u12g4\"", 1, "expected four hex digits after \\u"},
      {"\"\\ud800\"", 1, "expected a low surrogate"},
      {"\"\\udc00\"", 1, "a lone low surrogate"},
      {"\"\xff\"", 1, "expected valid UTF-8 in a string"},
      {"\"\xc0\xaf\"", 1, "expected valid UTF-8"},   // overlong
      {"\"\xed\xa0\x80\"", 1, "expected valid UTF-8"},  // a surrogate in UTF-8
      {"1 2", 1, "expected end of file after the JSON value, found '2'"},
      {"{} x", 1, "expected end of file after the JSON value"},
      {"{\"a\":\n\n[1,\n2,\nx]}", 5, "expected a JSON value, found 'x]}'"},
  };
  for (const Case& c : cases) {
    const ParseError e = error_of(c.text);
    INFO(c.text << "\n-> " << e.what());
    CHECK(e.file() == "bad.json");
    CHECK(e.line() == c.line);
    CHECK(e.message().find(c.contains) != std::string::npos);
  }
}

TEST_CASE("JSON: depth and size limits", "[json_reader]") {
  std::string deep(100000, '[');
  const ParseError e = error_of(deep);
  CHECK(e.message().find("expected nesting at most 64 deep") != std::string::npos);
  std::string ok(64, '[');
  ok += std::string(64, ']');
  CHECK(vsdm::parse_json(ok, "ok").is_array());
  vsdm::JsonLimits small;
  small.max_bytes = 10;
  CHECK(error_of("[1, 2, 3, 4, 5]", small).message().find("at most 10 bytes, found 15 bytes") != std::string::npos);
  // Many members: linear, not quadratic, in the duplicate check.
  std::string wide = "{";
  for (int i = 0; i < 50000; ++i) wide += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
  wide += "}";
  CHECK(vsdm::parse_json(wide, "wide").members().size() == 50000);
}

TEST_CASE("JSON helpers name the member and its line", "[json_reader]") {
  const JsonValue v = vsdm::parse_json("{\"type\": \"sphere\",\n \"radius\": \"one\",\n \"center\": [0, 0]}", "t.json");
  try {
    vsdm::json_number(*v.find("radius"), "\"radius\"", "t.json");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(std::string(e.what()) == "t.json:2: expected a number for \"radius\", found a string");
  }
  try {
    vsdm::json_numbers(*v.find("center"), 3, "\"center\"", "t.json");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(std::string(e.what()) == "t.json:3: expected an array of 3 numbers for \"center\", found an array of 2 values");
  }
  try {
    vsdm::json_member(v, "axes", "t.json");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(std::string(e.what()) == "t.json:1: expected a member \"axes\" in the object, found none");
  }
  try {
    vsdm::json_only_members(v, {"type", "center"}, "t.json");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(std::string(e.what()) == "t.json:2: expected one of the members \"type\", \"center\", found \"radius\"");
  }
}
