// kernel/repair/ball_growth.h: regions grown by simple tets stay balls.
#include "kernel/repair/ball_growth.h"

#include <random>

#include <catch2/catch.hpp>

#include "tests/support/labelled_cube.h"
#include "tests/support/structure_oracle.h"

using vsdm::BallRegion;
using vsdm::TetMesh;
using vsdm::test::labelled_cube;
using vsdm::test::region_is_ball;
using Flags = std::vector<std::uint8_t>;

namespace {

Flags flags_of(const TetMesh& m, std::int32_t label) {
  Flags f(m.tets.size(), 0);
  for (std::size_t t = 0; t < m.tets.size(); ++t) f[t] = m.labels[t] == label;
  return f;
}

std::size_t count(const Flags& f) {
  std::size_t n = 0;
  for (const auto x : f) n += x;
  return n;
}

// Every allowed tet outside the region with a face on it is not simple:
// the growth stopped only where it had to.
bool maximal(const TetMesh& m, const vsdm::MeshTopology& topo, const Flags& allowed, const Flags& region, bool cone) {
  BallRegion r(m, topo, cone);
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (region[t]) r.add(static_cast<std::int32_t>(t));
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    if (!allowed[t] || region[t]) continue;
    bool touches = false;
    for (int i = 0; i < 4; ++i) touches |= r.face_in(static_cast<std::int32_t>(t), i);
    if (touches && r.simple(static_cast<std::int32_t>(t))) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("the simple-tet table on two tets and on a cell", "[ball_growth]") {
  // One Kuhn cell: its 6 tets around the main diagonal.
  const TetMesh m = labelled_cube(1, [](int, int, int) { return 1; });
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  BallRegion r(m, topo, false);
  CHECK(r.simple(0));  // the first tet of a region
  r.add(0);
  std::size_t face_neighbours = 0;
  for (std::int32_t t = 1; t < 6; ++t) {
    int shared = 0;
    for (int i = 0; i < 4; ++i) shared += topo.neighbor(static_cast<std::size_t>(t), i) == 0;
    // Every tet of the cell holds the diagonal, which tet 0 holds: with
    // no face on tet 0, t would touch it along that edge only.
    CHECK(r.simple(t) == (shared == 1));
    face_neighbours += shared;
  }
  CHECK(face_neighbours == 2);
  // Growing around the diagonal: the last tet closes the fan with two
  // faces on the region and its edge opposite both outside: simple; the
  // whole cell is a ball.
  Flags all(6, 1);
  const Flags grown = vsdm::grow_ball(m, topo, all, std::vector<double>(6, 0.0), 0);
  CHECK(count(grown) == 6);
  CHECK(region_is_ball(m, grown));
  // The cone side: the whole cell is on the boundary; the outside takes
  // every tet but one (the last would fill the sphere).
  const Flags outside = vsdm::grow_ball(m, topo, all, std::vector<double>(6, 0.0), -1);
  CHECK(count(outside) == 5);
}

TEST_CASE("a ring of cells: the grown ball stops where the loop would close", "[ball_growth]") {
  // Eight cells around the middle one of a 3 x 3 layer: a solid torus.
  const TetMesh m = labelled_cube(5, [](int i, int j, int k) {
    return k == 2 && i >= 1 && i <= 3 && j >= 1 && j <= 3 && !(i == 2 && j == 2) ? 12 : 1;
  });
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const Flags ring = flags_of(m, 12);
  REQUIRE(!region_is_ball(m, ring));
  std::int32_t seed = 0;
  while (!ring[seed]) ++seed;
  const Flags grown = vsdm::grow_ball(m, topo, ring, std::vector<double>(m.tets.size(), 0.0), seed);
  CHECK(region_is_ball(m, grown));
  CHECK(count(grown) < count(ring));
  CHECK(count(grown) > count(ring) / 2);
  CHECK(maximal(m, topo, ring, grown, false));
  for (std::size_t t = 0; t < m.tets.size(); ++t) CHECK((!grown[t] || ring[t]));

  // From the outside: the ring's hole must stay unfilled by the outside
  // ball; what it leaves (ring plus the tets it could not take) is a ball.
  Flags outside_allowed(m.tets.size());
  for (std::size_t t = 0; t < m.tets.size(); ++t) outside_allowed[t] = !ring[t];
  const Flags outside = vsdm::grow_ball(m, topo, outside_allowed, std::vector<double>(m.tets.size(), 0.0), -1);
  Flags left(m.tets.size());
  for (std::size_t t = 0; t < m.tets.size(); ++t) left[t] = !outside[t];
  CHECK(count(left) > count(ring));
  CHECK(region_is_ball(m, left));
  CHECK(maximal(m, topo, outside_allowed, outside, true));
}

TEST_CASE("random regions: whatever the order, the grown ball is a ball and maximal", "[ball_growth]") {
  std::mt19937_64 rng(12);
  std::size_t cut_seen = 0, fill_seen = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::uniform_int_distribution<int> pick(0, 9);
    const int threshold = 3 + trial % 5;
    TetMesh m = labelled_cube(5, [&](int i, int j, int k) {
      const bool inner = i > 0 && j > 0 && k > 0 && i < 4 && j < 4 && k < 4;
      return inner && pick(rng) < threshold ? 12 : 1;
    });
    // Some single tets too, for pinches at edges and vertices.
    for (int s = 0; s < 4; ++s) {
      const std::size_t t = std::uniform_int_distribution<std::size_t>(0, m.tets.size() - 1)(rng);
      m.labels[t] = m.labels[t] == 12 ? 1 : 12;
    }
    const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
    const Flags set = flags_of(m, 12);
    if (count(set) == 0) continue;
    std::vector<double> priority(m.tets.size());
    for (double& p : priority) p = std::uniform_real_distribution<double>(0, 1)(rng);
    std::int32_t seed = 0;
    while (!set[seed]) ++seed;
    const Flags grown = vsdm::grow_ball(m, topo, set, priority, seed);
    CHECK(region_is_ball(m, grown));
    CHECK(maximal(m, topo, set, grown, false));
    cut_seen += count(set) - count(grown);

    Flags outside_allowed(m.tets.size());
    for (std::size_t t = 0; t < m.tets.size(); ++t) outside_allowed[t] = !set[t];
    const Flags outside = vsdm::grow_ball(m, topo, outside_allowed, priority, -1);
    Flags left(m.tets.size());
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
      left[t] = !outside[t];
      CHECK((!outside[t] || outside_allowed[t]));
    }
    CHECK(region_is_ball(m, left));
    CHECK(maximal(m, topo, outside_allowed, outside, true));
    fill_seen += count(left) - count(set);
  }
  // The random sets were not all balls already: both sides had work.
  CHECK(cut_seen > 0);
  CHECK(fill_seen > 0);
}
