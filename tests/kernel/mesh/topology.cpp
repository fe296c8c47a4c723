// kernel/mesh/topology.h: adjacency, faces, boundary orientation, links, classes.
#include "kernel/mesh/topology.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/exact/orientation.h"

using vsdm::MeshTopology;
using vsdm::TetMesh;

namespace {

TetMesh cube(int n, std::function<bool(int, int, int)> keep = {}) {
  vsdm::CubeMeshOptions o;
  o.n = n;
  o.keep_cell = std::move(keep);
  return vsdm::make_cube_mesh(o);
}

}  // namespace

TEST_CASE("a single tet: four outward boundary faces", "[topology]") {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}};
  m.labels = {1};
  const MeshTopology t = MeshTopology::build(m);
  REQUIRE(t.faces().size() == 4);
  REQUIRE(t.boundary_faces().size() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(t.neighbor(0, i) == -1);
    const vsdm::Triangle f = t.faces()[t.tet_face(0, i)].v;
    // Outward: the opposite vertex lies behind the face.
    CHECK(vsdm::orientation(m.points[f[0]], m.points[f[1]], m.points[f[2]], m.points[i]) == vsdm::Sign::Negative);
  }
  CHECK(t.one_ball(2).size() == 1);
}

TEST_CASE("a cube mesh: counts, symmetric neighbours, outward boundary", "[topology]") {
  const int n = 3;
  const TetMesh m = cube(n);
  const MeshTopology t = MeshTopology::build(m);
  const std::size_t nt = m.tets.size();
  // Each tet has 4 faces; boundary faces are counted once, interior twice.
  CHECK(t.boundary_faces().size() == static_cast<std::size_t>(12 * n * n));
  CHECK(t.faces().size() == (4 * nt + t.boundary_faces().size()) / 2);
  CHECK(t.overshared_faces().empty());
  std::size_t ball_total = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v) ball_total += t.one_ball(static_cast<std::int32_t>(v)).size();
  CHECK(ball_total == 4 * nt);
  for (std::size_t k = 0; k < nt; ++k)
    for (int i = 0; i < 4; ++i) {
      const std::int32_t u = t.neighbor(k, i);
      if (u < 0) continue;
      int back = 0;
      for (int j = 0; j < 4; ++j) back += t.neighbor(static_cast<std::size_t>(u), j) == static_cast<std::int32_t>(k);
      REQUIRE(back == 1);
    }
  // Every boundary triangle faces away from the cube's centre.
  const vsdm::Point3 centre{0.5, 0.5, 0.5};
  for (const vsdm::Triangle& f : t.boundary_triangles())
    REQUIRE(vsdm::orientation(m.points[f[0]], m.points[f[1]], m.points[f[2]], centre) == vsdm::Sign::Negative);
  // On-boundary vertices: (n+1)^3 - (n-1)^3.
  std::size_t on = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v) on += t.on_boundary(static_cast<std::int32_t>(v));
  CHECK(on == static_cast<std::size_t>((n + 1) * (n + 1) * (n + 1) - (n - 1) * (n - 1) * (n - 1)));
}

TEST_CASE("link faces: orientation with the vertex equals the tet's sign", "[topology]") {
  vsdm::CubeMeshOptions o;
  o.n = 5;
  o.jitter = 0.45;
  o.seed = 1;
  const TetMesh m = vsdm::make_cube_mesh(o);
  const MeshTopology t = MeshTopology::build(m);
  int checked = 0, negative = 0;
  for (std::int32_t v = 0; v < static_cast<std::int32_t>(m.points.size()); ++v) {
    const std::vector<vsdm::Triangle> link = t.link_faces(m, v);
    const vsdm::IdRange ball = t.one_ball(v);
    REQUIRE(link.size() == ball.size());
    for (std::size_t i = 0; i < link.size(); ++i) {
      const vsdm::Tet& k = m.tets[ball.begin()[i]];
      const vsdm::Sign tet = vsdm::test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]);
      const vsdm::Triangle& f = link[i];
      CHECK(std::find(f.begin(), f.end(), v) == f.end());
      REQUIRE(vsdm::orientation(m.points[f[0]], m.points[f[1]], m.points[f[2]], m.points[v]) == tet);
      ++checked;
      negative += tet == vsdm::Sign::Negative;
    }
  }
  CHECK(checked == static_cast<int>(4 * m.tets.size()));
  CHECK(negative > 0);  // both signs exercised
}

TEST_CASE("vertex classes: OMS, IMS, inner", "[topology]") {
  // 4x4x4 cells, the central 2x2x2 cells labelled 7.
  TetMesh m = cube(4);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const std::size_t cell = t / 6;
    const int i = static_cast<int>(cell % 4), j = static_cast<int>((cell / 4) % 4), k = static_cast<int>(cell / 16);
    if (i >= 1 && i <= 2 && j >= 1 && j <= 2 && k >= 1 && k <= 2) m.labels[t] = 7;
  }
  const MeshTopology t = MeshTopology::build(m);
  const vsdm::VertexClasses vc = vsdm::classify_vertices(m, t, {{7}});
  CHECK(vc.count(vsdm::VertexClass::Oms) == 125 - 27);
  CHECK(vc.count(vsdm::VertexClass::Ims) == 27 - 1);  // the 3x3x3 block's surface
  CHECK(vc.count(vsdm::VertexClass::Inner) == 1);     // its centre
  const std::int32_t centre = 2 + 5 * (2 + 5 * 2);
  CHECK(vc.cls[centre] == vsdm::VertexClass::Inner);
  CHECK(vc.structure[centre] == -1);
  // The structure surface is closed: 2 * 6 * 2^2 triangles, outward.
  const auto surf = vsdm::label_set_surface(m, t, {7});
  CHECK(surf.size() == 48);
  const vsdm::Point3 mid{0.5, 0.5, 0.5};
  for (const vsdm::Triangle& f : surf)
    REQUIRE(vsdm::orientation(m.points[f[0]], m.points[f[1]], m.points[f[2]], mid) == vsdm::Sign::Negative);
}

TEST_CASE("out-of-range indices are refused", "[topology]") {
  TetMesh m = cube(1);
  m.tets[2][1] = 99;
  CHECK_THROWS_AS(MeshTopology::build(m), std::invalid_argument);
}

TEST_CASE("link_vertices of a Kuhn-cube interior vertex are its 14 edge neighbours", "[topology]") {
  // In the Kuhn subdivision every interior vertex has 14 edge neighbours:
  // 6 along the axes, 6 along the face diagonals of one direction, and 2
  // along the main diagonal.
  vsdm::CubeMeshOptions c;
  c.n = 2;
  const vsdm::TetMesh m = vsdm::make_cube_mesh(c);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::int32_t centre = -1;
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (m.points[v] == vsdm::Point3{0.5, 0.5, 0.5}) centre = static_cast<std::int32_t>(v);
  REQUIRE(centre >= 0);
  const std::vector<std::int32_t> link = vsdm::link_vertices(m, topo, centre);
  CHECK(link.size() == 14);
  CHECK(std::is_sorted(link.begin(), link.end()));
  CHECK(std::adjacent_find(link.begin(), link.end()) == link.end());
  CHECK(std::find(link.begin(), link.end(), centre) == link.end());
  // Every link vertex is one cell step away along each axis at most.
  for (const std::int32_t w : link)
    for (int k = 0; k < 3; ++k) CHECK(std::fabs(m.points[w][k] - 0.5) <= 0.5);
}
