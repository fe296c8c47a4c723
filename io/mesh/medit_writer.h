#pragma once
// MEDIT .mesh ASCII writer, MeshVersionFormatted 2 (binary64 coordinates,
// shortest round-trip decimals), labels as tet refs, vertex refs 0.

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

std::string write_medit_string(const TetMesh& mesh);

}  // namespace vsdm
