// libFuzzer harness for the VTK XML reader (io/mesh/vtu_reader.h): XML by
// expat, then ASCII, base64, appended raw and base64 data, zlib blocks, both
// header types and byte orders. Bad input must end in a ParseError; anything
// else that escapes is a bug. An accepted mesh must be well formed and
// survive write_vtu_string (binary and ASCII) + read_vtu unchanged.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/mesh_checks.h"
#include "io/mesh/vtu_reader.h"
#include "io/mesh/vtu_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  vsdm::TetMesh mesh;
  vsdm::ReadInfo info;
  try {
    mesh = vsdm::read_vtu(bytes, "fuzz.vtu", &info);
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  vsdm::fuzz::check_well_formed(mesh);
  for (const bool binary : {true, false}) {
    const std::string written = vsdm::write_vtu_string(mesh, {}, binary);
    const vsdm::TetMesh back = vsdm::fuzz::read_back([&] { return vsdm::read_vtu(written, "round-trip.vtu"); });
    vsdm::fuzz::check_same_mesh(mesh, back);
  }
  return 0;
}
