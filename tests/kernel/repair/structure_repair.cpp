// kernel/repair/structure_repair.h: hand-made defects on Kuhn cubes, each
// repaired with the relabelled set checked against an independent count
// (validate_mesh as the judge, brute force over small sets of tets), or
// refused with its reason.
#include "kernel/repair/structure_repair.h"

#include <algorithm>
#include <functional>
#include <random>
#include <set>
#include <tuple>

#include <catch2/catch.hpp>

#include "kernel/exact/orientation.h"
#include "kernel/repair/vertex_cover.h"
#include "tests/support/labelled_cube.h"
#include "tests/support/structure_oracle.h"

using vsdm::RepairCause;
using vsdm::StructureRepairOptions;
using vsdm::StructureRepairResult;
using vsdm::TetMesh;
using vsdm::test::labelled_cube;
using vsdm::test::structures_valid;

namespace {

using Structures = std::vector<std::vector<std::int32_t>>;

StructureRepairResult repair(TetMesh& m, const Structures& s, double share = 1.0) {
  StructureRepairOptions o;
  o.max_share = share;
  return vsdm::repair_structures(m, vsdm::MeshTopology::build(m), s, o);
}

std::set<std::int32_t> relabelled(const StructureRepairResult& r) {
  std::set<std::int32_t> s;
  for (const auto& x : r.relabelled) s.insert(x.tet);
  return s;
}

// The tets of the balls of the given vertices.
std::vector<std::int32_t> around(const TetMesh& m, const std::vector<std::int32_t>& vertices) {
  std::set<std::int32_t> s;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (const std::int32_t v : vertices)
      if (std::count(m.tets[t].begin(), m.tets[t].end(), v)) s.insert(static_cast<std::int32_t>(t));
  return {s.begin(), s.end()};
}

std::int32_t vertex_at(const TetMesh& m, double x, double y, double z) {
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (std::abs(m.points[v][0] - x) < 1e-12 && std::abs(m.points[v][1] - y) < 1e-12 && std::abs(m.points[v][2] - z) < 1e-12)
      return static_cast<std::int32_t>(v);
  FAIL("no vertex there");
  return -1;
}

// The fewest tets among `candidates` whose label toggles between 12 and 1
// make structure 12 valid, by brute force over the subsets of up to
// max_size tets (0 when it is valid already, -1 when none is found).
int brute_min(TetMesh m, const std::vector<std::int32_t>& candidates, int max_size) {
  const auto toggle = [&](std::int32_t t) { m.labels[t] = m.labels[t] == 12 ? 1 : 12; };
  std::function<bool(std::size_t, int)> search = [&](std::size_t from, int left) {
    if (left == 0) return structures_valid(m, {{12}});
    for (std::size_t i = from; i < candidates.size(); ++i) {
      toggle(candidates[i]);
      const bool ok = search(i + 1, left - 1);
      toggle(candidates[i]);
      if (ok) return true;
    }
    return false;
  };
  for (int size = 0; size <= max_size; ++size)
    if (search(0, size)) return size;
  return -1;
}

void check_labels_follow(const TetMesh& before, const TetMesh& after, const StructureRepairResult& r) {
  for (std::size_t t = 0; t < before.tets.size(); ++t) {
    const auto it = std::find_if(r.relabelled.begin(), r.relabelled.end(),
                                 [&](const vsdm::RelabelledTet& x) { return x.tet == static_cast<std::int32_t>(t); });
    if (it == r.relabelled.end()) {
      CHECK(after.labels[t] == before.labels[t]);
    } else {
      CHECK(it->old_label == before.labels[t]);
      CHECK(it->new_label == after.labels[t]);
      CHECK(it->new_label != it->old_label);
    }
  }
  CHECK(after.tets == before.tets);
  CHECK(after.points == before.points);
}

// The stubs' closure, counted here from the labels alone: no tet of 12
// that shares a face with a tet that left 12 is held by 12 through one face
// only (phase 3's stubs would have taken it).
bool no_stub_left(const TetMesh& m, const StructureRepairResult& r) {
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  for (const auto& x : r.relabelled) {
    if (x.old_label != 12) continue;
    for (int f = 0; f < 4; ++f) {
      const std::int32_t u = topo.neighbor(static_cast<std::size_t>(x.tet), f);
      if (u < 0 || m.labels[u] != 12) continue;
      int held = 0;
      for (int g = 0; g < 4; ++g) {
        const std::int32_t w = topo.neighbor(static_cast<std::size_t>(u), g);
        held += w >= 0 && m.labels[w] == 12;
      }
      if (held == 1) return false;
    }
  }
  return true;
}

// How many tets the repair relabelled for a cause other than the stubs.
std::size_t not_stubs(const StructureRepairResult& r) {
  return static_cast<std::size_t>(std::count_if(r.relabelled.begin(), r.relabelled.end(),
                                                [](const vsdm::RelabelledTet& x) { return x.cause != RepairCause::Stub; }));
}

}  // namespace

