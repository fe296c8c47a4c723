#pragma once
// The 1-rings of a triangle surface (section 2: "for each vertex v, its
// 1-ring region R_v consists of the patches p containing v"): for every
// vertex, the triangles around it and its neighbour vertices, as compressed
// rows. Built once per surface; connectivity never changes during mSDM.

#include <cstdint>
#include <vector>

#include "kernel/mesh/topology.h"

namespace vsdm {

class SurfaceRings {
 public:
  /// Vertex ids must lie in [0, num_vertices) (std::invalid_argument).
  SurfaceRings(std::size_t num_vertices, const std::vector<Triangle>& triangles);

  std::size_t num_vertices() const { return face_offsets_.size() - 1; }
  /// The triangles of R_v, ascending.
  IdRange faces(std::int32_t v) const {
    return {faces_.data() + face_offsets_[v], faces_.data() + face_offsets_[v + 1]};
  }
  /// The vertices sharing an edge with v, ascending.
  IdRange neighbours(std::int32_t v) const {
    return {neighbours_.data() + neighbour_offsets_[v], neighbours_.data() + neighbour_offsets_[v + 1]};
  }

 private:
  std::vector<std::int64_t> face_offsets_, neighbour_offsets_;
  std::vector<std::int32_t> faces_, neighbours_;
};

}  // namespace vsdm
