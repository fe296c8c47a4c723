// Tests for io/json/json_writer.h: exact output of small documents (pretty and
// compact), string escaping, numbers at their limits, and every misuse that
// must throw std::logic_error.

#include "io/json/json_writer.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

using vsdm::json_quote;
using vsdm::JsonWriter;

namespace {

// One document used in both layouts.
void write_sample(JsonWriter& w) {
  w.begin_object();
  w.key("name").value("cube");
  w.key("tets").value(std::int64_t{6000});
  w.key("ok").value(true);
  w.key("ids").begin_array().value(3).value(-1).end_array();
  w.key("empty_obj").begin_object().end_object();
  w.key("empty_arr").begin_array().end_array();
  w.key("nested").begin_object().key("x").value(0.5).key("n").null().end_object();
  w.end_object();
}

std::string one_double(double d) {
  JsonWriter w(0);
  w.value(d);
  return w.str();
}

}  // namespace

TEST_CASE("json: pretty output with indent 2", "[json]") {
  JsonWriter w(2);
  write_sample(w);
  CHECK(w.str() ==
        "{\n"
        "  \"name\": \"cube\",\n"
        "  \"tets\": 6000,\n"
        "  \"ok\": true,\n"
        "  \"ids\": [\n"
        "    3,\n"
        "    -1\n"
        "  ],\n"
        "  \"empty_obj\": {},\n"
        "  \"empty_arr\": [],\n"
        "  \"nested\": {\n"
        "    \"x\": 0.5,\n"
        "    \"n\": null\n"
        "  }\n"
        "}");
}

TEST_CASE("json: indent 4 and the default indent", "[json]") {
  JsonWriter w4(4);
  w4.begin_array().value(false).begin_object().key("a").value(1).end_object().end_array();
  CHECK(w4.str() == "[\n    false,\n    {\n        \"a\": 1\n    }\n]");

  JsonWriter wd;
  wd.begin_object().key("a").begin_array().value(1).end_array().end_object();
  CHECK(wd.str() == "{\n  \"a\": [\n    1\n  ]\n}");
}

TEST_CASE("json: compact output with indent 0", "[json]") {
  JsonWriter w(0);
  write_sample(w);
  CHECK(w.str() ==
        "{\"name\":\"cube\",\"tets\":6000,\"ok\":true,\"ids\":[3,-1],\"empty_obj\":{},"
        "\"empty_arr\":[],\"nested\":{\"x\":0.5,\"n\":null}}");
}

TEST_CASE("json: empty containers and scalars at the top level", "[json]") {
  {
    JsonWriter w;
    w.begin_object().end_object();
    CHECK(w.str() == "{}");
  }
  {
    JsonWriter w;
    w.begin_array().end_array();
    CHECK(w.str() == "[]");
  }
  {
    JsonWriter w;
    w.begin_array().begin_array().end_array().begin_object().end_object().end_array();
    CHECK(w.str() == "[\n  [],\n  {}\n]");
  }
  {
    JsonWriter w;
    w.value("top");
    CHECK(w.str() == "\"top\"");
  }
  {
    JsonWriter w;
    w.null();
    CHECK(w.str() == "null");
  }
}

TEST_CASE("json: string escaping", "[json]") {
  CHECK(json_quote("") == "\"\"");
  CHECK(json_quote("plain") == "\"plain\"");
  CHECK(json_quote("a\"b") == "\"a\\\"b\"");
  CHECK(json_quote("a\\b") == "\"a\\\\b\"");
  CHECK(json_quote("a\nb") == "\"a\\nb\"");
  CHECK(json_quote("\t\r\b\f") == "\"\\t\\r\\b\\f\"");
  CHECK(json_quote(std::string_view("\x00\x01\x1f", 3)) == "\"\\u0000\\u0001\\u001f\"");
  CHECK(json_quote("\x7f") == "\"\\u007f\"");
  // '/' needs no escape.
  CHECK(json_quote("a/b") == "\"a/b\"");

  SECTION("valid multi-byte UTF-8 passes through") {
    CHECK(json_quote("\xc3\xa9") == "\"\xc3\xa9\"");                  // U+00E9
    CHECK(json_quote("\xe2\x82\xac") == "\"\xe2\x82\xac\"");          // U+20AC
    CHECK(json_quote("\xf0\x9f\x98\x80") == "\"\xf0\x9f\x98\x80\"");  // U+1F600
    CHECK(json_quote("\xef\xbf\xbf") == "\"\xef\xbf\xbf\"");          // U+FFFF
    CHECK(json_quote("\xf4\x8f\xbf\xbf") == "\"\xf4\x8f\xbf\xbf\"");  // U+10FFFF
  }
  SECTION("invalid UTF-8 bytes become \\u00XX") {
    CHECK(json_quote("\xff") == "\"\\u00ff\"");
    CHECK(json_quote("\x80") == "\"\\u0080\"");        // lone continuation byte
    CHECK(json_quote("a\xc3") == "\"a\\u00c3\"");      // truncated at the end
    CHECK(json_quote("\xc3x") == "\"\\u00c3x\"");      // lead byte without continuation
    CHECK(json_quote("\xc0\xaf") == "\"\\u00c0\\u00af\"");  // overlong '/'
    CHECK(json_quote("\xe0\x80\xaf") == "\"\\u00e0\\u0080\\u00af\"");  // overlong 3-byte
    CHECK(json_quote("\xed\xa0\x80") == "\"\\u00ed\\u00a0\\u0080\"");  // surrogate U+D800
    CHECK(json_quote("\xf4\x90\x80\x80") == "\"\\u00f4\\u0090\\u0080\\u0080\"");  // > U+10FFFF
    CHECK(json_quote("\xf5\x80") == "\"\\u00f5\\u0080\"");
    // A broken sequence followed by a valid one: only the broken bytes change.
    CHECK(json_quote("\xe2\x82\xc3\xa9") == "\"\\u00e2\\u0082\xc3\xa9\"");
  }
  SECTION("keys are escaped too") {
    JsonWriter w(0);
    w.begin_object().key("a\"\n\xff").value(1).end_object();
    CHECK(w.str() == "{\"a\\\"\\n\\u00ff\":1}");
  }
}

