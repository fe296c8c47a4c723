#pragma once
// Reads a label image in any format vsdm knows, chosen by the file's first
// bytes (after gzip, which is recognised by its magic bytes) and, where the
// bytes cannot tell, by its name:
//
//   INR             "#INRIMAGE-4#{"                         .inr, .inr.gz
//   NIfTI-1 / -2    sizeof_hdr 348 / 540 and "n+1" / "n+2"   .nii, .nii.gz
//   NIfTI pair      sizeof_hdr and "ni1" / "ni2"             .hdr + .img (either named; .gz too)
//   Analyze 7.5     sizeof_hdr 348, no magic                 .hdr + .img
//   FreeSurfer MGH  version 1, by the name                   .mgh, .mgz
//
// The image carries its voxel-to-world affine (io/image/label_image.h); the
// info says where it came from.

#include <cstddef>
#include <string>
#include <vector>

#include "io/image/label_image.h"

namespace vsdm {

struct ImageInfo {
  std::string format;         ///< "INR", "NIfTI-1", "NIfTI-2", "NIfTI-1 pair", "NIfTI-2 pair", "Analyze 7.5", "MGH"
  std::string type;           ///< the stored voxel type: "uint8", ..., or INR's "unsigned fixed"
  int bits = 8;
  bool big_endian = false;
  bool gzip = false;          ///< a file read was gzip-compressed
  std::string affine_source;  ///< e.g. "sform (code 2, aligned)"; INR: "TX/TY/TZ and VX/VY/VZ"
  std::vector<std::string> notes;
  /// Input: also compute the SHA-256 of every file read (reports).
  bool want_sha256 = false;
  struct File {
    std::string path;
    std::size_t bytes = 0;
    std::string sha256;       ///< of the bytes read (before gunzip)
  };
  std::vector<File> files;    ///< the header and the image file of a pair
};

/// Reads a label image. ParseError (file, line or 0, message) for anything
/// that is not one of the formats above or not a valid one of them.
LabelImage read_image(const std::string& path, ImageInfo* info = nullptr);

}  // namespace vsdm
