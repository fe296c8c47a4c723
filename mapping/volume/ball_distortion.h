#pragma once
// The distortion of a vertex's ball as Table 1 counts it, for step v9
// (mapping/volume/quality_optimization.h): per tet of the ball, a smooth
// step S(x) = 1 / (1 + exp(-8 (x - 1))) of its mean face-angle error over
// r_angle's threshold 0.3 pi / 3, plus S of its volume-share error over
// r_vol's threshold 0.3 / N (mapping/metrics/volume_distortion.h): about
// the number of the ball's tets that fail the two thresholds. v9's
// tie-breaker between trials of equal scores, and what its polish lowers.
// (A linear sum of the errors, like E_v, lowered r_vol on the brain: it
// spends its moves on tets far over the threshold, which count once.)

#include <cmath>
#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

/// What ball_distortion needs that v's trials do not change, per tet of v's
/// ball (in one_ball order): the model's face angles, and the angle error
/// term of the face opposite v (v's moves leave that face alone).
struct BallDistortionCache {
  struct TetTerms {
    double model[4][3];
    double opposite_err;
    int at;  ///< v's local index: kFaceOpposite[at] is the face opposite v
  };
  std::vector<TetTerms> tets;
};

/// Fills `c` for v's ball at v's position now (any position of v will do:
/// the terms it holds do not depend on it).
void cache_ball_distortion(const TetMesh& mesh, const TetMesh& model, const MeshTopology& topo, std::int32_t v,
                           BallDistortionCache& c);

/// The distortion of v's ball at the positions now, with the cache of v's
/// ball: the same bits as computing every face anew, at 3/8 of the atan2.
/// share0: per tet, the model's volume share; inv_total: 1 / the mapped
/// total volume. The terms are not negative, so the partial sums never
/// fall: once one reaches `bound` it is returned (the whole is at least
/// that much). With `parts`, also its angle and volume terms apart
/// (parts[0], parts[1]; partial when the bound was reached).
double ball_distortion(const TetMesh& mesh, const MeshTopology& topo, const std::vector<double>& share0,
                       double inv_total, std::int32_t v, const BallDistortionCache& c, double bound = INFINITY,
                       double* parts = nullptr);

}  // namespace vsdm
