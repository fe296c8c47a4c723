#pragma once
// vSDM, the volumetric Self-organizing Deformable Model (section 3 of the
// paper), steps v1-v8, end to end:
//
//   align  similarity transform of the model into the outer target (the
//          paper assumes the OTS covers the initial model)
//   v1     mSDM of the OMS onto the OTS (m1, m2, m4)
//   v2     relaxation of the other vertices (discrete harmonic map)
//   v3     Correction method 1, then method 2 for OMS vertices along the OTS
//   v4     angle- and volume-preserving mapping, OMS fixed
//   v5     per IMS: inner target (automatic: PCA of the mapped IMS; or
//          given), then mSDM of the IMS onto its ITS
//   v6     relaxation of the inner vertices, OMS and IMS fixed
//   v7     Correction methods 1 and 2 (IMS along their ITS, OMS along the OTS)
//   v8     angle- and volume-preserving mapping, OMS and IMS fixed
//   v9     (not in the paper; issue 13) max-min quality optimisation of the
//          worst tets and surface triangles, OMS and IMS vertices sliding
//          along their targets (mapping/volume/quality_optimization.h); kept
//          only if the map certifies after it whenever it did before
//
// After every step the exact census of the tets (and from v1 on the exact
// foldover census of the OMS about the OTS centre, from v5 on of each IMS
// about its ITS centre) goes into the step's report, with its timing.
//
// Constraint kept throughout the surface stages: a tet whose four vertices
// are all constrained (OMS, or OMS and IMS) has a sign that only the
// surface maps decide (DESIGN.md, hard cases), so every m4 move is refused
// when it raises the number of non-positive such tets around the moving
// vertex. m1 and m2 are unconstrained (m1's positions are provisional, and
// m2 must be free to undo m1's folds: a fold-free surface map comes first);
// v3/v7 repair the tets they leave non-positive by method 2.
//
// vSDM never changes connectivity: the result has the model's vertices in
// the same order, the same tets and labels; only positions change. This
// module certifies nothing; the caller writes the result, reads it back and
// runs mapping/certificate/map_certificate.h on what it read.

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/exact/census.h"
#include "kernel/repair/chords.h"
#include "kernel/mesh/tet_mesh.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/surface/fold_test.h"
#include "mapping/target/inner_target.h"
#include "mapping/surface/msdm.h"
#include "mapping/metrics/surface_distance.h"
#include "mapping/metrics/volume_distortion.h"
#include "mapping/volume/correction.h"
#include "mapping/volume/preserving_map.h"

