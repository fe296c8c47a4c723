// libFuzzer harness for the Gmsh reader (io/mesh/gmsh_reader.h), formats 2.x and
// 4.1, ASCII and binary (both byte orders). Bad input must end in a ParseError; anything else that escapes is a
// bug. An accepted mesh must be well formed and survive write_gmsh22_string
// + read_gmsh unchanged (so a 4.1 file also goes through 2.2).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/mesh_checks.h"
#include "io/mesh/gmsh_reader.h"
#include "io/mesh/gmsh_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  vsdm::TetMesh mesh;
  vsdm::ReadInfo info;
  try {
    mesh = vsdm::read_gmsh(text, "fuzz.msh", &info);
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  vsdm::fuzz::check_well_formed(mesh);
  const std::string written = vsdm::write_gmsh22_string(mesh);
  const vsdm::TetMesh back =
      vsdm::fuzz::read_back([&] { return vsdm::read_gmsh(written, "round-trip.msh"); });
  vsdm::fuzz::check_same_mesh(mesh, back);
  return 0;
}
