#pragma once
// Chords of internal structures, and the splits that give every tet in or
// around a structure a free vertex.
//
// vSDM maps each structure's surface onto a convex ellipsoid (step v5) and
// then keeps those IMS vertices on it; a tet whose four vertices are IMS
// vertices has no free vertex for Correction method 1 (DESIGN.md, hard
// cases), and outside the structure it is often impossible to make
// positive:
// - An outer chord of a structure is a mesh edge whose two endpoints lie
//   on the structure's surface but which is not an edge of it, and whose
//   tets are all outside the structure. With both ends on a convex
//   surface the segment runs through the structure's inside, so every tet
//   holding it is inverted unless the mapped surface is dented there.
//   (An inner chord runs through the structure's own tets: no obstacle on
//   a convex target, but its tets may have no free vertex either.)
// - Without any chord, an outside tet can still have four IMS vertices:
//   all six edges on the surface, e.g. a tet filling a pit of three
//   surface triangles around one vertex. On a convex target that vertex
//   lies above the plane of the other three and the tet is inverted, for
//   every placement.
// Edges and faces of another structure's surface or of the boundary are
// never chords or split faces (only possible where structures touch).
// On the brain meshed at 3 mm such tets were all that vsdm map could not
// certify.
//
// A mesher may choose its connectivity, vSDM may not: split_chords is for
// the mesh generators (vsdm mesh-image, vsdm phantom) and for
// `vsdm split-chords`, never for vsdm map. It splits every chord ab at its
// midpoint m, replacing each tet (a, b, c, d) around it by (a, m, c, d) and
// (m, b, c, d); then, for each tet left with four IMS vertices, it splits
// its largest face that lies on no surface at the centroid (each of the two
// tets holding the face becomes three). The region and the labels stay;
// each new vertex is an inner vertex (on no surface), so every new edge
// and tet has a free vertex and no chord is created. Every new tet is
// checked strictly positive by the exact predicate; a split that would
// make one non-positive (a rounded midpoint on a sliver) is not made and
// is reported.
//
//        a                  a
//       /|\ .              /|\ .
//      c-|-d      ->      c-m-d   (and every other tet around ab)
//       \|/ .              \|/ .
//        b                  b

#include <array>
#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

using Edge = std::array<std::int32_t, 2>;

/// Per structure (a label set, as validation's structures): its chords, as
/// ascending vertex pairs (a < b), ascending; outer ones run through tets
/// outside the structure, inner ones through its own tets.
struct Chords {
  std::vector<std::vector<Edge>> outer, inner;
  /// Per structure, the tets outside it (resp. in it) whose four vertices
  /// lie on its surface.
  std::vector<std::size_t> four_ims_outside, four_ims_inside;
  std::size_t total_outer() const;
  std::size_t total_inner() const;
};

/// The chords of each structure. topo: the mesh's topology.
Chords find_chords(const TetMesh& mesh, const MeshTopology& topo,
                   const std::vector<std::vector<std::int32_t>>& structures);

/// Which side of each structure split_chords works on. Inner chords are no
/// obstacle on a convex target (the segment stays inside), but a tet of a
/// thin structure whose four vertices are IMS vertices has no free vertex
/// either: Both gives every such tet one.
enum class ChordSides { Outer, Both };

struct ChordSplitResult {
  Chords before;                      ///< the chords found in the input
  std::size_t split = 0;              ///< chords split
  std::size_t faces_split = 0;        ///< faces of tets with four IMS vertices split
  std::size_t vertices_added = 0;     ///< one per split, appended in split order
  std::size_t tets_added = 0;         ///< appended
  /// Chords not split: the rounded midpoint would have made a tet
  /// non-positive. Ascending vertex pairs.
  std::vector<Edge> refused;
  /// Tets left with four IMS vertices: no face of theirs could be split.
  std::vector<std::int32_t> refused_tets;
  Chords after;                       ///< recounted on the mesh returned
};

/// Splits the chords of every structure at their midpoints (structure by
/// structure, outer chords then inner ones, ascending pairs; an edge that
/// is a chord of two touching structures once), then a face of every tet
/// still holding four IMS vertices of one structure (outside it, and with
/// ChordSides::Both inside too), in ascending tet order. Existing vertices
/// keep their ids and positions, and a split tet keeps its id for one of
/// its parts; the mesh must be valid (indices in range), and its tets
/// positive for the result to be (a split of a non-positive tet is refused
/// like a rounding failure). Deterministic.
ChordSplitResult split_chords(TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures,
                              ChordSides sides);

}  // namespace vsdm
