#pragma once
// Validation of a tet mesh with precise diagnostics, and the topology facts
// that decide whether it can be mapped to a ball (section 3 of the paper
// needs one component, a genus-0 outer surface, and each internal structure
// a closed genus-0 surface strictly inside).
//
// Errors make the mesh invalid (it is not a simplicial 3-manifold with
// boundary, or its arrays are inconsistent). Obstacles to mapping are facts,
// not errors: a torus is a valid mesh that cannot be mapped to a ball.

#include <cstdint>
#include <string>
#include <vector>

#include "kernel/mesh/surface_topology.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

class MeshTopology;

enum class Severity { Error, Warning };

struct ValidationIssue {
  Severity severity = Severity::Error;
  std::string code;                ///< stable identifier, e.g. "index_out_of_range"
  std::size_t count = 0;           ///< how many items have the problem
  std::vector<std::int64_t> ids;   ///< the first few offending ids (tets or vertices)
  std::string message;             ///< one human sentence, with the first ids
};

/// One internal structure (a set of labels) and its surface, the IMS.
struct StructureReport {
  std::vector<std::int32_t> labels;
  std::size_t tets = 0;
  std::size_t tet_components = 0;      ///< connected through faces
  std::size_t surface_vertices = 0;
  SurfaceTopology surface;
  bool touches_outer = false;          ///< shares a vertex with the outer surface
  /// Surface vertices where the structure is sharp: its tets there fill
  /// less than ValidationOptions::sharp_share of the sphere of directions
  /// (kernel/mesh/solid_angle.h). A convex inner target gives each about
  /// half, so the tets outside such a tip are squeezed (a warning, issue 13).
  std::size_t sharp_vertices = 0;
  std::vector<std::int32_t> sharp_ids;  ///< those vertices, ascending
  double sharpest_share = 0.5;         ///< the smallest share (0.5: none below it, or no surface)
  std::int32_t sharpest_vertex = -1;
  std::vector<std::size_t> touches;    ///< indices of other structures sharing a vertex
};

struct ValidationOptions {
  /// Label sets of the internal structures (IMS) to report on.
  std::vector<std::vector<std::int32_t>> structures;
  /// Share of the sphere below which a structure's surface vertex is sharp
  /// (StructureReport::sharp_vertices). 0.1: the tips of a putamen's
  /// surface where corpus meshes by TetGen and Gmsh jammed (0.021-0.059);
  /// a cube's corner fills 0.125.
  double sharp_share = 0.1;
  /// How many offending ids an issue keeps.
  std::size_t max_ids = 20;
  /// Threads for the per-vertex link checks (0: every core); the result
  /// does not depend on it.
  unsigned threads = 1;
};

struct MeshValidation {
  std::vector<ValidationIssue> issues;

  // Facts; the topological ones are filled only when has_topology (every
  // index in range and no tet repeats a vertex).
  std::size_t vertices = 0, tets = 0, used_vertices = 0;
  std::vector<std::pair<std::int32_t, std::size_t>> label_counts;  ///< ascending label
  bool has_topology = false;
  std::size_t faces = 0, boundary_faces = 0, edges = 0;
  std::size_t tet_components = 0;
  SurfaceTopology outer;                   ///< the whole boundary surface
  std::vector<StructureReport> structures;
  /// Why the mesh cannot be mapped to a ball (empty: it can).
  std::vector<std::string> obstacles;

  bool valid() const;
  std::size_t error_count() const;
  bool mappable_to_ball() const { return valid() && has_topology && obstacles.empty(); }
};

/// When `topology` is given and the topology was analysed (has_topology),
/// it receives the MeshTopology built on the way (so that a caller need not
/// build it again).
MeshValidation validate_mesh(const TetMesh& mesh, const ValidationOptions& options = {},
                             MeshTopology* topology = nullptr);

}  // namespace vsdm
