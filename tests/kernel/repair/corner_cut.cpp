// kernel/repair/corner_cut.h: a structure touching the boundary at one
// vertex of a Kuhn cube, cut by hand-counted numbers and GMP rationals (on
// a dyadic grid the split points lie exactly on their edges, so each tet's
// parts keep its volume and the corners are exactly 1/64 of their tets);
// an edge contact left alone; a refused cut; and the invariants on random
// labellings of jittered cubes (conformity and the boundary sphere by
// validate_mesh, positivity and volume by rationals).
#include "kernel/repair/corner_cut.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>

#include <catch2/catch.hpp>

#include "kernel/exact/census.h"
#include "kernel/mesh/topology.h"
#include "kernel/mesh/validation.h"
#include "kernel/repair/prepare.h"
#include "kernel/repair/structure_repair.h"
#include "tests/support/exact_oracle.h"
#include "tests/support/labelled_cube.h"
#include "tests/support/prepare_oracle.h"
#include "tests/support/structure_oracle.h"

using vsdm::CornerCutOptions;
using vsdm::CornerCutResult;
using vsdm::MeshTopology;
using vsdm::Point3;
using vsdm::Tet;
using vsdm::TetMesh;

namespace {

using Structures = std::vector<std::vector<std::int32_t>>;

mpq_class total_volume(const TetMesh& m) {
  mpq_class v = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t) v += vsdm::test::rational_tet_det(m, t);
  return v;
}

std::int32_t vertex_at(const TetMesh& m, double x, double y, double z) {
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (m.points[v] == Point3{x, y, z}) return static_cast<std::int32_t>(v);
  return -1;
}

bool holds(const Tet& q, std::int32_t v) { return std::find(q.begin(), q.end(), v) != q.end(); }

// A 4^3 Kuhn cube (vertices on multiples of 1/4) whose structure 12 is the
// block of cells (1, 1..2, 1..2) and the two tets of cell (0, 2, 2) whose
// path leaves its corner v = (0, 1/2, 1/2) along x: their other vertices
// (1, 2..3, 2..3) / 4 are inside, so the structure touches the boundary at
// v alone. With edge_too, also the tet of that cell whose path starts
// along y then x: its vertex (0, 3/4, 1/2) is on the boundary too.
TetMesh touching_at_a_vertex(bool edge_too, std::int32_t& v) {
  TetMesh m = vsdm::test::labelled_cube(4, [](int i, int j, int k) {
    return i == 1 && j >= 1 && j <= 2 && k >= 1 && k <= 2 ? 12 : 1;
  });
  v = vertex_at(m, 0, 0.5, 0.5);
  const std::int32_t x = vertex_at(m, 0.25, 0.5, 0.5), yx = vertex_at(m, 0.25, 0.75, 0.5),
                     y = vertex_at(m, 0, 0.75, 0.5);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& q = m.tets[t];
    if (vsdm::test::cell_of(m, t, 4) != std::array<int, 3>{0, 2, 2} || !holds(q, v)) continue;
    if (holds(q, x) || (edge_too && holds(q, y) && holds(q, yx))) m.labels[t] = 12;
  }
  return m;
}

std::size_t structure_tets_at(const TetMesh& m, std::int32_t v) {
  std::size_t n = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t) n += m.labels[t] == 12 && holds(m.tets[t], v);
  return n;
}

// Nothing changed: the same points (bit for bit), tets and labels.
void check_same_mesh(const TetMesh& a, const TetMesh& b) {
  CHECK(a.points == b.points);
  CHECK(a.tets == b.tets);
  CHECK(a.labels == b.labels);
}

}  // namespace