TEST_CASE("a valid structure is left alone", "[structure_repair]") {
  TetMesh m = labelled_cube(5, [](int i, int j, int k) { return i >= 1 && i <= 2 && j >= 1 && j <= 3 && k == 2 ? 12 : 1; });
  const TetMesh before = m;
  const StructureRepairResult r = repair(m, {{12}}, 0.0);
  CHECK(r.applied());
  CHECK(r.relabelled.empty());
  CHECK(r.before[0].valid());
  CHECK(r.after[0].valid());
  CHECK(r.before[0].tets == 36);
  CHECK(m.labels == before.labels);
}

TEST_CASE("a one-tet island is taken out, and only it", "[structure_repair]") {
  TetMesh m = labelled_cube(6, [](int i, int j, int k) { return i >= 1 && i <= 2 && j >= 1 && j <= 2 && k >= 1 && k <= 2 ? 12 : 1; });
  std::int32_t island = -1;
  for (std::size_t t = 0; t < m.tets.size() && island < 0; ++t)
    if (vsdm::test::cell_of(m, t, 6) == std::array<int, 3>{4, 4, 3}) island = static_cast<std::int32_t>(t);
  m.labels[island] = 12;
  const TetMesh before = m;
  REQUIRE(!structures_valid(m, {{12}}));
  const StructureRepairResult r = repair(m, {{12}});
  REQUIRE(r.applied());
  CHECK(r.before[0].tet_components == 2);
  CHECK(r.before[0].surface_components == 2);
  CHECK(relabelled(r) == std::set<std::int32_t>{island});
  CHECK(r.relabelled[0].new_label == 1);
  CHECK(r.relabelled[0].cause == RepairCause::Cut);
  CHECK(structures_valid(m, {{12}}));
  check_labels_follow(before, m, r);
  // The volume moved is the island's.
  REQUIRE(r.volumes.size() == 2);
  const double v = r.relabelled[0].volume;
  CHECK(v == Approx(1.0 / (6 * 216)));
  CHECK(r.volumes[0].label == 1);
  CHECK(r.volumes[0].moved_in == v);
  CHECK(r.volumes[1].label == 12);
  CHECK(r.volumes[1].moved_out == v);
  CHECK(r.volumes[1].after == Approx(r.volumes[1].before - v));
}

TEST_CASE("a structure touching the boundary loses exactly its tets with a boundary vertex", "[structure_repair]") {
  TetMesh m = labelled_cube(5, [](int i, int j, int k) { return i <= 1 && j >= 1 && j <= 2 && k >= 1 && k <= 2 ? 12 : 1; });
  const TetMesh before = m;
  // The independent count: tets of 12 with a vertex on the plane x = 0.
  std::set<std::int32_t> expected;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (m.labels[t] == 12)
      for (const std::int32_t v : m.tets[t])
        if (m.points[v][0] == 0.0) expected.insert(static_cast<std::int32_t>(t));
  REQUIRE(expected.size() == 24);  // the four cells at x = 0

  SECTION("within a budget that allows it") {
    const StructureRepairResult r = repair(m, {{12}});
    REQUIRE(r.applied());
    CHECK(r.before[0].outer_contact == 9);  // the 3 x 3 vertices of the structure on x = 0
    CHECK(relabelled(r) == expected);
    for (const auto& x : r.relabelled) CHECK(x.cause == RepairCause::OuterContact);
    CHECK(structures_valid(m, {{12}}));
    check_labels_follow(before, m, r);
  }
  SECTION("over the default budget: refused, nothing changed") {
    const StructureRepairResult r = repair(m, {{12}}, 0.01);
    CHECK(!r.applied());
    INFO(r.refused);
    CHECK(r.refused.find("relabel 50 % of the volume of label 12 (structure 12) and 3.419 % of the volume of label 1") !=
          std::string::npos);
    CHECK(r.refused.find("budget of 1 %") != std::string::npos);
    CHECK(m.labels == before.labels);
  }
}

