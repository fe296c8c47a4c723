// kernel/mesh/validation.h: diagnostics and the facts that decide mappability,
// on hand-built meshes: a ball, a ball with a cavity, a torus, two
// components, pinched and broken meshes, internal structures.
#include "kernel/mesh/validation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"

using vsdm::MeshValidation;
using vsdm::TetMesh;

namespace {

TetMesh cube(int n, std::function<bool(int, int, int)> keep = {}) {
  vsdm::CubeMeshOptions o;
  o.n = n;
  o.keep_cell = std::move(keep);
  return vsdm::make_cube_mesh(o);
}

bool has_issue(const MeshValidation& v, const std::string& code, std::size_t count) {
  return std::any_of(v.issues.begin(), v.issues.end(),
                     [&](const vsdm::ValidationIssue& i) { return i.code == code && i.count == count; });
}

// Labels the tets of the cells for which pred(i, j, k) holds (full n-cube).
void label_cells(TetMesh& m, int n, std::int32_t label, std::function<bool(int, int, int)> pred) {
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const int cell = static_cast<int>(t / 6);
    if (pred(cell % n, (cell / n) % n, cell / (n * n))) m.labels[t] = label;
  }
}

}  // namespace

TEST_CASE("a ball is valid and mappable", "[validation]") {
  const MeshValidation v = vsdm::validate_mesh(cube(3));
  CHECK(v.valid());
  CHECK(v.issues.empty());
  CHECK(v.has_topology);
  CHECK(v.tet_components == 1);
  CHECK(v.outer.is_sphere());
  CHECK(v.outer.euler() == 2);
  CHECK(v.used_vertices == 64);
  CHECK(v.mappable_to_ball());
  CHECK(v.obstacles.empty());
  // Euler's formula for the ball: V - E + F - T = 1.
  CHECK(static_cast<long>(v.vertices) - static_cast<long>(v.edges) + static_cast<long>(v.faces) -
            static_cast<long>(v.tets) == 1);
  REQUIRE(v.label_counts.size() == 1);
  CHECK(v.label_counts[0] == std::pair<std::int32_t, std::size_t>{1, 162});
}

TEST_CASE("a ball with a cavity: two boundary spheres, not mappable", "[validation]") {
  const MeshValidation v = vsdm::validate_mesh(cube(3, [](int i, int j, int k) { return !(i == 1 && j == 1 && k == 1); }));
  CHECK(v.valid());
  CHECK(v.tet_components == 1);
  REQUIRE(v.outer.components.size() == 2);
  CHECK(v.outer.components[0].is_sphere());
  CHECK(v.outer.components[1].is_sphere());
  CHECK(v.outer.euler() == 4);
  CHECK_FALSE(v.mappable_to_ball());
  CHECK(v.obstacles.size() == 1);
}

TEST_CASE("a solid torus: genus 1", "[validation]") {
  const MeshValidation v = vsdm::validate_mesh(cube(3, [](int i, int j, int) { return !(i == 1 && j == 1); }));
  CHECK(v.valid());
  REQUIRE(v.outer.components.size() == 1);
  CHECK(v.outer.components[0].genus == 1);
  CHECK(v.outer.euler() == 0);
  CHECK_FALSE(v.mappable_to_ball());
}

TEST_CASE("two separate blocks: two components", "[validation]") {
  const MeshValidation v = vsdm::validate_mesh(cube(3, [](int i, int, int) { return i != 1; }));
  CHECK(v.valid());
  CHECK(v.tet_components == 2);
  CHECK(v.outer.components.size() == 2);
  CHECK_FALSE(v.mappable_to_ball());
}

TEST_CASE("cells touching at a vertex or along an edge are non-manifold", "[validation]") {
  // Two cells sharing only the grid vertex (1,1,1).
  MeshValidation v = vsdm::validate_mesh(cube(2, [](int i, int j, int k) { return i == j && j == k; }));
  CHECK_FALSE(v.valid());
  CHECK(has_issue(v, "non_manifold_vertex", 1));
  // Two cells sharing only an edge: both end vertices have pinched links.
  v = vsdm::validate_mesh(cube(2, [](int i, int j, int k) { return k == 0 && i == j; }));
  CHECK_FALSE(v.valid());
  CHECK(has_issue(v, "non_manifold_vertex", 2));
  CHECK(v.outer.nonmanifold_edges == 1);
}

TEST_CASE("array-level defects are errors with ids", "[validation]") {
  TetMesh m = cube(2);
  m.tets[3][2] = 1000;
  m.tets[5][1] = m.tets[5][0];
  MeshValidation v = vsdm::validate_mesh(m);
  CHECK_FALSE(v.valid());
  CHECK(has_issue(v, "index_out_of_range", 1));
  CHECK(has_issue(v, "repeated_index", 1));
  CHECK_FALSE(v.has_topology);
  const auto it = std::find_if(v.issues.begin(), v.issues.end(), [](const auto& i) { return i.code == "index_out_of_range"; });
  REQUIRE(it != v.issues.end());
  CHECK(it->ids == std::vector<std::int64_t>{3});
  CHECK(it->message.find("tets 3") != std::string::npos);

  m = cube(2);
  m.labels.pop_back();
  m.points[2][0] = std::numeric_limits<double>::infinity();
  v = vsdm::validate_mesh(m);
  CHECK(has_issue(v, "label_count", 47));
  CHECK(has_issue(v, "non_finite_coordinate", 1));

  v = vsdm::validate_mesh(TetMesh{});
  CHECK(has_issue(v, "no_tets", 0));
}

