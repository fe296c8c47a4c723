#pragma once
// Labelled tet meshes with CGAL Mesh_3, from a label image or from a
// labelled implicit function. This header is CGAL-free; the one translation
// unit that instantiates Mesh_3 is image_mesher.cpp (about 50 s and 3 GB to
// compile), in the vsdm_mesher library that only the CLI and test_mesher
// link.
//
// The initial triangulation is seeded from the connected components of a
// label image (CGAL/Mesh_3/initialize_triangulation_from_labeled_image.h):
// with Mesh_3's default random rays, small subdomains such as the putamina
// can vanish (DESIGN.md). Callers must still check that every label they
// need is in the output.
//
// Determinism: CGAL's random generators are seeded from options.seed (the
// domain's own, and CGAL's thread-local default generator, which Mesh_3's
// seeding uses: meshing reseeds it) and
// the output is put in a canonical order (vertices sorted by coordinates,
// tets by vertices), so the same input and options give the same mesh, bit
// for bit. Only Delaunay refinement runs: the sliver perturber is random,
// and CGAL 5.5's sliver exuder gave a different mesh from run to run (it
// breaks ties by cell address), so both are off. The exact census decides
// orientation; slivers are positive tets of small volume.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "io/image/label_image.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// Mesh_3's criteria, in mm and degrees.
struct MeshingCriteria {
  double facet_angle = 30;            ///< lower bound on surface triangle angles
  double facet_size = 3;              ///< upper bound on surface Delaunay ball radii
  double facet_distance = 0.75;       ///< upper bound on the surface approximation error
  double cell_radius_edge_ratio = 3;  ///< upper bound on circumradius / shortest edge
  double cell_size = 3;               ///< upper bound on tet circumradii
};

struct MesherOptions {
  MeshingCriteria criteria;
  std::uint64_t seed = 1;        ///< CGAL's random generators (initial rays)
  /// Finer sizes for some labels (label, size in mm): that label's cells and
  /// the surface patches bounding it use it as facet and cell size, with the
  /// facet distance scaled in proportion.
  std::vector<std::pair<std::int32_t, double>> label_sizes;
  /// Mesh_3's manifold option: refine until the surface complex is a
  /// manifold (only sensible when no two surfaces meet).
  bool manifold = false;
  /// Refinement stops here (0: no limit); the stats then say so.
  std::size_t max_vertices = 0;
  /// Accuracy of surface points, relative to the bounding box diagonal.
  double relative_error_bound = 1e-6;
};

struct MesherStats {
  std::size_t seed_components = 0;  ///< connected components found in the seeding image
  std::size_t initial_points = 0;    ///< vertices of the initial triangulation
  std::size_t triangulation_vertices = 0;
  std::size_t complex_cells = 0;     ///< cells in the complex (= output tets)
  std::size_t reordered = 0;         ///< tets whose vertex order had to be swapped (expected 0)
  bool vertex_limit_reached = false;
  double init_ms = 0, refine_ms = 0, extract_ms = 0;
};

/// A labelled implicit function: the subdomain label at a point in mm, 0
/// outside.
using LabelFunction = std::function<std::int32_t(const Point3&)>;

/// Meshes a label image (0 is the outside; the other values become the tets'
/// labels), interpolated as CGAL's labelled images are (the label with the
/// largest trilinear weight), in the image's frame (origin in doubles).
/// std::invalid_argument for an empty image or bad criteria.
TetMesh mesh_label_image(const LabelImage& image, const MesherOptions& options, MesherStats* stats = nullptr);

/// Meshes a labelled implicit function inside box = {min, max}. `seeds` is
/// a label image of the same function (any resolution): its connected
/// components seed the triangulation, nothing else of it is used.
TetMesh mesh_label_function(const LabelFunction& f, const std::array<Point3, 2>& box, const LabelImage& seeds,
                            const MesherOptions& options, MesherStats* stats = nullptr);

}  // namespace vsdm
