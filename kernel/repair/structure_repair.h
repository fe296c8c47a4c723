#pragma once
// Repairs of internal-structure surfaces by relabelling tets (vsdm prepare).
//
// vSDM maps each selected structure's surface (IMS) onto an ellipsoid
// strictly inside the outer target (section 3, step v5), so each structure
// must be one ball strictly inside the organ: its surface one closed
// 2-manifold of genus 0, sharing no vertex with the outer boundary or with
// another structure. Meshes made elsewhere break this in small ways
// (DESIGN.md, hard cases): a putamen touching itself along an edge (an
// edge of four surface triangles) or at a vertex, a one-tet island, a
// small handle or tunnel, a structure touching the boundary or another
// structure. The repair changes labels only (no vertex moves, no tet is
// split): a tet leaves a structure (it takes the label of the tets outside
// around it) or joins one (it takes the structure's label), in three
// phases, each removing one class of defect for good:
//
// 1. Outer contact. A structure tet with a vertex on the outer boundary
//    makes that vertex a surface vertex on the boundary, whatever else
//    holds: every such tet leaves, and no fewer would do.
// 2. Contact between structures A and B (a vertex in a tet of each): for
//    every such pair of tets one must leave. The fewest by volume is a
//    minimum-weight vertex cover of that bipartite graph, found exactly by
//    a maximum flow (vertex_cover.h).
// 3. Topology (pieces, pinches at an edge or a vertex, handles, cavities,
//    tunnels). A ball is grown inside the structure from its deepest tet,
//    deepest tets first (ball_growth.h): the region stays a ball, and the
//    tets it cannot take form the *cut*. A ball of the outside is grown
//    from the cone over the boundary into every other tet, farthest from
//    the structure first: the tets it cannot take form the *fill* (tets of
//    other structures, or touching the boundary or another structure,
//    must be taken, else the fill is not used). Structure minus the cut
//    and structure plus the fill are each a ball, provably; their pieces
//    (clusters of tets sharing vertices) are then tried cheapest first,
//    keeping each that lowers the count of defects (StructureFacts), and
//    when that stalls a ball is grown again inside what it reached. And
//    vertex by vertex: where the structure's tets around a vertex (or the
//    outside tets) fall into two or more fans, all but the heaviest change
//    side, then a ball is grown inside what is left (the local cut and
//    fill: at a self-contact along an edge, the lighter side at each end).
//    Of the five results the valid one that moves the least volume is kept.
//    Then the stubs (trim_stubs, stubs.h): where tets left the structure
//    (phases 1 and 3), a structure tet next to them that the structure
//    holds by one face only leaves too, and so on from it: a cut through a
//    handle one tet thick leaves no spikes hanging. When the stubs would put
//    the repair over the budget, they are kept.
//
// Each phase is re-checked by the facts of structure_facts.h (the surface's components,
// Euler characteristic and non-manifold edges and vertices, via
// surface_topology.h), and the result must be valid for every structure.
// Refused, with nothing changed, when a label's volume would change by more
// than max_share (moved in plus moved out, over its volume before).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "kernel/repair/structure_facts.h"

namespace vsdm {

enum class RepairCause : std::int8_t {
  OuterContact,      ///< phase 1: a structure tet with a vertex on the boundary
  StructureContact,  ///< phase 2: one of two structures' tets sharing a vertex
  Cut,               ///< phase 3: taken out of the structure
  Fill,              ///< phase 3: added to the structure
  SharpTip,          ///< phase 4 (blunt_share): at a surface vertex where the structure is sharp
  Stub,              ///< phase 3 (trim_stubs): left hanging by one face where tets left the structure
};

const char* to_string(RepairCause c);

struct RelabelledTet {
  std::int32_t tet = -1;
  std::int32_t old_label = 0, new_label = 0;
  std::int32_t structure = -1;  ///< the structure (index) it left or joined
  RepairCause cause = RepairCause::Cut;
  double volume = 0;            ///< binary64, information only
};

struct LabelVolumeChange {
  std::int32_t label = 0;
  double before = 0, moved_out = 0, moved_in = 0, after = 0;  ///< binary64 sums
  /// (moved_in + moved_out) / before: the share a budget bounds.
  double share() const { return before > 0 ? (moved_in + moved_out) / before : 0.0; }
};

struct StructureRepairOptions {
  /// The largest share of any label's volume that may be relabelled
  /// (LabelVolumeChange::share). 0.01: one per cent.
  double max_share = 0.01;
  /// At most this many pieces of the cut and the fill are tried one by
  /// one per structure (the cheapest); beyond, the pure cut or fill.
  std::size_t max_pieces = 200;
  /// Phase 4, off at 0: where a structure's tets fill less than this share
  /// of the sphere around a surface vertex (kernel/mesh/solid_angle.h;
  /// validation warns below ValidationOptions::sharp_share, 0.1), those
  /// tets leave it, for up to kBluntRounds rounds while some vertex is that
  /// sharp, and only while the structure stays one ball (a round that would
  /// break it is undone). Its convex inner target gives each surface vertex
  /// about half the sphere, so the tets outside a tip are squeezed: on
  /// TetGen and Gmsh brains of the corpus, the tets vsdm map left inverted
  /// sat at a putamen's tips (2.1-5.9 % of the sphere). The budget
  /// (max_share) counts these tets too; when they would put the repair
  /// over it, they stay, and a note says so. `vsdm prepare`: 0.1 unless
  /// --keep-tips (0 here, so that a caller of the library asks for it).
  double blunt_share = 0;
  /// Phase 3's stubs (above): a structure tet held by one face, next to a
  /// tet that left the structure, leaves too. `vsdm prepare --keep-stubs`:
  /// false.
  bool trim_stubs = true;
  /// Called with a short line as each phase starts (may be empty).
  std::function<void(const std::string&)> progress;
};

struct StructureRepairResult {
  std::vector<StructureFacts> before, after;  ///< per structure
  std::vector<RelabelledTet> relabelled;      ///< ascending tet id (each tet at most once)
  std::vector<LabelVolumeChange> volumes;     ///< labels whose tets changed, ascending
  /// Per structure, one line: what phase 3 found and which result it kept.
  std::vector<std::string> notes;
  /// Empty when the labels were changed; otherwise why nothing was.
  std::string refused;
  bool applied() const { return refused.empty(); }
};

/// Repairs every structure's surface by relabelling (the phases above) and
/// writes the new labels into mesh.labels, unless refused. The mesh must be
/// valid (validate_mesh) with positive tets, its boundary one sphere (else
/// no fill is used); label sets disjoint (std::invalid_argument).
/// Deterministic.
StructureRepairResult repair_structures(TetMesh& mesh, const MeshTopology& topo,
                                        const std::vector<std::vector<std::int32_t>>& structures,
                                        const StructureRepairOptions& options);

}  // namespace vsdm
