#pragma once
// Correction method 2 of the paper (section 3.1, step v7), and the same idea
// for OMS vertices (DESIGN.md, hard cases): remove the non-positive tets
// that Correction method 1 cannot reach, by moving *constrained* vertices
// (vertices that must stay on a target surface: OMS on the OTS, IMS on
// their ITS) along their target surface, inside their kernel region.
//
// The paper fits a quadric to the ITS around the kernel region of v_l and
// moves v_l towards the centroid of the part of that quadric inside the
// kernel. Our targets (sphere, ellipsoid) are quadrics themselves, so the
// fitted quadric is the target: v moves to a point of (K(v) intersected
// with the target surface S). K(v) is convex and the target's level
// function (target_level) is convex, so when K(v) has points inside and
// outside the target, each segment from an inside point of K to an outside
// one crosses S inside K. Per constrained vertex v of a non-positive tet:
//
//   P  = approx_kernel_polytope(link half-spaces of v, link_box(v))
//        (an OMS vertex has an open link, so K(v) is unbounded: the box
//        clips it)
//   C  = the volume centroid of P (strictly inside K)
//   trial positions, in binary64:
//     the crossings of S on the segments from C to the vertices of P on the
//       other side of S (bisection, to the last bit),
//     the projection onto S of their mean (the "centroid of the overlapping
//       area" of the paper),
//     the projections onto S of C and of every vertex of P;
//   when none is accepted (K(v) empty, or off S, or refused), the
//   "least-violating" trials: the projections onto S of the exact LP's
//   optimum (kernel/link/exact_lp.h: the point of the box with the largest
//   smallest margin) and of the centroid of v's link vertices.
//
// A trial position p is accepted only when, by exact predicates,
//   (a) the count of non-positive tets of v's ball drops, and (for the
//       trials from K) no tet of the ball that was positive becomes
//       non-positive; the least-violating trials only need the drop;
//   (b) no surface triangle around v (of any ConstrainedSurface) that was
//       strictly positive about its target's star centre stops being so:
//       orientation(centre, a, b, c) == Positive for outward (a, b, c), the
//       exact foldover test of mapping/surface/fold_test.h (so a fold-free surface
//       map stays fold-free);
//   (c) p is on the target: target.distance(p) <= on_target_tolerance *
//       target.size() (binary64; the default 1e-12 is far inside the
//       certificate's 1e-9);
//   (d) the caller's validator (if any) agrees.
// Of the accepted trials, v takes the one leaving the fewest non-positive
// tets in its ball, then the fewest folded triangles around v, then the
// largest smallest tet volume (signed_volume_approx, a tie-breaker only);
// the validator is asked in that order until it agrees.
//
// When v cannot move, its movable link vertices (each along its own
// target) move first, as in method 1's "move each vertex of the polyhedron into its own
// kernel, then retry v": each w takes the trial of K(w) (same generation,
// rules (b) to (d)) that makes no tet of its ball non-positive and raises
// the ball's smallest volume; then v is tried again, and if it still cannot
// move those link moves are undone (bit-identical), so nothing changes for
// nothing.
//
// Rounds alternate with Correction method 1 on the free vertices
// (mapping/volume/correction.h, with fixed = fixed or constrained), as the paper
// says: "otherwise ... we correct the inverted tetrahedron by Correction
// method 1". A round is one method-2 pass, then method 1 when some
// non-positive tet has a free vertex (after its first run, only when the
// method-2 pass before it moved something: a stuck method 1 stays stuck on
// unchanged positions), then the exact census. The loop ends when nothing
// non-positive is left, a round changes nothing, `patience` rounds in a row
// leave no fewer non-positive tets, or after max_rounds (a round whose
// method-1 region step stopped at its share of the budget with seeds left
// counts as neither: the next round goes on with those seeds). The count of
// non-positive tets never rises (both methods are monotone).
//
// Why surface moves come first by default (method1_first = false): the
// non-positive tets left for this stage are those a surface map broke, and
// method 1 spends long stuck rounds on them (relaxing whole neighbourhoods
// of free vertices) before giving up. On a 750k-tet ball whose 15k boundary
// vertices were jittered along the sphere (366 non-positive tets),
// method 2 first repaired everything in 0.08 s without touching a free
// vertex; method 1 first took 596 s and moved 23807 free vertices for the
// same result. Set method1_first for the paper's literal v7 order (method 1
// on the inner vertices, then method 2) when method 1 has not run yet.
//
// Fixed vertices never move. Constrained vertices move only along their own
// target; a constrained vertex that also lies on a triangle of a
// ConstrainedSurface with another target (an IMS touching the OMS) never
// moves here (it would leave the other target). Surfaces may share a target
// (the same TargetSurface object): then their vertices move freely on it.
// Connectivity never changes.
//
// Bounded: the whole run (method-1 runs included) stops when its budget
// (CorrectionBudget, machine-independent work units) is spent, and says so
// (stop); the state it hands on is never worse than its input. The
// least-violating trials use the binary64 maximin point
// (kernel/link/kernel_polytope.h), not the exact LP: a proposal needs no
// exact decision, and the exact rules above accept or refuse it.
//
// Cost: one exact census per round (whole mesh) and, when it runs, one
// call of correct_inversions (which builds its own topology); everything
// else is local to the balls of the constrained vertices of non-positive
// tets (and, for the report of what is left, one kernel analysis per
// movable vertex of a stuck cluster).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kernel/exact/census.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/volume/correction.h"
#include "mapping/volume/jam_breaker.h"
#include "mapping/target/target_surface.h"

