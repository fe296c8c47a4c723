#pragma once
// The four mSDM stages as separate functions over one shared, immutable
// problem description, for run_msdm (mapping/surface/msdm.h) and for tests. Each
// stage moves the positions x in place and records what it did in the
// StageReport's counters (iterations, moves, refusals, notes, converged);
// the foldover census and the figures are filled by run_msdm, not here.

#include <cstdint>
#include <vector>

#include "mapping/surface/fold_test.h"
#include "mapping/surface/msdm.h"
#include "mapping/metrics/surface_distortion.h"
#include "mapping/surface/surface_rings.h"

namespace vsdm {

struct SurfaceMapProblem {
  /// triangles must be oriented outwards; landmarks are projected onto the
  /// target here. Throws SurfaceInputError for bad landmarks or locks.
  SurfaceMapProblem(const std::vector<Point3>& model_points, std::vector<Triangle> outward_triangles,
                    const TargetSurface& target, const MsdmConstraints& constraints);

  const TargetSurface& target;
  std::vector<Point3> model;           ///< the model's own positions
  std::vector<Triangle> triangles;     ///< oriented outwards
  SurfaceRings rings;
  std::vector<FaceShape> original;     ///< the model's angles and areas
  FoldTest fold;
  std::vector<Landmark> landmarks;     ///< points on the target
  std::vector<std::uint8_t> locked;    ///< the caller's locks, one per vertex
  std::vector<std::uint8_t> is_landmark;
  MoveValidator validator;
  double model_mean_edge = 0.0;

  std::size_t num_vertices() const { return model.size(); }
  /// Whether any face of R_v would be folded with v at y (the others at x).
  bool ring_folds(std::int32_t v, const Point3& y, const std::vector<Point3>& x) const;
  /// The caller's validator (true when there is none).
  bool validator_accepts(std::int32_t v, const Point3& y, const std::vector<Point3>& x) const {
    return !validator || validator(v, y, x);
  }
  /// The mean edge length of the surface at positions x.
  double mean_edge(const std::vector<Point3>& x) const;
};

/// m1: fits the model to the target by competitive learning, then projects
/// every vertex onto it. Locked vertices stay.
void sdm_fit(const SurfaceMapProblem& problem, std::vector<Point3>& x, const SdmOptions& options, Rng& rng,
             StageReport& report);

/// m2: Eq. (1) on every vertex that is not fixed (locked, and landmarks when
/// landmarks_fixed), repeated until no face is folded or max_sweeps.
void remove_foldovers(const SurfaceMapProblem& problem, std::vector<Point3>& x, const FoldRemovalOptions& options,
                      bool landmarks_fixed, StageReport& report);

/// The fallback of m2: the surface afresh by a convex-combination embedding
/// and the inverse stereographic projection, tried from several outer faces;
/// x is replaced only by a candidate with no folded face (exact census), and
/// report.converged says whether it was.
void embed_convex(const SurfaceMapProblem& problem, std::vector<Point3>& x, const EmbeddingOptions& options,
                  StageReport& report);

/// m3: moves every landmark exactly onto its point by FFD steps; the other
/// vertices inside each lattice follow and are projected back onto the target.
void move_landmarks_ffd(const SurfaceMapProblem& problem, std::vector<Point3>& x, const FfdOptions& options,
                        StageReport& report);

/// m4: greedy minimisation of E_s (Eq. (2)); a move is refused when it would
/// fold a face of the 1-ring (the exact test for star-shaped targets) or when
/// the validator refuses it. Locked vertices and landmarks stay.
void optimize_angle_area(const SurfaceMapProblem& problem, std::vector<Point3>& x, const AngleAreaOptions& options,
                         double psi_s, Rng& rng, StageReport& report);

}  // namespace vsdm
