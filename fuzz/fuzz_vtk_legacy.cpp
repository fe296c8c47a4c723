// libFuzzer harness for the VTK legacy reader (io/mesh/vtk_legacy_reader.h),
// versions 2.0 to 5.1. Bad input must end in a ParseError; anything else that
// escapes is a bug. An accepted mesh must be well formed and survive
// write_vtk_legacy_string (4.2) + read_vtk_legacy unchanged.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/mesh_checks.h"
#include "io/mesh/vtk_legacy_reader.h"
#include "io/mesh/vtk_legacy_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  vsdm::TetMesh mesh;
  vsdm::ReadInfo info;
  try {
    mesh = vsdm::read_vtk_legacy(text, "fuzz.vtk", &info);
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  vsdm::fuzz::check_well_formed(mesh);
  const std::string written = vsdm::write_vtk_legacy_string(mesh);
  const vsdm::TetMesh back =
      vsdm::fuzz::read_back([&] { return vsdm::read_vtk_legacy(written, "round-trip.vtk"); });
  vsdm::fuzz::check_same_mesh(mesh, back);
  return 0;
}
