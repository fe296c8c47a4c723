// kernel/repair/prepare.h: the invariants of vsdm prepare, checked with GMP
// rationals on random labelled cubes with defects and a mixed or mirrored
// vertex order, and every refusal with its reason.
#include "kernel/repair/prepare.h"

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <functional>
#include <tuple>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "tests/support/labelled_cube.h"
#include "tests/support/prepare_oracle.h"

using vsdm::PrepareOptions;
using vsdm::PrepareRefusal;
using vsdm::PrepareResult;
using vsdm::TetMesh;
using vsdm::test::labelled_cube;

namespace {

using Structures = std::vector<std::vector<std::int32_t>>;

void check_invariants(const TetMesh& in, const TetMesh& out, const PrepareResult& r, const Structures& structures) {
  CHECK(vsdm::test::prepare_violation(in, out, r, structures) == "");
}

// Two rough balls (12 left, 51 right), their cells near the surface
// toggled at random, then a few single tets: every defect at random.
TetMesh rough_structures(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  const double c = (n - 1) / 2.0, r12 = 0.22 * n * (0.8 + 0.4 * u(rng)), r51 = 0.18 * n * (0.8 + 0.4 * u(rng));
  TetMesh m = labelled_cube(n, [&](int i, int j, int k) {
    const auto d = [&](double x) { return std::sqrt((i - x) * (i - x) + (j - c) * (j - c) + (k - c) * (k - c)); };
    for (const auto& [x, r, l] : {std::tuple<double, double, std::int32_t>{0.3 * n - 0.5, r12, 12}, {0.7 * n - 0.5, r51, 51}}) {
      const double dist = d(x);
      if (std::abs(dist - r) < 0.8 ? u(rng) < 0.5 : dist < r) return l;
    }
    return 1;
  });
  for (int s = 0; s < 3; ++s) {
    const std::size_t t = std::uniform_int_distribution<std::size_t>(0, m.tets.size() - 1)(rng);
    m.labels[t] = std::array<std::int32_t, 3>{1, 12, 51}[rng() % 3];
  }
  return m;
}

}  // namespace

TEST_CASE("prepare keeps every invariant on random defects, orders and jitter", "[prepare]") {
  std::mt19937_64 rng(2024);
  std::size_t prepared = 0, reordered = 0, relabelled = 0, split = 0;
  for (int trial = 0; trial < 24; ++trial) {
    TetMesh m = rough_structures(rng, 6 + trial % 3);
    // A little jitter keeps every tet positive but makes midpoints round.
    vsdm::CubeMeshOptions o;
    o.n = 6 + trial % 3;
    o.jitter = 0.1;
    o.seed = static_cast<std::uint64_t>(trial);
    m.points = vsdm::make_cube_mesh(o).points;
    if (trial % 3 == 1)
      for (std::size_t t = 0; t < m.tets.size(); ++t) vsdm::flip_tet(m, t);  // mirrored
    if (trial % 3 == 2)
      for (std::size_t t = 0; t < m.tets.size(); t += 1 + rng() % 5) vsdm::flip_tet(m, t);  // mixed
    const TetMesh input = m;
    PrepareOptions po;
    po.structures = {{12}, {51}};
    po.repair.max_share = 1e9;
    const PrepareResult r = vsdm::prepare_mesh(m, po);
    if (!r.ok()) {
      // A structure that nothing is left of is the one refusal expected.
      INFO(r.reason);
      CHECK(r.refusal == PrepareRefusal::StructureRepair);
      CHECK(r.reason.find("nothing would be left") != std::string::npos);
      CHECK(m.points == input.points);
      CHECK(m.tets == input.tets);
      CHECK(m.labels == input.labels);
      continue;
    }
    ++prepared;
    reordered += r.orientation.reordered;
    relabelled += r.structures.relabelled.size();
    split += r.chords.vertices_added;
    CHECK(r.order_inconsistent == (trial % 3 == 2));
    if (trial % 3 == 1) CHECK(r.orientation.reordered == input.tets.size());
    check_invariants(input, m, r, po.structures);
  }
  CHECK(prepared >= 18);
  CHECK(reordered > 0);
  CHECK(relabelled > 0);
  CHECK(split > 0);
}

