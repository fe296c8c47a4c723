// kernel/repair/reorient.h: consistent vertex order, most tets positive.
#include "kernel/repair/reorient.h"

#include <random>

#include <catch2/catch.hpp>

#include "kernel/exact/census.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/validation.h"

namespace {

std::size_t inconsistent_faces(const vsdm::TetMesh& m) {
  for (const auto& i : vsdm::validate_mesh(m).issues)
    if (i.code == "inconsistent_orientation") return i.count;
  return 0;
}

}  // namespace

TEST_CASE("random flips are undone exactly", "[reorient]") {
  vsdm::CubeMeshOptions o;
  o.n = 4;
  const vsdm::TetMesh ref = vsdm::make_cube_mesh(o);
  vsdm::TetMesh m = ref;
  std::mt19937 rng(3);
  std::size_t flipped = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (rng() % 3 == 0) {
      vsdm::flip_tet(m, t);
      ++flipped;
    }
  REQUIRE(inconsistent_faces(m) > 0);
  const vsdm::ReorientResult r = vsdm::reorient_consistently(m);
  CHECK(r.orientable);
  CHECK(r.components == 1);
  CHECK(r.reordered == flipped);
  CHECK(m.tets == ref.tets);
  CHECK(inconsistent_faces(m) == 0);
}

TEST_CASE("a mirrored mesh comes out positive, a tangled one keeps its geometry", "[reorient]") {
  vsdm::CubeMeshOptions o;
  o.n = 4;
  o.jitter = 0.45;
  o.seed = 2;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::Census before = vsdm::exact_census(m);
  REQUIRE(before.negative > 0);  // tangled
  for (std::size_t t = 0; t < m.tets.size(); ++t) vsdm::flip_tet(m, t);
  const vsdm::ReorientResult r = vsdm::reorient_consistently(m);
  CHECK(r.reordered == m.tets.size());
  const vsdm::Census after = vsdm::exact_census(m);
  CHECK(after.negative_ids == before.negative_ids);  // geometry untouched
  CHECK(after.positive == before.positive);
}

TEST_CASE("components are oriented independently", "[reorient]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  o.keep_cell = [](int i, int, int) { return i != 1; };
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  // Mirror only the first component (cells with i == 0 come first per row,
  // so pick tets by their x coordinate).
  std::size_t mirrored = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (m.points[m.tets[t][0]][0] < 0.5) {
      vsdm::flip_tet(m, t);
      ++mirrored;
    }
  const vsdm::ReorientResult r = vsdm::reorient_consistently(m);
  CHECK(r.components == 2);
  CHECK(r.reordered == mirrored);
  CHECK(vsdm::exact_census(m).all_positive());
}
