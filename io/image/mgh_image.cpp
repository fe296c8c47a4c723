#include "io/image/mgh_image.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "io/common/double_format.h"
#include "io/common/parse_error.h"

namespace vsdm {
namespace {

constexpr std::size_t kHeaderBytes = 284;

std::uint32_t be32(std::string_view b, std::size_t at) {
  std::uint32_t w = 0;
  for (std::size_t i = 0; i < 4; ++i) w = (w << 8) | static_cast<unsigned char>(b[at + i]);
  return w;
}
std::int32_t i32(std::string_view b, std::size_t at) { return static_cast<std::int32_t>(be32(b, at)); }
double f32(std::string_view b, std::size_t at) {
  const std::uint32_t u = be32(b, at);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

}  // namespace

LabelImage parse_mgh(std::string_view b, const std::string& name, MghInfo* info) {
  const auto fail = [&](const std::string& m) -> void { throw ParseError(name, 0, m); };
  if (b.size() < kHeaderBytes)
    fail("expected a 284-byte MGH header, found " + std::to_string(b.size()) + " bytes (truncated)");
  if (i32(b, 0) != 1) fail("expected MGH version 1 (big endian), found " + std::to_string(i32(b, 0)));
  MghInfo mi;
  std::int64_t dims[3];
  static const char* const kDim[3] = {"width", "height", "depth"};
  for (std::size_t d = 0; d < 3; ++d) {
    dims[d] = i32(b, 4 + 4 * d);
    if (dims[d] < 1 || dims[d] > kMaxImageDim)
      fail(std::string("expected the ") + kDim[d] + " in 1..65535, found " + std::to_string(dims[d]));
  }
  const std::int32_t frames = i32(b, 16);
  if (frames != 1)
    fail("expected one frame, found " + std::to_string(frames) + ": a series of volumes is not a label image");
  const std::int32_t type = i32(b, 20);
  switch (type) {
    case 0: mi.type = VoxelType::UInt8; break;
    case 1: mi.type = VoxelType::Int32; break;
    case 3: mi.type = VoxelType::Float32; break;
    case 4: mi.type = VoxelType::Int16; break;
    default:
      fail("expected an MGH voxel type 0 (uchar), 1 (int), 3 (float) or 4 (short), found " + std::to_string(type));
  }
  const std::int16_t good = static_cast<std::int16_t>((static_cast<unsigned char>(b[28]) << 8) |
                                                      static_cast<unsigned char>(b[29]));
  double delta[3] = {1, 1, 1};
  double mdc[3][3] = {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}};  // rows: the RAS directions of the x, y, z axes
  double c_ras[3] = {0, 0, 0};
  mi.good_ras = good > 0;
  if (mi.good_ras) {
    for (std::size_t d = 0; d < 3; ++d) {
      delta[d] = f32(b, 30 + 4 * d);
      if (!(std::isfinite(delta[d]) && delta[d] > 0))
        fail("expected voxel size " + std::to_string(d) + " > 0, found " + format_double(delta[d]));
      for (std::size_t k = 0; k < 3; ++k) mdc[d][k] = f32(b, 42 + 12 * d + 4 * k);
      c_ras[d] = f32(b, 78 + 4 * d);
    }
  } else {
    mi.notes.push_back("goodRASFlag 0 (no geometry in the file): FreeSurfer's default coronal frame, 1 mm voxels, centred at 0");
  }
  // vox2ras: M = Mdc^T diag(delta), t = c_ras - M (dims / 2).
  Affine3 a{};
  for (std::size_t r = 0; r < 3; ++r) {
    double centre = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      a[r][c] = mdc[c][r] * delta[c];
      centre += a[r][c] * static_cast<double>(dims[c]) / 2;
    }
    a[r][3] = c_ras[r] - centre;
  }
  const std::uint64_t need = static_cast<std::uint64_t>(dims[0]) * static_cast<std::uint64_t>(dims[1]) *
                             static_cast<std::uint64_t>(dims[2]) * voxel_bytes(mi.type);
  if (b.size() - kHeaderBytes < need)
    fail("expected " + std::to_string(need) + " bytes of voxel data after the header (" + std::to_string(dims[0]) + " x " +
         std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + " " + to_string(mi.type) + "), found " +
         std::to_string(b.size() - kHeaderBytes) + " (truncated?)");
  LabelImage img;
  img.nx = dims[0];
  img.ny = dims[1];
  img.nz = dims[2];
  try {
    set_world_affine(img, a);
  } catch (const std::invalid_argument& e) {
    fail(std::string("expected a usable vox2ras (direction cosines Mdc), found: ") + e.what());
  }
  decode_voxels(img, reinterpret_cast<const unsigned char*>(b.data() + kHeaderBytes), mi.type, true, {}, name,
                to_string(mi.type));
  if (info) *info = std::move(mi);
  return img;
}

}  // namespace vsdm