TEST_CASE("json: doubles are the shortest round trip, non-finite is null", "[json]") {
  CHECK(one_double(0.1) == "0.1");
  CHECK(one_double(1.0 / 3.0) == "0.3333333333333333");
  CHECK(one_double(-0.0) == "-0");
  CHECK(one_double(2.5) == "2.5");
  CHECK(one_double(5e-324) == "5e-324");
  CHECK(one_double(std::numeric_limits<double>::max()) == "1.7976931348623157e+308");
  CHECK(one_double(std::nextafter(1.0, 2.0)) == "1.0000000000000002");
  CHECK(one_double(std::numeric_limits<double>::quiet_NaN()) == "null");
  CHECK(one_double(std::numeric_limits<double>::infinity()) == "null");
  CHECK(one_double(-std::numeric_limits<double>::infinity()) == "null");

  // Every written value reads back to the same bits.
  for (const double d : {0.1, 1e-300, 123456.789, -7.0e15 + 0.5, 6.02214076e23}) {
    const std::string s = one_double(d);
    CHECK(std::stod(s) == d);
  }
}

TEST_CASE("json: integers at their limits", "[json]") {
  JsonWriter w(0);
  w.begin_array()
      .value(std::numeric_limits<std::int64_t>::min())
      .value(std::numeric_limits<std::int64_t>::max())
      .value(std::numeric_limits<std::uint64_t>::max())
      .value(std::uint64_t{0})
      .value(-1)
      .end_array();
  CHECK(w.str() == "[-9223372036854775808,9223372036854775807,18446744073709551615,0,-1]");
}

TEST_CASE("json: misuse throws std::logic_error", "[json]") {
  SECTION("value in an object without a key") {
    JsonWriter w;
    w.begin_object();
    CHECK_THROWS_AS(w.value(1), std::logic_error);
    CHECK_THROWS_AS(w.begin_array(), std::logic_error);
    CHECK_THROWS_AS(w.null(), std::logic_error);
  }
  SECTION("two keys in a row") {
    JsonWriter w;
    w.begin_object().key("a");
    CHECK_THROWS_AS(w.key("b"), std::logic_error);
  }
  SECTION("key in an array or at the top level") {
    JsonWriter w;
    CHECK_THROWS_AS(w.key("top"), std::logic_error);
    w.begin_array();
    CHECK_THROWS_AS(w.key("a"), std::logic_error);
  }
  SECTION("mismatched ends") {
    JsonWriter w;
    w.begin_object();
    CHECK_THROWS_AS(w.end_array(), std::logic_error);
    w.key("a").begin_array();
    CHECK_THROWS_AS(w.end_object(), std::logic_error);
    w.end_array();
    w.key("dangling");
    CHECK_THROWS_AS(w.end_object(), std::logic_error);
  }
  SECTION("end with nothing open") {
    JsonWriter w;
    CHECK_THROWS_AS(w.end_object(), std::logic_error);
    CHECK_THROWS_AS(w.end_array(), std::logic_error);
  }
  SECTION("str() on an empty or unbalanced document") {
    JsonWriter w;
    CHECK_THROWS_AS(w.str(), std::logic_error);
    w.begin_object().key("a").begin_array();
    CHECK_THROWS_AS(w.str(), std::logic_error);
    w.end_array();
    CHECK_THROWS_AS(w.str(), std::logic_error);
    w.end_object();
    CHECK(w.str() == "{\n  \"a\": []\n}");
  }
  SECTION("two top-level values") {
    JsonWriter w;
    w.value(1);
    CHECK_THROWS_AS(w.value(2), std::logic_error);
    CHECK_THROWS_AS(w.begin_object(), std::logic_error);
    CHECK_THROWS_AS(w.end_object(), std::logic_error);
    CHECK(w.str() == "1");

    JsonWriter v;
    v.begin_array().end_array();
    CHECK_THROWS_AS(v.begin_array(), std::logic_error);
  }
  SECTION("negative indent") {
    CHECK_THROWS_AS(JsonWriter(-1), std::logic_error);
  }
}
