#include "kernel/mesh/vertex_colouring.h"

namespace vsdm {

VertexColouring colour_vertices(const TetMesh& mesh, const MeshTopology& topo, const std::vector<std::int32_t>& order) {
  // Adjacent: sharing a tet (a vertex meets itself in its own tets; it is
  // not coloured yet then, so it forbids nothing).
  return detail::first_fit(mesh.points.size(), order, [&](std::int32_t v, auto&& f) {
    for (const std::int32_t t : topo.one_ball(v))
      for (const std::int32_t w : mesh.tets[t]) f(w);
  });
}

}  // namespace vsdm
