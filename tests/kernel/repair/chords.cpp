// kernel/repair/chords.h: chords of internal structures and their splits.
#include "kernel/repair/chords.h"

#include <algorithm>
#include <iterator>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <catch2/catch.hpp>

#include "kernel/exact/census.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/exact/orientation.h"
#include "kernel/mesh/validation.h"
#include "tests/support/exact_oracle.h"
#include "tests/support/labelled_cube.h"

using vsdm::Chords;
using vsdm::ChordSides;
using vsdm::Edge;
using vsdm::TetMesh;
using vsdm::test::labelled_cube;

namespace {

// Sorted face -> the tets holding it.
std::map<std::array<std::int32_t, 3>, std::vector<std::size_t>> faces_of(const TetMesh& m) {
  std::map<std::array<std::int32_t, 3>, std::vector<std::size_t>> faces;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      std::array<std::int32_t, 3> f{};
      int k = 0;
      for (int j = 0; j < 4; ++j)
        if (j != i) f[k++] = m.tets[t][j];
      std::sort(f.begin(), f.end());
      faces[f].push_back(t);
    }
  return faces;
}

// The chords by brute force over vertex pairs, without topology: surfaces
// from face counts, edges from the tets.
struct OracleChords {
  std::vector<Edge> outer, inner;
};

OracleChords oracle_chords(const TetMesh& m, const std::vector<std::vector<std::int32_t>>& structures,
                           std::size_t structure) {
  const auto in = [&](std::size_t s, std::size_t t) {
    return std::count(structures[s].begin(), structures[s].end(), m.labels[t]) > 0;
  };
  const auto faces = faces_of(m);
  std::set<std::int32_t> ims;
  std::set<Edge> surface_edges;  // of every structure and of the boundary
  for (const auto& [f, ts] : faces) {
    bool surface = ts.size() == 1;
    for (std::size_t s = 0; s < structures.size(); ++s) {
      const bool here = ts.size() == 1 ? in(s, ts[0]) : in(s, ts[0]) != in(s, ts[1]);
      surface |= here;
      if (here && s == structure) ims.insert(f.begin(), f.end());
    }
    if (surface) {
      surface_edges.insert({f[0], f[1]});
      surface_edges.insert({f[0], f[2]});
      surface_edges.insert({f[1], f[2]});
    }
  }
  OracleChords out;
  const std::vector<std::int32_t> v(ims.begin(), ims.end());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j) {
      const Edge e{v[i], v[j]};
      if (surface_edges.count(e)) continue;
      for (std::size_t t = 0; t < m.tets.size(); ++t) {
        const auto& q = m.tets[t];
        if (std::count(q.begin(), q.end(), e[0]) && std::count(q.begin(), q.end(), e[1])) {
          (in(structure, t) ? out.inner : out.outer).push_back(e);
          break;
        }
      }
    }
  return out;
}

std::vector<vsdm::Triangle> sorted_surface(const TetMesh& m, const std::vector<std::int32_t>& labels) {
  std::vector<vsdm::Triangle> s = vsdm::label_set_surface(m, vsdm::MeshTopology::build(m), labels);
  for (auto& t : s) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(s.begin(), s.end());
  return s;
}

double label_volume(const TetMesh& m, std::int32_t label) {
  double v = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (m.labels[t] == label) {
      const auto& q = m.tets[t];
      v += vsdm::signed_volume_approx(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]);
    }
  return v;
}

}  // namespace

