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
// the mesh generators (vsdm mesh-image, vsdm phantom), `vsdm split-chords`
// and `vsdm prepare`, never for vsdm map. It splits every chord ab at its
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
// The outer boundary is the same kind of obstacle (DESIGN.md, hard cases):
// after v1 a tet with four OMS vertices has no free vertex, and Mesh_3 and
// TetGen leave about a thousand of them on a brain. With
// ChordSplitOptions::boundary the OMS counts as one more constrained
// surface: its chords (interior edges joining two OMS vertices) and the
// bridges (interior edges joining two different surfaces) are split too,
// and afterwards every tet has a free vertex.
//        a                  a
//       /|\ .              /|\ .
//      c-|-d      ->      c-m-d   (and every other tet around ab)
//       \|/ .              \|/ .
//        b                  b

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

using Edge = std::array<std::int32_t, 2>;

/// Per structure (a label set, as validation's structures): its chords, as
/// ascending vertex pairs (a < b), ascending; outer ones run through tets
/// outside the structure, inner ones through its own tets. With the outer
/// boundary (find_chords(..., true)) also the boundary's chords and the
/// bridges between surfaces.
struct Chords {
  std::vector<std::vector<Edge>> outer, inner;
  /// Per structure, the tets outside it (resp. in it) whose four vertices
  /// lie on its surface.
  std::vector<std::size_t> four_ims_outside, four_ims_inside;
  /// Interior edges joining two vertices of the outer boundary (OMS), on
  /// no surface. After step v1 both ends lie on the outer target and no
  /// free vertex of the tets around is the edge's.
  std::vector<Edge> boundary;
  /// Interior edges on no surface joining two constrained vertices of
  /// different surfaces (OMS and an IMS, or two IMSs).
  std::vector<Edge> bridges;
  /// Tets whose four vertices are OMS vertices (with the boundary only).
  std::size_t four_oms = 0;
  /// Tets with no free vertex: four vertices on constrained surfaces (every
  /// structure's surface, and the outer boundary when it was asked for).
  std::size_t no_free_vertex = 0;
  std::size_t total_outer() const;
  std::size_t total_inner() const;
};

/// The chords of each structure (and, with boundary, of the outer boundary,
/// the bridges and the tets with four OMS vertices). topo: the mesh's
/// topology. At most 63 structures (std::invalid_argument).
Chords find_chords(const TetMesh& mesh, const MeshTopology& topo,
                   const std::vector<std::vector<std::int32_t>>& structures, bool boundary = false);

/// Which side of each structure split_chords works on. Inner chords are no
/// obstacle on a convex target (the segment stays inside), but a tet of a
/// thin structure whose four vertices are IMS vertices has no free vertex
/// either: Both gives every such tet one.
enum class ChordSides { Outer, Both };

/// What split_chords works on.
struct ChordSplitOptions {
  ChordSides sides = ChordSides::Both;
  /// The outer boundary is a constrained surface too (vsdm prepare): its
  /// chords and the bridges between surfaces are split as well, and every
  /// tet with four constrained vertices, of any surfaces, gets a free
  /// vertex. false: the structures alone, as vsdm mesh-image does.
  bool boundary = false;
  /// Called with a short line as each step starts (may be empty).
  std::function<void(const std::string&)> progress;
};

struct ChordSplitResult {
  Chords before;                      ///< the chords found in the input
  std::size_t split = 0;              ///< chords split
  std::size_t faces_split = 0;        ///< faces of tets with no free vertex split
  std::size_t tets_split = 0;         ///< tets with no free vertex split at an inner point (no face could be)
  std::size_t vertices_added = 0;     ///< one per split, appended in split order
  std::size_t tets_added = 0;         ///< appended
  /// Chords not split: no candidate point made every new tet strictly
  /// positive (a rounded midpoint on a sliver), or, around an edge of tets
  /// with different labels, lay exactly on the edge. Ascending pairs.
  std::vector<Edge> refused;
  /// Tets left without a free vertex: no face and no inner point of theirs
  /// could be split.
  std::vector<std::int32_t> refused_tets;
  Chords after;                       ///< recounted on the mesh returned
};

/// Splits the chords at their midpoints (structure by structure, outer
/// chords then inner ones, ascending pairs; then, with the boundary, its
/// chords and the bridges; an edge listed twice is split once), then, in
/// ascending tet order, a face of every tet still without a free vertex
/// (with ChordSides::Outer, outside its structure only): the largest face
/// on no surface, at its centroid, or, when no face can be split, the tet
/// itself at its centroid (a tet that is a whole structure).
///
/// Guarantees: existing vertices keep their ids and positions, and a split
/// tet keeps its id for one of its parts; every new vertex lies on no
/// surface (it is free); surfaces and boundary keep their triangles; every
/// new tet is strictly positive by the exact predicate; and each label's
/// volume is unchanged exactly: the tets around a simplex replace its ring
/// by a cone from the new point over the same boundary, which preserves the
/// ring's signed volume for any point, and where the ring holds tets of
/// different labels the point must lie exactly on the simplex (exact
/// orientation tests), so that each tet's parts keep its volume. A split
/// that meets neither condition at any candidate point (the midpoint, then
/// the points at 1/4 and 3/4; for faces the centroid, then three other
/// points of the face) is not made and is reported. The mesh must be valid
/// (indices in range); a non-positive tet is never split. Deterministic.
ChordSplitResult split_chords(TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures,
                              const ChordSplitOptions& options);

/// split_chords of the structures alone (ChordSplitOptions{sides, false}).
ChordSplitResult split_chords(TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures,
                              ChordSides sides);

}  // namespace vsdm
