#pragma once
// Format dispatch: read any supported tet-mesh format, write the writable
// ones. The format follows the file extension (docs/formats.md):
//   .mesh          MEDIT ASCII (read v1/v2, write v2)
//   .vtk           VTK legacy ASCII unstructured grid (read, write)
//   .vtu           VTK XML unstructured grid (read, write)
//   .msh           Gmsh 2.2 / 4.1, ASCII and binary (read; write 2.2 ASCII)
//   .node / .ele   TetGen (read, write; either file names the pair)

#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

enum class MeshFormat { Medit, VtkLegacy, Vtu, Gmsh, TetGen };

const char* to_string(MeshFormat f);

/// The format named by a path's extension; ParseError(path, 0, ...) listing
/// the supported extensions when it is none of them.
MeshFormat format_from_path(const std::string& path);

/// What a reader found besides the mesh: the format, its version and
/// non-fatal notes (e.g. "no label field: all tets labelled 0",
/// "skipped 120 triangles").
struct ReadInfo {
  MeshFormat format = MeshFormat::Medit;
  std::string version;
  std::vector<std::string> notes;
  /// Input: also compute the SHA-256 of every file read (reports).
  bool want_sha256 = false;
  /// Every file read (both of a TetGen pair), its size and, when asked, the
  /// SHA-256 of exactly the bytes that were parsed.
  struct File {
    std::string path;
    std::size_t bytes = 0;
    std::string sha256;
  };
  std::vector<File> files;
};

/// Reads a tet mesh, format from the extension. Throws ParseError on bad
/// input ("file:line: expected X, found Y").
TetMesh read_mesh(const std::string& path, ReadInfo* info = nullptr);

/// Per-tet and per-vertex fields that some formats can carry (.vtu, .vtk).
struct MeshFields {
  struct CellField {
    std::string name;
    std::vector<double> values;  ///< one per tet
  };
  struct PointIntField {
    std::string name;
    std::vector<std::int32_t> values;  ///< one per vertex
  };
  std::vector<CellField> cell_fields;
  std::vector<PointIntField> point_int_fields;
};

struct WriteOptions {
  bool vtu_binary = true;  ///< .vtu: base64 inline binary (false: ASCII)
};

/// Writes a tet mesh atomically, format from the extension. std::runtime_error
/// (or ParseError for an unknown extension) on failure.
void write_mesh(const std::string& path, const TetMesh& mesh, const MeshFields& fields = {},
                const WriteOptions& options = {});

}  // namespace vsdm
