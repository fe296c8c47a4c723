#pragma once
// Gmsh .msh 2.2 ASCII writer: nodes 1..n, tets (type 4) with physical and
// elementary tag = label.

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

std::string write_gmsh22_string(const TetMesh& mesh);

}  // namespace vsdm