TEST_CASE("a structure touching the boundary at one vertex keeps all but the corners of its tets there",
          "[corner_cut]") {
  std::int32_t v = -1;
  TetMesh m = touching_at_a_vertex(false, v);
  REQUIRE(v >= 0);
  REQUIRE(structure_tets_at(m, v) == 2);
  const TetMesh in = m;
  const MeshTopology topo = MeshTopology::build(m);
  const CornerCutResult r = vsdm::cut_corners(m, topo, {{12}});
  CHECK(r.contact_vertices == 1);
  CHECK(r.edge_contacts == 0);
  REQUIRE(r.cut == std::vector<std::int32_t>{v});
  CHECK(r.refused.empty());
  CHECK(r.structure_tets == 2);
  // Far ends: (1, 2, 2), (1, 3, 2), (1, 2, 3), (1, 3, 3) / 4.
  CHECK(r.vertices_added == 4);
  CHECK(r.off_edge == 0);
  // One new tet per (tet at v, far end in it): counted on the input.
  std::size_t pairs = 0;
  for (const Tet& q : in.tets)
    if (holds(q, v))
      for (const std::int32_t a : q)
        pairs += a != v && std::abs(in.points[a][0] - 0.25) < 1e-12 && in.points[a][1] >= 0.5 && in.points[a][2] >= 0.5;
  CHECK(r.tets_added == pairs);
  CHECK(m.tets.size() == in.tets.size() + r.tets_added);
  CHECK(m.points.size() == in.points.size() + 4);
  CHECK(std::memcmp(m.points.data(), in.points.data(), in.points.size() * sizeof(Point3)) == 0);
  // The split points, at a quarter of each edge from v.
  for (std::size_t i = in.points.size(); i < m.points.size(); ++i) {
    CHECK(m.points[i][0] == 0.0625);
    CHECK((m.points[i][1] == 0.5 || m.points[i][1] == 0.5625));
  }

  // Conforming, the boundary the same sphere, every tet positive, volumes
  // exact per label.
  CHECK(vsdm::validate_mesh(m).valid());
  CHECK(vsdm::exact_census(m).all_positive());
  CHECK(vsdm::test::unoriented_boundary(m) == vsdm::test::unoriented_boundary(in));
  CHECK(total_volume(m) == total_volume(in));
  CHECK(vsdm::test::rational_label_volumes(m) == vsdm::test::rational_label_volumes(in));

  // Of the structure's tets only the corners keep v, each 1/64 of its tet,
  // which keeps its id; no other structure tet has a boundary vertex.
  mpq_class corners = 0, cut = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    if (m.labels[t] != 12) continue;
    const Tet& q = m.tets[t];
    if (holds(q, v)) {
      CHECK(t < in.tets.size());
      CHECK(std::count_if(q.begin(), q.end(), [&](std::int32_t w) { return w >= static_cast<std::int32_t>(in.points.size()); }) == 3);
      corners += vsdm::test::rational_tet_det(m, t);
      cut += vsdm::test::rational_tet_det(in, t);
    } else {
      CHECK(std::none_of(q.begin(), q.end(), [&](std::int32_t w) { return w < static_cast<std::int32_t>(topo.num_vertices()) && topo.on_boundary(w); }));
    }
  }
  CHECK(cut > 0);
  CHECK(corners * 64 == cut);

  // The repair then relabels the two corners, and the structure is valid.
  TetMesh repaired = m;
  const vsdm::StructureRepairResult sr = vsdm::repair_structures(repaired, MeshTopology::build(repaired), {{12}}, {});
  REQUIRE(sr.applied());
  REQUIRE(sr.relabelled.size() == 2);
  mpq_class relabelled = 0;
  for (const vsdm::RelabelledTet& x : sr.relabelled) {
    CHECK(x.cause == vsdm::RepairCause::OuterContact);
    CHECK(x.new_label == 1);
    relabelled += vsdm::test::rational_tet_det(m, static_cast<std::size_t>(x.tet));
  }
  CHECK(relabelled * 64 == cut);
  CHECK(vsdm::test::structures_valid(repaired, {{12}}));
}

