#include "io/mesh/vtk_legacy_writer.h"

#include <charconv>
#include <stdexcept>
#include <string>

#include "io/common/double_format.h"

namespace vsdm {
namespace {

/// Legacy VTK names are single tokens: blanks (and other control
/// characters) become '_', an empty name becomes "_".
std::string token_name(const std::string& name) {
  if (name.empty()) return "_";
  std::string out = name;
  for (char& c : out)
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7f) c = '_';
  return out;
}

void check_sizes(const TetMesh& mesh, const MeshFields& fields) {
  const std::size_t nv = mesh.points.size();
  if (mesh.labels.size() != mesh.tets.size())
    throw std::invalid_argument("write_vtk_legacy: " + std::to_string(mesh.labels.size()) +
                                " labels for " + std::to_string(mesh.tets.size()) + " tets");
  for (const Tet& t : mesh.tets)
    for (const std::int32_t v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw std::invalid_argument("write_vtk_legacy: tet vertex " + std::to_string(v) +
                                    " out of range for " + std::to_string(nv) + " points");
  for (const auto& f : fields.cell_fields)
    if (f.values.size() != mesh.tets.size())
      throw std::invalid_argument("write_vtk_legacy: cell field '" + f.name + "' has " +
                                  std::to_string(f.values.size()) + " values for " +
                                  std::to_string(mesh.tets.size()) + " tets");
  for (const auto& f : fields.point_int_fields)
    if (f.values.size() != nv)
      throw std::invalid_argument("write_vtk_legacy: point field '" + f.name + "' has " +
                                  std::to_string(f.values.size()) + " values for " +
                                  std::to_string(nv) + " points");
}

}  // namespace

std::string write_vtk_legacy_string(const TetMesh& mesh, const MeshFields& fields) {
  check_sizes(mesh, fields);
  const std::size_t nv = mesh.points.size();
  const std::size_t nt = mesh.tets.size();

  std::string out;
  // About 25 characters per coordinate, 40 per tet and 12 per field value.
  out.reserve(128 + nv * 75 + nt * (40 + 12 * (1 + fields.cell_fields.size())) +
              nv * 12 * fields.point_int_fields.size());
  out += "# vtk DataFile Version 4.2\nvsdm\nASCII\nDATASET UNSTRUCTURED_GRID\n";

  out += "POINTS " + std::to_string(nv) + " double\n";
  for (const Point3& p : mesh.points) {
    append_double(out, p[0]);
    out += ' ';
    append_double(out, p[1]);
    out += ' ';
    append_double(out, p[2]);
    out += '\n';
  }

  out += "CELLS " + std::to_string(nt) + " " + std::to_string(5 * nt) + "\n";
  for (const Tet& t : mesh.tets) {
    out += '4';
    for (const std::int32_t v : t) {
      out += ' ';
      append_int(out, v);
    }
    out += '\n';
  }
  out += "CELL_TYPES " + std::to_string(nt) + "\n";
  for (std::size_t i = 0; i < nt; ++i) out += "10\n";

  out += "CELL_DATA " + std::to_string(nt) + "\n";
  out += "SCALARS label int 1\nLOOKUP_TABLE default\n";
  for (const std::int32_t l : mesh.labels) {
    append_int(out, l);
    out += '\n';
  }
  for (const auto& f : fields.cell_fields) {
    out += "SCALARS " + token_name(f.name) + " double 1\nLOOKUP_TABLE default\n";
    for (const double x : f.values) {
      append_double(out, x);
      out += '\n';
    }
  }

  if (!fields.point_int_fields.empty()) {
    out += "POINT_DATA " + std::to_string(nv) + "\n";
    for (const auto& f : fields.point_int_fields) {
      out += "SCALARS " + token_name(f.name) + " int 1\nLOOKUP_TABLE default\n";
      for (const std::int32_t x : f.values) {
        append_int(out, x);
        out += '\n';
      }
    }
  }
  return out;
}

}  // namespace vsdm
