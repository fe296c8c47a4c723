#include "mapping/surface/surface_rings.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vsdm {

SurfaceRings::SurfaceRings(std::size_t nv, const std::vector<Triangle>& triangles)
    : face_offsets_(nv + 1, 0), neighbour_offsets_(nv + 1, 0) {
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (const std::int32_t v : triangles[f]) {
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw std::invalid_argument("SurfaceRings: triangle " + std::to_string(f) + " names vertex " +
                                    std::to_string(v) + " of " + std::to_string(nv));
      ++face_offsets_[v + 1];
    }
  for (std::size_t v = 0; v < nv; ++v) face_offsets_[v + 1] += face_offsets_[v];
  faces_.resize(static_cast<std::size_t>(face_offsets_[nv]));
  std::vector<std::int64_t> fill(face_offsets_.begin(), face_offsets_.end() - 1);
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (const std::int32_t v : triangles[f]) faces_[fill[v]++] = static_cast<std::int32_t>(f);

  // Neighbours: the other two corners of each face around v, deduplicated.
  std::vector<std::int32_t> scratch;
  for (std::size_t v = 0; v < nv; ++v) {
    scratch.clear();
    for (std::int64_t k = face_offsets_[v]; k < face_offsets_[v + 1]; ++k)
      for (const std::int32_t w : triangles[faces_[k]])
        if (w != static_cast<std::int32_t>(v)) scratch.push_back(w);
    std::sort(scratch.begin(), scratch.end());
    scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
    neighbours_.insert(neighbours_.end(), scratch.begin(), scratch.end());
    neighbour_offsets_[v + 1] = static_cast<std::int64_t>(neighbours_.size());
  }
}

}  // namespace vsdm
