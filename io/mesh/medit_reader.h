#pragma once
// MEDIT .mesh ASCII reader (MeshVersionFormatted 1 and 2, Dimension 3).
// Tetrahedra refs become labels; Triangles/Edges/Corners/... sections are
// read past (counted in ReadInfo notes). Indices are 1-based in the file.

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// Parses MEDIT text. source_name is used in error messages only.
TetMesh read_medit(std::string_view text, const std::string& source_name, ReadInfo* info = nullptr);

}  // namespace vsdm
