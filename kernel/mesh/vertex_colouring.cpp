#include "kernel/mesh/vertex_colouring.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vsdm {

VertexColouring colour_vertices(const TetMesh& mesh, const MeshTopology& topo, const std::vector<std::int32_t>& order) {
  const std::size_t nv = mesh.points.size();
  std::vector<std::int32_t> colour(nv, -1);
  // forbidden[c] == stamp: colour c is taken by a neighbour of the vertex
  // being coloured (stamps avoid clearing the array per vertex).
  std::vector<std::size_t> forbidden;
  std::size_t colours = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::int32_t v = order[i];
    if (v < 0 || static_cast<std::size_t>(v) >= nv)
      throw std::invalid_argument("colour_vertices: vertex " + std::to_string(v) + " out of range");
    if (colour[v] >= 0) throw std::invalid_argument("colour_vertices: vertex " + std::to_string(v) + " listed twice");
    const std::size_t stamp = i + 1;
    for (const std::int32_t t : topo.one_ball(v))
      for (const std::int32_t w : mesh.tets[t])
        if (colour[w] >= 0) forbidden[static_cast<std::size_t>(colour[w])] = stamp;
    std::size_t c = 0;
    while (c < colours && forbidden[c] == stamp) ++c;
    if (c == colours) {
      ++colours;
      forbidden.push_back(0);
    }
    colour[v] = static_cast<std::int32_t>(c);
  }
  VertexColouring out;
  out.offsets.assign(colours + 1, 0);
  for (const std::int32_t v : order) ++out.offsets[static_cast<std::size_t>(colour[v]) + 1];
  for (std::size_t c = 0; c < colours; ++c) out.offsets[c + 1] += out.offsets[c];
  out.vertices.resize(order.size());
  std::vector<std::size_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  // Ascending ids within a colour: walk the vertices in id order.
  for (std::size_t v = 0; v < nv; ++v)
    if (colour[v] >= 0) out.vertices[fill[static_cast<std::size_t>(colour[v])]++] = static_cast<std::int32_t>(v);
  return out;
}

}  // namespace vsdm
