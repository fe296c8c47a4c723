#pragma once
// TetGen .node/.ele reader. Indices 0- or 1-based (the first node index of
// the .node file decides, as TetGen does); the first element attribute (the
// region attribute, an integer value) is the label, 0 when there is none.
// Second-order (10-node) tets keep their 4 corners. TetGen's own orientation
// convention is opposite to ours: the reader does not reorder, the census
// reports what the file holds.

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// node_text and ele_text are the contents of the two files; the names are
/// used in error messages (each error names the file it is in). Missing
/// trailing header fields take TetGen's defaults; data lines must have exactly
/// the announced columns and consecutive indices. info (optional) gets format
/// TetGen and notes (no region attribute, 10-node tets, extra attributes).
TetMesh read_tetgen(std::string_view node_text, const std::string& node_name,
                    std::string_view ele_text, const std::string& ele_name,
                    ReadInfo* info = nullptr);

/// Given either path of the pair (x.node or x.ele, lower case), the two
/// paths; ParseError(path, 0, "expected a .node or .ele file") otherwise.
void tetgen_pair_paths(const std::string& path, std::string& node_path, std::string& ele_path);

}  // namespace vsdm