TEST_CASE("chords of one cube cell: the Kuhn diagonal is its only chord", "[chords]") {
  // The middle cell of a 3^3 cube: its 6 tets share the main diagonal, its
  // faces' diagonals and edges are surface edges, and no outside tet has
  // two of its vertices on a non-surface edge.
  const TetMesh m = labelled_cube(3, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1 ? 12 : 1; });
  const Chords c = vsdm::find_chords(m, vsdm::MeshTopology::build(m), {{12}});
  REQUIRE(c.inner.size() == 1);
  CHECK(c.outer[0].empty());
  REQUIRE(c.inner[0].size() == 1);
  const Edge d = c.inner[0][0];
  for (const std::int32_t v : d) {
    const auto& p = m.points[v];
    const bool low = std::abs(p[0] - 1.0 / 3) < 1e-12, high = std::abs(p[0] - 2.0 / 3) < 1e-12;
    CHECK((low || high));
    CHECK(p[0] == p[1]);
    CHECK(p[1] == p[2]);
  }
  CHECK(c.four_ims_inside[0] == 6);
  CHECK(c.four_ims_outside[0] == 0);

  TetMesh s = m;
  const vsdm::ChordSplitResult r = vsdm::split_chords(s, {{12}}, ChordSides::Both);
  CHECK(r.split == 1);
  CHECK(r.vertices_added == 1);
  CHECK(r.tets_added == 6);
  CHECK(r.refused.empty());
  REQUIRE(s.points.size() == m.points.size() + 1);
  CHECK(s.tets.size() == m.tets.size() + 6);
  for (int a = 0; a < 3; ++a) CHECK(s.points.back()[a] == Approx(0.5).epsilon(1e-15));
  CHECK(r.after.inner[0].empty());
  CHECK(r.after.four_ims_inside[0] == 0);  // each half has the centre as a free vertex
  CHECK(vsdm::exact_census(s).all_positive());

  // Outer only: the inner diagonal stays.
  TetMesh o = m;
  const vsdm::ChordSplitResult ro = vsdm::split_chords(o, {{12}}, ChordSides::Outer);
  CHECK(ro.split == 0);
  CHECK(o.points == m.points);
  CHECK(o.tets == m.tets);
}

TEST_CASE("a split that would leave a non-positive tet is refused", "[chords]") {
  TetMesh m = labelled_cube(3, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1 ? 12 : 1; });
  std::size_t first = m.tets.size();
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (m.labels[t] == 12) first = std::min(first, t);
  vsdm::flip_tet(m, first);  // the same points, negative: its parts would be too
  const TetMesh before = m;
  const vsdm::ChordSplitResult r = vsdm::split_chords(m, {{12}}, ChordSides::Both);
  CHECK(r.split == 0);
  REQUIRE(r.refused.size() == 1);
  CHECK(r.refused[0] == r.before.inner[0][0]);
  CHECK(r.after.inner[0].size() == 1);
  // The flipped tet is never split: it is the one non-positive tet left.
  CHECK(m.tets[first] == before.tets[first]);
  const vsdm::Census c = vsdm::exact_census(m);
  CHECK(c.negative == 1);
  CHECK(c.zero == 0);
  CHECK(std::equal(before.points.begin(), before.points.end(), m.points.begin()));
}

