#include "io/mesh/mesh_io.h"

#include "io/common/file_util.h"
#include "io/mesh/gmsh_reader.h"
#include "io/mesh/gmsh_writer.h"
#include "io/mesh/medit_reader.h"
#include "io/mesh/medit_writer.h"
#include "io/common/parse_error.h"
#include "io/common/sha256.h"
#include "io/mesh/tetgen_reader.h"
#include "io/mesh/tetgen_writer.h"
#include "io/mesh/vtk_legacy_reader.h"
#include "io/mesh/vtk_legacy_writer.h"
#include "io/mesh/vtu_reader.h"
#include "io/mesh/vtu_writer.h"

namespace vsdm {

const char* to_string(MeshFormat f) {
  switch (f) {
    case MeshFormat::Medit: return "MEDIT";
    case MeshFormat::VtkLegacy: return "VTK legacy";
    case MeshFormat::Vtu: return "VTK XML (.vtu)";
    case MeshFormat::Gmsh: return "Gmsh";
    case MeshFormat::TetGen: return "TetGen";
  }
  return "?";
}

MeshFormat format_from_path(const std::string& path) {
  const std::string e = lower_extension(path);
  if (e == ".mesh") return MeshFormat::Medit;
  if (e == ".vtk") return MeshFormat::VtkLegacy;
  if (e == ".vtu") return MeshFormat::Vtu;
  if (e == ".msh") return MeshFormat::Gmsh;
  if (e == ".node" || e == ".ele") return MeshFormat::TetGen;
  throw ParseError(path, 0,
                   "unknown mesh format '" + e +
                       "': expected one of .mesh (MEDIT), .vtk (VTK legacy), .vtu (VTK XML), "
                       ".msh (Gmsh), .node/.ele (TetGen)");
}

namespace {

// Reads a file once, recording its size and digest for the report.
std::string read_recorded(const std::string& path, ReadInfo* info) {
  std::string data = read_file(path);
  if (info) info->files.push_back({path, data.size(), info->want_sha256 ? sha256_hex(data) : std::string()});
  return data;
}

}  // namespace

TetMesh read_mesh(const std::string& path, ReadInfo* info) {
  const MeshFormat f = format_from_path(path);
  if (info) info->files.clear();
  switch (f) {
    case MeshFormat::Medit: return read_medit(read_recorded(path, info), path, info);
    case MeshFormat::VtkLegacy: return read_vtk_legacy(read_recorded(path, info), path, info);
    case MeshFormat::Gmsh: return read_gmsh(read_recorded(path, info), path, info);
    case MeshFormat::TetGen: {
      std::string node, ele;
      tetgen_pair_paths(path, node, ele);
      const std::string node_text = read_recorded(node, info);
      const std::string ele_text = read_recorded(ele, info);
      return read_tetgen(node_text, node, ele_text, ele, info);
    }
    case MeshFormat::Vtu: return read_vtu(read_recorded(path, info), path, info);
  }
  throw ParseError(path, 0, "unknown mesh format");
}

void write_mesh(const std::string& path, const TetMesh& mesh, const MeshFields& fields,
                const WriteOptions& options) {
  switch (format_from_path(path)) {
    case MeshFormat::Medit: write_file_atomic(path, write_medit_string(mesh)); return;
    case MeshFormat::VtkLegacy: write_file_atomic(path, write_vtk_legacy_string(mesh, fields)); return;
    case MeshFormat::Vtu: write_file_atomic(path, write_vtu_string(mesh, fields, options.vtu_binary)); return;
    case MeshFormat::Gmsh: write_file_atomic(path, write_gmsh22_string(mesh)); return;
    case MeshFormat::TetGen: {
      std::string node_path, ele_path, node, ele;
      tetgen_pair_paths(path, node_path, ele_path);
      write_tetgen_strings(mesh, node, ele);
      write_file_atomic(node_path, node);
      write_file_atomic(ele_path, ele);
      return;
    }
  }
}

}  // namespace vsdm
