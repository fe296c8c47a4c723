#pragma once
// Gmsh .msh reader, format 2.2 (and 2.0/2.1) and 4.1, ASCII and binary
// (io/mesh/gmsh_binary_reader.h: either byte order). Node tags may be
// sparse; 4-node tetrahedra (type 4) are read, lower-dimensional elements are
// skipped and counted, other 3D elements are an error. The label is the
// physical tag (2.2: first tag; 4.1: the volume entity's physical tag from
// $Entities, or the entity tag when it has none, noted in ReadInfo).

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// Reads a .msh text. Points keep the order of $Nodes, tets index them
/// 0-based. 10-node tetrahedra (type 11) keep their 4 corners (noted); their
/// edge nodes stay as vertices no tet uses. Parametric nodes (4.1) are read,
/// their parametric coordinates dropped. Unknown sections are skipped (noted).
/// info (optional) gets format Gmsh, version "2.0"/"2.1"/"2.2"/"4.1" and the notes.
/// Binary files get a first note "binary, little endian" (or big).
/// @throws ParseError (source_name, line, "expected X, found Y"; binary
///         files: line 0 and "at byte N: ...") on bad input, including
///         other versions and no tetrahedron at all.
TetMesh read_gmsh(std::string_view text, const std::string& source_name, ReadInfo* info = nullptr);

}  // namespace vsdm
