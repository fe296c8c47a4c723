#pragma once
// The stubs a structure repair leaves (vsdm prepare, structure_repair.h,
// phase 3): where tets left a structure, a tet of it next to them that the
// structure holds through one face only leaves too, and so on from it.
//
// A cut through a handle one tet thick severs it in one place and leaves its
// two halves hanging as spikes; a chain to the boundary leaves one when its
// tet on the boundary goes. Mapped onto a convex inner target (step v5) a
// spike squeezes the tets around it: on the corpus's handle and boundary
// defects hundreds stayed inverted whatever v7 did.
//
//        apex p
//         /|\        the stub u = (a, b, c, p) hangs by face abc; taking it
//        / | \       out replaces its three surface faces abp, bcp, cap by
//       a--|--c      abc. When p is in no other tet of the structure, u
//        \ | /       meets the rest in the closed face abc alone, and a ball
//         \|/        minus such a tet is a ball: no check needed. While the
//          b         structure is valid that is always so (a ball and a tet
//   (the rest below) held through one face are a valid ball together only
//                    when they meet in that face alone); for any other case
//                    `still_valid` decides, after the tentative removal.

#include <cstdint>
#include <functional>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

struct StubTrim {
  std::vector<std::int32_t> tets;  ///< the stubs taken, in the order they left
  std::size_t checked = 0;         ///< times still_valid was asked (0 when k was valid)
};

/// Breadth first from every tet t with original[t] == k and owner[t] != k
/// (it left structure k): each face neighbour u with owner[u] == k and
/// original[u] == k (a tet added to k by the repair stays) that k holds
/// through exactly one face gets owner[u] = -1, unless its apex is in
/// another tet of k and still_valid() then says no (u goes back to k).
/// owner and original have one entry per tet (std::invalid_argument
/// otherwise). Deterministic.
StubTrim trim_stubs(const TetMesh& mesh, const MeshTopology& topo, std::int32_t k,
                    const std::vector<std::int32_t>& original, std::vector<std::int32_t>& owner,
                    const std::function<bool()>& still_valid);

}  // namespace vsdm
