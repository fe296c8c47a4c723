#pragma once
// Step v9 (not in the paper; issue 13, docs/quality.md): raise the worst
// elements of a certified map. After v8 every tet is positive, but some are
// near-flat: positive only in binary64, flipped by a float32 export, useless
// for a finite-element solve. This stage is a local max-min optimisation of
// the elements' quality against the model's:
//
//   tet t        score(t) = min( rho(t) / volume_share_floor,
//                                (eta'(t) / eta(t)) / shape_floor )
//                rho the volume-share ratio, eta the mean ratio
//                (mapping/metrics/tet_quality.h), eta' mapped, eta model;
//   triangle f   score(f) = min( area-share ratio / area_share_floor,
//   of a target               smallest corner-angle ratio / angle_floor )
//   surface
//
// so an element meets the floors exactly when its score is at least 1. In
// passes, each vertex of an element scoring below `goal` (worst first) moves
// to the best of a few trial positions when that raises the scores of its
// ball (its tets, and its surface triangles when it is constrained),
// compared by leximin over the scores capped at `goal`: in these passes the
// smallest never falls, so neither does the mesh's. Of the trials that raise them, those
// gaining at least half the best gain of the smallest score compete on the
// distortion of the ball as Table 1 counts it (a smooth count of its tets
// over r_angle's and r_vol's thresholds), the least distortion winning; a
// trial of equal scores and less distortion is taken too. Then polish
// sweeps where the stage moved lower that distortion, with no element
// falling below the smaller of its score and half way from the floors to
// the goal (so none crosses the floors downwards, and the mesh's smallest
// score ends at least at the smaller of its value before v9 and that keep).
//
//   free vertex         trials: the centroid of its link, the kernel
//                       centroid (kernel/link/kernel_polytope.h), the apex
//                       of a regular tet on the face opposite it in its worst
//                       tet, when the volume share holds that tet down the
//                       point that maximises the smallest volume share of
//                       its ball (an LP, kernel/link/kernel_polytope.h), and
//                       points on the way to each;
//   constrained vertex  (OMS on the OTS, IMS on its ITS): the same points
//                       projected onto its target, the projection of the
//                       mean of its surface neighbours, and steps along the
//                       target in eight tangent directions; it slides along
//                       its target inside its kernel, like Correction method
//                       2 (mapping/volume/surface_correction.h).
//
// A trial is accepted only when, by exact predicates (binary64 proposes, the
// exact layer decides), every tet of the ball is strictly positive, and for
// a constrained vertex every surface triangle around it stays strictly
// positive about its target's star centre (the foldover test of
// mapping/surface/fold_test.h) and the point is within on_target_tolerance
// x size of the target. So a certified map stays certified move by move:
// positivity is kept exactly, the surface maps stay fold-free, and OMS and
// IMS vertices stay on their targets. Fixed vertices and vertices on the
// surfaces of two targets never move. Connectivity never changes.
//
// Order: a pass colours its free vertices, then its constrained ones, first-
// fit in the worst-first order (no two vertices of a colour share a tet),
// and visits the colours in turn, the vertices of a colour concurrently; a
// polish sweep likewise. Each visit reads and writes only its own star, so
// the result does not depend on the number of threads.
//
// Work budget: at most max_passes passes and max_visits vertex visits; the
// stage reports when the budget ran out, and always hands on a valid state
// (every accepted move is complete).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/volume/region_lift.h"
#include "mapping/volume/surface_correction.h"