TEST_CASE("two touching structures are parted by the lightest cover", "[structure_repair]") {
  // Two cells of 12 and two of 51 in a row along x.
  TetMesh m = labelled_cube(6, [](int i, int j, int k) {
    if (j == 2 && k == 2 && (i == 1 || i == 2)) return 12;
    if (j == 2 && k == 2 && (i == 3 || i == 4)) return 51;
    return 1;
  });
  const TetMesh before = m;
  // The independent minimum: a brute force over the subsets of 12's tets
  // at a shared vertex (the plane x = 3/6).
  std::vector<std::int32_t> left, right;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    bool on_plane = false;
    for (const std::int32_t v : m.tets[t]) on_plane |= std::abs(m.points[v][0] - 0.5) < 1e-12;
    if (on_plane && m.labels[t] == 12) left.push_back(static_cast<std::int32_t>(t));
    if (on_plane && m.labels[t] == 51) right.push_back(static_cast<std::int32_t>(t));
  }
  REQUIRE(left.size() <= 16);
  double best = 1e300;
  for (std::uint32_t s = 0; s < (1u << left.size()); ++s) {
    double w = 0;
    std::set<std::int32_t> forced;
    for (std::size_t i = 0; i < left.size(); ++i) {
      const auto& q = m.tets[left[i]];
      if (s >> i & 1) {
        w += vsdm::signed_volume_approx(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]);
        continue;
      }
      for (const std::int32_t b : right)
        for (const std::int32_t v : m.tets[b])
          if (std::count(q.begin(), q.end(), v)) forced.insert(b);
    }
    for (const std::int32_t b : forced) {
      const auto& q = m.tets[b];
      w += vsdm::signed_volume_approx(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]);
    }
    best = std::min(best, w);
  }
  const StructureRepairResult r = repair(m, {{12}, {51}});
  REQUIRE(r.applied());
  CHECK(r.before[0].structure_contact == 4);
  CHECK(r.before[1].structure_contact == 4);
  double moved = 0;
  std::size_t contact = 0;
  for (const auto& x : r.relabelled)
    if (x.cause == RepairCause::StructureContact) {
      moved += x.volume;
      ++contact;
      CHECK(x.new_label == 1);
    }
  CHECK(contact > 0);
  CHECK(moved == Approx(best).epsilon(1e-12));
  CHECK(structures_valid(m, {{12}, {51}}));
  check_labels_follow(before, m, r);
}

TEST_CASE("a structure pinched at an edge: the fewest tets, as the brute force finds", "[structure_repair]") {
  // Cells (1,1,2) and (2,2,2) share only the edge x = y = 2/5.
  TetMesh m = labelled_cube(5, [](int i, int j, int k) {
    return k == 2 && ((i == 1 && j == 1) || (i == 2 && j == 2)) ? 12 : 1;
  });
  const TetMesh before = m;
  const std::int32_t a = vertex_at(m, 0.4, 0.4, 0.4), b = vertex_at(m, 0.4, 0.4, 0.6);
  const int minimum = brute_min(m, around(m, {a, b}), 3);
  REQUIRE(minimum >= 1);
  const StructureRepairResult r = repair(m, {{12}});
  REQUIRE(r.applied());
  CHECK(r.before[0].nonmanifold_edges == 1);
  CHECK(static_cast<int>(r.relabelled.size()) == minimum);
  CHECK(structures_valid(m, {{12}}));
  check_labels_follow(before, m, r);
}

