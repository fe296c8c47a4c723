#pragma once
// Kuhn cube meshes (kernel/generate/cube_mesh.h) whose cells carry labels:
// the hand-made structures of the repair tests and harnesses. Cell (i, j, k)
// spans [i, i+1] x [j, j+1] x [k, k+1] / n; each of its 6 tets holds the
// cell's main diagonal, so every tet of it holds the corner (i, j, k).

#include <cmath>
#include <functional>

#include "kernel/generate/cube_mesh.h"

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

}  // namespace vsdm::test
