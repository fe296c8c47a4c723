#pragma once
// TetGen .node/.ele writer, 1-based, one region attribute (the label).

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// The .node and the .ele text of the mesh.
void write_tetgen_strings(const TetMesh& mesh, std::string& node_text, std::string& ele_text);

}  // namespace vsdm