TEST_CASE("a structure touching itself along an edge (a C whose ends meet): cut, as few as the brute force", "[structure_repair]") {
  // Seven cells of a layer around (2, 2): the ends (3, 2) and (2, 1) meet
  // along the edge x = 3/6, y = 2/6 only; one piece, one surface with a
  // non-manifold edge. Joining the ends would make a ring (genus 1).
  const std::set<std::pair<int, int>> c{{2, 1}, {1, 1}, {1, 2}, {1, 3}, {2, 3}, {3, 3}, {3, 2}};
  TetMesh m = labelled_cube(6, [&](int i, int j, int k) { return k == 2 && c.count({i, j}) ? 12 : 1; });
  const TetMesh before = m;
  // The brute force over the two end cells (a fill cannot help: it would
  // close the ring), every set of up to all of their 12 tets.
  std::vector<std::int32_t> ends;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const auto cell = vsdm::test::cell_of(m, t, 6);
    if (cell[2] == 2 && ((cell[0] == 3 && cell[1] == 2) || (cell[0] == 2 && cell[1] == 1)))
      ends.push_back(static_cast<std::int32_t>(t));
  }
  REQUIRE(ends.size() == 12);
  const int minimum = brute_min(m, ends, 6);
  REQUIRE(minimum >= 1);
  SECTION("the stubs kept: the fewest") {
    StructureRepairOptions o;
    o.max_share = 1.0;
    o.trim_stubs = false;
    const StructureRepairResult r = vsdm::repair_structures(m, vsdm::MeshTopology::build(m), {{12}}, o);
    REQUIRE(r.applied());
    CHECK(r.before[0].tet_components == 1);
    CHECK(r.before[0].nonmanifold_edges == 1);
    CHECK(static_cast<int>(r.relabelled.size()) == minimum);
    for (const auto& x : r.relabelled) CHECK(x.cause == RepairCause::Cut);
    CHECK(structures_valid(m, {{12}}));
    check_labels_follow(before, m, r);
  }
  SECTION("by default: the fewest, then the tets of the cut cell left hanging by one face") {
    const StructureRepairResult r = repair(m, {{12}});
    REQUIRE(r.applied());
    CHECK(static_cast<int>(not_stubs(r)) == minimum);
    for (const auto& x : r.relabelled) CHECK((x.cause == RepairCause::Cut || x.cause == RepairCause::Stub));
    CHECK(r.relabelled.size() > not_stubs(r));  // a Kuhn cell cut in part leaves stubs
    CHECK(no_stub_left(m, r));
    CHECK(structures_valid(m, {{12}}));
    check_labels_follow(before, m, r);
  }
}

TEST_CASE("a structure pinched at a vertex: the fewest tets, as the brute force finds", "[structure_repair]") {
  TetMesh m = labelled_cube(5, [](int i, int j, int k) { return (i == 1 && j == 1 && k == 1) || (i == 2 && j == 2 && k == 2) ? 12 : 1; });
  const TetMesh before = m;
  const std::int32_t p = vertex_at(m, 0.4, 0.4, 0.4);
  const int minimum = brute_min(m, around(m, {p}), 3);
  REQUIRE(minimum >= 1);
  const StructureRepairResult r = repair(m, {{12}});
  REQUIRE(r.applied());
  CHECK(r.before[0].nonmanifold_vertices == 1);
  CHECK(static_cast<int>(r.relabelled.size()) == minimum);
  CHECK(structures_valid(m, {{12}}));
  check_labels_follow(before, m, r);
}

TEST_CASE("a handle and a cavity: repaired, no more than the obvious fix moves", "[structure_repair]") {
  SECTION("a ring of eight cells (genus 1)") {
    TetMesh m = labelled_cube(5, [](int i, int j, int k) {
      return k == 2 && i >= 1 && i <= 3 && j >= 1 && j <= 3 && !(i == 2 && j == 2) ? 12 : 1;
    });
    const TetMesh before = m;
    REQUIRE(!structures_valid(m, {{12}}));
    const StructureRepairResult r = repair(m, {{12}});
    REQUIRE(r.applied());
    CHECK(r.before[0].euler == 0);
    CHECK(!r.relabelled.empty());
    CHECK(not_stubs(r) <= 6);  // filling the middle cell would do
    CHECK(no_stub_left(m, r));
    CHECK(structures_valid(m, {{12}}));
    check_labels_follow(before, m, r);
  }
  SECTION("a 3 x 3 x 3 block with an empty middle cell") {
    TetMesh m = labelled_cube(5, [](int i, int j, int k) {
      const bool block = i >= 1 && i <= 3 && j >= 1 && j <= 3 && k >= 1 && k <= 3;
      return block && !(i == 2 && j == 2 && k == 2) ? 12 : 1;
    });
    const TetMesh before = m;
    const StructureRepairResult r = repair(m, {{12}});
    REQUIRE(r.applied());
    CHECK(r.before[0].surface_components == 2);
    CHECK(r.relabelled.size() <= 6);  // the cavity's volume
    CHECK(structures_valid(m, {{12}}));
    check_labels_follow(before, m, r);
  }
}

