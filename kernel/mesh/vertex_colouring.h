#pragma once
// A colouring of vertices of a tet mesh in which no two vertices of one
// colour lie in a common tet. Moving the vertices of one colour changes
// disjoint sets of tets, and no vertex of the colour lies in the 1-ball of
// another: whatever a move of one of them reads (its 1-ball, the positions
// of its link) the others do not write. So the vertices of a colour can be
// moved concurrently, in any order, with the result of moving them one
// after the other (the preserving map of steps v4/v8 relies on it).

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

struct VertexColouring {
  std::vector<std::int32_t> vertices;  ///< grouped by colour, ascending ids within a colour
  std::vector<std::size_t> offsets;    ///< colour c is vertices[offsets[c], offsets[c + 1])

  std::size_t colours() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  IdRange colour(std::size_t c) const {
    return {vertices.data() + offsets[c], vertices.data() + offsets[c + 1]};
  }
};

/// First-fit greedy colouring of the vertices of `order`, taken in that
/// order (each gets the smallest colour that no vertex sharing a tet with
/// it has yet). Vertices outside `order` are not coloured and do not
/// constrain anything. A vertex listed twice or out of range:
/// std::invalid_argument.
VertexColouring colour_vertices(const TetMesh& mesh, const MeshTopology& topo, const std::vector<std::int32_t>& order);

}  // namespace vsdm
