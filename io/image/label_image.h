#pragma once
// A labelled voxel grid (a segmentation) and the INR (INRIMAGE-4) format that
// CGAL, medInria and the MRI tools use for it, plain or gzip-compressed.
//
// Voxel (i, j, k) is the sample at origin + (i*vx, j*vy, k*vz) millimetres
// in the image's grid frame (CGAL's Image_3 convention: the labelled function
// is interpolated between samples), the frame Mesh_3 meshes in; labels are
// stored x fastest: index = i + nx * (j + ny * k).
//
// The image's affine maps voxel indices to world millimetres, as the file
// says (NIfTI's sform or qform, MGH's vox2ras): world = A (i, j, k, 1). For
// INR and Analyze it is the grid frame itself. For an oblique or flipped
// affine the grid frame has the affine's column lengths as spacing and the
// origin at 0, so sizes in the grid frame are millimetres (exactly so unless
// the affine shears), and grid_to_world() carries a mesh into world space.
//
// An INR file is a text header of KEY=VALUE lines that starts with
// "#INRIMAGE-4#{", ends with a line "##}" and is padded with newlines to a
// multiple of 256 bytes, followed by the raw voxels:
//
//   #INRIMAGE-4#{
//   XDIM=256          voxels along x (likewise YDIM, ZDIM; VDIM must be 1)
//   TYPE=unsigned fixed   or "signed fixed", "float"
//   PIXSIZE=8 bits    8, 16, 32 or 64
//   CPU=decm          decm / alpha / pc: little endian; sun / sgi: big endian
//   VX=1              voxel size in mm (VY, VZ); TX, TY, TZ: the origin
//   ... newlines ...
//   ##}
//
// Reading never trusts the header: the voxel count must match the bytes
// that follow exactly, before anything is allocated, and every failure is a
// ParseError "file:line: expected X, found Y" (line 0: the file as a whole
// or its voxel data).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// Voxel index -> world mm: rows of a 3x4 matrix, world = A (i, j, k, 1).
using Affine3 = std::array<std::array<double, 4>, 3>;

struct LabelImage {
  std::int64_t nx = 0, ny = 0, nz = 0;
  std::array<double, 3> spacing{1.0, 1.0, 1.0};  ///< VX, VY, VZ (mm), > 0: the grid frame
  std::array<double, 3> origin{0.0, 0.0, 0.0};   ///< TX, TY, TZ (mm): voxel (0,0,0) in the grid frame
  std::vector<std::int32_t> labels;              ///< nx*ny*nz labels, x fastest
  /// Voxel index -> world mm, as the file says; the grid frame for INR.
  /// Set spacing and origin with make_label_image or set_world_affine:
  /// changing them alone leaves an affine that no longer is the grid, and
  /// the mesh would be carried by it.
  Affine3 affine{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};

  std::size_t size() const { return static_cast<std::size_t>(nx * ny * nz); }
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>(i + nx * (j + ny * k));
  }
  std::int32_t at(std::int64_t i, std::int64_t j, std::int64_t k) const { return labels[index(i, j, k)]; }
  /// The position of voxel (i, j, k) in mm.
  Point3 position(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return {origin[0] + static_cast<double>(i) * spacing[0], origin[1] + static_cast<double>(j) * spacing[1],
            origin[2] + static_cast<double>(k) * spacing[2]};
  }
};

/// The affine of the grid frame: diag(spacing), then origin.
Affine3 grid_affine(const std::array<double, 3>& spacing, const std::array<double, 3>& origin);

/// True when world and grid frame are the same (the affine is diag(spacing)
/// and origin, bit for bit): no transform is needed after meshing.
bool world_is_grid(const LabelImage& image);

/// Sets the affine and the grid frame that goes with it: an affine whose
/// linear part is a positive diagonal is the grid frame itself (spacing the
/// diagonal, origin the translation); any other has spacing = the lengths
/// of its columns and origin 0. std::invalid_argument for a non-finite or
/// singular affine.
void set_world_affine(LabelImage& image, const Affine3& affine);

/// A point of the grid frame (a vertex Mesh_3 made) in world mm.
Point3 grid_to_world(const LabelImage& image, const Point3& p);

/// The determinant of the affine's linear part (< 0: a mirror).
double affine_determinant(const Affine3& a);

/// An empty (all 0) image of the given size; std::invalid_argument for a
/// non-positive dimension. Its affine is the grid frame.
LabelImage make_label_image(std::int64_t nx, std::int64_t ny, std::int64_t nz,
                            std::array<double, 3> spacing = {1.0, 1.0, 1.0},
                            std::array<double, 3> origin = {0.0, 0.0, 0.0});

/// How the voxels were stored in the file.
struct InrInfo {
  std::string type;             ///< "unsigned fixed", "signed fixed" or "float"
  int bits = 8;                 ///< PIXSIZE
  bool big_endian = false;
  bool gzip = false;            ///< the file was gzip-compressed
  std::size_t header_bytes = 0;
  std::vector<std::string> notes;  ///< ignored fields, unusual layout
};

/// Largest dimension accepted along an axis (CGAL Mesh_3's component search
/// indexes voxels with 16 bits).
inline constexpr std::int64_t kMaxImageDim = 65535;

/// Parses an uncompressed INR image from memory. Integer types of 8, 16 or
/// 32 bits (and 64 bits when every value fits) become int32 labels; float
/// voxels are accepted when every value is a whole number in int32 range.
LabelImage parse_inr(std::string_view bytes, const std::string& name, InrInfo* info = nullptr);

/// Reads an .inr or .inr.gz file (gzip is recognised by its magic bytes,
/// not by the name).
LabelImage read_label_image(const std::string& path, InrInfo* info = nullptr);

/// The INR bytes of an image, with the smallest integer type that holds
/// every label (unsigned fixed 8/16 bits, else signed 8/16/32 bits),
/// little endian, doubles written so that they read back bit for bit.
std::string inr_string(const LabelImage& image);

/// Writes an image atomically; a name ending in ".gz" is gzip-compressed.
/// std::runtime_error on failure.
void write_label_image(const std::string& path, const LabelImage& image);

}  // namespace vsdm
