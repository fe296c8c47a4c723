#pragma once
// NIfTI-1, NIfTI-2 and Analyze 7.5 label images: vsdm's own reader, with
// every header field it uses checked (the NIfTI-1 and NIfTI-2 standards,
// nifti1.h / nifti2.h of the NIfTI DFWG; Analyze 7.5 as Mayo's dbh.h).
//
//   .nii             NIfTI-1 (348-byte header, magic "n+1") or NIfTI-2 (540
//                    bytes, "n+2"), extensions, then the voxels at vox_offset
//   .hdr + .img      a NIfTI pair (magic "ni1" / "ni2") or Analyze 7.5 (no magic)
//
// Either byte order (sizeof_hdr tells which). The voxel-to-world affine is
// chosen as nibabel's img.affine does: the sform when sform_code > 0, else the
// qform (quaternion, qfac = pixdim[0], pixdim, qoffset) when qform_code > 0,
// else the standard's method 1, pixdim * index (nibabel centres the grid and
// flips x there instead). Analyze 7.5 holds no orientation: pixdim * index.
//
// Refused, each with the field and its value: a wrong sizeof_hdr or magic, a
// dim[0] outside 1..7, a dimension outside 1..65535, more than one volume
// (dim[4] > 1), a data type that is not an integer or real scalar (complex,
// RGB, bit), a bitpix that disagrees with it, a vox_offset inside the header
// or not a whole number, voxel data shorter or longer than the dimensions
// say, a quaternion of norm above 1, non-positive pixdim where the affine
// uses it, a singular affine, and voxels that are not whole int32 numbers
// (after scl_slope / scl_inter when set).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/image/label_image.h"
#include "io/image/voxel_data.h"

namespace vsdm {

enum class NiftiKind { Nifti1, Nifti2, Analyze };

struct NiftiInfo {
  NiftiKind kind = NiftiKind::Nifti1;
  bool pair = false;          ///< a .hdr + .img pair
  bool big_endian = false;
  VoxelType type = VoxelType::UInt8;
  std::string affine_source;  ///< "sform (code 2, aligned)", "qform (code 1, scanner)", "pixdim (...)"
  VoxelScaling scaling;
  std::vector<std::string> notes;
};

const char* to_string(NiftiKind k);

/// The header the bytes start with (by sizeof_hdr, in either byte order, and
/// the magic), and whether it belongs to a pair; std::nullopt for none.
struct NiftiHeaderKind {
  NiftiKind kind;
  bool pair;
};
std::optional<NiftiHeaderKind> nifti_header_kind(std::string_view bytes);

/// A single-file NIfTI-1 or NIfTI-2 image (.nii). ParseError(name, 0, ...).
LabelImage parse_nifti(std::string_view bytes, const std::string& name, NiftiInfo* info = nullptr);

/// A header and its image file: a NIfTI pair or Analyze 7.5.
LabelImage parse_nifti_pair(std::string_view header, std::string_view image, const std::string& header_name,
                            const std::string& image_name, NiftiInfo* info = nullptr);

/// A single-file NIfTI-2 image, little endian, the smallest integer type
/// that holds every label, the affine as its sform (code 2, binary64): it
/// reads back bit for bit.
std::string nifti2_string(const LabelImage& image);

}  // namespace vsdm
