#pragma once
// From a segmentation image to a labelled tet mesh ready for mapping: select
// the organ and its internal structures, repair (organ_image.h), mesh with
// Mesh_3 seeded from the image's components (image_mesher.h), and check that
// every requested label made it into the mesh, then carry the mesh into the
// image's world frame (its voxel-to-world affine, io/image/label_image.h).
// Validation and the exact census of the file are the caller's (the CLI
// certifies the file it writes).

#include <functional>
#include <string>

#include "io/organ/image_mesher.h"
#include "io/organ/organ_image.h"
#include "io/image/label_image.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

struct OrganModelOptions {
  OrganSpec spec;
  RepairOptions repair;
  /// Facet and cell size (mm); 0: three times the largest voxel spacing,
  /// rounded to 0.1 mm.
  double size = 0;
  /// Surface approximation error (mm); 0: size / 4.
  double facet_distance = 0;
  /// Facet and cell size inside and around the internal structures (mm);
  /// 0: the same as size.
  double inner_size = 0;
  std::uint64_t seed = 1;
  std::size_t max_vertices = 0;  ///< 0: no limit
};

struct OrganModel {
  TetMesh mesh;
  OrganImage prepared;        ///< the relabelled, repaired, cropped image that was meshed
  MeshingCriteria criteria;   ///< as used
  /// Mesh_3's manifold option was on: it is, exactly when the voxels show
  /// no surface meeting another (with meeting surfaces it never ends).
  bool manifold = false;
  MesherStats stats;
  /// Mesh_3 meshes in the image's grid frame; an image whose affine is not
  /// that frame (an oblique or flipped NIfTI or MGH) has the mesh's points
  /// carried into world mm after meshing.
  struct World {
    bool applied = false;     ///< false: the grid frame is the world (INR, Analyze, axis-aligned NIfTI)
    double determinant = 1;   ///< of the affine's linear part
    bool reoriented = false;  ///< determinant < 0 (a mirror): vertices 2 and 3 of every tet swapped
  } world;
};

/// Stage messages ("repairs", "meshing", ...) for progress output.
using ProgressFn = std::function<void(const std::string&)>;

/// Throws OrganSpecError (bad request), OrganDataError (the image cannot
/// give the model, e.g. a structure is missing from the mesh: the message
/// says what to change; or the affine's rounding left a tet non-positive,
/// which the exact census checks after the transform).
OrganModel build_organ_model(const LabelImage& image, const OrganModelOptions& options, const std::string& name,
                             const ProgressFn& progress = {});

}  // namespace vsdm
