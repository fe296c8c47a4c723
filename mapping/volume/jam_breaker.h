#pragma once
// The jam breaker of steps v3/v7 (issue 12): what Correction methods 1 and 2
// leave when they stop with a few non-positive tets ("no moves", patience
// or budget spent). Methods 1 and 2 move one vertex at a time into its
// kernel (or along its target inside it); a jam is a cluster where every
// movable vertex's kernel is empty until some *other* vertex moves first,
// and the single-vertex least-violating moves, the Jacobi and maximin
// region sweeps of method 1 and the descent steps of method 2 all stall.
//
// The breaker moves many vertices at once. For each non-positive tet t0
// (ascending ids, a few passes while the count falls):
//
//   for k = 1, 2, ..., max_rings (and at most max_region_vertices):
//     R = the movable vertices within k rings of t0's vertices (rings grow
//         through every vertex, fixed or not, so a region reaches past a
//         constrained surface)
//     minimise, in binary64, over the positions of R (free vertices in
//     space, sliding vertices along their target: tangent steps, then the
//     target's projection), the untangling energy of Garanzha, Kaporin,
//     Kudryavtseva, Protais, Ray and Sokolov ("Foldover-free maps in 50
//     lines of code", ACM TOG 2021) over every tet around R:
//         f(J) = tr(J^T J) / chi(det J, eps)^(2/3) + lambda (det^2 J + 1) / chi(det J, eps),
//         chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2,
//     J the Jacobian from a reference tet to the tet (its own shape for a
//     positive tet, its mirror image for an inverted one, a regular tet of
//     the local mean volume for a flat or nearly flat one, its vertices'
//     positive tets giving that volume); chi keeps f finite for inverted
//     tets, and eps falls with the smallest det as in the paper. Each
//     positive surface triangle around a sliding vertex adds the tet
//     (star centre, triangle) with its own shape as reference: the barrier
//     that keeps the surface triangulation fold-free. L-BFGS, Armijo
//     backtracking, steps at most half a mean edge.
//     keep the new positions only if, by exact predicates, the count of
//     non-positive tets among the tets around R strictly falls, and the
//     caller's slide rules (on target, no fold, validator) accept them;
//     the sliding vertices the rules refuse go back to their old places
//     (bit for bit) and stay there, and the verdict is taken again with
//     the others as they are; when the count then does not fall, the rest
//     of R is minimised again around them from where it is, and judged
//     again (at most kRuleAttempts verdicts); else restore R bit for bit.
//     Why minimise again: the rules know things the energy does not (vsdm
//     map's surface floor of issue 13 is the validator of method 2), and a
//     region's optimum places its free vertices for the slides it made. On
//     brain_gmsh_2 (Gmsh) the optimum of every region around the last 4
//     tets had none left, the floor refused 2-6 of its 10-70 slides, and
//     with those put back alone every region kept at least 4; minimised
//     again around them, the first region cleared all 4. Why judge as it
//     is first: minimising again is not always better; on brain_boundary
//     the regions of its third attempt's last 12 tets cleared them as they
//     were and, minimised again, cleared none.
//
// The count of non-positive tets of the mesh is therefore monotone: it only
// changes by a kept region, which lowers it. A non-positive tet with no
// movable vertex is counted (unreachable) and never touched. Connectivity
// never changes; fixed vertices never move.
//
// Bounded: work is counted in CorrectionBudget units (one per exact tet
// orientation or triangle test, kEnergyWorkPerElement per element energy
// and gradient), in its own WorkMeter (it grows while the count falls, as
// for methods 1 and 2), so a run stops at the same place on every machine.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/volume/correction.h"

