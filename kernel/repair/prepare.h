#pragma once
// vsdm prepare: from a valid labelled tet mesh made anywhere to a model
// that vsdm map can certify, changing as little as possible and saying
// what changed (docs/prepare.md).
//
// In order:
// 1. the mesh must be valid (a simplicial 3-manifold with boundary, every
//    index in range) but for its vertex order, and hold every structure
//    label;
// 2. vertex order (reorient.h): a mirrored or mixed order is made
//    consistent and positive; a tet still non-positive after that is
//    geometry, not order (refused: vsdm untangle);
// 3. the mesh must be one component with a genus-0 boundary (prepare never
//    changes the boundary);
// 4. structure surfaces (structure_repair.h): relabelling, within the
//    budget; when that is refused, corner cuts (corner_cut.h): where a
//    structure touches the boundary at one vertex only, its tets there are
//    cut short of it, and the repair, run again, relabels their corners;
// 5. chords (chords.h, with the outer boundary): afterwards every tet has a
//    free vertex, unless a split was refused (reported);
// 6. the result is validated again: every structure a genus-0 ball
//    strictly inside, every tet strictly positive.
//
// Invariants (tests/kernel/repair/prepare.cpp and fuzz/fuzz_prepare.cpp
// check them with GMP rationals): old vertices keep their ids and bits;
// the boundary keeps its triangles (new vertices are never on it); the
// total signed volume is exactly that of the reoriented input; each
// label's volume changes exactly by the volumes of the tets relabelled
// (and by the rounding of the corner cuts' split points, CornerCutResult::
// off_edge).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kernel/exact/census.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/validation.h"
#include "kernel/repair/chords.h"
#include "kernel/repair/corner_cut.h"
#include "kernel/repair/reorient.h"
#include "kernel/repair/structure_repair.h"

namespace vsdm {

struct PrepareOptions {
  /// The label sets of the internal structures (disjoint, non-empty).
  std::vector<std::vector<std::int32_t>> structures;
  /// Corner cuts (corner_cut.h) when the repairs are refused, to run them
  /// again; nullopt: none. They change the mesh only where a structure
  /// touches the outer boundary at a vertex alone.
  std::optional<CornerCutOptions> corners = CornerCutOptions{};
  /// The structure repairs and their budget (1 % of a label's volume).
  StructureRepairOptions repair;
  /// Chord splits (both sides of each structure, and the outer boundary);
  /// nullopt: none.
  std::optional<ChordSides> chords = ChordSides::Both;
  /// Called at the start of each step with a short line (may be empty).
  std::function<void(const std::string&)> progress;
};

enum class PrepareRefusal {
  None,
  InvalidMesh,       ///< not a valid tet mesh (beyond its vertex order)
  MissingLabel,      ///< a structure label that no tet has
  NotOrientable,     ///< no consistent vertex order exists
  NonPositive,       ///< inverted or flat tets whatever the order
  NotABall,          ///< several components, or the boundary is not one sphere
  StructureRepair,   ///< a structure cannot be repaired within the budget
  NotMappable,       ///< the result still fails validation (a bug: report it)
};

const char* to_string(PrepareRefusal r);

struct PrepareResult {
  PrepareRefusal refusal = PrepareRefusal::None;
  std::string reason;             ///< one sentence when refused
  std::size_t input_vertices = 0, input_tets = 0;
  bool order_inconsistent = false;  ///< the input's vertex order was mixed
  Census input_census;              ///< of the input as read (when indices were valid)
  ReorientResult orientation;       ///< reordered == 0 when nothing changed
  /// The corner cuts were made (the repair without them was refused, with
  /// them it was not); the relabelled ids of `structures` are then of the
  /// mesh after the cuts. `corners` holds the cuts also when they were
  /// tried and did not help (the mesh is then refused).
  bool corners_ran = false;
  bool corners_tried = false;  ///< cut_corners ran (the repair without it was refused)
  std::string corners_because; ///< the refusal of the repair without the cuts, when tried
  CornerCutResult corners;
  StructureRepairResult structures;
  bool chords_ran = false;
  ChordSplitResult chords;
  MeshValidation output;            ///< of the result, with the structures
  Census output_census;
  double corners_seconds = 0, repair_seconds = 0, chords_seconds = 0;  ///< wall time of the steps
  bool ok() const { return refusal == PrepareRefusal::None; }
};

/// Prepares mesh for vsdm map. On success mesh is the result; when
/// refused, mesh is left as it was. std::invalid_argument for options
/// that are not meaningful (an empty label set, a label in two sets).
PrepareResult prepare_mesh(TetMesh& mesh, const PrepareOptions& options);

}  // namespace vsdm