TEST_CASE("random defects: every structure comes out valid, labels follow the report", "[structure_repair]") {
  std::mt19937_64 rng(5);
  std::size_t repaired = 0;
  for (int trial = 0; trial < 30; ++trial) {
    // Two rough balls, left (12) and right (51), their cells near the
    // surface toggled at random: pieces, pinches, handles, cavities and
    // contacts, at random.
    std::uniform_real_distribution<double> u(0, 1);
    const double r12 = 1.3 + u(rng), r51 = 1.3 + u(rng);
    TetMesh m = labelled_cube(8, [&](int i, int j, int k) {
      const auto d = [&](double c) { return std::sqrt((i + 0.5 - c) * (i + 0.5 - c) + (j - 3.5) * (j - 3.5) + (k - 3.5) * (k - 3.5)); };
      for (const auto& [c, r, l] : {std::tuple<double, double, std::int32_t>{2.6, r12, 12}, {5.4, r51, 51}}) {
        const double x = d(c);
        if (std::abs(x - r) < 0.8 ? u(rng) < 0.5 : x < r) return l;
      }
      return 1;
    });
    for (int s = 0; s < 6; ++s) {
      const std::size_t t = std::uniform_int_distribution<std::size_t>(0, m.tets.size() - 1)(rng);
      m.labels[t] = std::array<std::int32_t, 3>{1, 12, 51}[rng() % 3];
    }
    const TetMesh before = m;
    const StructureRepairResult r = repair(m, {{12}, {51}}, 1e9);
    if (!r.applied()) {
      // Only a structure that nothing is left of may be refused here.
      INFO(r.refused);
      CHECK(r.refused.find("could not be repaired") != std::string::npos);
      CHECK(m.labels == before.labels);
      continue;
    }
    ++repaired;
    CHECK(structures_valid(m, {{12}, {51}}));
    check_labels_follow(before, m, r);
    for (const auto& x : r.relabelled) CHECK((x.new_label == 1 || x.new_label == 12 || x.new_label == 51));
  }
  CHECK(repaired > 25);
}

TEST_CASE("phase 4 (blunt_share): a tet glued onto a box by one face leaves it, off by default, within the budget",
          "[structure_repair]") {
  // A 2x2x2 box of cells, and one tet of the cell beside it with a face on
  // the box: still one ball, but at the tet's far vertex the structure fills
  // only that tet's solid angle (a Kuhn tet's: 1/48 or 1/16 of the sphere,
  // tests/kernel/mesh/validation.cpp), below a tenth, while every vertex of
  // the box fills at least an eighth.
  TetMesh m = labelled_cube(6, [](int i, int j, int k) {
    return i >= 2 && i <= 3 && j >= 2 && j <= 3 && k >= 2 && k <= 3 ? 12 : 1;
  });
  const std::int32_t spike = vsdm::test::tet_on_low_x_face(m, 6, 4, 2, 2);
  REQUIRE(spike >= 0);
  m.labels[spike] = 12;
  REQUIRE(structures_valid(m, {{12}}));
  vsdm::ValidationOptions vo;
  vo.structures = {{12}};
  REQUIRE(vsdm::validate_mesh(m, vo).structures[0].sharp_vertices == 1);

  TetMesh off = m;
  CHECK(repair(off, {{12}}).relabelled.empty());  // off by default
  CHECK(off.labels == m.labels);

  StructureRepairOptions o;
  o.max_share = 1.0;
  o.blunt_share = 0.1;
  TetMesh on = m;
  const StructureRepairResult r = vsdm::repair_structures(on, vsdm::MeshTopology::build(on), {{12}}, o);
  INFO(r.refused);
  REQUIRE(r.applied());
  REQUIRE(r.relabelled.size() == 1);
  CHECK(r.relabelled[0].tet == spike);
  CHECK(r.relabelled[0].cause == RepairCause::SharpTip);
  CHECK(r.relabelled[0].new_label == 1);
  CHECK(on.labels[spike] == 1);
  CHECK(structures_valid(on, {{12}}));
  CHECK(vsdm::validate_mesh(on, vo).structures[0].sharp_vertices == 0);
  REQUIRE(r.notes.size() == 1);
  CHECK(r.notes[0].find("1 sharp surface vertices") != std::string::npos);

  // The budget counts these tets: the spike is 1/48 of the box's volume.
  // Over it, the tip stays and the rest of the repair (here nothing) is
  // made, and the note names the budget that would take it.
  o.max_share = 1e-3;
  TetMesh tight = m;
  const StructureRepairResult kept = vsdm::repair_structures(tight, vsdm::MeshTopology::build(tight), {{12}}, o);
  INFO(kept.refused);
  CHECK(kept.applied());
  CHECK(kept.relabelled.empty());
  CHECK(tight.labels == m.labels);
  REQUIRE(kept.notes.size() == 1);
  CHECK(kept.notes[0].find("the 1 tets at sharp tips stay: with them, the repair would relabel") != std::string::npos);
  CHECK(kept.notes[0].find("a budget of 0.03 (--max-relabel-share) would let them leave") != std::string::npos);
}

