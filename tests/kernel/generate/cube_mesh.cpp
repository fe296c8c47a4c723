// kernel/generate/cube_mesh.h: the generated meshes the demo, tests and benchmarks use.
#include "kernel/generate/cube_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"
#include "kernel/exact/census.h"

TEST_CASE("a Kuhn cube has 6 n^3 positive tets and (n+1)^3 vertices", "[cube_mesh]") {
  for (int n : {1, 2, 5}) {
    vsdm::CubeMeshOptions o;
    o.n = n;
    o.size = 2.0;
    const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
    CHECK(m.tets.size() == static_cast<std::size_t>(6 * n * n * n));
    CHECK(m.points.size() == static_cast<std::size_t>((n + 1) * (n + 1) * (n + 1)));
    CHECK(m.labels.size() == m.tets.size());
    for (const vsdm::Tet& t : m.tets)
      REQUIRE(vsdm::test::rational_orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) ==
              vsdm::Sign::Positive);
    CHECK(m.points.back() == vsdm::Point3{2.0, 2.0, 2.0});
  }
}

TEST_CASE("jitter is deterministic per seed and leaves the boundary in place", "[cube_mesh]") {
  vsdm::CubeMeshOptions o;
  o.n = 4;
  o.jitter = 0.1;
  o.seed = 9;
  const vsdm::TetMesh a = vsdm::make_cube_mesh(o), b = vsdm::make_cube_mesh(o);
  CHECK(a.points == b.points);
  o.seed = 10;
  const vsdm::TetMesh c = vsdm::make_cube_mesh(o);
  CHECK(a.points != c.points);
  CHECK(a.points[0] == vsdm::Point3{0, 0, 0});
  // A small jitter keeps every tet positive.
  CHECK(vsdm::exact_census(a).all_positive());
}

TEST_CASE("dropped cells drop their unused vertices", "[cube_mesh]") {
  vsdm::CubeMeshOptions o;
  o.n = 2;
  o.keep_cell = [](int i, int j, int k) { return i == 0 && j == 0 && k == 0; };
  const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  CHECK(m.tets.size() == 6);
  CHECK(m.points.size() == 8);
  for (const vsdm::Tet& t : m.tets)
    for (auto v : t) CHECK((v >= 0 && v < 8));
}

TEST_CASE("flip_tet inverts exactly one tet", "[cube_mesh]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  vsdm::flip_tet(m, 17);
  const vsdm::Census c = vsdm::exact_census(m);
  CHECK(c.negative == 1);
  CHECK(c.negative_ids == std::vector<std::int32_t>{17});
  CHECK_THROWS_AS(vsdm::flip_tet(m, m.tets.size()), std::out_of_range);
  vsdm::CubeMeshOptions zero;
  zero.n = 0;
  CHECK_THROWS_AS(vsdm::make_cube_mesh(zero), std::invalid_argument);
}