namespace vsdm {

/// Input the pipeline cannot map (labels missing, a structure touching the
/// outer surface, not genus 0, inner targets that do not fit, ...): the
/// message says what and how to fix it.
class VsdmInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One internal structure and the inner target it is mapped onto.
struct InnerTargetSpec {
  std::vector<std::int32_t> labels;  ///< model labels of the structure (usually one)
  bool automatic = true;             ///< the paper's LT from the IMS distribution after v4
  EllipsoidPose pose;                ///< when not automatic: the ellipsoid, in target coordinates
};

/// The target volume: an outer sphere or ellipsoid holding the inner ones.
struct VolumeTargetSpec {
  bool sphere = true;      ///< outer is a sphere (pose.axes all equal, rotation ignored)
  EllipsoidPose outer;     ///< centre, semi-axes (radius), rotation
  std::vector<InnerTargetSpec> inner;
};

/// The similarity transform x -> scale (x - from) + to applied to the model
/// before v1 (no rotation).
struct Alignment {
  Point3 from{0, 0, 0};    ///< the model's OMS centroid
  Point3 to{0, 0, 0};      ///< the outer target's centre
  double scale = 1.0;
  Point3 apply(const Point3& x) const;
};

struct VsdmOptions {
  std::uint64_t seed = 1;
  double mu_v = 0.5;                 ///< Eq. (7)
  /// The model after alignment fits in this share of the outer target.
  double fill = 0.95;
  /// Relative clearance kept between automatic inner targets and between
  /// them and the outer one.
  double inner_margin = 0.05;
  /// v5: after the PCA targets are made to fit, each automatic one is moved
  /// and resized so that the shell between it and the outer target has room
  /// in proportion to the model's (fit_inner_targets_to_shell, issue 13).
  bool inner_shell_fit = true;
  /// When v7 leaves non-positive tets: v7 again from v6's output with the
  /// free vertices on the wrong side of an IMS or of the OMS moved across it
  /// (mapping/volume/side_check.h), keeping the run that leaves fewer.
  bool side_check = true;
  /// A last resort, when the final corrections still leave non-positive
  /// tets: from each v5-v7 attempt's v6 output, a global untangling of every
  /// free vertex, each tet aiming at the model's shape
  /// (untangle_free_vertices, mapping/volume/jam_breaker.h), and v7 again
  /// (per attempt the run that leaves fewer); then v8 and the final
  /// corrections again, and the map that leaves fewer is kept. A map that
  /// certifies without it never reaches it. Its work bound: this many
  /// units per tet.
  bool global_untangle = true;
  std::size_t untangle_work_per_tet = 10'000;
  std::size_t preserving_sweeps = 12;  ///< v4 and v8 (most of the gain comes in the first ten)
  PreservingSearch preserving_search = PreservingSearch::Pattern;  ///< v4 and v8 (the paper's; Gradient lowers r_angle on the phantom)
  /// Threads (0: every core this process may use): the colour classes of
  /// v4/v8, the census and the Table 1 figures, and the v5 mSDMs of separate
  /// IMSs run on this many. Results do not depend on it.
  unsigned threads = 0;
  /// When v7 leaves non-positive tets, v5-v7 run again from the state after
  /// v4 with other mSDM seeds, up to this many attempts in all; the attempt
  /// with the fewest non-positive tets is kept (each is in the stage list).
  std::size_t inner_attempts = 3;
  /// After v8, while tets are left, up to this many rounds of: the
  /// correction (v7, or v3 without inner structures) again from v8's
  /// output, undone when it lowers nothing, then v8 again with its free
  /// vertices in another seeded order. 0: none, the paper's order. Only a
  /// map that does not certify after v8 runs them.
  std::size_t final_corrections = 4;
  /// v9: passes of the quality optimisation (0: no v9) and its goal (the
  /// elements scoring below it are worked on; 1 means "at the floors").
  std::size_t quality_passes = 40;
  double quality_goal = 2.0;
  MsdmOptions msdm;                  ///< v1 and v5 (seed and on_stage are set per call)
  /// The work bound of each correction step (v3, and v7 per attempt):
  /// machine-independent units (mapping/volume/correction.h), about 20 s of
  /// one core here, and a wall-clock guard of last resort. A step that
  /// spends it says so in its notes and hands on what it has (never more
  /// non-positive tets than it got).
  CorrectionBudget correction_budget{200'000'000, 120.0, 20'000'000};
  /// The growth of that budget (CorrectionBudget::max_work): while each
  /// stretch of correction_budget.work units ends with fewer non-positive
  /// tets, the step goes on, up to correction_budget.work plus this many
  /// units per tet of the mesh (issue 12: v7 on a 515k-tet head spent
  /// 2e8 units in 3.6 s with the count still falling). 0: no growth.
  std::size_t correction_work_per_tet = 4000;
  /// When a correction step (v3, a v7 attempt) leaves at least one and at
  /// most this many non-positive tets, it runs once more from its input
  /// with another strategy (method 1's regions unshared,
  /// SurfaceCorrectionOptions::method1_region_share 1) and a budget of its
  /// own, and keeps the run that leaves fewer (0: never).
  std::size_t correction_retry_max_left = 500;
  /// Progress: step name ("v1", ...), fraction of the step done (0..1, or
  /// -1 when unknown), a short text.
  std::function<void(const std::string&, double, const std::string&)> progress;
  /// Called after every step with its report and the positions it left
  /// (tests check each step's contract through it).
  std::function<void(const struct VsdmStage&, const TetMesh&)> on_stage;
};

/// What one step did and the state it left.
struct VsdmStage {
  std::string name;                  ///< "align", "v1", ..., "v8"
  std::string title;
  double seconds = 0.0;               ///< the step itself
  double census_seconds = 0.0;       ///< the censuses after it (exact, foldover, constrained tets)
  double cpu_seconds = 0.0;          ///< CPU time of the step, all threads (about seconds x threads busy)
  Census census;                     ///< exact, of every tet, after the step
  bool has_oms_folds = false;
  FoldCensus oms_folds;              ///< exact, OMS about the OTS centre
  std::vector<FoldCensus> ims_folds; ///< per IMS about its ITS centre (from v5 on)
  /// Non-positive tets whose four vertices are constrained (OMS/IMS).
  std::size_t constrained_non_positive = 0;
  std::size_t moves = 0;
  /// Quality after the step (binary64 figures, docs/quality.md): the
  /// smallest mean ratio, the smallest volume-share ratio against the model,
  /// and the tets whose volume share is below 1/100 of the model's.
  double min_mean_ratio = 0, min_volume_share = 0;
  std::size_t volume_share_below_floor = 0;
  double energy_before = 0, energy_after = 0;  ///< v4, v8: E_v of Eq. (7)
  std::vector<std::string> notes;
  std::vector<StageReport> msdm;     ///< v1, v5: the mSDM stages
};

/// The paper's Table 1 for one run.
struct Table1 {
  std::size_t inverted = 0;                  ///< IT: non-positive tets of the result
  std::vector<SurfaceDistance> e_d;          ///< per IMS, in the model's units
  VolumeDistortion before_v8, after_v8;      ///< r_angle, r_vol (and per-tet errors after)
  /// After v9 (the result's figures; equal to after_v8 when v9 did not run).
  VolumeDistortion final_figures;
};

struct VsdmResult {
  TetMesh mapped;                    ///< target coordinates
  /// The model's chords and tets with four IMS vertices, per structure, and
  /// those of the outer boundary (kernel/repair/chords.h, with the boundary):
  /// outer ones are the likeliest to stay non-positive.
  Chords chords;
  Alignment alignment;
  std::vector<EllipsoidPose> inner_targets;  ///< as used (target coordinates)
  std::vector<std::string> placement_notes;
  std::vector<VsdmStage> stages;
  Table1 table;
  std::vector<std::int32_t> vertex_class;    ///< 0 inner, 1 IMS, 2 OMS (kernel/mesh/topology.h VertexClass)
  unsigned threads = 1;                      ///< threads used (options.threads resolved)
  /// Checking the input before the steps: validation, the exact census,
  /// topology, chords, vertex classes.
  double check_seconds = 0.0;
  /// No non-positive tet after v8 (exact); the file's certificate is the
  /// caller's.
  bool all_positive = false;
  std::string failure;               ///< why not, when not
};

/// Runs v1-v8. Throws VsdmInputError for input it cannot map (the mesh must
/// be valid, all tets positive, mappable to a ball with its structures).
VsdmResult run_vsdm(const TetMesh& model, const VolumeTargetSpec& target, const VsdmOptions& options);

/// The outer target as a TargetSurface (SphereTarget or EllipsoidTarget).
std::unique_ptr<TargetSurface> make_outer_target(const VolumeTargetSpec& target);
/// An inner target as an EllipsoidTarget.
EllipsoidTarget make_ellipsoid_target(const EllipsoidPose& pose);

}  // namespace vsdm
