// kernel/repair/stubs.h: the stubs of a chain from a box to the boundary,
// counted from the chain as built; the check asked only where the apex is
// held elsewhere; a tet the repair added stays; bad sizes refused.
#include "kernel/repair/stubs.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "tests/support/labelled_cube.h"
#include "tests/support/structure_oracle.h"

using vsdm::TetMesh;

namespace {

constexpr int kN = 8;

// An 8^3 cube, a 3^3 box of cells (label 12) and the chain to the boundary
// from the tet glued onto its x = 3/8 face (tests/support/labelled_cube.h),
// labelled 12 too: from the boundary end to the glued tet.
struct BoxAndChain {
  TetMesh mesh;
  std::vector<std::int32_t> chain;
  std::vector<std::int32_t> box_owner;  // 0 on the box, -1 elsewhere
};

BoxAndChain box_and_chain() {
  BoxAndChain b;
  b.mesh = vsdm::test::labelled_cube(
      kN, [](int i, int j, int k) { return i >= 3 && i <= 5 && j >= 3 && j <= 5 && k >= 3 && k <= 5 ? 12 : 1; });
  b.box_owner.assign(b.mesh.tets.size(), -1);
  for (std::size_t t = 0; t < b.mesh.tets.size(); ++t)
    if (b.mesh.labels[t] == 12) b.box_owner[t] = 0;
  b.chain = vsdm::test::chain_to_boundary(b.mesh, kN, 2, 4, 4, 12, 1);
  for (const std::int32_t t : b.chain) b.mesh.labels[t] = 12;
  return b;
}

}  // namespace

TEST_CASE("trim_stubs: the chain's tets left once its end on the boundary went, the box alone stays", "[stubs]") {
  BoxAndChain b = box_and_chain();
  REQUIRE(b.chain.size() >= 4);
  std::vector<std::int32_t> original = b.box_owner;
  for (const std::int32_t t : b.chain) original[t] = 0;
  std::vector<std::int32_t> owner = original;
  std::set<std::int32_t> rest;  // the chain without its tets on the boundary
  for (const std::int32_t t : b.chain)
    if (vsdm::test::touches_x0(b.mesh, t)) owner[t] = -1;
    else rest.insert(t);
  REQUIRE(!rest.empty());
  {
    TetMesh valid = b.mesh;  // what phase 1 leaves is a valid structure
    for (std::size_t t = 0; t < valid.tets.size(); ++t) valid.labels[t] = owner[t] == 0 ? 12 : 1;
    REQUIRE(vsdm::test::structures_valid(valid, {{12}}));
  }
  std::size_t asked = 0;
  const vsdm::StubTrim r = vsdm::trim_stubs(b.mesh, vsdm::MeshTopology::build(b.mesh), 0, original, owner, [&] {
    ++asked;
    return true;
  });
  CHECK(std::set<std::int32_t>(r.tets.begin(), r.tets.end()) == rest);
  CHECK(r.tets.size() == rest.size());  // each once
  CHECK(owner == b.box_owner);
  CHECK(r.checked == 0);  // valid all along: every apex was the stub's alone
  CHECK(asked == 0);

  SECTION("a tet the repair added stays, and holds what lies behind it") {
    // The chain's tets from the boundary end: touching ones first, then
    // the rest in order. Mark the middle one of the rest as added.
    std::vector<std::int32_t> order;
    for (const std::int32_t t : b.chain)
      if (rest.count(t)) order.push_back(t);
    REQUIRE(order.size() >= 2);
    const std::size_t mid = order.size() / 2;
    std::vector<std::int32_t> orig2 = original, own2 = original;
    orig2[order[mid]] = -1;
    for (const std::int32_t t : b.chain)
      if (vsdm::test::touches_x0(b.mesh, t)) own2[t] = -1;
    const vsdm::StubTrim r2 =
        vsdm::trim_stubs(b.mesh, vsdm::MeshTopology::build(b.mesh), 0, orig2, own2, [] { return true; });
    CHECK(std::set<std::int32_t>(r2.tets.begin(), r2.tets.end()) ==
          std::set<std::int32_t>(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(mid)));
    CHECK(own2[order[mid]] == 0);
  }
}

TEST_CASE("trim_stubs: a stub whose apex another tet holds leaves only if the check says so", "[stubs]") {
  // The box, the tet u glued onto it, one face neighbour s of u outside
  // that left, and a tet w holding u's apex but no face of u: not valid
  // (w touches u at a vertex), so the check is asked.
  BoxAndChain b = box_and_chain();
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  const std::int32_t u = b.chain.back();
  std::int32_t s = -1;
  for (int f = 0; f < 4 && s < 0; ++f) {
    const std::int32_t x = topo.neighbor(static_cast<std::size_t>(u), f);
    if (x >= 0 && b.box_owner[x] < 0) s = x;
  }
  REQUIRE(s >= 0);
  std::set<std::int32_t> box_vertices;
  for (std::size_t t = 0; t < b.mesh.tets.size(); ++t)
    if (b.box_owner[t] == 0) box_vertices.insert(b.mesh.tets[t].begin(), b.mesh.tets[t].end());
  std::int32_t apex = -1;
  for (const std::int32_t v : b.mesh.tets[u])
    if (!box_vertices.count(v)) apex = v;
  REQUIRE(apex >= 0);
  std::int32_t w = -1;
  for (const std::int32_t t : topo.one_ball(apex)) {
    if (t == u || t == s || b.box_owner[t] == 0) continue;
    int shared = 0;
    for (const std::int32_t v : b.mesh.tets[t]) shared += std::count(b.mesh.tets[u].begin(), b.mesh.tets[u].end(), v);
    const bool touches_box = std::any_of(b.mesh.tets[t].begin(), b.mesh.tets[t].end(),
                                         [&](std::int32_t v) { return box_vertices.count(v) > 0; });
    if (shared == 1 && !touches_box) w = t;
  }
  REQUIRE(w >= 0);
  std::vector<std::int32_t> original = b.box_owner;
  original[u] = original[s] = original[w] = 0;
  for (const bool yes : {false, true}) {
    std::vector<std::int32_t> owner = original;
    owner[s] = -1;
    std::size_t asked = 0;
    const vsdm::StubTrim r = vsdm::trim_stubs(b.mesh, topo, 0, original, owner, [&] {
      ++asked;
      CHECK(owner[u] == -1);  // asked after the tentative removal
      return yes;
    });
    CHECK(asked == 1);
    CHECK(r.checked == 1);
    CHECK(owner[u] == (yes ? -1 : 0));
    CHECK(r.tets == (yes ? std::vector<std::int32_t>{u} : std::vector<std::int32_t>{}));
    CHECK(owner[w] == 0);  // held by no face: not a stub
  }
}

TEST_CASE("trim_stubs: nothing left, nothing trimmed, and sizes that do not match are refused", "[stubs]") {
  BoxAndChain b = box_and_chain();
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  std::vector<std::int32_t> owner = b.box_owner;
  const vsdm::StubTrim r = vsdm::trim_stubs(b.mesh, topo, 0, b.box_owner, owner, [] { return true; });
  CHECK(r.tets.empty());
  CHECK(owner == b.box_owner);
  std::vector<std::int32_t> short_owner(3, 0);
  CHECK_THROWS_AS(vsdm::trim_stubs(b.mesh, topo, 0, b.box_owner, short_owner, [] { return true; }),
                  std::invalid_argument);
  CHECK_THROWS_AS(vsdm::trim_stubs(b.mesh, topo, 0, short_owner, owner, [] { return true; }), std::invalid_argument);
}
