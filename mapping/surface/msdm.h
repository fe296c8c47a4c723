#pragma once
// mSDM, the modified Self-organizing Deformable Model (section 2 of the
// paper): maps a closed genus-0 triangle surface onto a target surface with
// no foldovers, in four steps:
//
//   m1  SDM fit: competitive learning with random control points on the
//       target (mapping/surface/sdm_fit.cpp)
//   m2  foldover removal: Eq. (1) on all vertices, repeated until no face is
//       folded (mapping/surface/foldover_removal.cpp); when it stalls, a
//       convex-combination embedding (mapping/surface/convex_embedding.cpp)
//   m3  landmarks by free-form deformation, then m2 again with the landmarks
//       fixed if needed (mapping/surface/ffd_landmarks.cpp)
//   m4  angle- and area-preserving optimisation, Eqs. (2)-(6), by greedy
//       moves inside each vertex's 1-ring (mapping/surface/angle_area_optimization.cpp)
//
// The surface is (points, triangles): vSDM (steps v1 and v5) calls this on
// the outer surface of a tet mesh and on each internal structure's surface,
// with some vertices locked and with an extra constraint that every move
// must pass (MsdmConstraints::validator), e.g. "tets whose four vertices are
// all on the surface stay positive" (DESIGN.md, hard cases).
//
// After every stage the foldover census (exact for star-shaped targets,
// mapping/surface/fold_test.h) and the distortion figures go into the stage report,
// computed in one place (run_msdm); a stage never starts from a state the
// census flagged without saying so. The final certificate is
// mapping/certificate/surface_certificate.h, to be run on what is written to a file.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/surface/fold_test.h"
#include "mapping/metrics/surface_distortion.h"
#include "mapping/target/target_surface.h"