TEST_CASE("a tet filling a pit of the surface gets a free vertex by a face split", "[chords]") {
  // The structure (label 12) is the tet a b c e less the tet a b c d around
  // an inner point d: its surface has a pit of three triangles around d,
  // filled by the outside tet a b c d, whose six edges are all surface
  // edges (no chord). A cap tet a b c f outside keeps face a b c interior.
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, -0.1}, {0.3, 0.3, -1}, {0.3, 0.3, 1}};
  enum { a, b, c, d, e, f };
  m.tets = {{a, b, d, e}, {b, c, d, e}, {c, a, d, e}, {a, b, c, d}, {a, b, c, f}};
  m.labels = {12, 12, 12, 1, 1};
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (vsdm::tet_orientation(m, t) == vsdm::Sign::Negative) vsdm::flip_tet(m, t);
  REQUIRE(vsdm::exact_census(m).all_positive());
  const Chords ch = vsdm::find_chords(m, vsdm::MeshTopology::build(m), {{12}});
  CHECK(ch.outer[0].empty());
  CHECK(ch.inner[0] == std::vector<Edge>{{d, e}});  // through the structure only
  CHECK(ch.four_ims_outside[0] == 1);
  CHECK(ch.four_ims_inside[0] == 3);

  TetMesh s = m;
  const vsdm::ChordSplitResult r = vsdm::split_chords(s, {{12}}, ChordSides::Outer);
  CHECK(r.split == 0);
  CHECK(r.faces_split == 1);
  CHECK(r.vertices_added == 1);
  CHECK(r.tets_added == 4);  // the pit and the cap each become three
  CHECK(r.refused_tets.empty());
  CHECK(r.after.four_ims_outside[0] == 0);
  CHECK(r.after.four_ims_inside[0] == 3);
  REQUIRE(s.points.size() == 7);
  CHECK(s.points[6][0] == Approx(1.0 / 3));  // the centroid of a b c
  CHECK(s.points[6][1] == Approx(1.0 / 3));
  CHECK(s.points[6][2] == 0);
  CHECK(vsdm::exact_census(s).all_positive());
  CHECK(sorted_surface(s, {12}) == sorted_surface(m, {12}));

  // Both sides: the inner chord d e is split too, so no tet inside keeps
  // four IMS vertices.
  TetMesh both = m;
  const vsdm::ChordSplitResult rb = vsdm::split_chords(both, {{12}}, ChordSides::Both);
  CHECK(rb.split == 1);
  CHECK(rb.faces_split == 1);
  CHECK(rb.tets_added == 3 + 4);
  CHECK(rb.after.four_ims_outside[0] == 0);
  CHECK(rb.after.four_ims_inside[0] == 0);
  CHECK(rb.after.total_inner() == 0);
  CHECK(vsdm::exact_census(both).all_positive());
  CHECK(sorted_surface(both, {12}) == sorted_surface(m, {12}));
}

