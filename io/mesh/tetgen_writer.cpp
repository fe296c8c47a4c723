#include "io/mesh/tetgen_writer.h"

// TetGen .node ("n 3 0 0") and .ele ("m 4 1"), both 1-based, the label as
// the one region attribute. Coordinates are shortest round-trip decimals, so
// read_tetgen gives back the same bits. The tets are written as they are:
// TetGen's orientation convention is opposite to ours (tetgen_reader.h).

#include <charconv>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "io/common/double_format.h"

namespace vsdm {
void write_tetgen_strings(const TetMesh& mesh, std::string& node_text, std::string& ele_text) {
  if (mesh.labels.size() != mesh.tets.size())
    throw std::invalid_argument("write_tetgen_strings: " + std::to_string(mesh.labels.size()) +
                                " labels for " + std::to_string(mesh.tets.size()) + " tets");
  const auto n = static_cast<std::int64_t>(mesh.points.size());
  std::string node;
  node.reserve(32 + mesh.points.size() * 64);
  append_int(node, n);
  node += " 3 0 0\n";
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    append_int(node, static_cast<std::int64_t>(i) + 1);
    for (const double c : mesh.points[i]) {
      node += ' ';
      append_double(node, c);
    }
    node += '\n';
  }

  std::string ele;
  ele.reserve(32 + mesh.tets.size() * 40);
  append_int(ele, static_cast<std::int64_t>(mesh.tets.size()));
  ele += " 4 1\n";
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    append_int(ele, static_cast<std::int64_t>(t) + 1);
    for (const std::int32_t v : mesh.tets[t]) {
      if (v < 0 || v >= n)
        throw std::invalid_argument("write_tetgen_strings: tet " + std::to_string(t) +
                                    " has vertex index " + std::to_string(v) + " outside [0, " +
                                    std::to_string(n) + ")");
      ele += ' ';
      append_int(ele, static_cast<std::int64_t>(v) + 1);
    }
    ele += ' ';
    append_int(ele, mesh.labels[t]);
    ele += '\n';
  }
  node_text = std::move(node);
  ele_text = std::move(ele);
}

}  // namespace vsdm
