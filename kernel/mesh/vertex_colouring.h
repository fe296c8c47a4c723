#pragma once
// A colouring of vertices of a tet mesh in which no two vertices of one
// colour lie in a common tet. Moving the vertices of one colour changes
// disjoint sets of tets, and no vertex of the colour lies in the 1-ball of
// another: whatever a move of one of them reads (its 1-ball, the positions
// of its link) the others do not write. So the vertices of a colour can be
// moved concurrently, in any order, with the result of moving them one
// after the other (the preserving map of steps v4/v8 relies on it; step m4
// colours a surface's vertex graph the same way).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

struct VertexColouring {
  std::vector<std::int32_t> vertices;  ///< grouped by colour, ascending ids within a colour
  std::vector<std::size_t> offsets;    ///< colour c is vertices[offsets[c], offsets[c + 1])

  std::size_t colours() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  IdRange colour(std::size_t c) const {
    return {vertices.data() + offsets[c], vertices.data() + offsets[c + 1]};
  }
};

/// First-fit greedy colouring of the vertices of `order`, taken in that
/// order (each gets the smallest colour that no vertex sharing a tet with
/// it has yet). Vertices outside `order` are not coloured and do not
/// constrain anything. A vertex listed twice or out of range:
/// std::invalid_argument.
VertexColouring colour_vertices(const TetMesh& mesh, const MeshTopology& topo, const std::vector<std::int32_t>& order);

/// The same first-fit colouring for any graph on vertices 0..n-1:
/// neighbours(v) returns a range of the vertices adjacent to v (a surface's
/// 1-ring neighbours, for instance); no two adjacent vertices of `order`
/// get one colour.
template <class Neighbours>
VertexColouring colour_graph(std::size_t n, const std::vector<std::int32_t>& order, Neighbours neighbours);

namespace detail {
// The first-fit core: colours[v] for the vertices of order, -1 elsewhere;
// each_neighbour(v, f) calls f(w) for every vertex w adjacent to v.
template <class EachNeighbour>
VertexColouring first_fit(std::size_t n, const std::vector<std::int32_t>& order, EachNeighbour each_neighbour);
}  // namespace detail

template <class Neighbours>
VertexColouring colour_graph(std::size_t n, const std::vector<std::int32_t>& order, Neighbours neighbours) {
  return detail::first_fit(n, order, [&](std::int32_t v, auto&& f) {
    for (const std::int32_t w : neighbours(v)) f(w);
  });
}

template <class EachNeighbour>
VertexColouring detail::first_fit(std::size_t n, const std::vector<std::int32_t>& order, EachNeighbour each_neighbour) {
  std::vector<std::int32_t> colour(n, -1);
  // forbidden[c] == stamp: colour c is taken by a neighbour of the vertex
  // being coloured (stamps avoid clearing the array per vertex).
  std::vector<std::size_t> forbidden;
  std::size_t colours = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::int32_t v = order[i];
    if (v < 0 || static_cast<std::size_t>(v) >= n)
      throw std::invalid_argument("vertex colouring: vertex " + std::to_string(v) + " out of range");
    if (colour[v] >= 0) throw std::invalid_argument("vertex colouring: vertex " + std::to_string(v) + " listed twice");
    const std::size_t stamp = i + 1;
    each_neighbour(v, [&](std::int32_t w) {
      if (colour[w] >= 0) forbidden[static_cast<std::size_t>(colour[w])] = stamp;
    });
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
  for (std::size_t v = 0; v < n; ++v)
    if (colour[v] >= 0) out.vertices[fill[static_cast<std::size_t>(colour[v])]++] = static_cast<std::int32_t>(v);
  return out;
}

}  // namespace vsdm
