#pragma once
// Which cell array of a VTK file (legacy or XML) holds the tets' labels. The
// names the tools give it, best first (compared case-insensitively):
//   label, labels    vsdm's writers, and most hand-made files
//   ref, medit:ref   MEDIT's refs (meshio names them medit:ref)
//   gmsh:physical    Gmsh's physical tags, as meshio converts them
//   cell_tags        meshio / dolfinx cell tags
//   tetgen:ref       TetGen's region attribute, as meshio converts it
//   MeshDomain       CGAL's VTU output of Mesh_3 (the subdomain index)
//   material, materialid, region, subdomain, cell_label, CellEntityIds
// When none is present, the first integer one-component cell array is the
// label (e.g. gmsh:geometrical); when there is no such array, every label is
// 0, with a note.

#include <string_view>

namespace vsdm {

/// The rank of a cell array name: 0 for the best name, larger for the
/// others; kLabelFallbackRank for a name not in the list.
int label_array_rank(std::string_view name);

/// The rank of a name not in the list (an integer array there can still be
/// the fallback label): the number of listed names.
inline constexpr int kLabelFallbackRank = 14;

}  // namespace vsdm