namespace vsdm {

/// A surface whose vertices must stay on a target: the OMS (boundary
/// triangles, outward) on the OTS, or one IMS (label_set_surface, outward
/// from the structure) on its ITS. The target must be a SphereTarget or an
/// EllipsoidTarget (std::invalid_argument otherwise).
struct ConstrainedSurface {
  const TargetSurface* target = nullptr;
  std::vector<Triangle> triangles;  ///< global vertex ids, oriented outwards
};

struct SurfaceCorrectionProgress {
  std::size_t round = 0;
  std::size_t non_positive = 0;   ///< after the round (exact census); during it: now
  std::size_t surface_moves = 0;  ///< in this round (so far)
  std::size_t work = 0;           ///< work units spent so far by the run (methods 1 and 2)
  bool in_round = false;          ///< a heartbeat during the round, not its end
  bool method1 = false;           ///< the heartbeat or round end of a Correction method 1 run inside it
  bool jam = false;               ///< the jam breaker's (work: the rounds' plus the breaker's own)
};

struct SurfaceCorrectionOptions {
  /// One entry per vertex: the index of the ConstrainedSurface the vertex
  /// lies on, or -1 for a free vertex (moved by Correction method 1). Every
  /// vertex of a surface's triangles must be constrained or fixed
  /// (std::invalid_argument otherwise: method 1 would move it off its
  /// target).
  std::vector<std::int32_t> surface_of;
  /// One entry per vertex (or empty): non-zero never moves at all.
  std::vector<std::uint8_t> fixed;
  std::size_t max_rounds = 50;
  /// Stop after this many rounds in a row without fewer non-positive tets.
  std::size_t patience = 3;
  /// Run method 1 once before the first round (the paper's v7 order; see
  /// above for why not by default).
  bool method1_first = false;
  /// Options of the Correction method 1 rounds in between (its `fixed` is
  /// filled in: fixed or constrained vertices).
  std::size_t method1_max_rounds = 200;
  /// Its patience (rounds without fewer non-positive tets). Short by
  /// default: a stuck method 1 is usually waiting for a surface move, and
  /// gets another run after each method-2 pass that moved something.
  std::size_t method1_patience = 1;
  /// Its region step (CorrectionOptions::region_share, region_rings,
  /// max_region_vertices).
  double method1_region_share = 0.25;
  std::size_t method1_region_rings = 6;
  std::size_t method1_max_region_vertices = 96;
  /// A trial position must lie within this times target.size() of its
  /// target (binary64 distance).
  double on_target_tolerance = 1e-12;
  /// Extra constraint on a surface move (vertex, proposed position, current
  /// positions of all vertices, the vertex still at its old place): return
  /// false to refuse it. Asked only for trials that passed the exact tests.
  std::function<bool(std::int32_t, const Point3&, const std::vector<Point3>&)> validator;
  /// Called after every round and at every heartbeat (of method 2, and of
  /// the method-1 runs inside the rounds: `method1`).
  std::function<void(const SurfaceCorrectionProgress&)> progress;
  /// Bounds the whole run, method-1 runs included (each gets what is left
  /// of the current stretch and of the cap, and grows by the same rule).
  /// Work units as in correction.h (a trial costs the tets of its ball).
  CorrectionBudget budget;
  /// When no trial repairs a vertex: step it along its surface so that its
  /// non-positive tets become less negative (no new non-positive tet, no
  /// fold; exact rules), and keep going while such steps happen, up to
  /// max_rounds. A descent towards repairs that single moves cannot reach.
  bool descend = true;
  /// The jam breaker (mapping/volume/jam_breaker.h), run once after the
  /// rounds when tets are left (at most jam.max_left; 0: never), unless the
  /// wall-clock guard fired. Its work is its own budget's (jam.budget), not
  /// part of `budget`: the rounds may have spent theirs.
  JamBreakerOptions jam;
};

struct SurfaceCorrectionReport {
  Census before, after;
  std::size_t rounds = 0;
  std::size_t descent_moves = 0;      ///< Goal::Descend steps (not repairs by themselves)
  std::size_t surface_moves = 0;      ///< constrained vertices moved along their target
  std::size_t least_violating_moves = 0;  ///< of which from the least-violating trials (K(v) missed S)
  std::size_t neighbour_moves = 0;    ///< of which link vertices moved to make room for a repair
  std::size_t surface_attempts = 0;   ///< constrained vertices of non-positive tets examined
  std::size_t refused_fold = 0;       ///< trials refused: a surface triangle would fold
  std::size_t refused_validator = 0;  ///< trials refused by the caller's validator
  std::size_t refused_off_target = 0; ///< trials refused: farther than the tolerance from the target
  std::size_t kernel_empty = 0;       ///< attempts whose kernel polytope (binary64) was empty
  std::size_t no_crossing = 0;        ///< attempts whose non-empty kernel lies on one side of the target
  std::size_t shared_vertices = 0;    ///< constrained vertices on surfaces of two targets: never moved here
  std::size_t method1_runs = 0;
  std::size_t method1_moves = 0;      ///< vertex + neighbour + improving + region moves of method 1
  std::size_t work = 0;               ///< work units spent, methods 1 and 2 (CorrectionBudget)
  std::size_t method1_work = 0;       ///< of which in correct_inversions
  std::size_t budget_extensions = 0;  ///< budget stretches granted beyond the first, method-1 runs' included
  std::size_t budget_cap = 0;         ///< the cap the budget could grow to (0: unbounded)
  CorrectionStop stop = CorrectionStop::Done;  ///< why the rounds ended (a method-1 run's budget stop included)
  /// What is left: non-positive tets grouped by shared vertices.
  /// free_vertices counts free (unconstrained, unfixed) vertices,
  /// tets_all_fixed the tets whose four vertices are fixed or constrained,
  /// kernel_* the kernel outcomes of its movable (free or constrained,
  /// unfixed) vertices.
  std::vector<StuckCluster> stuck;
  double seconds = 0.0;
  double method1_seconds = 0.0;       ///< of which in correct_inversions
  /// The jam breaker's run (ran false when it did not run); its work is not
  /// in `work`. `after` and `stuck` include what it did.
  JamBreakerReport jam;
  bool success() const { return after.all_positive(); }
};

/// Runs methods 1 and 2 in place. `topo` must be the topology of `mesh`.
/// std::invalid_argument for wrong sizes (surface_of, fixed, topo),
/// out-of-range surface indices or triangle vertices, a free vertex on a
/// surface triangle, or unsupported (or null) targets.
SurfaceCorrectionReport correct_with_surfaces(TetMesh& mesh, const MeshTopology& topo,
                                              const std::vector<ConstrainedSurface>& surfaces,
                                              const SurfaceCorrectionOptions& options);

/// The convex level function of a sphere or ellipsoid target: < 1 inside,
/// 1 on the surface, > 1 outside (binary64). Sphere: |p - c| / r;
/// ellipsoid: sqrt(sum_i (y_i / a_i)^2) with y = to_local(p). Both are
/// norms about the centre (positively homogeneous of degree 1).
/// std::invalid_argument for other targets.
double target_level(const TargetSurface& target, const Point3& p);

}  // namespace vsdm