TEST_CASE("prepare over the budget relabels the corners only, 1/64 of the tets uncut", "[corner_cut]") {
  std::int32_t v = -1;
  const TetMesh in = touching_at_a_vertex(false, v);
  // Two whole tets are 2/26 of the structure, over the budget of 1 %: the
  // corners are cut. With no cut, and a budget of 1, the tets leave it.
  const auto relabelled_volume = [&](bool cut) {
    TetMesh m = in;
    vsdm::PrepareOptions po;
    po.structures = {{12}};
    if (!cut) {
      po.corners.reset();
      TetMesh refused = in;
      CHECK(vsdm::prepare_mesh(refused, po).refusal == vsdm::PrepareRefusal::StructureRepair);
      po.repair.max_share = 1;
    }
    const vsdm::PrepareResult r = vsdm::prepare_mesh(m, po);
    REQUIRE(r.ok());
    CHECK(r.corners_tried == cut);
    CHECK(vsdm::test::prepare_violation(in, m, r, po.structures) == "");
    CHECK(r.corners_ran == cut);
    CHECK(r.corners.cut.size() == (cut ? 1u : 0u));
    CHECK(r.structures.relabelled.size() == 2);
    // The tets relabelled, as they were when relabelled (after the cut).
    TetMesh before = in;
    if (cut) vsdm::cut_corners(before, MeshTopology::build(before), po.structures);
    mpq_class sum = 0;
    for (const vsdm::RelabelledTet& x : r.structures.relabelled) sum += vsdm::test::rational_tet_det(before, static_cast<std::size_t>(x.tet));
    return sum;
  };
  const mpq_class with = relabelled_volume(true), without = relabelled_volume(false);
  CHECK(without > 0);
  CHECK(with * 64 == without);
  // Within the budget uncut, nothing is cut: the same mesh as without.
  TetMesh a = in, b = in;
  vsdm::PrepareOptions po;
  po.structures = {{12}};
  po.repair.max_share = 1;
  const vsdm::PrepareResult ra = vsdm::prepare_mesh(a, po);
  po.corners.reset();
  vsdm::prepare_mesh(b, po);
  CHECK(!ra.corners_tried);
  check_same_mesh(a, b);
}

TEST_CASE("a structure touching the boundary along an edge is left to the relabelling", "[corner_cut]") {
  std::int32_t v = -1;
  TetMesh m = touching_at_a_vertex(true, v);
  REQUIRE(structure_tets_at(m, v) == 3);
  const TetMesh in = m;
  const CornerCutResult r = vsdm::cut_corners(m, MeshTopology::build(m), {{12}});
  // v and (0, 3/4, 1/2), both at the edge tet.
  CHECK(r.contact_vertices == 2);
  CHECK(r.edge_contacts == 2);
  CHECK(r.cut.empty());
  CHECK(r.tets_added == 0);
  check_same_mesh(m, in);
}

TEST_CASE("a corner cut that would flatten a tet is refused and changes nothing", "[corner_cut]") {
  std::int32_t v = -1;
  TetMesh m = touching_at_a_vertex(false, v);
  const TetMesh in = m;
  CornerCutOptions o;
  // v + 1e-300 (a - v) rounds onto the line x of v: the corner is flat.
  o.fraction = 1e-300;
  const CornerCutResult r = vsdm::cut_corners(m, MeshTopology::build(m), {{12}}, o);
  CHECK(r.contact_vertices == 1);
  CHECK(r.cut.empty());
  CHECK(r.refused == std::vector<std::int32_t>{v});
  check_same_mesh(m, in);
  o.fraction = 1;
  CHECK_THROWS_AS(vsdm::cut_corners(m, MeshTopology::build(m), {{12}}, o), std::invalid_argument);
}

