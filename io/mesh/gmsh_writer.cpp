#include "io/mesh/gmsh_writer.h"

// Gmsh .msh 2.2 ASCII: nodes numbered 1..n in mesh order, one type-4 element
// per tet with two tags (physical, elementary), both the label. Coordinates
// are shortest round-trip decimals, so read_gmsh gives back the same bits.

#include <charconv>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "io/common/double_format.h"

namespace vsdm {
std::string write_gmsh22_string(const TetMesh& mesh) {
  if (mesh.labels.size() != mesh.tets.size())
    throw std::invalid_argument("write_gmsh22_string: " + std::to_string(mesh.labels.size()) +
                                " labels for " + std::to_string(mesh.tets.size()) + " tets");
  const auto n = static_cast<std::int64_t>(mesh.points.size());
  std::string out;
  out.reserve(96 + mesh.points.size() * 64 + mesh.tets.size() * 48);
  out += "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n";
  append_int(out, n);
  out += '\n';
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    append_int(out, static_cast<std::int64_t>(i) + 1);
    for (const double c : mesh.points[i]) {
      out += ' ';
      append_double(out, c);
    }
    out += '\n';
  }
  out += "$EndNodes\n$Elements\n";
  append_int(out, static_cast<std::int64_t>(mesh.tets.size()));
  out += '\n';
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    append_int(out, static_cast<std::int64_t>(t) + 1);
    out += " 4 2 ";
    append_int(out, mesh.labels[t]);
    out += ' ';
    append_int(out, mesh.labels[t]);
    for (const std::int32_t v : mesh.tets[t]) {
      if (v < 0 || v >= n)
        throw std::invalid_argument("write_gmsh22_string: tet " + std::to_string(t) +
                                    " has vertex index " + std::to_string(v) + " outside [0, " +
                                    std::to_string(n) + ")");
      out += ' ';
      append_int(out, static_cast<std::int64_t>(v) + 1);
    }
    out += '\n';
  }
  out += "$EndElements\n";
  return out;
}

}  // namespace vsdm