namespace vsdm {

/// Bad input to run_msdm (not a closed genus-0 surface, bad landmarks, ...):
/// the message says what and where.
class SurfaceInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A feature vertex of the model and its point on the target (section 2:
/// "we manually select the vertices from M_s as feature vertices, and their
/// corresponding points from the target surface"). The point is projected
/// onto the target first; the vertex ends exactly there (bit for bit).
struct Landmark {
  std::int32_t vertex = -1;
  Point3 point{};
};

/// The extra-constraint hook: called for every single-vertex move that m2,
/// m3 and m4 propose, after their own foldover test, with the vertex, its
/// proposed position and the current positions of all vertices (the move not
/// yet applied). Return false to refuse the move (the vertex stays). m1 is
/// not constrained: its positions are provisional. A caller keeping tets
/// with all four vertices on the surface positive checks the exact
/// orientation of those tets with `proposed` in place of `vertex`.
using MoveValidator =
    std::function<bool(std::int32_t vertex, const Point3& proposed, const std::vector<Point3>& positions)>;

struct MsdmConstraints {
  std::vector<Landmark> landmarks;
  /// Vertices that never move (empty, or one flag per vertex). They must
  /// already lie on the target.
  std::vector<std::uint8_t> locked;
  MoveValidator validator;  ///< empty: no extra constraint
  /// Whether m2 (the first foldover removal) asks the validator too. vSDM
  /// turns it off: a fold-free surface map comes first (m1 is unconstrained
  /// and m2 must be free to undo its folds), and the tets m2 leaves
  /// non-positive are the correction stages' (Correction method 2).
  bool validate_m2 = true;
};

/// Step m1 (section 2 and the SDM of ref. [10]): competitive learning.
struct SdmOptions {
  /// Control points = iterations_per_vertex x vertices.
  double iterations_per_vertex = 12.0;
  /// Learning rate epsilon, decaying geometrically from start to end as
  /// log sigma goes from its start to its end.
  double learning_rate_start = 0.6;
  double learning_rate_end = 0.01;
  /// Neighbourhood width sigma(t) in edges (topological distance): it starts
  /// at neighbourhood_start x sqrt(vertices) edges (the edge diameter of a
  /// genus-0 surface grows like sqrt(vertices)) and ends at neighbourhood_end
  /// edges, with sigma^-2 growing linearly in t. The neighbourhood weight is
  /// exp(-d^2 / (2 sigma^2)) for vertices at most 2.5 sigma edges away.
  double neighbourhood_start = 0.5;
  double neighbourhood_end = 1.5;
  /// Share of control points that are landmark points (their feature vertex
  /// wins), when there are landmarks.
  double landmark_share = 0.05;
};

/// Step m2: Eq. (1) sweeps over all vertices until no face is folded.
struct FoldRemovalOptions {
  std::size_t max_sweeps = 3000;
  /// Give up when the folded-face count has not reached a new low for this
  /// many sweeps (iterated smoothing on a closed target eventually drifts
  /// towards a collapsed map; waiting longer does not help then).
  std::size_t stall_sweeps = 400;
};

/// The fallback of step m2 (not in the paper; mapping/surface/convex_embedding.cpp):
/// when Eq. (1)'s sweeps stop with folded faces, a convex-combination
/// (Tutte) embedding of the surface in the plane, carried onto the target by
/// the inverse stereographic projection, fold-free by construction up to
/// rounding and kept only when the exact census finds no folded face. Not
/// tried with locked vertices, with a validator asked in m2, or on a target
/// without a star centre.
struct EmbeddingOptions {
  bool enabled = true;
  /// Outer faces tried, spread over the surface (farthest-point sampling).
  std::size_t candidates = 8;
};

/// Step m3: Sederberg-Parry FFD around each landmark.
struct FfdOptions {
  /// Lattice half-size: lattice_scale times the landmark's distance to its
  /// point, but at most lattice_max_thickness times the target's thickness()
  /// (a lattice must not reach the other side of a thin target), and at
  /// least lattice_min_edges mean edge lengths.
  double lattice_scale = 3.0;
  double lattice_max_thickness = 0.5;
  double lattice_min_edges = 4.0;
  /// Each FFD step moves the landmark by at most this share of the lattice
  /// half-size (several steps when it is far).
  double max_step_share = 0.25;
};

/// Step m4: greedy minimisation of E_s, Eq. (2).
struct AngleAreaOptions {
  double mu_s = 0.5;    ///< Eq. (2): 0 preserves angles only, 1 areas only
  double psi_s = 0.0;   ///< Eq. (2) scale; 0 means default_psi_s(F) = 3 / (pi F)
  std::size_t max_sweeps = 12;
  /// Trial step towards each neighbour and each 1-ring face centroid, as a
  /// share of the way there; it shrinks by step_decay each sweep.
  double step_start = 0.35;
  double step_decay = 0.7;
  double step_min = 0.02;
  /// The floor next to the foldover test (issue 13): a triangle's area share
  /// (its share of the mapped area over its share of the model's) at least
  /// area_floor, and each corner angle at least angle_floor times the
  /// model's. A move never takes a triangle of the 1-ring below the floor
  /// nor makes one below it worse; a vertex on a triangle below it takes the
  /// trial that raises its ring's worst triangle most (max-min), whatever
  /// E_s says. 0 turns a floor off.
  double area_floor = 0.01;
  double angle_floor = 0.05;
  /// Threads that rank the trials of a colour of vertices (0: every core);
  /// the result does not depend on it.
  unsigned threads = 1;
};

/// What one stage did and the state it left, measured in one place.
struct StageReport {
  std::string name;    ///< "m1", "m2", "m2 embedding", "m3", "m2 after m3", "m4"
  std::string title;   ///< "SDM fit", ...
  double seconds = 0.0;
  std::size_t iterations = 0;       ///< control points (m1), sweeps (m2, m4), outer faces tried (m2 embedding), FFD steps (m3)
  std::size_t moves = 0;            ///< vertex moves applied
  std::size_t refused_fold = 0;     ///< moves refused by the foldover test
  std::size_t refused_validator = 0;///< moves refused by the caller's validator
  std::size_t refused_floor = 0;    ///< m4: moves refused by the area and angle floor
  std::size_t floor_moves = 0;      ///< m4: moves that raised a triangle below the floor
  bool converged = true;            ///< the stage reached its goal
  std::vector<std::string> notes;
  FoldCensus folds;                 ///< of the state after the stage
  SurfaceDistortion distortion;     ///< of the state after the stage
  double max_distance = 0.0;        ///< largest vertex distance to the target / target size
  double landmark_max_error = 0.0;  ///< largest landmark distance to its point / target size
};

struct MsdmOptions {
  std::uint64_t seed = 1;
  SdmOptions m1;
  FoldRemovalOptions m2;
  EmbeddingOptions m2_embedding;
  FfdOptions m3;
  AngleAreaOptions m4;
  bool run_m4 = true;
  /// Called after each stage with its report (progress output).
  std::function<void(const StageReport&)> on_stage;
};

struct MsdmResult {
  std::vector<Point3> points;       ///< the mapped positions, model vertex order
  std::vector<StageReport> stages;
  /// The model's triangles were oriented inwards; the stages used them
  /// reversed (the caller's triangles are untouched).
  bool reversed_orientation = false;
  /// Projected landmark points (where each landmark vertex ended).
  std::vector<Landmark> landmarks;
  double psi_s = 0.0;               ///< the psi_s used (after the default)
  /// No folded face after the last stage (exact for star-shaped targets).
  bool fold_free = false;
  std::string failure;              ///< why not, when not
};

/// Checks that (points, triangles) is one closed, manifold, oriented genus-0
/// surface with every vertex in a triangle and finite coordinates, and
/// whether its triangles are oriented outwards (by the sign of the enclosed
/// volume). Throws SurfaceInputError with a clear message otherwise.
/// Returns true when the triangles are oriented inwards.
bool check_genus0_surface(const std::vector<Point3>& points, const std::vector<Triangle>& triangles);

/// Runs m1, m2, m3 (when there are landmarks) and m4 (unless disabled).
/// Throws SurfaceInputError for bad input; never claims a certificate (see
/// mapping/certificate/surface_certificate.h).
MsdmResult run_msdm(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                    const TargetSurface& target, const MsdmConstraints& constraints, const MsdmOptions& options);

}  // namespace vsdm
