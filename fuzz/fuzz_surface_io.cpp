// libFuzzer harness for the surface readers (io/surface/surface_io.h): the same
// bytes go to the OFF, OBJ and STL readers. Bad input must end in a
// ParseError; anything else that escapes (another exception, a sanitizer
// report, a trap below) is a bug. An accepted surface must be well formed
// (finite coordinates, indices in range, no triangle naming a vertex twice)
// and survive the matching writer and the reader again bit for bit (STL
// ASCII carries binary64; a binary STL input is float32, which its binary
// writer reproduces exactly).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "io/common/parse_error.h"
#include "io/surface/surface_io.h"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "\nvsdm surface fuzz check failed: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
  __builtin_trap();
}

void check_well_formed(const vsdm::SurfaceMesh& m) {
  if (m.triangles.empty()) fail("reader accepted a surface without triangles");
  for (const vsdm::Point3& p : m.points)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) fail("non-finite coordinate");
  for (const vsdm::Triangle& t : m.triangles) {
    for (const std::int32_t v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= m.points.size()) fail("index out of range");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) fail("a triangle names a vertex twice");
  }
}

void check_same(const vsdm::SurfaceMesh& a, const vsdm::SurfaceMesh& b) {
  if (a.points.size() != b.points.size())
    fail("round trip changed the number of points", std::to_string(a.points.size()) + " -> " + std::to_string(b.points.size()));
  if (!a.points.empty() && std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(vsdm::Point3)) != 0)
    fail("round trip changed coordinate bits");
  if (a.triangles != b.triangles) fail("round trip changed the triangles");
}

template <typename Read>
vsdm::SurfaceMesh read_back(Read&& read) {
  try {
    return read();
  } catch (const vsdm::ParseError& e) {
    fail("writer output does not read back", e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const vsdm::SurfaceMesh m = vsdm::read_off(text, "fuzz.off");
    check_well_formed(m);
    check_same(m, read_back([&] { return vsdm::read_off(vsdm::write_off_string(m), "back.off"); }));
  } catch (const vsdm::ParseError&) {
  }
  try {
    const vsdm::SurfaceMesh m = vsdm::read_obj(text, "fuzz.obj");
    check_well_formed(m);
    check_same(m, read_back([&] { return vsdm::read_obj(vsdm::write_obj_string(m), "back.obj"); }));
  } catch (const vsdm::ParseError&) {
  }
  try {
    vsdm::SurfaceReadInfo info;
    const vsdm::SurfaceMesh m = vsdm::read_stl(text, "fuzz.stl", &info);
    check_well_formed(m);
    // Welded and numbered by first appearance: writing and reading again
    // gives the same surface.
    check_same(m, read_back([&] { return vsdm::read_stl(vsdm::write_stl_ascii_string(m), "back.stl"); }));
    if (info.format == vsdm::SurfaceFormat::StlBinary)
      check_same(m, read_back([&] { return vsdm::read_stl(vsdm::write_stl_binary_string(m), "back.stl"); }));
  } catch (const vsdm::ParseError&) {
  }
  return 0;
}
