#pragma once
// The voxel grid of a label image or mask: its dimensions, one byte per
// voxel (x fastest, LabelImage's order), and the neighbour visitors that
// the segmentation repairs share (6 face neighbours, all 26).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vsdm {

struct GridDims {
  std::int64_t nx = 0, ny = 0, nz = 0;
  std::size_t size() const { return static_cast<std::size_t>(nx * ny * nz); }
};

/// One byte per voxel, x fastest (LabelImage's order): 1 inside, 0 outside.
using VoxelMask = std::vector<std::uint8_t>;

namespace voxel_grid {

// Visits the face neighbours (6) of voxel v = (i, j, k) that lie in the grid.
template <typename F>
inline void for_face_neighbours(const GridDims& d, std::int64_t i, std::int64_t j, std::int64_t k, std::size_t v, F&& f) {
  const std::size_t sx = 1, sy = static_cast<std::size_t>(d.nx), sz = static_cast<std::size_t>(d.nx * d.ny);
  if (i > 0) f(v - sx);
  if (i + 1 < d.nx) f(v + sx);
  if (j > 0) f(v - sy);
  if (j + 1 < d.ny) f(v + sy);
  if (k > 0) f(v - sz);
  if (k + 1 < d.nz) f(v + sz);
}

// Visits the 26 neighbours of (i, j, k) that lie in the grid.
template <typename F>
inline void for_all_neighbours(const GridDims& d, std::int64_t i, std::int64_t j, std::int64_t k, F&& f) {
  if (i > 0 && j > 0 && k > 0 && i + 1 < d.nx && j + 1 < d.ny && k + 1 < d.nz) {
    // Inside: no bounds to check (the common case, kept fast).
    const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(d.nx), sz = static_cast<std::ptrdiff_t>(d.nx * d.ny);
    const std::ptrdiff_t v = static_cast<std::ptrdiff_t>(i) + sy * static_cast<std::ptrdiff_t>(j) +
                             sz * static_cast<std::ptrdiff_t>(k);
    for (std::ptrdiff_t dk = -sz; dk <= sz; dk += sz)
      for (std::ptrdiff_t dj = -sy; dj <= sy; dj += sy)
        for (std::ptrdiff_t di = -1; di <= 1; ++di)
          if (di || dj || dk) f(static_cast<std::size_t>(v + dk + dj + di));
    return;
  }
  for (std::int64_t dk = -1; dk <= 1; ++dk) {
    const std::int64_t kk = k + dk;
    if (kk < 0 || kk >= d.nz) continue;
    for (std::int64_t dj = -1; dj <= 1; ++dj) {
      const std::int64_t jj = j + dj;
      if (jj < 0 || jj >= d.ny) continue;
      for (std::int64_t di = -1; di <= 1; ++di) {
        const std::int64_t ii = i + di;
        if (ii < 0 || ii >= d.nx || (di == 0 && dj == 0 && dk == 0)) continue;
        f(static_cast<std::size_t>(ii + d.nx * (jj + d.ny * kk)));
      }
    }
  }
}

inline void decode(const GridDims& d, std::size_t v, std::int64_t& i, std::int64_t& j, std::int64_t& k) {
  const std::int64_t s = static_cast<std::int64_t>(v);
  i = s % d.nx;
  j = (s / d.nx) % d.ny;
  k = s / (d.nx * d.ny);
}

inline bool on_border(const GridDims& d, std::int64_t i, std::int64_t j, std::int64_t k) {
  return i == 0 || j == 0 || k == 0 || i == d.nx - 1 || j == d.ny - 1 || k == d.nz - 1;
}

}  // namespace voxel_grid
}  // namespace vsdm
