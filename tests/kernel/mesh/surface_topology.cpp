// kernel/mesh/surface_topology.h: Euler characteristic, genus and defects of
// hand-built triangle surfaces.
#include "kernel/mesh/surface_topology.h"

#include <catch2/catch.hpp>

using vsdm::SurfaceTopology;
using vsdm::Triangle;

namespace {

// Outward tetrahedron boundary on vertices a..a+3.
std::vector<Triangle> tetra(std::int32_t a) {
  return {{a + 1, a + 2, a + 3}, {a, a + 3, a + 2}, {a, a + 1, a + 3}, {a, a + 2, a + 1}};
}

// An m x n grid on a torus: vertex (i, j) -> i * n + j, two triangles per quad.
std::vector<Triangle> torus(int m, int n) {
  std::vector<Triangle> t;
  const auto id = [&](int i, int j) { return static_cast<std::int32_t>(((i + m) % m) * n + (j + n) % n); };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

}  // namespace

TEST_CASE("a tetrahedron's boundary is a sphere", "[surface]") {
  const SurfaceTopology s = vsdm::analyze_surface(tetra(0));
  CHECK(s.vertices == 4);
  CHECK(s.edges == 6);
  CHECK(s.faces == 4);
  CHECK(s.euler() == 2);
  REQUIRE(s.components.size() == 1);
  CHECK(s.components[0].genus == 0);
  CHECK(s.is_sphere());
}

TEST_CASE("a torus has genus 1", "[surface]") {
  const SurfaceTopology s = vsdm::analyze_surface(torus(4, 5));
  CHECK(s.euler() == 0);
  REQUIRE(s.components.size() == 1);
  CHECK(s.components[0].genus == 1);
  CHECK(s.components[0].closed);
  CHECK_FALSE(s.is_sphere());
}

TEST_CASE("two spheres are two components", "[surface]") {
  auto t = tetra(0);
  const auto u = tetra(10);
  t.insert(t.end(), u.begin(), u.end());
  const SurfaceTopology s = vsdm::analyze_surface(t);
  CHECK(s.components.size() == 2);
  CHECK(s.euler() == 4);
  CHECK(s.components[1].first_face == 4);
  CHECK(s.components[1].is_sphere());
  CHECK_FALSE(s.is_sphere());
}

TEST_CASE("an open surface has boundary edges and no genus", "[surface]") {
  auto t = tetra(0);
  t.pop_back();
  const SurfaceTopology s = vsdm::analyze_surface(t);
  CHECK(s.boundary_edges == 3);
  CHECK_FALSE(s.components[0].closed);
  CHECK(s.components[0].genus == -1);
  CHECK(s.euler() == 1);
}

TEST_CASE("three triangles on one edge are non-manifold", "[surface]") {
  const std::vector<Triangle> t = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const SurfaceTopology s = vsdm::analyze_surface(t);
  CHECK(s.nonmanifold_edges == 1);
  CHECK_FALSE(s.components[0].manifold);
}

TEST_CASE("two spheres sharing one vertex: a non-manifold vertex", "[surface]") {
  auto t = tetra(0);
  for (Triangle f : tetra(3)) t.push_back(f);  // vertices 3..6: shares vertex 3
  const SurfaceTopology s = vsdm::analyze_surface(t);
  CHECK(s.nonmanifold_vertices == 1);
  // Connected through the shared vertex: one component, V 7 E 12 F 8.
  REQUIRE(s.components.size() == 1);
  CHECK(s.components[0].vertices == 7);
  CHECK(s.components[0].euler == 3);
  CHECK_FALSE(s.components[0].manifold);
  CHECK(s.components[0].genus == -1);
}

TEST_CASE("a flipped triangle is misoriented", "[surface]") {
  auto t = tetra(0);
  std::swap(t[0][1], t[0][2]);
  const SurfaceTopology s = vsdm::analyze_surface(t);
  CHECK(s.misoriented_edges == 3);
  CHECK_FALSE(s.components[0].oriented);
  CHECK_FALSE(s.is_sphere());
}

TEST_CASE("negative ids are a contract violation", "[surface]") {
  CHECK_THROWS_AS(vsdm::analyze_surface({{0, -1, 2}}), std::invalid_argument);
  const SurfaceTopology empty = vsdm::analyze_surface({});
  CHECK(empty.components.empty());
  CHECK_FALSE(empty.is_sphere());
}
