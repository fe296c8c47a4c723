#pragma once
// Steps v4 and v8 of the paper (section 3.2): the angle- and/or
// volume-preserving mapping. It minimises
//
//   E_v = sum_v [ (1 - mu_v) psi_v E_angle^(B)(v) + mu_v E_vol(v) ]     (Eq. 7)
//   E_angle^(B)(v) = sum over the faces p of the tets of B_v, over their
//                    three angles, of |phi(theta) - theta|               (Eq. 8)
//   E_vol(v) = sum over the tets t of B_v of |phi(V_t)/phi(V_w) - V_t/V_w|  (Eqs. 9, 10)
//
// greedily, as the paper says: one vertex at a time, moved to a position
// within its 1-ball that lowers its local energy (the terms of Eq. (7) that
// depend on its position), "until all vertices are not moved". A trial
// position is refused unless every tet of the ball is strictly positive at
// it by exact predicates, so a stage that starts without inverted tets ends
// without them. Fixed vertices never move (v4: the OMS; v8: OMS and IMS),
// so phi(V_w), the volume enclosed by the fixed boundary, stays constant.
//
// How it is fast (issue 14), each part keeping the paper's energy as the
// judge of every move:
// - Order: the free vertices are coloured so that no two of a colour share
//   a tet (kernel/mesh/vertex_colouring.h); a sweep visits the colours in a
//   seeded random order and the vertices of one colour concurrently. A move
//   reads and writes only its own 1-ball, so the result is that of visiting
//   them one at a time, and it is the same for any number of threads.
// - Incremental energies: the angle error of every face and the volume term
//   of every tet are kept for the current positions and updated by each
//   move, so the energy at the current position costs no trigonometry; each
//   face through the vertex is evaluated once per trial (it lies in two
//   tets of the ball, which count it twice, as Eq. (8) does).
// - The exact test rides on the volume: the determinant computed for
//   Eq. (10) comes with CGAL's semi-static error bound
//   (kernel/exact/orientation_filter.h), and only the tets the bound cannot
//   decide go to the exact predicate.
// - Search: the paper's pattern of seven trials by default (below), or the
//   steepest-descent directions of the local energy,
//   of its angle terms and of its volume terms, at the vertex's step h, the
//   best taken; when none lowers the energy, the first at h/2, then the
//   direction to the centroid of the polyhedron at h: three to five trials
//   a visit, each direction worth more than an axis. The pattern is the six
//   axis directions and the centroid direction at h, the best taken; it is
//   the default because the gradient search, faster per visit, ends with a
//   lower r_angle on the default phantom (76.2 % against 80.2 % after v8). Either way the step grows by half after
//   a move and halves after a visit without one.

#include <cstdint>
#include <functional>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

/// How a vertex looks for a better position.
enum class PreservingSearch {
  Gradient,  ///< the descent directions of the energy and of its two terms; then h/2; then the centroid
  Pattern,   ///< the best of seven trials: +-x, +-y, +-z and towards the centroid of the polyhedron (default)
};

struct PreservingOptions {
  double mu_v = 0.5;           ///< Eq. (7): 0 angle-preserving, 1 volume-preserving (paper: 0.5)
  /// Eq. (7)'s scaling factor. 0 (default): chosen at the start so that
  /// both terms have the same mean over the mesh (the paper: "to adjust the
  /// ranges of the two error terms").
  double psi_v = 0.0;
  std::vector<std::uint8_t> fixed;  ///< one entry per vertex; non-zero never moves
  std::uint64_t seed = 1;
  std::size_t max_sweeps = 30;      ///< a sweep visits every free vertex once
  /// A vertex stops moving when its step falls below this fraction of the
  /// mean edge length around it (measured at its first visit).
  double min_step = 1e-3;
  PreservingSearch search = PreservingSearch::Pattern;
  /// Threads that move the vertices of a colour (0: every core). The result
  /// does not depend on it.
  unsigned threads = 1;
  std::function<void(std::size_t sweep, std::size_t moves, double energy)> progress;
};

struct PreservingReport {
  std::size_t sweeps = 0, moves = 0;
  std::size_t trials = 0;          ///< trial positions evaluated
  std::size_t refused = 0;         ///< trial positions refused by the exact test (a tet of the ball not positive)
  std::size_t exact_calls = 0;     ///< orientations the filter could not decide (sent to the exact predicate)
  std::size_t colours = 0;         ///< colour classes of the free vertices
  unsigned threads = 1;            ///< threads used
  double psi_v = 0.0;              ///< the scaling factor used
  double energy_before = 0.0, energy_after = 0.0;  ///< E_v of Eq. (7)
  bool converged = false;          ///< a sweep moved nothing
};

/// Moves the free vertices of `mapped` (same tets as `original`). The
/// caller runs the exact census after the stage; this stage never makes a
/// positive tet non-positive. std::invalid_argument for mismatched meshes.
PreservingReport preserve_angles_volumes(TetMesh& mapped, const TetMesh& original, const MeshTopology& topo,
                                         const PreservingOptions& options);

}  // namespace vsdm