TEST_CASE("prepare refuses what it cannot repair, and leaves the mesh as it was", "[prepare]") {
  PrepareOptions po;
  po.structures = {{12}};
  const auto refused = [&](TetMesh m, PrepareRefusal why, const std::string& text) {
    const TetMesh before = m;
    const PrepareResult r = vsdm::prepare_mesh(m, po);
    CHECK(r.refusal == why);
    INFO(r.reason);
    CHECK(r.reason.find(text) != std::string::npos);
    CHECK(m.points == before.points);
    CHECK(m.tets == before.tets);
    CHECK(m.labels == before.labels);
  };
  const auto block = [](int i, int j, int k) { return i >= 1 && i <= 2 && j >= 1 && j <= 2 && k >= 1 && k <= 2 ? 12 : 1; };

  SECTION("a label no tet has") {
    po.structures = {{12}, {13}};
    refused(labelled_cube(4, block), PrepareRefusal::MissingLabel, "no tet has label 13 (labels present: 1, 12)");
  }
  SECTION("a label in two structures") {
    po.structures = {{12}, {1, 12}};
    TetMesh m = labelled_cube(4, block);
    CHECK_THROWS_AS(vsdm::prepare_mesh(m, po), std::invalid_argument);
  }
  SECTION("an invalid mesh: two cells sharing only a vertex") {
    vsdm::CubeMeshOptions o;
    o.n = 2;
    o.keep_cell = [](int i, int j, int k) { return i == j && j == k; };
    TetMesh m = vsdm::make_cube_mesh(o);
    m.labels.assign(m.tets.size(), 12);
    refused(m, PrepareRefusal::InvalidMesh, "vertices whose link is not a sphere");
  }
  SECTION("tangled geometry") {
    vsdm::CubeMeshOptions o;
    o.n = 5;
    o.jitter = 0.7;
    TetMesh m = vsdm::make_cube_mesh(o);
    for (std::size_t t = 0; t < m.tets.size(); ++t) m.labels[t] = t % 7 ? 1 : 12;
    refused(m, PrepareRefusal::NonPositive, "whatever the vertex order");
  }
  SECTION("not one ball: a cube with a cavity") {
    vsdm::CubeMeshOptions o;
    o.n = 3;
    o.keep_cell = [](int i, int j, int k) { return !(i == 1 && j == 1 && k == 1); };
    TetMesh m = vsdm::make_cube_mesh(o);
    for (std::size_t t = 0; t < m.tets.size(); ++t) m.labels[t] = t < 6 ? 12 : 1;
    refused(m, PrepareRefusal::NotABall, "prepare does not change the outer boundary");
  }
  SECTION("a repair over the budget") {
    TetMesh m = labelled_cube(4, [](int i, int j, int k) { return i <= 1 && j >= 1 && j <= 2 && k >= 1 && k <= 2 ? 12 : 1; });
    refused(m, PrepareRefusal::StructureRepair, "more than the budget of 1 %");
  }
}

TEST_CASE("prepare of a clean model changes nothing but the chords", "[prepare]") {
  TetMesh m = labelled_cube(5, [](int i, int j, int k) { return i >= 1 && i <= 3 && j >= 1 && j <= 3 && k >= 1 && k <= 3 ? 12 : 1; });
  const TetMesh input = m;
  PrepareOptions po;
  po.structures = {{12}};
  po.chords.reset();
  const PrepareResult r = vsdm::prepare_mesh(m, po);
  REQUIRE(r.ok());
  CHECK(r.orientation.reordered == 0);
  CHECK(r.structures.relabelled.empty());
  CHECK(!r.chords_ran);
  CHECK(m.points == input.points);
  CHECK(m.tets == input.tets);
  CHECK(m.labels == input.labels);
  // With the chords: the boundary's and the structure's, and then every tet
  // has a free vertex.
  po.chords = vsdm::ChordSides::Both;
  TetMesh s = input;
  const PrepareResult rc = vsdm::prepare_mesh(s, po);
  REQUIRE(rc.ok());
  CHECK(rc.chords.before.no_free_vertex > 0);
  CHECK(rc.chords.before.four_oms > 0);
  CHECK(rc.chords.after.no_free_vertex == 0);
  check_invariants(input, s, rc, po.structures);
}

TEST_CASE("the invariant oracle notices each kind of broken invariant", "[prepare]") {
  TetMesh m = labelled_cube(5, [](int i, int j, int k) { return i >= 1 && i <= 3 && j >= 1 && j <= 3 && k >= 1 && k <= 3 ? 12 : 1; });
  m.labels[0] = 12;  // an island at a corner: relabelled by the repair
  const TetMesh input = m;
  PrepareOptions po;
  po.structures = {{12}};
  po.repair.max_share = 1;
  const PrepareResult r = vsdm::prepare_mesh(m, po);
  REQUIRE(r.ok());
  REQUIRE(!r.structures.relabelled.empty());
  REQUIRE(vsdm::test::prepare_violation(input, m, r, po.structures).empty());
  const auto broken = [&](const std::function<void(TetMesh&, PrepareResult&)>& edit, const std::string& what) {
    TetMesh x = m;
    PrepareResult y = r;
    edit(x, y);
    CHECK(vsdm::test::prepare_violation(input, x, y, po.structures).find(what) != std::string::npos);
  };
  broken([](TetMesh& x, PrepareResult&) { x.points[3][0] += 1e-9; }, "an old vertex moved");
  broken([](TetMesh& x, PrepareResult&) { x.labels[100] = x.labels[100] == 1 ? 12 : 1; }, "label");
  broken([](TetMesh&, PrepareResult& y) { y.structures.relabelled.pop_back(); }, "label");
  broken([](TetMesh& x, PrepareResult&) { vsdm::flip_tet(x, 5); }, "not strictly positive");
  broken([](TetMesh& x, PrepareResult&) { x.labels.back() = x.labels.back() == 1 ? 12 : 1; }, "volume");
  broken([](TetMesh& x, PrepareResult&) { x.points.back()[0] += 10; }, "not strictly positive");
}
