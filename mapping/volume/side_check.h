#pragma once
// The side check after v6 (issue 13): free vertices that the harmonic solve
// left on the wrong side of a constrained surface, put back across it.
//
// A structure's mapped surface (IMS) is a star around its ellipsoid's
// centre once v5 has mapped it (every ray from the centre crosses it once;
// the certificate checks it at the end), and so is the OMS about the
// ball's. In a valid map every free vertex outside a structure lies outside
// its polyhedron and every free vertex of the structure inside it. v6 places
// the free vertices at the uniform-weight harmonic positions of the paper
// (the centroid of their link), which knows nothing of the surfaces: on a
// TetGen brain meshed with a quality bound (-q1.2, 665k tets) it left 1392
// free vertices of the background inside putamen 51's mapped surface, most
// of them within an edge of it. Correction method 1 moves one vertex at a
// time into its kernel, and a vertex whose neighbours are trapped with it
// has none: v7 left 189 tets inverted there, in clusters of such vertices.
//
// For every free vertex and every surface, the ray from the surface's
// centre through the vertex is cast against the surface's triangles
// (binary64, Moller-Trumbore, the triangles bucketed by the cube map of
// their directions from the centre). A vertex on the wrong side moves
// along that ray to just across the surface: a tenth (`offset`) of the
// crossed triangle's mean edge beyond it (outside) or inside it (at most
// halfway to the centre). A ray that crosses no triangle, or several at
// different distances (a folded surface), leaves its vertex where it is
// (counted as undecided). Constrained vertices never move, nor does a
// vertex whose ray needs no test: one farther from the centre than every
// surface vertex is outside, one nearer than every triangle's plane is
// inside.
//
// binary64 proposes: the positions are a better start for v7, not a claim;
// the exact census after the stage counts what is left. Not always better:
// vsdm map runs it only when v7 from the paper's v6 leaves tets, and keeps
// the v7 run that leaves fewer (mapping/pipeline/vsdm_pipeline.cpp).
// Deterministic (one pass in vertex order, surfaces in the order given; a
// vertex moved across one surface is tested against the next where it now
// is). Work: one ray test per vertex and surface that the distance bounds
// do not decide, each against the triangles of one cube-map cell (and the
// degenerate ones, whose plane passes through the centre, tested by every
// ray).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

/// One constrained surface, as mapped in the mesh the check moves.
struct SideSurface {
  std::string name;                ///< for the notes ("IMS 12", "OMS")
  Point3 centre{};                 ///< the star centre of the mapped surface
  std::vector<Triangle> triangles;  ///< the surface (vertex ids of the mesh)
  /// The labels of the tets on the surface's inner side (the structure's).
  /// Empty: every tet is (the outer boundary).
  std::vector<std::int32_t> labels;
};

struct SideCheckOptions {
  /// How far across a moved vertex lands, in mean edges of the crossed
  /// triangle.
  double offset = 0.1;
};

struct SideCheckSurfaceReport {
  std::string name;
  std::size_t tested = 0;     ///< rays cast
  std::size_t moved_out = 0;  ///< outer-side vertices that were inside, moved out
  std::size_t moved_in = 0;   ///< inner-side vertices that were outside, moved in
  std::size_t undecided = 0;  ///< rays with no crossing, or crossings at different distances
};

struct SideCheckReport {
  std::vector<SideCheckSurfaceReport> surfaces;
  std::size_t moved() const;
};

/// Moves the free vertices (fixed[v] == 0) on the wrong side of each
/// surface across it, in place. A free vertex's side is its first tet's
/// label (a free vertex is on no surface, so all its tets agree).
/// std::invalid_argument for wrong sizes, a triangle with a vertex out of
/// range, or an offset that is not positive and finite.
SideCheckReport put_on_their_side(TetMesh& mesh, const MeshTopology& topo, const std::vector<std::uint8_t>& fixed,
                                  const std::vector<SideSurface>& surfaces, const SideCheckOptions& options = {});

/// One line for a stage's notes.
std::string side_check_note(const SideCheckReport& r);

}  // namespace vsdm
