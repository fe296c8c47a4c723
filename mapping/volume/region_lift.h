#pragma once
// v9's region lift (issue 13): what the max-min passes of v9 leave below the
// floors. A pass moves one vertex at a time to the best of its trials,
// each vertex's best given where its neighbours are. Where two or three
// free vertices hold the same thin tets between them, each is at its own
// optimum and none moves, though moving them together would raise the
// tets: on a TetGen head (323k tets) the passes stalled for their last 30
// passes at a smallest score of 0.917, two tets under a patch of the
// brain's surface held down by one free vertex and its two free
// neighbours.
//
// The lift moves the free vertices around a seed tet together. For each
// seed (a tet below the floors, worst first, still below when its turn
// comes; with surfaces, a surface triangle too):
//
//   R = the movable free vertices of the tets around the seed's vertices
//   E = the tets around R
//   repeat (at most max_steps):
//     d = the max-min direction: the point of least norm in the convex hull
//         of the gradients (forward differences) of the active elements of
//         E, those within a twentieth of m (the smallest capped score) and
//         those at most a twentieth above the floors, by Frank-Wolfe steps;
//         along d every active element rises at first order (d . g_i is at
//         least |d|^2), and d is 0 when no direction raises them all
//     step along d (at most a twentieth of the seed's mean edge for the
//     vertex that moves most), halving up to 12 times until the capped
//     scores of E, ascending, beat the current ones by leximin (v9's rule:
//     the smallest never falls), no element of E at or above the floors
//     falls below them (the polish's rule: none is traded down across them)
//     and, by exact predicates, every tet of E is strictly positive;
//     when that fails, the same along g, the gradient of a soft minimum of
//     E's capped scores (the scores' gradients weighted by
//     exp(-softness (s - m) / m)); else stop.
//   Why both: where tens of elements sit at the floors around one below
//   them, their pull outweighs its own in g, and a step along g lowers the
//   smallest (on phantom_boundary, at every step size); d cannot. Where d
//   is refused (its first-order gain lost to curvature), g still climbs.
//
// With surfaces (RegionLiftSurfaces, v9's), R also holds the movable
// constrained vertices of those tets (OMS on the OTS, IMS on its ITS), and
// they slide: their gradient loses its component along the target's normal
// and the stepped point is projected onto the target. E then holds the
// surface triangles around them too, with v9's triangle scores, under the
// same leximin and floor rules, and a step is kept only when, for every
// sliding vertex it moved, the caller's exact rules agree (every surface
// triangle around it strictly positive about its target's star centre, the
// point on its target). A surface triangle below the floors is a seed too.
// Why: around a sharp vertex of a structure the passes leave clusters of
// tets and triangles at the floors, each held there by the others; the
// free vertices alone cannot make the room, the structure's vertices must
// spread along their target. On phantom_boundary the passes stalled at a
// smallest score of 0.960 for 40 passes (6 elements below the floors, three
// IMS vertices of a sharp tip), and the lift over the free vertices alone
// kept 2 of 4 regions and left 4 elements below; with the slides it met
// every floor. A slide the rules refuse (a sliver triangle at a sharp
// vertex folds at the smallest slide) goes back, bit for bit, and the step
// is judged without it, asking the rules again about the others, whose
// triangles it shares.
//
// binary64 proposes, the exact layer decides: every kept step leaves every
// tet strictly positive (and, with surfaces, every surface triangle around a
// moved sliding vertex fold-free and the vertex on its target), so a
// certified map stays certified. The totals that the shares divide by are
// held fixed during the lift (as within one of v9's passes); free vertices
// alone leave the mapped total volume as it is. Connectivity never changes.
// Bounded: at most max_seeds regions of max_steps steps each; the
// evaluations are counted.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

/// v9's score of a tet (quality_optimization.h): the smaller of its volume
/// share ratio over volume_share_floor and its mean ratio against the
/// model's over shape_floor; 1 means at the floors. vol is its mapped
/// volume, inv_total one over the mapped total, share0 its model volume
/// share, eta and eta0 its mapped and model mean ratios.
inline double v9_tet_score(double vol, double inv_total, double share0, double eta, double eta0,
                           double volume_share_floor, double shape_floor) {
  const double rho = vol * inv_total / share0;
  const double sigma = eta0 > 0 ? eta / eta0 : 1.0;
  const double a = rho / volume_share_floor, b = sigma / shape_floor;
  return a < b ? a : b;
}

