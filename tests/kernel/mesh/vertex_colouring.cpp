// kernel/mesh/vertex_colouring.h: no two vertices of a colour share a tet
// (checked against the tets themselves), every listed vertex gets exactly
// one colour, first-fit uses few colours, bad input throws.
#include "kernel/mesh/vertex_colouring.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"

TEST_CASE("no tet holds two vertices of one colour", "[vertex_colouring]") {
  vsdm::CubeMeshOptions o;
  o.n = 6;
  const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::mt19937_64 rng(11);
  for (int rep = 0; rep < 3; ++rep) {
    // A random subset (every other vertex kept at random), in random order.
    std::vector<std::int32_t> order;
    for (std::size_t v = 0; v < m.points.size(); ++v)
      if (rep == 0 || rng() % 2) order.push_back(static_cast<std::int32_t>(v));
    std::shuffle(order.begin(), order.end(), rng);
    const vsdm::VertexColouring c = vsdm::colour_vertices(m, topo, order);
    REQUIRE(c.vertices.size() == order.size());
    std::vector<int> colour(m.points.size(), -1);
    for (std::size_t k = 0; k < c.colours(); ++k) {
      const vsdm::IdRange r = c.colour(k);
      REQUIRE(!r.empty());
      REQUIRE(std::is_sorted(r.begin(), r.end()));
      for (const std::int32_t v : r) {
        REQUIRE(colour[v] == -1);
        colour[v] = static_cast<int>(k);
      }
    }
    for (const std::int32_t v : order) REQUIRE(colour[v] >= 0);
    for (const vsdm::Tet& t : m.tets)
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          if (colour[t[i]] >= 0) REQUIRE(colour[t[i]] != colour[t[j]]);
    // First fit: at most one more colour than the largest number of
    // neighbours (a Kuhn cube vertex has at most 14).
    CHECK(c.colours() <= 15);
    CHECK(c.colours() >= 4);  // a tet's four vertices need four
  }
}

TEST_CASE("colour_vertices refuses duplicates and out-of-range ids", "[vertex_colouring]") {
  vsdm::CubeMeshOptions o;
  o.n = 2;
  const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  CHECK_THROWS_AS(vsdm::colour_vertices(m, topo, {0, 1, 0}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::colour_vertices(m, topo, {0, static_cast<std::int32_t>(m.points.size())}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::colour_vertices(m, topo, {-1}), std::invalid_argument);
  CHECK(vsdm::colour_vertices(m, topo, {}).colours() == 0);
}
