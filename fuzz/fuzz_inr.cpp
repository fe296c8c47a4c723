// libFuzzer harness for the INR label image reader (io/image/label_image.h) and,
// on the small images it accepts, the repairs (io/organ/organ_image.h). Bad input
// must end in a ParseError (or, for the repairs, an OrganSpecError or
// OrganDataError); anything else that escapes, a sanitizer report or a trap
// below is a bug. An accepted image must be well formed and survive
// inr_string + parse_inr unchanged; a repaired organ must be one voxel
// component whose labels follow the output convention.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "io/organ/organ_image.h"
#include "io/image/label_image.h"
#include "io/common/parse_error.h"
#include "io/common/zlib_stream.h"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "\nvsdm fuzz check failed: %s\n", what);
  __builtin_trap();
}

void check_well_formed(const vsdm::LabelImage& img) {
  if (img.nx < 1 || img.ny < 1 || img.nz < 1 || img.nx > vsdm::kMaxImageDim || img.ny > vsdm::kMaxImageDim ||
      img.nz > vsdm::kMaxImageDim)
    fail("dimension out of range");
  if (img.labels.size() != img.size()) fail("labels and dimensions disagree");
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(img.spacing[static_cast<std::size_t>(a)]) && img.spacing[static_cast<std::size_t>(a)] > 0))
      fail("spacing not finite and positive");
    if (!std::isfinite(img.origin[static_cast<std::size_t>(a)])) fail("origin not finite");
  }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_round_trip(const vsdm::LabelImage& img) {
  const std::string bytes = vsdm::inr_string(img);
  vsdm::LabelImage back;
  try {
    back = vsdm::parse_inr(bytes, "round-trip.inr");
  } catch (const vsdm::ParseError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    fail("the written image does not read back");
  }
  if (back.nx != img.nx || back.ny != img.ny || back.nz != img.nz || back.labels != img.labels)
    fail("round trip changed the voxels");
  for (std::size_t a = 0; a < 3; ++a)
    if (!same_bits(back.spacing[a], img.spacing[a]) || !same_bits(back.origin[a], img.origin[a]))
      fail("round trip changed the geometry");
}

// The repairs on a small image: the organ is every non-zero label, the
// first non-zero label seen (if another exists) an internal structure.
void check_repairs(const vsdm::LabelImage& img) {
  if (img.size() > 512) return;  // keep the harness fast
  vsdm::OrganSpec spec;
  std::int32_t first = 0, second = 0;
  for (std::int32_t l : img.labels) {
    if (l == 0) continue;
    if (!first) first = l;
    else if (l != first && !second) second = l;
  }
  if (second) spec.inner = {{first}};
  spec.bulk_label = second ? (first == 1 ? 2 : 1) : 1;
  vsdm::RepairOptions opt;
  opt.max_closing_radius = 2;
  opt.detach_inner = (img.labels[0] & 1) != 0;
  vsdm::OrganImage r;
  try {
    r = vsdm::prepare_organ_image(img, spec, opt, "fuzz.inr");
  } catch (const vsdm::OrganSpecError&) {
    return;
  } catch (const vsdm::OrganDataError&) {
    return;
  }
  check_well_formed(r.image);
  vsdm::GridDims d{r.image.nx, r.image.ny, r.image.nz};
  vsdm::VoxelMask organ(r.image.size());
  for (std::size_t v = 0; v < organ.size(); ++v) {
    const std::int32_t l = r.image.labels[v];
    if (l != 0 && l != spec.bulk_label && (spec.inner.empty() || l != spec.inner[0][0]))
      fail("a voxel label outside the output convention");
    organ[v] = l != 0;
  }
  const vsdm::VoxelTopology t = vsdm::voxel_topology(organ, d);
  if (t.components != 1) fail("the repaired organ is not one component");
  if (t.cavities != 0) fail("the repaired organ has a cavity");
  if (t.voxels != r.organ_after.voxels) fail("organ_after does not describe the image");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::string inflated;
  vsdm::LabelImage img;
  try {
    if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) {
      inflated = vsdm::gunzip(bytes, "fuzz.inr.gz", std::size_t(1) << 20);
      bytes = inflated;
    }
    img = vsdm::parse_inr(bytes, "fuzz.inr");
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  check_well_formed(img);
  check_round_trip(img);
  check_repairs(img);
  return 0;
}
