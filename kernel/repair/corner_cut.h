#pragma once
// Corner cuts: where a structure touches the outer boundary at one vertex
// only, the structure's tets there are cut short of that vertex, so that the
// structure repair's outer-contact phase (structure_repair.h) relabels small
// corners instead of whole tets (vsdm prepare, docs/prepare.md).
//
// A structure tet with a vertex v on the outer boundary makes v a surface
// vertex on the boundary; the repair takes every such tet out of the
// structure. On a coarse mesh one such tet can be several per cent of a
// structure's volume (phantom_boundary of the corpus: one tet, 8 % of a
// putamen, over the 1 % budget). Where no structure tet at v has another
// vertex on the boundary (the contact is at v alone), the cut ends it:
// every edge va of a structure tet at v is split at p_a = v + s (a - v)
// (s = CornerCutOptions::fraction, rounded to binary64), the splits done one
// after the other in ascending order of a, each splitting every tet around
// its edge in two. A structure tet (v, a, b, c), a < b < c, becomes
//
//          v                the corner (v, p_a, p_b, p_c), at v, keeps the
//         /|\ .             tet's id; the frustum below it is the three
//      p_a-p_b-p_c          tets (p_a, a, b, c), (p_b, p_a, b, c) and
//       / |   \ .           (p_c, p_a, p_b, c): each quad face's diagonal
//      a--b----c            joins the point of its earlier split to the
//                           other old vertex, the same on both sides.
//
// of volumes s^3, (1 - s), s (1 - s) and s^2 (1 - s) of the tet's; a tet
// outside the structures around v is split along the edges it shares.
// Being a sequence of edge splits, the result is conforming whatever the
// geometry; every edge split is interior (a is not on the boundary), so
// the boundary keeps its triangles, and every new vertex lies inside. Of
// the structure's tets, only the corners keep v, and the repair then
// relabels them (cause outer_contact): s^3 of the volume of the tets at v.
//
// The cut at v is all or nothing: every new tet must be strictly positive by
// the exact predicate, else nothing at v changes and v is reported.
// The total signed volume is kept exactly for any split points (the tets
// around an interior edge are replaced by a cone from the new point over
// the same boundary); each tet's parts keep its volume exactly when p_a lies
// exactly on the segment va (on a dyadic grid, say), and otherwise the
// labels' volumes move by the rounding of p_a (counted in off_edge).
//
// A mesher may choose its connectivity, vSDM may not: this is for vsdm
// prepare, never for vsdm map; prepare cuts only when its repair without
// the cuts is refused (prepare.h), since relabelled whole, the tets take the
// structure farther from the boundary.

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

struct CornerCutOptions {
  /// Where an edge va at a corner is split: v + fraction (a - v). At 1/4
  /// the relabelled corner is 1/64 of the tet (1/8 at 1/2, which on a coarse
  /// mesh can itself exceed a budget of 1 %), while the thinnest frustum
  /// tet, the needle (p_c, p_a, p_b, c), keeps s^2 (1 - s) = 3/64 of the
  /// tet's volume (1/8 at 1/2, 7/512 at 1/8): smaller fractions trade the
  /// relabelled volume for needles. In (0, 1) (std::invalid_argument).
  double fraction = 0.25;
};

struct CornerCutResult {
  double fraction = 0;  ///< CornerCutOptions::fraction, as used
  /// Boundary vertices that are vertices of a structure tet, of which:
  std::size_t contact_vertices = 0;
  /// those where a structure tet there has another boundary vertex (a
  /// contact along an edge or a face): a cut would not end the contact, so
  /// they are left to the relabelling;
  std::size_t edge_contacts = 0;
  /// the vertices cut, ascending;
  std::vector<std::int32_t> cut;
  /// and those not cut because a new tet would not be strictly positive
  /// (rounded points on a sliver), ascending.
  std::vector<std::int32_t> refused;
  std::size_t vertices_added = 0;  ///< appended: per vertex cut, its split points by ascending far end
  std::size_t tets_added = 0;      ///< appended (each cut tet keeps its id for its part at v)
  std::size_t structure_tets = 0;  ///< structure tets cut (each leaves a corner at its vertex)
  /// Split points not exactly on their edge (exact test): each moves label
  /// volume by its rounding between the tets around the edge.
  std::size_t off_edge = 0;
  /// binary64 sums, information only: the structure tets cut, and their
  /// corners (what the repair then relabels).
  double tets_volume = 0, corners_volume = 0;
};

/// Cuts the corners (above) at every boundary vertex where structures
/// touch the boundary at that vertex alone, in ascending vertex order.
/// topo: the mesh's topology (no longer the mesh's when something was cut).
/// The mesh must be valid with every tet strictly positive.
CornerCutResult cut_corners(TetMesh& mesh, const MeshTopology& topo,
                            const std::vector<std::vector<std::int32_t>>& structures,
                            const CornerCutOptions& options = {});

}  // namespace vsdm
