#pragma once
// The voxel words of an image file turned into int32 labels, whatever the
// file's type and byte order: INR, NIfTI, Analyze and MGH share it. Integers
// must fit int32; floats, and integers under a linear scaling (NIfTI's
// scl_slope / scl_inter), must be whole numbers in the int32 range: a label
// image is not an intensity image, and a fraction is refused, never rounded.

#include <cstddef>
#include <string>

#include "io/image/label_image.h"

namespace vsdm {

enum class VoxelType { UInt8, Int8, UInt16, Int16, UInt32, Int32, UInt64, Int64, Float32, Float64 };

std::size_t voxel_bytes(VoxelType t);
/// "uint8", "int16", ..., "float32", "float64".
const char* to_string(VoxelType t);

/// value = slope * stored + inter, when active.
struct VoxelScaling {
  bool active = false;
  double slope = 1, inter = 0;
};

/// Decodes img.size() words at data into img.labels (resized). type_text
/// names the stored type in messages ("unsigned fixed 32 bits", "float32").
/// ParseError(name, 0, "voxel (i, j, k) holds ...") for a value that is not
/// a label.
void decode_voxels(LabelImage& img, const unsigned char* data, VoxelType type, bool big_endian,
                   const VoxelScaling& scaling, const std::string& name, const std::string& type_text);

/// "voxel (i, j, k)" of the n-th voxel (x fastest).
std::string voxel_name(const LabelImage& img, std::size_t n);

}  // namespace vsdm
