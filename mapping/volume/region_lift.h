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
// comes):
//
//   R = the movable free vertices of the tets around the seed's vertices
//   E = the tets around R
//   repeat (at most max_steps):
//     g = the gradient over R of a soft minimum of E's scores capped at the
//         goal: the scores' gradients (forward differences) weighted by
//         exp(-softness (s - m) / m), m the smallest capped score
//     step along g (at most a twentieth of the seed's mean edge for the
//     vertex that moves most), halving up to 12 times until the capped
//     scores of E, ascending, beat the current ones by leximin (v9's rule:
//     the smallest never falls), no tet of E at or above the floors falls
//     below them (the polish's rule: none is traded down across them) and,
//     by exact predicates, every tet of E is strictly positive; else stop.
//
// binary64 proposes, the exact layer decides: every kept step leaves every
// tet strictly positive, so a certified map stays certified. Only free
// vertices move (no surface map changes), so the mapped total volume that
// the shares divide by stays the same. Connectivity never changes.
// Bounded: at most max_seeds regions of max_steps steps each; the
// evaluations are counted.

#include <cstddef>
#include <cstdint>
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
};

struct RegionLiftReport {
  std::size_t seeds = 0;        ///< regions tried
  std::size_t kept = 0;         ///< of which at least one step was kept
  std::size_t steps = 0;        ///< steps kept, in all
  std::size_t moved = 0;        ///< distinct vertices moved
  std::size_t evaluations = 0;  ///< tet scores evaluated (the work)
};

/// Runs the lift in place. share0 and eta0: per tet, its model volume share
/// and mean ratio; inv_total: one over the mapped total volume; movable: per
/// vertex, non-zero for a free vertex the lift may move; scores: per tet,
/// its score now, which gives the seeds (the tets below 1, ascending, ties
/// by id). `moved`, when given, gets 1 for every vertex moved.
/// std::invalid_argument for sizes that do not match the mesh.
RegionLiftReport lift_regions(TetMesh& mesh, const MeshTopology& topo, const std::vector<double>& share0,
                              const std::vector<double>& eta0, double inv_total,
                              const std::vector<std::uint8_t>& movable, const std::vector<double>& scores,
                              const RegionLiftOptions& options, std::vector<std::uint8_t>* moved = nullptr);

/// For v9's note: "region lift: K of S regions kept (M vertices moved)";
/// empty when no region was tried.
std::string lift_note(const RegionLiftReport& r);

}  // namespace vsdm