TEST_CASE("chords agree with a brute-force oracle, and splits keep every invariant", "[chords]") {
  std::mt19937_64 rng(7);
  std::size_t outer_seen = 0, inner_seen = 0, four_outside_seen = 0, shared_seen = 0;
  for (int trial = 0; trial < 12; ++trial) {
    // Random cells of the 3^3 interior of a 5^3 cube for two structures,
    // so that concave corners (outer chords) and thin parts occur.
    std::map<std::array<int, 3>, std::int32_t> cells;
    std::uniform_int_distribution<int> pick(0, 5);
    for (int i = 1; i < 4; ++i)
      for (int j = 1; j < 4; ++j)
        for (int k = 1; k < 4; ++k) {
          const int x = pick(rng);
          cells[{i, j, k}] = x < 2 ? 12 : x == 2 ? 51 : 1;
        }
    const TetMesh m = labelled_cube(5, [&](int i, int j, int k) {
      const auto it = cells.find({i, j, k});
      return it == cells.end() ? 1 : it->second;
    });
    const std::vector<std::vector<std::int32_t>> structures{{12}, {51}};
    const Chords c = vsdm::find_chords(m, vsdm::MeshTopology::build(m), structures);
    for (std::size_t k = 0; k < structures.size(); ++k) {
      const OracleChords o = oracle_chords(m, structures, k);
      CHECK(c.outer[k] == o.outer);
      CHECK(c.inner[k] == o.inner);
      outer_seen += o.outer.size();
      inner_seen += o.inner.size();
      four_outside_seen += c.four_ims_outside[k];
    }
    for (const Edge& e : c.outer[0]) shared_seen += std::binary_search(c.inner[1].begin(), c.inner[1].end(), e);

    for (const ChordSides sides : {ChordSides::Outer, ChordSides::Both}) {
      TetMesh s = m;
      const vsdm::ChordSplitResult r = vsdm::split_chords(s, structures, sides);
      CHECK(r.before.outer == c.outer);
      CHECK(r.refused.empty());
      CHECK(r.refused_tets.empty());
      // Where the structures touch, an edge can be a chord of both.
      std::set<Edge> asked, outer_any;
      for (std::size_t k = 0; k < structures.size(); ++k) {
        asked.insert(c.outer[k].begin(), c.outer[k].end());
        outer_any.insert(c.outer[k].begin(), c.outer[k].end());
        if (sides == ChordSides::Both) asked.insert(c.inner[k].begin(), c.inner[k].end());
      }
      CHECK(r.split == asked.size());
      CHECK(r.vertices_added == r.split + r.faces_split);
      CHECK(s.points.size() == m.points.size() + r.vertices_added);
      CHECK(s.tets.size() == m.tets.size() + r.tets_added);
      CHECK(std::equal(m.points.begin(), m.points.end(), s.points.begin()));  // old vertices untouched
      // No chord of the sides asked for is left, and outer splits leave
      // the other inner chords alone.
      CHECK(r.after.total_outer() == 0);
      CHECK(r.after.four_ims_outside == std::vector<std::size_t>(structures.size(), 0));
      if (sides == ChordSides::Both) {
        CHECK(r.after.total_inner() == 0);
        CHECK(r.after.four_ims_inside == std::vector<std::size_t>(structures.size(), 0));
      }
      for (std::size_t k = 0; k < structures.size() && sides == ChordSides::Outer; ++k) {
        std::vector<Edge> kept;
        for (const Edge& e : c.inner[k])
          if (!outer_any.count(e)) kept.push_back(e);
        CHECK(r.after.inner[k] == kept);
      }
      // The recount agrees with the oracle on the split mesh too.
      for (std::size_t k = 0; k < structures.size(); ++k) {
        const OracleChords o = oracle_chords(s, structures, k);
        CHECK(r.after.outer[k] == o.outer);
        CHECK(r.after.inner[k] == o.inner);
      }
      // The same surfaces, boundary and regions; every tet positive.
      CHECK(vsdm::exact_census(s).all_positive());
      CHECK(vsdm::validate_mesh(s).valid());
      for (const auto& st : structures) CHECK(sorted_surface(s, st) == sorted_surface(m, st));
      CHECK(sorted_surface(s, {1, 12, 51}) == sorted_surface(m, {1, 12, 51}));
      for (const std::int32_t l : {1, 12, 51}) CHECK(label_volume(s, l) == Approx(label_volume(m, l)).epsilon(1e-12));
      // New vertices lie on no structure's surface (they are free).
      const vsdm::VertexClasses vc = vsdm::classify_vertices(s, vsdm::MeshTopology::build(s), structures);
      for (std::size_t v = m.points.size(); v < s.points.size(); ++v) CHECK(vc.cls[v] == vsdm::VertexClass::Inner);
    }
  }
  // The random structures did produce chords of both kinds, and outside
  // tets with four IMS vertices: the checks above were not vacuous.
  CHECK(outer_seen > 0);
  CHECK(inner_seen > 0);
  CHECK(four_outside_seen > 0);
  CHECK(shared_seen > 0);  // and chords of both structures at once
}

namespace {

// With the outer boundary, by brute force over the edges of the tets:
// boundary chords, bridges, tets with four OMS vertices and tets with no
// free vertex.
struct OracleBoundary {
  std::vector<Edge> boundary, bridges;
  std::size_t four_oms = 0, no_free = 0;
};

OracleBoundary oracle_boundary(const TetMesh& m, const std::vector<std::vector<std::int32_t>>& structures) {
  const auto faces = faces_of(m);
  const auto in = [&](std::size_t s, std::size_t t) {
    return std::count(structures[s].begin(), structures[s].end(), m.labels[t]) > 0;
  };
  // surfaces[v]: the surfaces of v (0 the boundary, s + 1 structure s).
  std::map<std::int32_t, std::set<std::size_t>> surfaces;
  std::set<Edge> surface_edges;
  for (const auto& [f, ts] : faces) {
    std::set<std::size_t> on;
    if (ts.size() == 1) on.insert(0);
    for (std::size_t s = 0; s < structures.size(); ++s)
      if (ts.size() == 1 ? in(s, ts[0]) : in(s, ts[0]) != in(s, ts[1])) on.insert(s + 1);
    if (on.empty()) continue;
    for (const std::int32_t v : f) surfaces[v].insert(on.begin(), on.end());
    surface_edges.insert({f[0], f[1]});
    surface_edges.insert({f[0], f[2]});
    surface_edges.insert({f[1], f[2]});
  }
  OracleBoundary o;
  std::set<Edge> boundary, bridges;
  for (const auto& q : m.tets) {
    o.four_oms += std::all_of(q.begin(), q.end(), [&](std::int32_t v) { return surfaces[v].count(0) > 0; });
    o.no_free += std::all_of(q.begin(), q.end(), [&](std::int32_t v) { return !surfaces[v].empty(); });
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const Edge e{std::min(q[i], q[j]), std::max(q[i], q[j])};
        if (surface_edges.count(e) || surfaces[e[0]].empty() || surfaces[e[1]].empty()) continue;
        std::vector<std::size_t> common;
        std::set_intersection(surfaces[e[0]].begin(), surfaces[e[0]].end(), surfaces[e[1]].begin(),
                              surfaces[e[1]].end(), std::back_inserter(common));
        if (std::count(common.begin(), common.end(), 0)) boundary.insert(e);
        else if (common.empty()) bridges.insert(e);
      }
  }
  o.boundary.assign(boundary.begin(), boundary.end());
  o.bridges.assign(bridges.begin(), bridges.end());
  return o;
}

}  // namespace

