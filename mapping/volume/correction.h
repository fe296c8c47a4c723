#pragma once
// Correction method 1 of the paper (section 3.1, steps v3 and v7): remove
// inverted tets by moving vertices into the kernel regions of their link
// polyhedra.
//
//   for each free vertex v of a non-positive tet:
//     if the link of v is star-shaped (its kernel K(v) has interior):
//       move v into K(v), to its centroid when that is certified inside
//     else:
//       move each free vertex w of the link of v into K(w), then retry v
//     if v still has no kernel: move v to the least-violating position (the
//       exact LP's optimum) when that leaves fewer non-positive tets around v
//       (an extension: the paper stops at the link vertices)
//   when a round leaves as many non-positive tets as before: relax the free
//     vertices of growing neighbourhoods (1 to 3 rings) of each stuck tet
//     together, kept only if the neighbourhood gets better (extension)
//   repeat until no non-positive tet is left or nothing improves
//
// Every position taken is certified strictly inside the kernel by exact
// predicates, so every tet around a moved vertex is strictly positive after
// the move: the number of non-positive tets never rises (each move is also
// checked by an exact census of the touched tets, and undone if it made
// that census worse, which would be a bug). Fixed vertices never move.
// Connectivity never changes.
//
// Why here and not in kernel/: this is a mapping stage (it decides where
// vertices go, under a policy of fixed sets and rounds), built on the
// kernel's exact link geometry (kernel/link/link_kernel.h), which stays free of
// policy.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kernel/exact/census.h"
#include "kernel/link/link_kernel.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

struct CorrectionProgress {
  std::size_t round = 0;
  std::size_t non_positive = 0;  ///< non-positive tets after the round
  std::size_t moves = 0;         ///< vertex moves in the round
};

struct CorrectionOptions {
  /// One entry per vertex: non-zero never moves. Required (the caller
  /// decides; vsdm untangle fixes the boundary by default).
  std::vector<std::uint8_t> fixed;
  std::size_t max_rounds = 200;
  /// Stop after this many rounds in a row without fewer non-positive tets.
  std::size_t patience = 20;
  /// Called after every round (progress on long runs).
  std::function<void(const CorrectionProgress&)> progress;
};

/// A connected group (through shared vertices) of tets left non-positive.
struct StuckCluster {
  std::vector<std::int32_t> tets;
  std::size_t free_vertices = 0;       ///< free vertices among its tets
  std::size_t tets_all_fixed = 0;      ///< tets whose four vertices are fixed: method 1 cannot touch them
  std::size_t kernel_empty = 0, kernel_flat = 0, kernel_thin = 0;  ///< outcomes of its free vertices' kernels
};

struct CorrectionReport {
  Census before, after;
  std::size_t rounds = 0;
  std::size_t vertex_moves = 0;      ///< a vertex of a non-positive tet moved into its kernel
  std::size_t neighbour_moves = 0;   ///< a link vertex moved into its kernel (v not star-shaped)
  std::size_t improving_moves = 0;   ///< least-violating moves (empty kernel, fewer bad tets around v)
  std::size_t region_moves = 0;      ///< neighbourhoods of stuck clusters relaxed together
  std::size_t undone_moves = 0;      ///< certified moves the touched-tet census refused (expected 0)
  std::size_t cached_kernels = 0;    ///< kernel analyses skipped: link unchanged since a failure
  KernelStats kernel;
  std::vector<StuckCluster> stuck;   ///< what is left, and why
  double seconds = 0.0;
  bool success() const { return after.all_positive(); }
};

/// The smallest binary64 signed volume of the tets of v's 1-ball: the
/// tie-breaker of both correction methods (approximate; never a decision).
double min_ball_volume_approx(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v);

/// Groups non-positive tets (ascending ids) into clusters sharing a vertex,
/// and counts per cluster its free vertices (is_free), its tets with no
/// free vertex, and the kernel outcome of each of its movable vertices
/// (movable; every vertex counted once). Shared by methods 1 and 2.
std::vector<StuckCluster> stuck_clusters(const TetMesh& mesh, const MeshTopology& topo,
                                         const std::vector<std::int32_t>& bad_tets,
                                         const std::function<bool(std::int32_t)>& is_free,
                                         const std::function<bool(std::int32_t)>& movable,
                                         KernelStats* stats = nullptr);

/// Runs Correction method 1 in place. std::invalid_argument when `fixed` has
/// the wrong size or an index is out of range (validate first).
CorrectionReport correct_inversions(TetMesh& mesh, const CorrectionOptions& options);

}  // namespace vsdm
