// libFuzzer harness for the NIfTI-1/2, Analyze 7.5 and MGH readers
// (io/image/nifti_image.h, io/image/mgh_image.h). The first byte picks the
// reader: 0 a single-file NIfTI, 1 a header + image pair (the header is the
// first 348 or 540 bytes, as sizeof_hdr says), 2 MGH; the rest is the file,
// gunzipped when it starts with the gzip magic. Bad input must end in a
// ParseError; anything else that escapes is a bug. An accepted image must be
// well formed (dimensions, finite non-singular affine, its grid frame) and
// survive nifti2_string + parse_nifti bit for bit.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "io/common/parse_error.h"
#include "io/common/zlib_stream.h"
#include "io/image/mgh_image.h"
#include "io/image/nifti_image.h"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "\nvsdm fuzz check failed: %s\n", what);
  __builtin_trap();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check(const vsdm::LabelImage& img) {
  if (img.nx < 1 || img.ny < 1 || img.nz < 1 || img.nx > vsdm::kMaxImageDim || img.ny > vsdm::kMaxImageDim ||
      img.nz > vsdm::kMaxImageDim)
    fail("dimension out of range");
  if (img.labels.size() != img.size()) fail("labels and dimensions disagree");
  for (const auto& row : img.affine)
    for (const double x : row)
      if (!std::isfinite(x)) fail("non-finite affine");
  const double det = vsdm::affine_determinant(img.affine);
  if (!(det != 0) || !std::isfinite(det)) fail("singular affine accepted");
  for (std::size_t a = 0; a < 3; ++a)
    if (!(std::isfinite(img.spacing[a]) && img.spacing[a] > 0) || !std::isfinite(img.origin[a]))
      fail("grid frame not finite and positive");
  const std::string bytes = vsdm::nifti2_string(img);
  vsdm::LabelImage back;
  try {
    back = vsdm::parse_nifti(bytes, "round-trip.nii");
  } catch (const vsdm::ParseError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    fail("the written image does not read back");
  }
  if (back.nx != img.nx || back.ny != img.ny || back.nz != img.nz || back.labels != img.labels)
    fail("round trip changed the voxels");
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 4; ++c)
      if (!same_bits(back.affine[r][c], img.affine[r][c])) fail("round trip changed the affine");
  for (std::size_t a = 0; a < 3; ++a)
    if (!same_bits(back.spacing[a], img.spacing[a]) || !same_bits(back.origin[a], img.origin[a]))
      fail("round trip changed the grid frame");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int mode = data[0] % 3;
  std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string inflated;
  vsdm::LabelImage img;
  try {
    if (vsdm::is_gzip(bytes)) {
      inflated = vsdm::gunzip(bytes, "fuzz.gz", std::size_t(1) << 20);
      bytes = inflated;
    }
    if (mode == 0) {
      img = vsdm::parse_nifti(bytes, "fuzz.nii");
    } else if (mode == 1) {
      const std::size_t split = bytes.size() >= 4 && (bytes[0] == 0x1c || bytes[3] == 0x1c) ? 540 : 348;
      const std::size_t h = std::min(split, bytes.size());
      img = vsdm::parse_nifti_pair(bytes.substr(0, h), bytes.substr(h), "fuzz.hdr", "fuzz.img");
    } else {
      img = vsdm::parse_mgh(bytes, "fuzz.mgh");
    }
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  check(img);
  return 0;
}