TEST_CASE("the outer boundary's chords: a brute-force count, and afterwards every tet has a free vertex", "[chords]") {
  std::mt19937_64 rng(17);
  std::size_t boundary_seen = 0, bridges_seen = 0, four_oms_seen = 0;
  for (int trial = 0; trial < 12; ++trial) {
    std::uniform_int_distribution<int> pick(0, 5);
    std::map<std::array<int, 3>, std::int32_t> cells;
    for (int i = 1; i < 4; ++i)
      for (int j = 1; j < 4; ++j)
        for (int k = 1; k < 4; ++k) {
          const int x = pick(rng);
          cells[{i, j, k}] = x < 2 ? 12 : x == 2 ? 51 : 1;
        }
    const int n = 2 + trial % 4;  // small cubes: structures one cell from the boundary
    const TetMesh m = labelled_cube(n + 2, [&](int i, int j, int k) {
      const auto it = cells.find({i, j, k});
      return it == cells.end() || i > n || j > n || k > n ? 1 : it->second;
    });
    const std::vector<std::vector<std::int32_t>> structures{{12}, {51}};
    const Chords c = vsdm::find_chords(m, vsdm::MeshTopology::build(m), structures, true);
    const OracleBoundary o = oracle_boundary(m, structures);
    CHECK(c.boundary == o.boundary);
    CHECK(c.bridges == o.bridges);
    CHECK(c.four_oms == o.four_oms);
    CHECK(c.no_free_vertex == o.no_free);
    boundary_seen += o.boundary.size();
    bridges_seen += o.bridges.size();
    four_oms_seen += o.four_oms;
    // Without the boundary nothing of it is counted.
    const Chords plain = vsdm::find_chords(m, vsdm::MeshTopology::build(m), structures);
    CHECK(plain.boundary.empty());
    CHECK(plain.bridges.empty());
    CHECK(plain.four_oms == 0);
    CHECK(plain.outer == c.outer);

    TetMesh s = m;
    vsdm::ChordSplitOptions opt;
    opt.boundary = true;
    const vsdm::ChordSplitResult r = vsdm::split_chords(s, structures, opt);
    CHECK(r.refused.empty());
    CHECK(r.refused_tets.empty());
    CHECK(r.vertices_added == r.split + r.faces_split + r.tets_split);
    CHECK(r.after.boundary.empty());
    CHECK(r.after.bridges.empty());
    CHECK(r.after.four_oms == 0);
    CHECK(r.after.no_free_vertex == 0);
    const OracleBoundary after = oracle_boundary(s, structures);
    CHECK(after.no_free == 0);
    // The invariant vSDM needs, by the pipeline's own vertex classes.
    const vsdm::VertexClasses vc = vsdm::classify_vertices(s, vsdm::MeshTopology::build(s), structures);
    for (const auto& q : s.tets)
      CHECK(std::any_of(q.begin(), q.end(), [&](std::int32_t v) { return vc.cls[v] == vsdm::VertexClass::Inner; }));
    CHECK(vsdm::exact_census(s).all_positive());
    CHECK(std::equal(m.points.begin(), m.points.end(), s.points.begin()));
    for (const auto& st : structures) CHECK(sorted_surface(s, st) == sorted_surface(m, st));
    CHECK(sorted_surface(s, {1, 12, 51}) == sorted_surface(m, {1, 12, 51}));
    for (const std::int32_t l : {1, 12, 51}) CHECK(label_volume(s, l) == Approx(label_volume(m, l)).epsilon(1e-12));
  }
  CHECK(boundary_seen > 0);
  CHECK(bridges_seen > 0);
  CHECK(four_oms_seen > 0);
}

