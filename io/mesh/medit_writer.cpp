#include "io/mesh/medit_writer.h"

#include <charconv>

#include "io/common/double_format.h"

namespace vsdm {
std::string write_medit_string(const TetMesh& mesh) {
  std::string out;
  out.reserve(64 + mesh.points.size() * 64 + mesh.tets.size() * 40);
  // Version 2: binary64 coordinates (version 1 means float32).
  out += "MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n";
  append_int(out, static_cast<std::int64_t>(mesh.points.size()));
  out += '\n';
  for (const Point3& p : mesh.points) {
    append_double(out, p[0]);
    out += ' ';
    append_double(out, p[1]);
    out += ' ';
    append_double(out, p[2]);
    out += " 0\n";
  }
  out += "\nTetrahedra\n";
  append_int(out, static_cast<std::int64_t>(mesh.tets.size()));
  out += '\n';
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    for (int i = 0; i < 4; ++i) {
      append_int(out, static_cast<std::int64_t>(mesh.tets[t][i]) + 1);
      out += ' ';
    }
    append_int(out, t < mesh.labels.size() ? mesh.labels[t] : 0);
    out += '\n';
  }
  out += "\nEnd\n";
  return out;
}

}  // namespace vsdm
