// libFuzzer harness for the strict JSON reader (io/json/json_reader.h). Bad input
// must end in a ParseError; an accepted document, written again with the
// project's JsonWriter, must parse to the same value (numbers bit for bit,
// strings byte for byte, members in order). Deep nesting must be refused,
// not recursed into (the sanitizer would report the stack overflow).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "io/json/json_reader.h"
#include "io/json/json_writer.h"
#include "io/common/parse_error.h"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "\nvsdm json fuzz check failed: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
  __builtin_trap();
}

void write(vsdm::JsonWriter& w, const vsdm::JsonValue& v) {
  switch (v.kind()) {
    case vsdm::JsonValue::Kind::Null: w.null(); break;
    case vsdm::JsonValue::Kind::Bool: w.value(v.boolean()); break;
    case vsdm::JsonValue::Kind::Number: w.value(v.number()); break;
    case vsdm::JsonValue::Kind::String: w.value(std::string_view(v.string())); break;
    case vsdm::JsonValue::Kind::Array:
      w.begin_array();
      for (const vsdm::JsonValue& x : v.items()) write(w, x);
      w.end_array();
      break;
    case vsdm::JsonValue::Kind::Object:
      w.begin_object();
      for (const auto& m : v.members()) {
        w.key(m.first);
        write(w, m.second);
      }
      w.end_object();
      break;
  }
}

void check_same(const vsdm::JsonValue& a, const vsdm::JsonValue& b) {
  if (a.kind() != b.kind()) fail("round trip changed a value's kind");
  switch (a.kind()) {
    case vsdm::JsonValue::Kind::Null: break;
    case vsdm::JsonValue::Kind::Bool:
      if (a.boolean() != b.boolean()) fail("round trip changed a boolean");
      break;
    case vsdm::JsonValue::Kind::Number: {
      const double x = a.number(), y = b.number();
      if (std::memcmp(&x, &y, sizeof x) != 0) fail("round trip changed a number's bits");
      break;
    }
    case vsdm::JsonValue::Kind::String:
      if (a.string() != b.string()) fail("round trip changed a string");
      break;
    case vsdm::JsonValue::Kind::Array:
      if (a.items().size() != b.items().size()) fail("round trip changed an array's size");
      for (std::size_t i = 0; i < a.items().size(); ++i) check_same(a.items()[i], b.items()[i]);
      break;
    case vsdm::JsonValue::Kind::Object:
      if (a.members().size() != b.members().size()) fail("round trip changed an object's size");
      for (std::size_t i = 0; i < a.members().size(); ++i) {
        if (a.members()[i].first != b.members()[i].first) fail("round trip changed a member name");
        check_same(a.members()[i].second, b.members()[i].second);
      }
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  vsdm::JsonValue v;
  try {
    v = vsdm::parse_json(text, "fuzz.json");
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  vsdm::JsonWriter w(0);
  write(w, v);
  vsdm::JsonValue back;
  try {
    back = vsdm::parse_json(w.str(), "back.json");
  } catch (const vsdm::ParseError& e) {
    fail("JsonWriter output does not parse", e.what());
  }
  check_same(v, back);
  return 0;
}