namespace vsdm {

/// What the breaker may do with a vertex.
enum class JamRole : std::uint8_t {
  Fixed,  ///< never moves
  Free,   ///< moves in space
  Slide,  ///< moves along its target surface (JamSlideRules)
};

/// A triangle of a constrained surface whose orientation about `centre`
/// (orientation(centre, a, b, c)) is positive and must stay so.
struct JamFace {
  Point3 centre;
  Triangle tri;
};

/// How sliding vertices move and what makes their moves acceptable; the
/// caller (method 2) owns the targets and the rules. Every member is
/// required when some vertex has JamRole::Slide.
struct JamSlideRules {
  /// The point of v's target closest to p.
  std::function<Point3(std::int32_t v, const Point3& p)> project;
  /// The outward unit normal of v's target at (the point closest to) p.
  std::function<Point3(std::int32_t v, const Point3& p)> normal;
  /// Appends the positive surface triangles around v (the fold barrier).
  std::function<void(std::int32_t v, std::vector<JamFace>& out)> faces;
  /// The exact rules, asked after a region passed the tet count: the mesh
  /// holds the new positions, `old[i]` was the position of `moved[i]` (the
  /// sliding vertices that moved). Returns the moved vertices that break a
  /// rule (empty: keep them all); the breaker puts those back and asks
  /// again (the tet count first). May change positions while it works, but
  /// must leave the new ones in place.
  std::function<std::vector<std::int32_t>(const std::vector<std::int32_t>& moved, const std::vector<Point3>& old)> accept;
};

struct JamBreakerOptions {
  /// Runs only when at most this many tets are non-positive (0: never):
  /// a jam, not a tangle (a tangle is methods 1 and 2's work).
  std::size_t max_left = 2000;
  /// Region growth per seed tet: rings and movable vertices.
  std::size_t max_rings = 4;
  std::size_t max_region_vertices = 300;
  /// Passes over the tets left, while a pass lowers the count.
  std::size_t passes = 4;
  /// eps updates (outer) and L-BFGS iterations per update (inner).
  std::size_t outer_iterations = 30;
  std::size_t inner_iterations = 100;
  /// Work units one region's optimisation may spend.
  std::size_t region_work = 20'000'000;
  /// The volume term's weight (Garanzha et al.'s lambda).
  double lambda = 1.0;
  /// Its own budget: 1e8 units (about 10 s), growing by 1e8 while the
  /// count falls, up to 3e8 (v7 runs up to three times in `vsdm map`).
  CorrectionBudget budget{100'000'000, 0.0, 20'000'000, 300'000'000, 100'000'000};
};

struct JamBreakerProgress {
  std::size_t pass = 0;
  std::size_t regions_tried = 0;
  std::size_t non_positive = 0;  ///< now (exact)
  std::size_t work = 0;
};

struct JamBreakerReport {
  bool ran = false;                 ///< false: nothing left, or more than max_left
  std::size_t before = 0, after = 0;  ///< non-positive tets (exact)
  std::size_t unreachable = 0;      ///< non-positive tets left with no movable vertex
  std::size_t passes = 0;
  std::size_t regions_tried = 0;    ///< optimisations run (each ring of each seed)
  std::size_t regions_kept = 0;     ///< of which kept (the count fell)
  std::size_t regions_refused_count = 0;  ///< refused: the exact count of the first optimum did not fall
  std::size_t regions_refused_rules = 0;  ///< refused by the slide rules (or by the count once minimised around what they sent back)
  std::size_t rule_resolves = 0;    ///< of the kept regions: minimised again around vertices the rules sent back
  std::size_t vertices_moved = 0;   ///< over the kept regions
  std::size_t slides = 0;           ///< of which sliding vertices
  std::size_t work = 0;
  std::size_t budget_extensions = 0;
  CorrectionStop stop = CorrectionStop::Done;
  double seconds = 0.0;
};

/// Work units per element (tet or fold barrier) per energy-and-gradient
/// evaluation: about four exact filtered orientations' worth of binary64.
constexpr std::size_t kEnergyWorkPerElement = 4;

/// Runs the breaker in place. `role` has one entry per vertex; `topo` is
/// the topology of `mesh`. std::invalid_argument for wrong sizes, or a
/// sliding vertex without the rules.
JamBreakerReport break_jams(TetMesh& mesh, const MeshTopology& topo, const std::vector<JamRole>& role,
                            const JamSlideRules& slides, const JamBreakerOptions& options,
                            const std::function<void(const JamBreakerProgress&)>& progress = {});

/// One line for a stage's notes: what the breaker did.
std::string jam_note(const JamBreakerReport& r);

// The global untangler of vsdm map's last resort (issue 13; from each v5-v7
// attempt's v6 output when the final corrections leave tets): the same energy and
// loop as the breaker's regions, over every free vertex of the mesh at
// once, the constrained vertices fixed. Where the breaker starts from each
// tet's own shape (a jam's neighbourhood is already good), this one aims
// every tet at the shape it has in a reference mesh of the same
// connectivity (vsdm map: the aligned model), since after v6 thousands of
// tets are non-positive and the positive ones around them are no shape to
// keep. On a 3-pyramid TetGen kidney (87,697 tets), v6 left 3,453-3,863
// non-positive tets; methods 1 and 2 took them to 56-259 and jammed there
// in each of three v5 attempts, while this, at vsdm map's work cap, took
// the first attempt's 3,863 to 30 (18 s on 2 threads) and v7 cleared them.
//
// The result is kept only if, by exact predicates, fewer tets of the mesh
// are non-positive than before; else every position is restored bit for
// bit. So the count never rises, and the fixed vertices never move.
// Bounded by its own work meter (kEnergyWorkPerElement units per element
// and evaluation, the exact counts one unit per tet).

struct UntangleOptions {
  std::size_t outer_iterations = 30;  ///< eps updates
  std::size_t inner_iterations = 100; ///< L-BFGS iterations per update
  double lambda = 1.0;                ///< the volume term's weight
  /// Work units in all (0: unbounded), and a wall-clock guard (0: none);
  /// progress every `heartbeat` units.
  std::size_t work = 0;
  double seconds = 0.0;
  std::size_t heartbeat = 20'000'000;
  /// Threads for the energy (0: every core); the result does not depend on it.
  unsigned threads = 1;
};

struct UntangleReport {
  std::size_t before = 0, after = 0;  ///< non-positive tets of the mesh (exact)
  bool kept = false;                  ///< the minimum was kept (after < before)
  std::size_t free_vertices = 0, elements = 0;
  std::size_t outer_iterations = 0;   ///< eps updates run
  double detmin = 0.0;                ///< the smallest det J at the end (reference to map)
  std::size_t work = 0;
  std::optional<CorrectionStop> stop; ///< set when the budget or the guard ended it
  double seconds = 0.0;
};

struct UntangleProgress {
  std::size_t outer = 0;  ///< eps updates so far
  double detmin = 0.0;
  std::size_t work = 0, cap = 0;
};

/// Untangles `mesh` in place: fixed[v] != 0 never moves. `reference` has
/// the mesh's tets (same count and order), meant positive in its own
/// points (an inverted one is aimed at; the exact verdict still keeps the
/// count from rising). std::invalid_argument for wrong sizes or a
/// reference tet that is flat.
UntangleReport untangle_free_vertices(TetMesh& mesh, const MeshTopology& topo, const std::vector<std::uint8_t>& fixed,
                                      const TetMesh& reference, const UntangleOptions& options,
                                      const std::function<void(const UntangleProgress&)>& progress = {});

/// One line for a stage's notes: what the untangler did.
std::string untangle_note(const UntangleReport& r);

}  // namespace vsdm