/// Leximin over two ascending score lists: 1 when a beats b by more than
/// rounding (a relative 1e-9) at the first place where they differ, -1 when
/// b beats a, 0 when equal.
int leximin_compare(const std::vector<double>& a, const std::vector<double>& b);

struct RegionLiftOptions {
  double volume_share_floor = 0.01, shape_floor = 0.1;  ///< v9's floors
  double goal = 2.0;              ///< scores are capped here (v9's goal)
  std::size_t max_seeds = 64;     ///< regions tried
  std::size_t max_steps = 60;     ///< ascent steps per region
  double softness = 20.0;         ///< the soft minimum's sharpness
  /// Each step tries the max-min direction first, then the soft minimum's
  /// gradient (false: the gradient alone, the lift before 24 Dec 2026). On
  /// 30 crushed balls (unit sphere, 4^3 cells) with their boundary sliding,
  /// the lift left every element above the floors on all 29 that the exact
  /// census accepts; the gradient alone on 23.
  bool maxmin_direction = true;
};

struct RegionLiftReport {
  std::size_t seeds = 0;        ///< regions tried
  std::size_t kept = 0;         ///< of which at least one step was kept
  std::size_t steps = 0;        ///< steps kept, in all
  std::size_t moved = 0;        ///< distinct vertices moved
  std::size_t slid = 0;         ///< of which along their target (movable 2)
  std::size_t evaluations = 0;  ///< tet scores evaluated (the work)
  std::size_t rounds = 0;       ///< lifts run one after another (v9's rounds; 0 from lift_regions)
};

/// What the lift needs to slide constrained vertices (movable value 2) along
/// their targets; v9 gives its own (quality_optimization.cpp). Every member
/// is required when some vertex slides.
struct RegionLiftSurfaces {
  /// The point of v's target closest to p, and its outward unit normal there.
  std::function<Point3(std::int32_t v, const Point3& p)> project, normal;
  /// The surface triangles around v, as the caller's ids (any numbering).
  std::function<void(std::int32_t v, std::vector<std::int32_t>& out)> triangles;
  /// A triangle's score at the positions now (v9's: 1 at the floors).
  std::function<double(std::int32_t id)> score;
  /// Exact rules for sliding vertex v at its position now: every surface
  /// triangle around it strictly positive about its target's star centre,
  /// and the point on its target within the tolerance.
  std::function<bool(std::int32_t v)> accept;
  /// Seeds besides the tets: surface triangles below the floors, as
  /// (score, id, vertices).
  struct Seed {
    double score;
    std::int32_t id;
    Triangle vertices;
  };
  std::vector<Seed> seeds;
};

/// Runs the lift in place. share0 and eta0: per tet, its model volume share
/// and mean ratio; inv_total: one over the mapped total volume; movable: per
/// vertex, 0 for a vertex that never moves, 1 for a free vertex the lift may
/// move, 2 for one that slides along its target (needs `surfaces`); scores:
/// per tet, its score now, which gives the seeds (the tets below 1 and the
/// surfaces' seeds, ascending, ties by tets first, then by id). `moved`, when
/// given, gets 1 for every vertex moved. std::invalid_argument for sizes that
/// do not match the mesh, a movable value above 2, or a sliding vertex
/// without surfaces.
RegionLiftReport lift_regions(TetMesh& mesh, const MeshTopology& topo, const std::vector<double>& share0,
                              const std::vector<double>& eta0, double inv_total,
                              const std::vector<std::uint8_t>& movable, const std::vector<double>& scores,
                              const RegionLiftOptions& options, std::vector<std::uint8_t>* moved = nullptr,
                              const RegionLiftSurfaces* surfaces = nullptr);

/// For v9's note: "region lift: K of S regions kept (M vertices moved)";
/// empty when no region was tried.
std::string lift_note(const RegionLiftReport& r);

}  // namespace vsdm
