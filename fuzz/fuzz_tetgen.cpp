// libFuzzer harness for the TetGen reader (io/mesh/tetgen_reader.h). The input is
// the .node text and the .ele text joined by the first "\n@@\n" (without it,
// all of it is the .node text and the .ele text is empty). Bad input must end
// in a ParseError; anything else that escapes is a bug. An accepted mesh must
// be well formed and survive write_tetgen_strings + read_tetgen unchanged.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/mesh_checks.h"
#include "io/mesh/tetgen_reader.h"
#include "io/mesh/tetgen_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSeparator = "\n@@\n";
  std::string_view node_text = text;
  std::string_view ele_text;
  if (const auto at = text.find(kSeparator); at != std::string_view::npos) {
    node_text = text.substr(0, at);
    ele_text = text.substr(at + kSeparator.size());
  }
  vsdm::TetMesh mesh;
  vsdm::ReadInfo info;
  try {
    mesh = vsdm::read_tetgen(node_text, "fuzz.node", ele_text, "fuzz.ele", &info);
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  vsdm::fuzz::check_well_formed(mesh);
  std::string node_out, ele_out;
  vsdm::write_tetgen_strings(mesh, node_out, ele_out);
  const vsdm::TetMesh back = vsdm::fuzz::read_back(
      [&] { return vsdm::read_tetgen(node_out, "round-trip.node", ele_out, "round-trip.ele"); });
  vsdm::fuzz::check_same_mesh(mesh, back);
  return 0;
}
