// libFuzzer harness for the target-volume description of vsdm map
// (cli/target_input.h, parse_volume_target). Bad input must end in a
// ParseError, never another exception or a crash; an accepted target must
// be one the pipeline can use: positive finite semi-axes, a sphere with
// three equal ones, an orthonormal right-handed rotation, finite centres,
// each label in at most one inner target, every inner target naming a
// label, and an ellipsoid object that EllipsoidTarget accepts.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "cli/target_input.h"
#include "io/common/parse_error.h"
#include "mapping/pipeline/vsdm_pipeline.h"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "\nvsdm target-volume fuzz check failed: %s\n", what);
  __builtin_trap();
}

void check_pose(const vsdm::EllipsoidPose& p, bool sphere) {
  for (const double c : p.centre)
    if (!std::isfinite(c)) fail("non-finite centre accepted");
  for (const double a : p.axes)
    if (!(a > 0 && std::isfinite(a))) fail("a semi-axis that is not positive and finite accepted");
  if (sphere && !(p.axes[0] == p.axes[1] && p.axes[1] == p.axes[2])) fail("a sphere with unequal axes");
  if (!sphere) {
    try {
      (void)vsdm::make_ellipsoid_target(p);  // orthonormal, det +1
    } catch (const std::invalid_argument&) {
      fail("an ellipsoid accepted that EllipsoidTarget refuses");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  vsdm::VolumeTargetSpec spec;
  try {
    spec = vsdm::cli::parse_volume_target(text, "fuzz.json");
  } catch (const vsdm::ParseError&) {
    return 0;
  }
  check_pose(spec.outer, spec.sphere);
  for (std::size_t k = 0; k < spec.inner.size(); ++k) {
    const vsdm::InnerTargetSpec& in = spec.inner[k];
    if (in.labels.empty()) fail("an inner target with no label");
    if (!in.automatic) check_pose(in.pose, false);
    for (std::size_t j = 0; j < k; ++j)
      for (const std::int32_t a : in.labels)
        for (const std::int32_t b : spec.inner[j].labels)
          if (a == b) fail("a label in two inner targets");
  }
  return 0;
}