namespace vsdm {

struct QualityOptimizationOptions {
  double volume_share_floor = 0.01;  ///< issue 13: no tet below 1/100 of its share in the model
  double shape_floor = 0.1;          ///< mean ratio at least this share of the model tet's
  double area_share_floor = 0.01;    ///< no surface triangle below 1/100 of its area share
  double angle_floor = 0.05;         ///< no corner angle below this share of the model's
  /// Elements scoring below this are worked on (2: twice the floors, room
  /// for rounding and for the float32 export).
  double goal = 2.0;
  /// One entry per vertex: the index of the ConstrainedSurface the vertex
  /// lies on, or -1 for a free vertex (as SurfaceCorrectionOptions).
  std::vector<std::int32_t> surface_of;
  std::vector<std::uint8_t> fixed;   ///< empty, or one entry per vertex: non-zero never moves
  /// Passes stop at max_passes, or earlier: when a pass moves nothing,
  /// when nothing is below the goal, or when nothing is below the floors and
  /// the pass raised the smallest score by less than min_gain times its
  /// value before the pass (above the floors the passes only buy margin,
  /// more slowly each time).
  /// 40: on our brain and liver the smallest score still rose 1-5 % a pass
  /// after 12 passes, with elements below the floors until pass 22 (liver).
  std::size_t max_passes = 40;
  /// The pass budget grows while it makes progress (as the correction's,
  /// mapping/volume/correction.h): when max_passes passes are spent with
  /// elements still below the floors and fewer of them than when the budget
  /// began, another pass_stretch passes are granted, and so on while each
  /// stretch ends with fewer elements below the floors than it began with,
  /// up to max_passes_cap passes in all (0: 5 x max_passes), and only
  /// while at most half of max_visits is spent (the rest is the polish's).
  /// max_visits bounds the work whatever the passes. On a TetGen head with the brain
  /// inside (323k tets), 40 passes left 40 tets below v9's floors and 15
  /// below 1/100 of their volume share; 200 passes left 8 and 7.
  std::size_t pass_stretch = 20;
  std::size_t max_passes_cap = 0;
  double min_gain = 0.01;
  /// Then sweeps over the vertices v9 moved and their link vertices, each
  /// move lowering the ball's distortion without lowering a capped score:
  /// polish_sweeps of them, and more (up to max_polish_sweeps in all) while
  /// r_angle or r_vol (mapping/metrics/volume_distortion.h, against the
  /// model) is below min_r_angle / min_r_vol (0: no target). The pipeline
  /// sets the targets to v8's figures, so that v9 does not lower Table 1.
  std::size_t polish_sweeps = 2;
  std::size_t max_polish_sweeps = 12;
  double min_r_angle = 0, min_r_vol = 0;
  /// When the polish ends with a figure below its target, it is undone and
  /// run again, guarded (if the visits left allow as many as it took):
  /// while a figure is below its target (measured before each sweep), a
  /// polish move may not raise that figure's terms of the ball's distortion,
  /// so the polish trades only the other figure; once a figure has been
  /// below, it runs to max_polish_sweeps (while it moves), guarding both
  /// when neither is below. Unguarded, the polish of a 215k-tet Gmsh head
  /// raised r_vol 61.2 -> 72.0 % and lowered r_angle 58.2 -> 57.9 %, below
  /// v8's; guarded, 58.5 / 67.6 %.
  bool guard_figures = true;
  /// After the passes, while elements (tets or surface triangles) are below
  /// the floors: the region lift (region_lift.h) of up to this many of them,
  /// worst first, free vertices in space and constrained ones along their
  /// target, before the polish (0: none). On a TetGen head (323k tets) the
  /// passes left 3 tets below the floors at a score of 0.917 for their last
  /// 30 passes.
  std::size_t lift_seeds = 1024;
  /// The lift again, seeded by the elements still below the floors, while a
  /// round lowers their count or raises the smallest score by min_gain or
  /// more, up to this many rounds in all. On a TetGen brain (1.7M tets) the passes left 90
  /// elements below the floors; the rounds left 63, 45, 34, 18, 15 (and
  /// every tet above 1/100 of its volume share; the sixth kept nothing),
  /// where one round of 64 seeds left 68.
  std::size_t lift_rounds = 8;
  std::size_t max_visits = 2000000;  ///< vertex visits in all (the work budget)
  double on_target_tolerance = 1e-12;  ///< times target.size()
  /// Threads (0: every core). The passes and sweeps move the vertices of
  /// one colour of a vertex colouring (kernel/mesh/vertex_colouring.h) at
  /// a time, concurrently: the result is the same bits for any number.
  unsigned threads = 1;
  struct Progress {
    std::size_t pass = 0, visits = 0, moves = 0;  ///< moves: in this pass so far
    /// Elements (tets and triangles) below the floors and the goal, and the
    /// smallest score: after the pass (during it, those of the last pass).
    std::size_t below_floor = 0, below_goal = 0;
    double min_score = 0;
    bool polish = false;  ///< a polish sweep (else a max-min pass)
    bool lift = false;    ///< the region lift (moves: its steps kept)
    bool done = false;    ///< the pass or sweep is complete
  };
  /// After every pass and sweep, and every 4096 visits within one (so that
  /// a long pass is never silent).
  std::function<void(const Progress&)> progress;
};

/// The worst elements of a state, by score.
struct QualityScores {
  double min_tet_score = 0, min_triangle_score = 0;
  std::int32_t worst_tet = -1;
  std::size_t tets_below_floor = 0, tets_below_goal = 0;        ///< score < 1, score < goal
  std::size_t triangles_below_floor = 0, triangles_below_goal = 0;
};

struct QualityOptimizationReport {
  QualityScores before, after;
  std::size_t passes = 0, visits = 0;
  std::size_t pass_extensions = 0;  ///< stretches of pass_stretch passes granted beyond max_passes
  std::size_t free_moves = 0, surface_moves = 0;  ///< all moves (max-min and polish)
  std::size_t polish_moves = 0;                   ///< of which in the polish sweeps
  std::size_t polish_sweeps = 0;                  ///< sweeps run
  std::size_t guarded_sweeps = 0;                 ///< of which guarded (guard_figures)
  bool polish_redone = false;  ///< the first polish ended below a target and was run again, guarded
  /// r_angle and r_vol after the polish (computed when there are targets),
  /// and whether they are still below the targets.
  double r_angle = 0, r_vol = 0;
  bool below_figure_targets = false;
  std::size_t refused_sign = 0;       ///< best trials refused: a tet of the ball would not be positive (exact)
  std::size_t refused_fold = 0;       ///< ... a surface triangle would fold (exact)
  std::size_t refused_off_target = 0; ///< ... farther than the tolerance from the target
  RegionLiftReport lift;              ///< the region lift after the passes (seeds 0: not run)
  bool converged = false;             ///< a pass moved nothing, nothing was below the goal, or min_gain (options)
  bool budget_exhausted = false;      ///< the passes (with their growth) or max_visits ran out first
  /// Tets below the floor before and at or above it after (what was raised).
  std::vector<std::int32_t> raised_tets;
  double seconds = 0;
};

/// Runs v9 in place on `mesh` (every tet strictly positive, same tets as
/// `model`; topo its topology). `surfaces` as for correct_with_surfaces
/// (sphere and ellipsoid targets). std::invalid_argument for mismatched
/// sizes, out-of-range surface indices, a free vertex on a surface triangle,
/// an unsupported target, or a mesh that is not all positive.
QualityOptimizationReport optimize_quality(TetMesh& mesh, const TetMesh& model, const MeshTopology& topo,
                                           const std::vector<ConstrainedSurface>& surfaces,
                                           const QualityOptimizationOptions& options);

/// The report in two lines, as `vsdm map` notes them under v9: the passes,
/// visits, moves and refusals, the budget's growth, the polish; then the
/// smallest scores and the elements below the floors before and after.
std::vector<std::string> quality_notes(const QualityOptimizationReport& r);

}  // namespace vsdm
