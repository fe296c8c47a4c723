#pragma once
// The organ image: the labels of a segmentation that form the organ and its
// internal structures, relabelled by the output convention, repaired
// (io/organ/voxel_repair.h) and cropped, with every change reported.
//
// The organ model: which labels form the organ and its internal structures,
// and the label convention of the output mesh (docs/organ_models.md):
//   - inner structure k keeps its first image label (--inner 12 -> 12);
//   - every other organ voxel gets bulk_label (default 1);
//   - everything else is outside (0).

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/image/label_image.h"
#include "io/organ/voxel_repair.h"

namespace vsdm {

struct OrganSpec {
  std::vector<std::int32_t> organ;               ///< organ labels; empty: every non-zero label
  std::vector<std::vector<std::int32_t>> inner;  ///< one label set per internal structure
  std::int32_t bulk_label = 1;
};

struct RepairOptions {
  bool repair = true;           ///< false: no repair at all (the facts are still reported)
  int closing_radius = -1;      ///< -1: the smallest that gives a ball, up to max_closing_radius
  int max_closing_radius = 8;   ///< voxels of the smallest spacing
  bool detach_inner = false;    ///< move inner voxels touching the outside or another structure to the bulk
  int margin = 2;               ///< background voxels kept around the organ in the output image
};

/// One repair applied (or a fact found), for the report.
struct RepairStep {
  std::string target;   ///< "organ" or "structure 12"
  std::string action;   ///< "largest_component", "closing", "fill_cavities", "detach"
  std::size_t added = 0, removed = 0;  ///< voxels
  int radius = -1;      ///< closing radius in voxels (closing only)
  std::string message;  ///< one human sentence
};

/// Where an internal structure touches what it must not (6-adjacent
/// voxels, the grid border counting as outside).
struct StructureContacts {
  std::int32_t label = 0;
  std::size_t voxels = 0;
  std::size_t touching_outside = 0;  ///< voxels of the structure face-adjacent to the outside
  std::vector<std::pair<std::int32_t, std::size_t>> touching;  ///< other structure label, voxels
};

struct OrganImage {
  LabelImage image;  ///< output labels, cropped to the organ plus a background margin
  std::array<std::int64_t, 3> offset{0, 0, 0};  ///< voxel (0,0,0) of image in the input's indices
  std::vector<std::int32_t> structure_labels;   ///< output label of each internal structure
  std::vector<std::size_t> input_voxels;        ///< per structure, before the repairs
  std::size_t organ_input_voxels = 0;
  std::vector<RepairStep> steps;
  VoxelTopology organ_before, organ_after;
  std::vector<VoxelTopology> structures_after;
  std::vector<StructureContacts> contacts;      ///< after the repairs
  /// What still stands in the way of a ball, each with the repair that
  /// would fix it (empty: nothing known from the voxels).
  std::vector<std::string> warnings;
};

/// A request that does not fit the image or itself: a label with no voxel,
/// a label in two structures, a bulk label that collides with a structure's.
class OrganSpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// The image cannot give the requested model (e.g. a structure lies wholly
/// outside the organ's largest component).
class OrganDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Selects the organ and its structures, relabels them by the convention
/// above, applies the repairs and crops. `name` names the image in errors.
OrganImage prepare_organ_image(const LabelImage& input, const OrganSpec& spec, const RepairOptions& options,
                               const std::string& name);

/// "0 (22019024), 84 (2), 85 (17702), ..." with at most max_labels entries.
std::string label_histogram_text(const LabelImage& image, std::size_t max_labels = 12);

}  // namespace vsdm
