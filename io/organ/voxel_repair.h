#pragma once
// Voxel-level repairs of a segmentation mask before meshing, each reporting
// what it changed (io/organ/organ_image.h applies them to an organ).
//
// Mapping an organ to a ball needs one component with a genus-0 outer
// surface and each internal structure one genus-0 body strictly inside.
// Segmentations are rarely like that: stray voxels, cavities, handles
// through sulci, structures that touch the outside. The voxel-level facts
// below predict the topology of the mesh that CGAL Mesh_3 makes from the
// image; the mesh's own validation (kernel/mesh/validation.h) has the last word.
//
// Digital topology: the foreground is 6-connected (voxels sharing a face),
// the background 26-connected. That is the pair under which the labelled
// function Mesh_3 interpolates separates voxels that share only an edge or
// a corner; the Euler characteristic below is that of the 6-adjacency
// cubical complex (voxels, face-adjacent pairs, 2x2 squares, 2x2x2 cubes).

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/organ/voxel_grid.h"

namespace vsdm {

struct VoxelTopology {
  std::size_t voxels = 0;
  std::size_t components = 0;  ///< 6-connected
  std::size_t cavities = 0;    ///< 26-connected background parts that do not reach the grid border
  std::int64_t euler = 0;      ///< of the 6-adjacency cubical complex
  /// The first Betti number b1 = b0 + b2 - euler: handles (tunnels). For one
  /// component without cavities it is the genus of the outer surface.
  std::int64_t tunnels() const {
    return static_cast<std::int64_t>(components) + static_cast<std::int64_t>(cavities) - euler;
  }
  /// One component, no cavity, no tunnel: its surface is one sphere.
  bool is_ball() const { return components == 1 && cavities == 0 && tunnels() == 0; }
};

/// std::invalid_argument when mask and dims disagree (every function here).
VoxelTopology voxel_topology(const VoxelMask& mask, const GridDims& dims);

struct ComponentRepair {
  std::size_t components = 0;  ///< 6-connected components before
  std::size_t kept = 0;        ///< voxels of the largest (ties: the first in voxel order)
  std::size_t removed = 0;     ///< voxels of the others, now outside
};
ComponentRepair keep_largest_component(VoxelMask& mask, const GridDims& dims);

struct CavityRepair {
  std::size_t cavities = 0;         ///< 26-connected background parts not reaching the border
  std::size_t filled_cavities = 0;
  std::size_t filled_voxels = 0;
};
/// Fills the cavities. With `fillable`, a cavity is filled only when every
/// one of its voxels is fillable (so a cavity holding another structure
/// stays).
CavityRepair fill_cavities(VoxelMask& mask, const GridDims& dims, const VoxelMask* fillable = nullptr);

/// Squared Euclidean distance (mm^2) from every voxel to the nearest voxel
/// of `feature`, with anisotropic spacing; +infinity when there is none.
/// With outside_is_feature, everything beyond the grid counts as feature.
std::vector<float> squared_distance_map(const VoxelMask& feature, const GridDims& dims,
                                        const std::array<double, 3>& spacing, bool outside_is_feature = false);

/// Morphological closing by a ball of radius_mm (dilation then erosion; the
/// grid's outside counts as background for both): it fills concavities and
/// handles narrower than the ball and never removes a voxel. With
/// `fillable`, only fillable voxels are added. Returns the voxels added.
std::size_t close_mask(VoxelMask& mask, const GridDims& dims, const std::array<double, 3>& spacing,
                       double radius_mm, const VoxelMask* fillable = nullptr);

struct ClosingRepair {
  int radius = 0;               ///< closing radius used, in voxels of the smallest spacing (0: none)
  double radius_mm = 0;
  std::size_t closed_voxels = 0;  ///< added by the closing
  std::size_t filled_voxels = 0;  ///< added by filling the cavities left
  std::size_t filled_cavities = 0;
  bool ball = false;            ///< the result is a voxel ball
  VoxelTopology before, after;
};
/// The smallest closing radius r in [0, max_radius] (voxels of the smallest
/// spacing) after which closing (keeping only what is 6-connected to the
/// mask), then filling cavities, leaves a voxel ball; applies it. When none does, applies max_radius (ball = false). The mask
/// should be one component (keep_largest_component first). With
/// radius >= 0 given, exactly that radius is used.
ClosingRepair close_to_ball(VoxelMask& mask, const GridDims& dims, const std::array<double, 3>& spacing,
                            int max_radius, const VoxelMask* fillable = nullptr, int radius = -1);

}  // namespace vsdm