TEST_CASE("a structure of one tet is split at its centroid: no face of it can be", "[chords]") {
  TetMesh m = labelled_cube(3, [](int, int, int) { return 1; });
  std::size_t middle = 0;
  while (vsdm::test::cell_of(m, middle, 3) != std::array<int, 3>{1, 1, 1}) ++middle;
  m.labels[middle] = 12;
  TetMesh s = m;
  vsdm::ChordSplitOptions opt;
  opt.boundary = true;
  const vsdm::ChordSplitResult r = vsdm::split_chords(s, {{12}}, opt);
  CHECK(r.tets_split == 1);
  CHECK(r.refused_tets.empty());
  CHECK(r.after.no_free_vertex == 0);
  CHECK(vsdm::exact_census(s).all_positive());
  CHECK(sorted_surface(s, {12}) == sorted_surface(m, {12}));
}

TEST_CASE("around tets of two labels a split point must lie exactly on the simplex", "[chords]") {
  // Outside labels 1 and 2 in a checkerboard, so that the rings of outer
  // chords hold both; coordinates that do not halve exactly, so that
  // rounded midpoints fall off their edges. Each label keeps its volume
  // exactly (GMP), whether a split used another point or was refused.
  std::mt19937_64 rng(23);
  std::size_t mixed_rings = 0, split = 0, refused = 0;
  for (int trial = 0; trial < 10; ++trial) {
    std::uniform_int_distribution<int> pick(0, 9);
    TetMesh m = labelled_cube(5, [&](int i, int j, int k) {
      const bool inner = i > 0 && j > 0 && k > 0 && i < 4 && j < 4 && k < 4;
      return inner && pick(rng) < 4 ? 12 : (i + j + k) % 2 ? 1 : 2;
    });
    for (auto& p : m.points)
      for (double& x : p) x = x * 0.7310585786300049 + 0.1;
    const std::vector<std::vector<std::int32_t>> structures{{12}};
    const Chords c = vsdm::find_chords(m, vsdm::MeshTopology::build(m), structures);
    for (const Edge& e : c.outer[0]) {
      std::set<std::int32_t> labels;
      for (std::size_t t = 0; t < m.tets.size(); ++t)
        if (std::count(m.tets[t].begin(), m.tets[t].end(), e[0]) && std::count(m.tets[t].begin(), m.tets[t].end(), e[1]))
          labels.insert(m.labels[t]);
      mixed_rings += labels.size() > 1;
    }
    TetMesh s = m;
    const vsdm::ChordSplitResult r = vsdm::split_chords(s, structures, ChordSides::Both);
    split += r.split;
    refused += r.refused.size();
    const auto volumes = [](const TetMesh& x) {
      std::map<std::int32_t, mpq_class> v;
      for (std::size_t t = 0; t < x.tets.size(); ++t) {
        const auto& q = x.tets[t];
        v[x.labels[t]] += vsdm::test::rational_det(x.points[q[0]], x.points[q[1]], x.points[q[2]], x.points[q[3]]);
      }
      return v;
    };
    CHECK(volumes(s) == volumes(m));
    CHECK(vsdm::exact_census(s).all_positive());
  }
  CHECK(mixed_rings > 0);
  CHECK(split > 0);
  CHECK(refused > 0);
}