TEST_CASE("unused vertices warn, duplicate and overshared faces are errors", "[validation]") {
  TetMesh m = cube(2);
  m.points.push_back({5, 5, 5});
  MeshValidation v = vsdm::validate_mesh(m);
  CHECK(v.valid());
  CHECK(has_issue(v, "unused_vertex", 1));

  m = cube(2);
  m.tets.push_back(m.tets[10]);
  std::swap(m.tets.back()[0], m.tets.back()[3]);  // same vertices, another order
  m.labels.push_back(1);
  v = vsdm::validate_mesh(m);
  CHECK_FALSE(v.valid());
  CHECK(has_issue(v, "duplicate_tet", 1));

  // A third tet on an interior face.
  m = cube(2);
  const auto topo = vsdm::MeshTopology::build(m);
  const vsdm::MeshFace* inner = nullptr;
  for (const auto& f : topo.faces())
    if (!f.on_boundary()) inner = &f;
  REQUIRE(inner);
  m.points.push_back({0.3, 0.7, 0.55});
  m.tets.push_back({inner->v[0], inner->v[1], inner->v[2], static_cast<std::int32_t>(m.points.size() - 1)});
  m.labels.push_back(1);
  v = vsdm::validate_mesh(m);
  CHECK(has_issue(v, "non_manifold_face", 1));
}

TEST_CASE("an internal structure strictly inside is mappable", "[validation]") {
  TetMesh m = cube(5);
  label_cells(m, 5, 12, [](int i, int j, int k) { return i >= 1 && i <= 2 && j >= 1 && j <= 3 && k >= 1 && k <= 3; });
  vsdm::ValidationOptions o;
  o.structures = {{12}};
  const MeshValidation v = vsdm::validate_mesh(m, o);
  REQUIRE(v.structures.size() == 1);
  const vsdm::StructureReport& s = v.structures[0];
  CHECK(s.tets == 6 * 2 * 3 * 3);
  CHECK(s.tet_components == 1);
  CHECK(s.surface.is_sphere());
  CHECK_FALSE(s.touches_outer);
  CHECK(s.surface_vertices == 3 * 4 * 4 - 1 * 2 * 2);
  CHECK(v.mappable_to_ball());
}

TEST_CASE("structures touching the outer surface or each other are obstacles", "[validation]") {
  TetMesh m = cube(4);
  label_cells(m, 4, 12, [](int i, int j, int k) { return i == 0 && j == 3 && k == 3; });   // on the boundary
  label_cells(m, 4, 51, [](int i, int j, int k) { return i == 2 && j == 2 && k == 2; });   // inside
  label_cells(m, 4, 52, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; });   // touches 51 at a vertex
  vsdm::ValidationOptions o;
  o.structures = {{12}, {51}, {52}, {99}};
  const MeshValidation v = vsdm::validate_mesh(m, o);
  REQUIRE(v.structures.size() == 4);
  CHECK(v.structures[0].touches_outer);
  CHECK_FALSE(v.structures[1].touches_outer);
  CHECK(v.structures[2].touches == std::vector<std::size_t>{1});
  CHECK(v.structures[1].touches == std::vector<std::size_t>{2});
  CHECK(v.structures[3].tets == 0);
  CHECK(has_issue(v, "missing_label", 0));
  CHECK_FALSE(v.valid());
  CHECK_FALSE(v.mappable_to_ball());
  CHECK(v.obstacles.size() >= 3);
}

TEST_CASE("a structure made of two blobs is not one sphere", "[validation]") {
  TetMesh m = cube(5);
  label_cells(m, 5, 4, [](int i, int j, int k) { return (i == 1 || i == 3) && j == 2 && k == 2; });
  vsdm::ValidationOptions o;
  o.structures = {{4}};
  const MeshValidation v = vsdm::validate_mesh(m, o);
  CHECK(v.valid());
  CHECK(v.structures[0].tet_components == 2);
  CHECK(v.structures[0].surface.components.size() == 2);
  CHECK_FALSE(v.mappable_to_ball());
}

