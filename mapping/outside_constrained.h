#pragma once
// A diagnostic before vSDM: a tet outside an internal structure whose four
// vertices all lie on the structure's surface (IMS) keeps all four on the
// convex inner target after v5, where it can be positive only inside a
// dent of the mapped surface, and no vertex of it is free, so Correction
// method 1 cannot touch it (DESIGN.md, hard cases). The repaired brain
// mesh at 3 mm has about 230 of them; they are where vsdm map can fail,
// and the report says how many there are before it starts.
//
// (Splitting an edge of each such tet at its midpoint was tried on that
// brain as an opt-in repair: it gave the tets a free vertex but left more
// tets uncorrectable after v7, 41 instead of 24, so it is not offered.)

#include <cstdint>
#include <vector>

#include "kernel/tet_mesh.h"
#include "kernel/topology.h"

namespace vsdm {

/// Per structure (a label set): the tets outside it whose four vertices
/// lie on its surface. topo: the mesh's topology.
std::vector<std::size_t> count_outside_constrained_tets(const TetMesh& mesh, const MeshTopology& topo,
                                                        const std::vector<std::vector<std::int32_t>>& structures);

}  // namespace vsdm