TEST_CASE("corner cuts keep the mesh conforming, positive and its volume, on random labellings", "[corner_cut]") {
  std::mt19937_64 rng(77);
  std::size_t cuts = 0, edge_contacts = 0, off_edge = 0, exact_trials = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 3 + trial % 3;
    vsdm::CubeMeshOptions o;
    o.n = n;
    o.jitter = trial % 2 ? 0.15 : 0.0;  // the grid: dyadic at n = 4
    o.seed = static_cast<std::uint64_t>(trial + 1);
    TetMesh m = vsdm::make_cube_mesh(o);
    const MeshTopology topo = MeshTopology::build(m);
    std::uniform_real_distribution<double> u(0, 1);
    // Two structures: tets at random, more of them at boundary vertices.
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
      const Tet& q = m.tets[t];
      const auto on = std::count_if(q.begin(), q.end(), [&](std::int32_t w) { return topo.on_boundary(w); });
      const double p = on == 0 ? 0.3 : on == 1 ? 0.25 : 0.03;
      m.labels[t] = u(rng) < p ? (u(rng) < 0.7 ? 12 : 51) : 1;
    }
    const TetMesh in = m;
    const Structures structures{{12}, {51}};
    const CornerCutResult r = vsdm::cut_corners(m, topo, structures);
    INFO("trial " << trial);
    CHECK(r.cut.size() + r.refused.size() + r.edge_contacts == r.contact_vertices);
    CHECK(m.points.size() == in.points.size() + r.vertices_added);
    CHECK(m.tets.size() == in.tets.size() + r.tets_added);
    CHECK(std::memcmp(m.points.data(), in.points.data(), in.points.size() * sizeof(Point3)) == 0);
    CHECK(vsdm::validate_mesh(m).valid());
    CHECK(vsdm::exact_census(m).all_positive());
    CHECK(vsdm::test::oracle_non_positive(m) == 0);
    CHECK(vsdm::test::unoriented_boundary(m) == vsdm::test::unoriented_boundary(in));
    CHECK(total_volume(m) == total_volume(in));
    if (r.off_edge == 0) CHECK(vsdm::test::rational_label_volumes(m) == vsdm::test::rational_label_volumes(in));
    if (n == 4 && o.jitter == 0) {
      ++exact_trials;
      CHECK(r.off_edge == 0);
    }
    // At a vertex cut, a structure tet holds it with three new vertices.
    for (const std::int32_t v : r.cut)
      for (std::size_t t = 0; t < m.tets.size(); ++t) {
        const Tet& q = m.tets[t];
        if (!holds(q, v) || (m.labels[t] != 12 && m.labels[t] != 51)) continue;
        CHECK(std::count_if(q.begin(), q.end(), [&](std::int32_t w) { return w >= static_cast<std::int32_t>(in.points.size()); }) == 3);
      }
    cuts += r.cut.size();
    edge_contacts += r.edge_contacts;
    off_edge += r.off_edge;
  }
  // The cases above must have happened.
  CHECK(cuts >= 100);
  CHECK(edge_contacts >= 100);
  CHECK(off_edge > 0);
  CHECK(exact_trials > 0);
}

TEST_CASE("prepare with corner cuts keeps its invariants on random spikes, orders and jitter", "[corner_cut]") {
  std::mt19937_64 rng(4242);
  std::size_t prepared = 0, cut = 0, off_edge = 0;
  for (int trial = 0; trial < 18; ++trial) {
    const int n = 4 + trial % 2;
    vsdm::CubeMeshOptions o;
    o.n = n;
    o.jitter = trial % 3 ? 0.1 : 0.0;
    o.seed = static_cast<std::uint64_t>(trial + 5);
    TetMesh m = vsdm::make_cube_mesh(o);
    const MeshTopology topo = MeshTopology::build(m);
    std::uniform_real_distribution<double> u(0, 1);
    // Structure 12: the tets with no boundary vertex (the block of inner
    // cells), and at some boundary vertices the tets with no other boundary
    // vertex, spikes glued to the block, each about 2 % of its volume: over
    // the budget of 1 % uncut.
    std::vector<std::uint8_t> spike(m.points.size(), 0);
    for (std::size_t v = 0; v < m.points.size(); ++v)
      spike[v] = topo.on_boundary(static_cast<std::int32_t>(v)) && u(rng) < 0.2;
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
      const Tet& q = m.tets[t];
      const auto on = std::count_if(q.begin(), q.end(), [&](std::int32_t w) { return topo.on_boundary(w); });
      const bool at_spike = std::any_of(q.begin(), q.end(), [&](std::int32_t w) { return spike[w] != 0; });
      m.labels[t] = on == 0 || (on == 1 && at_spike) ? 12 : 1;
    }
    if (trial % 3 == 1)
      for (std::size_t t = 0; t < m.tets.size(); ++t) vsdm::flip_tet(m, t);
    const TetMesh in = m;
    vsdm::PrepareOptions po;
    po.structures = {{12}};
    const vsdm::PrepareResult r = vsdm::prepare_mesh(m, po);
    INFO("trial " << trial << ": " << r.reason);
    if (!r.ok()) {
      CHECK(r.refusal == vsdm::PrepareRefusal::StructureRepair);
      continue;
    }
    ++prepared;
    cut += r.corners.cut.size();
    off_edge += r.corners.off_edge;
    CHECK(vsdm::test::prepare_violation(in, m, r, po.structures) == "");
  }
  CHECK(prepared >= 15);
  CHECK(cut >= 60);
  CHECK(off_edge > 0);
}
