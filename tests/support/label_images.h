#pragma once
// Small synthetic label images for the tests: balls painted into a grid.

#include <cstdint>

#include "io/image/label_image.h"

namespace vsdm::test {

/// Labels `label` the voxels of img within r voxels of (cx, cy, cz);
/// returns how many.
inline std::size_t paint_ball(LabelImage& img, double cx, double cy, double cz, double r, std::int32_t label) {
  std::size_t n = 0;
  for (std::int64_t k = 0; k < img.nz; ++k)
    for (std::int64_t j = 0; j < img.ny; ++j)
      for (std::int64_t i = 0; i < img.nx; ++i)
        if ((i - cx) * (i - cx) + (j - cy) * (j - cy) + (k - cz) * (k - cz) <= r * r) {
          img.labels[img.index(i, j, k)] = label;
          ++n;
        }
  return n;
}

/// An n^3 image (1 mm voxels) holding a centred ball of `label`, radius r voxels.
inline LabelImage ball_image(std::int64_t n, double r, std::int32_t label) {
  LabelImage img = make_label_image(n, n, n);
  const double c = (n - 1) / 2.0;
  paint_ball(img, c, c, c, r, label);
  return img;
}

}  // namespace vsdm::test
