#pragma once
// Kuhn cube meshes (kernel/generate/cube_mesh.h) whose cells carry labels:
// the hand-made structures of the repair tests and harnesses. Cell (i, j, k)
// spans [i, i+1] x [j, j+1] x [k, k+1] / n; each of its 6 tets holds the
// cell's main diagonal, so every tet of it holds the corner (i, j, k).

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm::test {

/// The cell of tet t of an n^3 Kuhn cube (the floor of its centroid).
inline std::array<int, 3> cell_of(const TetMesh& m, std::size_t t, int n) {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) {
    double s = 0;
    for (const std::int32_t v : m.tets[t]) s += m.points[v][a];
    c[a] = static_cast<int>(std::floor(s / 4 * n));
    c[a] = c[a] < 0 ? 0 : c[a] >= n ? n - 1 : c[a];
  }
  return c;
}

/// An n^3 Kuhn cube of unit size whose cells get the label cell_label(i, j, k).
inline TetMesh labelled_cube(int n, const std::function<std::int32_t(int, int, int)>& cell_label) {
  CubeMeshOptions o;
  o.n = n;
  TetMesh m = make_cube_mesh(o);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const std::array<int, 3> c = cell_of(m, t, n);
    m.labels[t] = cell_label(c[0], c[1], c[2]);
  }
  return m;
}

/// A Kuhn tet of cell (i, j, k) of an n^3 cube with three vertices on the
/// cell's face x = i / n (-1 if none): labelled like the cells on the other
/// side of that face, a spike glued onto them by one face.
inline std::int32_t tet_on_low_x_face(const TetMesh& m, int n, int i, int j, int k) {
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    if (cell_of(m, t, n) != std::array<int, 3>{i, j, k}) continue;
    int on_face = 0;
    for (const std::int32_t v : m.tets[t]) on_face += std::abs(m.points[v][0] - static_cast<double>(i) / n) < 1e-12;
    if (on_face == 3) return static_cast<std::int32_t>(t);
  }
  return -1;
}

/// Whether tet t has a vertex on the cube's face x = 0.
inline bool touches_x0(const TetMesh& m, std::int32_t t) {
  return std::any_of(m.tets[t].begin(), m.tets[t].end(), [&](std::int32_t v) { return m.points[v][0] == 0.0; });
}

/// A chain to the boundary: the shortest face-connected chain of tets
/// labelled `outside`, from the tet of cell (i, j, k) with three vertices on
/// the cell's face x = (i + 1) / n (glued onto the cells beyond it) to one
/// with a vertex on x = 0, touching the tets labelled `structure` only at
/// the first one's face. Ids from the boundary end to the glued one; empty
/// if there is none.
inline std::vector<std::int32_t> chain_to_boundary(const TetMesh& m, int n, int i, int j, int k, std::int32_t structure,
                                                   std::int32_t outside) {
  const MeshTopology topo = MeshTopology::build(m);
  std::vector<std::uint8_t> held(m.points.size(), 0);
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (m.labels[t] == structure)
      for (const std::int32_t v : m.tets[t]) held[v] = 1;
  std::int32_t start = -1;
  for (std::size_t t = 0; t < m.tets.size() && start < 0; ++t) {
    if (cell_of(m, t, n) != std::array<int, 3>{i, j, k} || m.labels[t] != outside) continue;
    int on_face = 0;
    for (const std::int32_t v : m.tets[t]) on_face += std::abs(m.points[v][0] - static_cast<double>(i + 1) / n) < 1e-12;
    if (on_face == 3) start = static_cast<std::int32_t>(t);
  }
  if (start < 0) return {};
  std::vector<std::int32_t> parent(m.tets.size(), -2), queue{start};
  parent[start] = -1;
  std::int32_t end = touches_x0(m, start) ? start : -1;
  for (std::size_t q = 0; q < queue.size() && end < 0; ++q)
    for (int f = 0; f < 4 && end < 0; ++f) {
      const std::int32_t u = topo.neighbor(static_cast<std::size_t>(queue[q]), f);
      if (u < 0 || parent[u] != -2 || m.labels[u] != outside) continue;
      if (std::any_of(m.tets[u].begin(), m.tets[u].end(), [&](std::int32_t v) {
            return held[v] && std::count(m.tets[start].begin(), m.tets[start].end(), v) == 0;
          }))
        continue;
      parent[u] = queue[q];
      queue.push_back(u);
      if (touches_x0(m, u)) end = u;
    }
  std::vector<std::int32_t> chain;
  for (std::int32_t t = end; t >= 0; t = parent[t]) chain.push_back(t);
  return chain;
}

}  // namespace vsdm::test