TEST_CASE("validation is the same on 1, 2 and 4 threads and hands out its topology", "[validation]") {
  // A 12-cube (10,368 tets: three chunks of vertex links) in which cells
  // along a diagonal touch only at vertices: many pinched links, spread
  // over the chunks.
  const TetMesh m = cube(12, [](int i, int j, int k) { return (i + j + k) % 4 != 0 || (i == j && j == k); });
  vsdm::ValidationOptions o;
  o.max_ids = 1000;
  const MeshValidation ref = vsdm::validate_mesh(m, o);
  REQUIRE(ref.has_topology);
  std::size_t pinched = 0;
  for (const vsdm::ValidationIssue& i : ref.issues)
    if (i.code == "non_manifold_vertex") pinched = i.count;
  CHECK(pinched > 0);
  for (const unsigned threads : {2u, 4u}) {
    o.threads = threads;
    vsdm::MeshTopology topo;
    const MeshValidation v = vsdm::validate_mesh(m, o, &topo);
    REQUIRE(v.issues.size() == ref.issues.size());
    for (std::size_t k = 0; k < v.issues.size(); ++k) {
      CHECK(v.issues[k].code == ref.issues[k].code);
      CHECK(v.issues[k].count == ref.issues[k].count);
      CHECK(v.issues[k].ids == ref.issues[k].ids);
    }
    CHECK(v.edges == ref.edges);
    // The topology handed out is the one MeshTopology::build makes.
    const vsdm::MeshTopology built = vsdm::MeshTopology::build(m);
    CHECK(topo.faces().size() == built.faces().size());
    CHECK(topo.boundary_faces() == built.boundary_faces());
    for (std::int32_t vtx = 0; vtx < static_cast<std::int32_t>(m.points.size()); ++vtx)
      REQUIRE(std::equal(topo.one_ball(vtx).begin(), topo.one_ball(vtx).end(), built.one_ball(vtx).begin(),
                         built.one_ball(vtx).end()));
  }
}

TEST_CASE("a structure's sharp surface vertices: none on a box, four on a single tet", "[validation]") {
  // A box of cells: its sharpest surface vertices are its corners, an
  // eighth of the sphere each (0.125, above the 0.1 threshold).
  TetMesh m = cube(5);
  label_cells(m, 5, 12, [](int i, int j, int k) { return i >= 1 && i <= 2 && j >= 1 && j <= 3 && k >= 1 && k <= 3; });
  vsdm::ValidationOptions o;
  o.structures = {{12}};
  MeshValidation v = vsdm::validate_mesh(m, o);
  REQUIRE(v.structures.size() == 1);
  CHECK(v.structures[0].sharp_vertices == 0);
  CHECK(v.structures[0].sharpest_share == Approx(0.125).epsilon(1e-12));
  CHECK_FALSE(has_issue(v, "sharp_structure_vertex", 8));
  // The threshold is an option: above an eighth, the box's 8 corners warn.
  o.sharp_share = 0.13;
  v = vsdm::validate_mesh(m, o);
  CHECK(v.structures[0].sharp_vertices == 8);
  CHECK(has_issue(v, "sharp_structure_vertex", 8));
  // Named by id, ascending: the box's corners, x in {1, 3}, y and z in
  // {1, 4} cells.
  REQUIRE(v.structures[0].sharp_ids.size() == 8);
  CHECK(std::is_sorted(v.structures[0].sharp_ids.begin(), v.structures[0].sharp_ids.end()));
  for (const std::int32_t id : v.structures[0].sharp_ids) {
    const vsdm::Point3& p = m.points[id];
    const auto at = [](double x, double a, double b) { return std::fabs(5 * x - a) < 1e-9 || std::fabs(5 * x - b) < 1e-9; };
    CHECK((at(p[0], 1, 3) && at(p[1], 1, 4) && at(p[2], 1, 4)));
  }
  CHECK(v.valid());  // a warning, not an error
  CHECK(v.mappable_to_ball());
  // One Kuhn tet of a middle cell, (0,0,0) (1,0,0) (1,1,0) (1,1,1) in cell
  // units (all six are congruent): by Girard's theorem its dihedral angles
  // at the edges from an end of the cell's diagonal are pi/2, pi/3, pi/4,
  // an excess of pi/12 (1/48 of the sphere), and from the two middle
  // vertices pi/2, pi/2, pi/4, an excess of pi/4 (1/16). All four are below
  // a tenth.
  TetMesh t = cube(5);
  std::size_t chosen = t.tets.size();
  for (std::size_t i = 0; i < t.tets.size() && chosen == t.tets.size(); ++i) {
    vsdm::Point3 g{0, 0, 0};
    for (const auto w : t.tets[i])
      for (int k = 0; k < 3; ++k) g[k] += t.points[w][k] / 4;
    if (std::fabs(g[0] - 0.5) < 0.1 && std::fabs(g[1] - 0.5) < 0.1 && std::fabs(g[2] - 0.5) < 0.1) chosen = i;
  }
  REQUIRE(chosen < t.tets.size());
  t.labels[chosen] = 12;
  o.sharp_share = 0.1;
  v = vsdm::validate_mesh(t, o);
  CHECK(v.structures[0].sharp_vertices == 4);
  std::vector<std::int32_t> corners(t.tets[chosen].begin(), t.tets[chosen].end());
  std::sort(corners.begin(), corners.end());
  CHECK(v.structures[0].sharp_ids == corners);
  CHECK(v.structures[0].sharpest_share == Approx(1.0 / 48).epsilon(1e-12));
  CHECK(has_issue(v, "sharp_structure_vertex", 4));
}
