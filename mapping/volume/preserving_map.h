#pragma once
// Steps v4 and v8 of the paper (section 3.2): the angle- and/or
// volume-preserving mapping. It minimises
//
//   E_v = sum_v [ (1 - mu_v) psi_v E_angle^(B)(v) + mu_v E_vol(v) ]     (Eq. 7)
//   E_angle^(B)(v) = sum over the faces p of the tets of B_v, over their
//                    three angles, of |phi(theta) - theta|               (Eq. 8)
//   E_vol(v) = sum over the tets t of B_v of |phi(V_t)/phi(V_w) - V_t/V_w|  (Eqs. 9, 10)
//
// greedily, as the paper says: one vertex at a time in a random order
// (seeded), moved to the position within its 1-ball that lowers its local
// energy most among a pattern of trial positions (the six axis directions
// and the direction to the centroid of its polyhedron, at a step that
// halves when nothing helps), "until all vertices are not moved". A trial
// position is refused unless every tet of the ball is strictly positive at
// it by exact predicates, so a stage that starts without inverted tets ends
// without them. Fixed vertices never move (v4: the OMS; v8: OMS and IMS),
// so phi(V_w), the volume enclosed by the fixed boundary, stays constant.

#include <cstdint>
#include <functional>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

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
  /// mean edge length around it.
  double min_step = 1e-3;
  std::function<void(std::size_t sweep, std::size_t moves, double energy)> progress;
};

struct PreservingReport {
  std::size_t sweeps = 0, moves = 0;
  std::size_t refused = 0;         ///< trial positions refused by the exact test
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
