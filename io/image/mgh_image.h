#pragma once
// FreeSurfer MGH label images (.mgh, and .mgz: the same gzip-compressed), as
// FreeSurfer's mghread and nibabel's MGHImage read them: a 284-byte
// big-endian header (version 1, width, height, depth, frames, type, dof,
// goodRASFlag, voxel sizes, the direction cosines Mdc and the RAS centre
// c_ras), the voxels, then an optional footer (scan parameters, tags) that is
// not read.
//
// The voxel-to-world affine is FreeSurfer's vox2ras: column j is Mdc's row j
// times voxel size j, and the translation puts voxel (width, height,
// depth) / 2 at c_ras. With goodRASFlag 0 the file has no geometry: the
// default of FreeSurfer and nibabel is used (coronal, 1 mm, centred at 0),
// with a note. Types: uchar (0), int (1), float (3), short (4). Refused: a
// version other than 1, more than one frame, another type, a non-positive
// voxel size, a singular affine, voxel data shorter than the header says.

#include <string>
#include <string_view>
#include <vector>

#include "io/image/label_image.h"
#include "io/image/voxel_data.h"

namespace vsdm {

struct MghInfo {
  VoxelType type = VoxelType::UInt8;
  bool good_ras = true;
  std::vector<std::string> notes;
};

/// An uncompressed MGH file. ParseError(name, 0, ...).
LabelImage parse_mgh(std::string_view bytes, const std::string& name, MghInfo* info = nullptr);

}  // namespace vsdm