TEST_CASE("phase 3's stubs: a chain of tets from a box to the boundary leaves whole, within the budget",
          "[structure_repair]") {
  // A 3 x 3 x 3 box of cells (162 tets) and the shortest face-connected
  // chain of outside tets from one glued onto its x = 3/8 face to one with
  // a vertex on x = 0, touching the box only at the first one's face:
  // phase 1 takes the chain's tets on the boundary out; what is left of
  // the chain hangs by one face, tet after tet, and leaves too.
  const int n = 8;
  TetMesh m = labelled_cube(n, [](int i, int j, int k) {
    return i >= 3 && i <= 5 && j >= 3 && j <= 5 && k >= 3 && k <= 5 ? 12 : 1;
  });
  const TetMesh box = m;
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const std::vector<std::int32_t> path = vsdm::test::chain_to_boundary(m, n, 2, 4, 4, 12, 1);
  std::set<std::int32_t> chain, touching;
  for (const std::int32_t t : path) {
    chain.insert(t);
    m.labels[t] = 12;
    if (vsdm::test::touches_x0(m, t)) touching.insert(t);
  }
  REQUIRE(chain.size() >= 4);
  REQUIRE(touching.size() < chain.size());
  REQUIRE(!structures_valid(m, {{12}}));
  {
    TetMesh valid = m;  // the chain is no defect but its touching the boundary
    for (const std::int32_t t : touching) valid.labels[t] = 1;
    REQUIRE(structures_valid(valid, {{12}}));
  }
  const TetMesh before = m;

  SECTION("trimmed: the box is what is left, exactly") {
    TetMesh x = m;
    const StructureRepairResult r = repair(x, {{12}});
    INFO(r.refused);
    REQUIRE(r.applied());
    CHECK(relabelled(r) == chain);
    std::size_t stubs = 0;
    for (const auto& t : r.relabelled) {
      CHECK(t.new_label == 1);
      CHECK((t.cause == RepairCause::Stub) == (touching.count(t.tet) == 0));
      stubs += t.cause == RepairCause::Stub;
    }
    CHECK(stubs == chain.size() - touching.size());
    CHECK(x.labels == box.labels);
    CHECK(no_stub_left(x, r));
    CHECK(structures_valid(x, {{12}}));
    check_labels_follow(before, x, r);
  }
  SECTION("kept (trim_stubs off): only the tets on the boundary leave, the rest hangs on") {
    StructureRepairOptions o;
    o.max_share = 1.0;
    o.trim_stubs = false;
    TetMesh x = m;
    const StructureRepairResult r = vsdm::repair_structures(x, topo, {{12}}, o);
    REQUIRE(r.applied());
    CHECK(relabelled(r) == touching);
    CHECK(structures_valid(x, {{12}}));
  }
  SECTION("over the budget with them: the stubs stay, the repair is still made, the note says why") {
    // Each tet is 1/162 of the box's volume: a budget for the tets on the
    // boundary and one more tet, not for the whole chain.
    StructureRepairOptions o;
    o.max_share = (static_cast<double>(touching.size()) + 0.5) / 162;
    TetMesh x = m;
    const StructureRepairResult r = vsdm::repair_structures(x, topo, {{12}}, o);
    INFO(r.refused);
    REQUIRE(r.applied());
    CHECK(relabelled(r) == touching);
    CHECK(structures_valid(x, {{12}}));
    bool said = false;
    for (const std::string& s : r.notes)
      said = said || (s.find("stub tets stay: with them, the repair would relabel") != std::string::npos &&
                      s.find("(--max-relabel-share) would let them leave") != std::string::npos);
    CHECK(said);
  }
}
