// libFuzzer harness for the MEDIT reader (io/mesh/medit_reader.h). Bad input must
// end in a ParseError; anything else that escapes (another exception, a
// sanitizer report, a trap below) is a bug. An accepted mesh must be well
// formed and survive write_medit_string + read_medit unchanged.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/mesh_checks.h"
#include "io/mesh/medit_reader.h"
#include "io/mesh/medit_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  vsdm::TetMesh mesh;
  vsdm::ReadInfo info;
  try {
    mesh = vsdm::read_medit(text, "fuzz.mesh", &info);
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  vsdm::fuzz::check_well_formed(mesh);
  const std::string written = vsdm::write_medit_string(mesh);
  const vsdm::TetMesh back =
      vsdm::fuzz::read_back([&] { return vsdm::read_medit(written, "round-trip.mesh"); });
  vsdm::fuzz::check_same_mesh(mesh, back);
  return 0;
}
