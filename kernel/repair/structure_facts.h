#pragma once
// The facts of an internal structure that vSDM needs (section 3: each IMS a
// closed genus-0 surface strictly inside), counted in time linear in the
// structure, for the structure repairs (structure_repair.h) to re-check
// each step.

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

/// What a structure looks like, as vSDM needs it.
struct StructureFacts {
  std::size_t tets = 0;
  double volume = 0;                    ///< binary64 sum, information only
  std::size_t tet_components = 0;       ///< connected through faces
  std::size_t surface_components = 0;   ///< connected through vertices
  std::int64_t euler = 0;               ///< of the whole surface
  std::size_t nonmanifold_edges = 0;    ///< edges of the surface in 4+ of its triangles
  std::size_t nonmanifold_vertices = 0; ///< surface vertices whose triangles form 2+ fans
  std::size_t outer_contact = 0;        ///< its vertices on the outer boundary
  std::size_t structure_contact = 0;    ///< its vertices in a tet of another structure
  /// A count of defects, 0 for a ball strictly inside: non-manifold edges
  /// and vertices, extra components, |2 - chi| of each surface component,
  /// and contact vertices (huge for an empty structure).
  std::size_t defects = 0;
  /// One ball strictly inside, touching no other structure.
  bool valid() const;
};

/// Counts the facts of sets of tets, reusing its scratch maps: each call
/// costs time linear in the set, not in the mesh.
class StructureFactsCounter {
 public:
  StructureFactsCounter(const TetMesh& mesh, const MeshTopology& topo);
  /// tets: the set's ids; in[t]: t is in the set (consistent with tets);
  /// other_vertex[v]: v lies in a tet of another structure.
  StructureFacts operator()(const std::vector<std::int32_t>& tets, const std::vector<std::uint8_t>& in,
                            const std::vector<std::uint8_t>& other_vertex);

 private:
  const TetMesh& mesh_;
  const MeshTopology& topo_;
  std::vector<std::int32_t> local_tet_, local_vertex_;
};

/// Facts of structure k (labels structures[k]) under the mesh's labels.
StructureFacts structure_facts(const TetMesh& mesh, const MeshTopology& topo,
                               const std::vector<std::vector<std::int32_t>>& structures, std::size_t k);

}  // namespace vsdm
