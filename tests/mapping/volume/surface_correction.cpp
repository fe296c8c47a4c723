// mapping/volume/surface_correction.h: Correction method 2 (constrained vertices
// moved along their target surface), checked against the GMP rational
// oracle, long-double distances to the targets, and bit-identity of what
// must not move.
#include "mapping/volume/surface_correction.h"

#include <cmath>
#include <cstring>

#include <catch2/catch.hpp>

#include "tests/support/ball_mesh.h"
#include "tests/support/exact_oracle.h"
#include "kernel/exact/census.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/target/icosphere.h"
#include "mapping/target/mesh_target.h"
#include "mapping/rng.h"
#include "mapping/target/sphere_target.h"

using vsdm::Point3;
using vsdm::Sign;
using vsdm::TetMesh;
using vsdm::test::rational_orientation;

using vsdm::test::oracle_non_positive;

namespace {

// The ball meshes and the fold and distance oracles (tests/support/ball_mesh.h).
using vsdm::test::ball_mesh;
using vsdm::test::BallMesh;
using vsdm::test::oracle_folded;
using vsdm::test::sphere_ball;
using vsdm::test::sphere_distance;

std::size_t count(const std::vector<std::uint8_t>& f) {
  std::size_t n = 0;
  for (std::uint8_t x : f) n += x;
  return n;
}

// |level - 1| of the ellipsoid in long double (R^T (p - c) / axes).
long double ellipsoid_level_error(const vsdm::EllipsoidTarget& e, const Point3& p) {
  long double q = 0;
  for (int j = 0; j < 3; ++j) {
    long double y = 0;
    for (int i = 0; i < 3; ++i)
      y += static_cast<long double>(e.rotation()[i][j]) * (static_cast<long double>(p[i]) - e.centre()[i]);
    y /= e.axes()[j];
    q += y * y;
  }
  return std::fabs(std::sqrt(q) - 1.0L);
}

// The first tet whose four vertices are constrained.
std::int32_t all_constrained_tet(const BallMesh& b, std::int32_t surface = 0) {
  for (std::size_t t = 0; t < b.mesh.tets.size(); ++t) {
    bool all = true;
    for (std::int32_t v : b.mesh.tets[t]) all &= b.surface_of[v] == surface;
    if (all) return static_cast<std::int32_t>(t);
  }
  return -1;
}

// Moves vertex v of tet t along the target past another vertex w of t:
// project(v + f (w - v)). Returns v.
std::int32_t push_across(BallMesh& b, std::int32_t t, const vsdm::TargetSurface& target, double f, int which = 1) {
  const std::int32_t v = b.mesh.tets[t][0], w = b.mesh.tets[t][which];
  const Point3 a = b.mesh.points[v], c = b.mesh.points[w];
  b.mesh.points[v] = target.project({a[0] + f * (c[0] - a[0]), a[1] + f * (c[1] - a[1]), a[2] + f * (c[2] - a[2])});
  return v;
}

bool same_bits(const Point3& a, const Point3& b) { return std::memcmp(&a, &b, sizeof(Point3)) == 0; }

// A rotation about the unit axis u by angle th (Rodrigues).
vsdm::Matrix3 rotation(Point3 u, double th) {
  const double l = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (double& x : u) x /= l;
  const double c = std::cos(th), s = std::sin(th), C = 1 - c;
  return {{{c + u[0] * u[0] * C, u[0] * u[1] * C - u[2] * s, u[0] * u[2] * C + u[1] * s},
           {u[1] * u[0] * C + u[2] * s, c + u[1] * u[1] * C, u[1] * u[2] * C - u[0] * s},
           {u[2] * u[0] * C - u[1] * s, u[2] * u[1] * C + u[0] * s, c + u[2] * u[2] * C}}};
}

// Moves every boundary vertex of an n = 8 ball by up to `share` of a cell
// along each axis, then back onto the sphere (seeded).
// Every free vertex fixed: only surface moves can help.
std::vector<std::uint8_t> free_vertices_fixed(const BallMesh& b) {
  std::vector<std::uint8_t> fixed(b.mesh.points.size(), 0);
  for (std::size_t v = 0; v < fixed.size(); ++v) fixed[v] = b.surface_of[v] < 0;
  return fixed;
}

void jitter_on_sphere(BallMesh& b, const vsdm::SphereTarget& s, double share, std::uint64_t seed) {
  vsdm::Rng rng(seed);
  const double h = 2.0 * s.radius() / 8;
  for (std::size_t v = 0; v < b.mesh.points.size(); ++v)
    if (b.surface_of[v] == 0) {
      Point3 p = b.mesh.points[v];
      for (double& x : p) x += share * h * rng.uniform(-1, 1);
      b.mesh.points[v] = s.project(p);
    }
}

}  // namespace

TEST_CASE("target_level on hand-computed points", "[surface_correction]") {
  const vsdm::SphereTarget s({1, 2, 3}, 2.0);
  CHECK(vsdm::target_level(s, {1, 2, 3}) == 0.0);
  CHECK(vsdm::target_level(s, {1, 2, 5}) == 1.0);
  CHECK(vsdm::target_level(s, {4, 2, 3}) == 1.5);
  CHECK(vsdm::target_level(s, {1, 1, 3}) == 0.5);
  CHECK(vsdm::target_level(s, {3, 4, 4}) == Approx(1.5).epsilon(1e-15));  // |(2, 2, 1)| = 3
  // Axes (1, 2, 3), rotated by 90 degrees about z: local x is world y.
  const vsdm::Matrix3 rz{{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}};
  const vsdm::EllipsoidTarget e({10, 0, 0}, {1, 2, 3}, rz);
  CHECK(vsdm::target_level(e, {10, 0, 0}) == 0.0);
  CHECK(vsdm::target_level(e, {10, 1, 0}) == 1.0);   // local (1, 0, 0)
  CHECK(vsdm::target_level(e, {8, 0, 0}) == 1.0);    // local (0, 2, 0)
  CHECK(vsdm::target_level(e, {10, 0, -3}) == 1.0);  // local (0, 0, -3)
  CHECK(vsdm::target_level(e, {11, 0, 0}) == 0.5);   // local (0, -1, 0): 1 / 2
  CHECK(vsdm::target_level(e, {10, 2, 0}) == 2.0);   // local (2, 0, 0)
  // local (0.6, 0.8 * 2, 0): sqrt(0.36 + 0.64) = 1
  CHECK(vsdm::target_level(e, {10 - 1.6, 0.6, 0}) == Approx(1.0).epsilon(1e-15));
  const vsdm::Icosphere ico = vsdm::make_icosphere(1);
  const vsdm::MeshTarget mt(ico.points, ico.triangles, Point3{0, 0, 0});
  CHECK_THROWS_AS(vsdm::target_level(mt, {0, 0, 0}), std::invalid_argument);
}

TEST_CASE("the ball meshes are positive and their outward boundary is positive about the centre", "[surface_correction]") {
  // The convention the fold rule relies on (mapping/surface/fold_test.h): an
  // outward triangle (a, b, c) of a surface around o has orientation(o, a,
  // b, c) positive; a reversed one would be negative.
  const vsdm::SphereTarget s({0.3, -0.2, 0.1}, 2.0);
  const BallMesh b = sphere_ball(4, s);
  CHECK(oracle_non_positive(b.mesh) == 0);
  CHECK(count(oracle_folded(b.mesh.points, b.boundary, s.centre())) == 0);
  std::vector<vsdm::Triangle> reversed = b.boundary;
  for (vsdm::Triangle& t : reversed) std::swap(t[1], t[2]);
  CHECK(count(oracle_folded(b.mesh.points, reversed, s.centre())) == reversed.size());
  CHECK(all_constrained_tet(b) >= 0);
  for (std::size_t v = 0; v < b.mesh.points.size(); ++v)
    if (b.surface_of[v] == 0) REQUIRE(sphere_distance(s, b.mesh.points[v]) <= 1e-15L * s.radius());
}

TEST_CASE("a boundary vertex pushed across its neighbours along the sphere is moved back", "[surface_correction]") {
  const vsdm::SphereTarget s({0.3, -0.2, 0.1}, 2.0);
  BallMesh b = sphere_ball(4, s);
  const std::int32_t t = all_constrained_tet(b);
  REQUIRE(t >= 0);
  const std::int32_t v = push_across(b, t, s, 1.7);
  // The setup: a tet with all four vertices on the sphere is inverted.
  REQUIRE(rational_orientation(b.mesh.points[b.mesh.tets[t][0]], b.mesh.points[b.mesh.tets[t][1]],
                               b.mesh.points[b.mesh.tets[t][2]], b.mesh.points[b.mesh.tets[t][3]]) != Sign::Positive);
  const std::size_t bad_before = oracle_non_positive(b.mesh);
  REQUIRE(bad_before > 0);
  REQUIRE(count(oracle_folded(b.mesh.points, b.boundary, s.centre())) > 0);
  // Fix every interior vertex of an even index and the 8 cube corners (not v).
  std::vector<std::uint8_t> fixed(b.mesh.points.size(), 0);
  for (std::size_t w = 0; w < fixed.size(); ++w) {
    const Point3& p = b.mesh.points[w];
    const bool corner = std::fabs(std::fabs(p[0] - s.centre()[0]) - std::fabs(p[1] - s.centre()[1])) < 1e-9 &&
                        std::fabs(std::fabs(p[1] - s.centre()[1]) - std::fabs(p[2] - s.centre()[2])) < 1e-9;
    fixed[w] = static_cast<std::int32_t>(w) != v && ((b.surface_of[w] < 0 && w % 2 == 0) || (b.surface_of[w] == 0 && corner));
  }
  REQUIRE(count(fixed) > 8);
  const TetMesh input = b.mesh;
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  opt.fixed = fixed;
  const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);

  CHECK(r.before.negative + r.before.zero == bad_before);
  CHECK(r.success());
  CHECK(r.after.positive == b.mesh.tets.size());
  CHECK(vsdm::exact_census(b.mesh).all_positive());
  CHECK(oracle_non_positive(b.mesh) == 0);
  CHECK(r.surface_moves >= 1);
  CHECK(r.refused_off_target == 0);
  CHECK(r.stuck.empty());
  CHECK(count(oracle_folded(b.mesh.points, b.boundary, s.centre())) == 0);
  CHECK_FALSE(same_bits(b.mesh.points[v], input.points[v]));
  for (std::size_t w = 0; w < fixed.size(); ++w) {
    if (fixed[w]) REQUIRE(same_bits(b.mesh.points[w], input.points[w]));
    if (b.surface_of[w] == 0) REQUIRE(sphere_distance(s, b.mesh.points[w]) <= 1e-12L * s.radius());
  }
  CHECK(b.mesh.tets == input.tets);
  CHECK(b.mesh.labels == input.labels);
}

TEST_CASE("method 1 repairs a free vertex between the surface moves", "[surface_correction]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  BallMesh b = sphere_ball(6, s);
  const std::int32_t t = all_constrained_tet(b);
  REQUIRE(t >= 0);
  push_across(b, t, s, 1.7);
  // The interior vertex nearest the centre, thrown across its ball.
  std::int32_t u = -1;
  for (std::size_t w = 0; w < b.mesh.points.size(); ++w)
    if (b.surface_of[w] < 0 && (u < 0 || vsdm::target_level(s, b.mesh.points[w]) < vsdm::target_level(s, b.mesh.points[u])))
      u = static_cast<std::int32_t>(w);
  const Point3 home = b.mesh.points[u];
  b.mesh.points[u] = {home[0] + 0.4, home[1] + 0.3, home[2] + 0.2};  // cells are 1/3 wide
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  std::size_t bad_at_u = 0;
  for (std::int32_t k : topo.one_ball(u)) {
    const vsdm::Tet& q = b.mesh.tets[k];
    bad_at_u += rational_orientation(b.mesh.points[q[0]], b.mesh.points[q[1]], b.mesh.points[q[2]], b.mesh.points[q[3]]) !=
                Sign::Positive;
  }
  REQUIRE(bad_at_u > 0);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  for (const bool first : {false, true}) {
    TetMesh m = b.mesh;
    opt.method1_first = first;
    const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(m, topo, {{&s, b.boundary}}, opt);
    INFO("method1_first " << first);
    CHECK(r.success());
    CHECK(oracle_non_positive(m) == 0);
    CHECK(r.method1_runs >= 1);
    CHECK(r.method1_moves >= 1);
    CHECK(r.surface_moves >= 1);
    CHECK_FALSE(same_bits(m.points[u], b.mesh.points[u]));
    for (std::size_t w = 0; w < m.points.size(); ++w)
      if (b.surface_of[w] == 0) REQUIRE(sphere_distance(s, m.points[w]) <= 1e-12L);
  }
}

TEST_CASE("jittered sphere maps are repaired and no surface triangle folds", "[surface_correction]") {
  const vsdm::SphereTarget s({0.3, -0.2, 0.1}, 2.0);
  for (const bool method1_first : {true, false})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      BallMesh b = sphere_ball(8, s);
      jitter_on_sphere(b, s, 0.25, seed);
      const std::size_t bad_before = oracle_non_positive(b.mesh);
      REQUIRE(bad_before >= 3);
      const std::vector<std::uint8_t> folded_before = oracle_folded(b.mesh.points, b.boundary, s.centre());
      const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
      vsdm::SurfaceCorrectionOptions opt;
      opt.surface_of = b.surface_of;
      opt.method1_first = method1_first;
      // Every report (round ends and heartbeats, of both methods) may only
      // go down; one round end per round.
      std::vector<std::size_t> history{bad_before};
      std::size_t round_ends = 0;
      opt.progress = [&](const vsdm::SurfaceCorrectionProgress& p) {
        history.push_back(p.non_positive);
        round_ends += !p.in_round;
      };
      const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);
      INFO("seed " << seed << " method1_first " << method1_first);
      CHECK(r.success());
      CHECK(oracle_non_positive(b.mesh) == 0);
      CHECK(r.surface_moves > 0);
      CHECK(r.refused_off_target == 0);
      CHECK(round_ends == r.rounds);
      for (std::size_t i = 1; i < history.size(); ++i) CHECK(history[i] <= history[i - 1]);
      // Every triangle that was positive about the centre still is.
      const std::vector<std::uint8_t> folded_after = oracle_folded(b.mesh.points, b.boundary, s.centre());
      for (std::size_t i = 0; i < folded_after.size(); ++i)
        if (!folded_before[i]) REQUIRE(!folded_after[i]);
      CHECK(count(folded_after) <= count(folded_before));
      for (std::size_t v = 0; v < b.mesh.points.size(); ++v)
        if (b.surface_of[v] == 0) REQUIRE(sphere_distance(s, b.mesh.points[v]) <= 1e-12L * s.radius());
    }
}

TEST_CASE("heavily jittered sphere maps need link vertices to make room", "[surface_correction]") {
  // Surface moves only (free vertices fixed), jitter 0.4 of a cell: some
  // inverted tets have no vertex with a repair in place; moving their
  // constrained link vertices first opens one.
  const vsdm::SphereTarget s({0.3, -0.2, 0.1}, 2.0);
  std::size_t neighbour_moves = 0;
  for (std::uint64_t seed : {3u, 4u}) {
    BallMesh b = sphere_ball(8, s);
    jitter_on_sphere(b, s, 0.4, seed);
    REQUIRE(oracle_non_positive(b.mesh) > 50);
    const std::vector<std::uint8_t> folded_before = oracle_folded(b.mesh.points, b.boundary, s.centre());
    const std::vector<std::uint8_t> fixed = free_vertices_fixed(b);
    const TetMesh input = b.mesh;
    const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
    vsdm::SurfaceCorrectionOptions opt;
    opt.surface_of = b.surface_of;
    opt.fixed = fixed;
    const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);
    INFO("seed " << seed);
    CHECK(r.success());
    CHECK(oracle_non_positive(b.mesh) == 0);
    CHECK(r.method1_runs == 0);
    neighbour_moves += r.neighbour_moves;
    const std::vector<std::uint8_t> folded_after = oracle_folded(b.mesh.points, b.boundary, s.centre());
    for (std::size_t i = 0; i < folded_after.size(); ++i)
      if (!folded_before[i]) REQUIRE(!folded_after[i]);
    for (std::size_t v = 0; v < b.mesh.points.size(); ++v) {
      if (fixed[v]) REQUIRE(same_bits(b.mesh.points[v], input.points[v]));
      else REQUIRE(sphere_distance(s, b.mesh.points[v]) <= 1e-12L * s.radius());
    }
  }
  CHECK(neighbour_moves > 0);
}

TEST_CASE("a validator that refuses everything leaves the mesh bit-identical", "[surface_correction]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  BallMesh b = sphere_ball(4, s);
  const std::int32_t t = all_constrained_tet(b);
  REQUIRE(t >= 0);
  push_across(b, t, s, 1.7);
  const std::size_t bad = oracle_non_positive(b.mesh);
  REQUIRE(bad > 0);
  // Free vertices fixed too: only surface moves could help.
  const std::vector<std::uint8_t> fixed = free_vertices_fixed(b);
  const TetMesh input = b.mesh;
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  opt.fixed = fixed;
  std::size_t calls = 0;
  opt.validator = [&](std::int32_t v, const Point3& p, const std::vector<Point3>& pts) {
    ++calls;
    // Asked with the mesh's current positions, about a constrained vertex
    // and a position on its target.
    CHECK(pts.size() == input.points.size());
    CHECK(same_bits(pts[v], input.points[v]));
    CHECK(b.surface_of[v] == 0);
    CHECK(sphere_distance(s, p) <= 1e-12L);
    return false;
  };
  const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);
  CHECK_FALSE(r.success());
  CHECK(r.surface_moves == 0);
  CHECK(r.refused_validator == calls);
  CHECK(calls > 0);
  CHECK(r.method1_runs == 0);
  for (std::size_t v = 0; v < input.points.size(); ++v) REQUIRE(same_bits(b.mesh.points[v], input.points[v]));
  // What is left is reported: every tet of it has four fixed-or-constrained vertices.
  CHECK(r.after.negative + r.after.zero == bad);
  std::size_t in_clusters = 0;
  for (const vsdm::StuckCluster& c : r.stuck) {
    in_clusters += c.tets.size();
    CHECK(c.tets_all_fixed == c.tets.size());
    CHECK(c.free_vertices == 0);
  }
  CHECK(in_clusters == bad);

  // The same case with a validator that agrees: repaired.
  b.mesh = input;
  opt.validator = [](std::int32_t, const Point3&, const std::vector<Point3>&) { return true; };
  const vsdm::SurfaceCorrectionReport ok = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);
  CHECK(ok.success());
  CHECK(oracle_non_positive(b.mesh) == 0);
}

TEST_CASE("a rotated ellipsoid target works", "[surface_correction]") {
  const vsdm::EllipsoidTarget e({0.5, -1.0, 2.0}, {2.0, 1.5, 1.0}, rotation({1, 2, 2}, 0.7));
  const auto& R = e.rotation();
  const auto& a = e.axes();
  BallMesh b = ball_mesh(6, 1.0, [&](const Point3& p) {
    Point3 q{};
    for (int i = 0; i < 3; ++i) q[i] = e.centre()[i] + R[i][0] * a[0] * p[0] + R[i][1] * a[1] * p[1] + R[i][2] * a[2] * p[2];
    return q;
  });
  for (std::size_t v = 0; v < b.mesh.points.size(); ++v)
    if (b.surface_of[v] == 0) b.mesh.points[v] = e.project(b.mesh.points[v]);
  REQUIRE(oracle_non_positive(b.mesh) == 0);
  REQUIRE(count(oracle_folded(b.mesh.points, b.boundary, e.centre())) == 0);
  // Two pushed vertices, far apart.
  const std::int32_t t = all_constrained_tet(b);
  REQUIRE(t >= 0);
  push_across(b, t, e, 1.7);
  std::int32_t t2 = -1;
  for (std::int32_t u = static_cast<std::int32_t>(b.mesh.tets.size()) - 1; u >= 0 && t2 < 0; --u) {
    bool all = true;
    for (std::int32_t v : b.mesh.tets[u]) all &= b.surface_of[v] == 0;
    if (all) t2 = u;
  }
  REQUIRE(t2 >= 0);
  push_across(b, t2, e, 1.7, 2);
  const std::size_t bad = oracle_non_positive(b.mesh);
  REQUIRE(bad >= 2);
  const TetMesh input = b.mesh;
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&e, b.boundary}}, opt);
  CHECK(r.success());
  CHECK(oracle_non_positive(b.mesh) == 0);
  CHECK(r.surface_moves >= 2);
  CHECK(count(oracle_folded(b.mesh.points, b.boundary, e.centre())) == 0);
  for (std::size_t v = 0; v < b.mesh.points.size(); ++v)
    if (b.surface_of[v] == 0) {
      REQUIRE(ellipsoid_level_error(e, b.mesh.points[v]) <= 1e-12L);
      REQUIRE(e.distance(b.mesh.points[v]) <= 1e-12 * e.size());
    }
}

TEST_CASE("link moves that buy no repair are undone bit-identically", "[surface_correction]") {
  const vsdm::SphereTarget s({0.3, -0.2, 0.1}, 2.0);
  BallMesh b = sphere_ball(4, s);
  const std::int32_t t = all_constrained_tet(b);
  REQUIRE(t >= 0);
  const std::int32_t v = push_across(b, t, s, 1.7);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  // Movable: v and the constrained link vertices of v outside every
  // non-positive tet (they have nothing to repair, only room to make).
  std::vector<std::uint8_t> in_bad(b.mesh.points.size(), 0);
  for (const vsdm::Tet& k : b.mesh.tets)
    if (rational_orientation(b.mesh.points[k[0]], b.mesh.points[k[1]], b.mesh.points[k[2]], b.mesh.points[k[3]]) !=
        Sign::Positive)
      for (std::int32_t w : k) in_bad[w] = 1;
  std::vector<std::uint8_t> fixed(b.mesh.points.size(), 1);
  fixed[v] = 0;
  std::size_t helpers = 0;
  for (std::int32_t k : topo.one_ball(v))
    for (std::int32_t w : b.mesh.tets[k])
      if (w != v && b.surface_of[w] == 0 && !in_bad[w] && fixed[w]) {
        fixed[w] = 0;
        ++helpers;
      }
  REQUIRE(helpers >= 2);
  const TetMesh input = b.mesh;
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  opt.fixed = fixed;
  std::size_t helper_asks = 0;
  opt.validator = [&](std::int32_t w, const Point3&, const std::vector<Point3>&) {
    helper_asks += w != v;
    return w != v;  // v itself may never move
  };
  const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);
  REQUIRE(helper_asks > 0);  // link vertices did move, for a while
  CHECK(r.refused_validator > 0);
  CHECK(r.surface_moves == 0);
  CHECK(r.neighbour_moves == 0);
  CHECK_FALSE(r.success());
  for (std::size_t w = 0; w < input.points.size(); ++w) REQUIRE(same_bits(b.mesh.points[w], input.points[w]));
}

TEST_CASE("an IMS vertex pushed along its inner sphere is moved back, the OMS stays", "[surface_correction]") {
  // Cube shells of max-norm 1 (the IMS of the central 2 x 2 x 2 block,
  // label 2) and 3 (the OMS) pushed onto spheres of radius 1 and 3.
  const Point3 c{0.25, 0.5, -0.125};
  const vsdm::SphereTarget inner(c, 1.0), outer(c, 3.0);
  BallMesh b = ball_mesh(6, 3.0, [&](const Point3& p) { return Point3{c[0] + p[0], c[1] + p[1], c[2] + p[2]}; });
  // Shells are at distances 0, 1, 2, 3 from c: a tet of the block has its
  // four vertices within 1.
  for (std::size_t t = 0; t < b.mesh.tets.size(); ++t) {
    bool in = true;
    for (std::int32_t v : b.mesh.tets[t]) in &= vsdm::target_level(inner, b.mesh.points[v]) < 1.5;
    b.mesh.labels[t] = in ? 2 : 1;
  }
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  const std::vector<vsdm::Triangle> ims = vsdm::label_set_surface(b.mesh, topo, {2});
  REQUIRE(ims.size() == 6 * 4 * 2);  // 6 faces of 2 x 2 squares, 2 triangles each
  for (const vsdm::Triangle& f : ims)
    for (std::int32_t v : f)
      if (b.surface_of[v] != 1) {
        b.surface_of[v] = 1;
        b.mesh.points[v] = inner.project(b.mesh.points[v]);
      }
  for (std::size_t v = 0; v < b.mesh.points.size(); ++v)
    if (b.surface_of[v] == 0) b.mesh.points[v] = outer.project(b.mesh.points[v]);
  REQUIRE(oracle_non_positive(b.mesh) == 0);
  const std::int32_t t = all_constrained_tet(b, 1);
  REQUIRE(t >= 0);
  push_across(b, t, inner, 1.7);
  const std::size_t bad = oracle_non_positive(b.mesh);
  REQUIRE(bad > 0);
  const TetMesh input = b.mesh;
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  const vsdm::SurfaceCorrectionReport r =
      vsdm::correct_with_surfaces(b.mesh, topo, {{&outer, b.boundary}, {&inner, ims}}, opt);
  CHECK(r.success());
  CHECK(oracle_non_positive(b.mesh) == 0);
  CHECK(r.surface_moves >= 1);
  CHECK(count(oracle_folded(b.mesh.points, ims, c)) == 0);
  CHECK(count(oracle_folded(b.mesh.points, b.boundary, c)) == 0);
  for (std::size_t v = 0; v < b.mesh.points.size(); ++v) {
    if (b.surface_of[v] == 1) REQUIRE(sphere_distance(inner, b.mesh.points[v]) <= 1e-12L * inner.radius());
    if (b.surface_of[v] == 0) REQUIRE(same_bits(b.mesh.points[v], input.points[v]));  // nothing to do there
  }
}

TEST_CASE("a constrained vertex on surfaces of two targets never moves", "[surface_correction]") {
  // Two target objects (the same sphere, but the function cannot know):
  // a vertex on both would leave one of them.
  const vsdm::SphereTarget s({0, 0, 0}, 1.0), s2({0, 0, 0}, 1.0);
  BallMesh b = sphere_ball(4, s);
  const std::int32_t t = all_constrained_tet(b);
  REQUIRE(t >= 0);
  const std::int32_t v = push_across(b, t, s, 1.7);
  // The triangles around v form a second surface on the same target: v and
  // its ring are on both.
  std::vector<vsdm::Triangle> rest, ring;
  for (const vsdm::Triangle& f : b.boundary)
    (f[0] == v || f[1] == v || f[2] == v ? ring : rest).push_back(f);
  REQUIRE(ring.size() >= 3);
  std::vector<std::uint8_t> shared(b.mesh.points.size(), 0);
  for (const vsdm::Triangle& f : ring)
    for (std::int32_t w : f) shared[w] = 1;
  bool ring_vertex_on_rest = false;
  for (const vsdm::Triangle& f : rest)
    for (std::int32_t w : f) ring_vertex_on_rest |= shared[w] && w != v;
  REQUIRE(ring_vertex_on_rest);
  const std::vector<std::uint8_t> fixed = free_vertices_fixed(b);
  const TetMesh input = b.mesh;
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;  // all on surface 0, including v
  opt.fixed = fixed;
  const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, rest}, {&s2, ring}}, opt);
  CHECK(r.shared_vertices == count(shared));
  for (std::size_t w = 0; w < shared.size(); ++w)
    if (shared[w]) REQUIRE(same_bits(b.mesh.points[w], input.points[w]));
  CHECK(r.after.negative + r.after.zero <= r.before.negative + r.before.zero);
  CHECK(oracle_non_positive(b.mesh) == r.after.negative + r.after.zero);

  // The same split on one target object: v moves again, and is repaired.
  b.mesh = input;
  const vsdm::SurfaceCorrectionReport one = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, rest}, {&s, ring}}, opt);
  CHECK(one.shared_vertices == 0);
  CHECK(one.success());
  CHECK(oracle_non_positive(b.mesh) == 0);
}

TEST_CASE("the fold rule refuses a repair that would fold a surface triangle", "[surface_correction]") {
  const vsdm::SphereTarget s({0.3, -0.2, 0.1}, 2.0);
  BallMesh b = sphere_ball(4, s);
  const std::int32_t t = all_constrained_tet(b);
  REQUIRE(t >= 0);
  const Point3 home = b.mesh.points[b.mesh.tets[t][0]];
  const std::int32_t v = push_across(b, t, s, 1.7), w = b.mesh.tets[t][1];
  const Point3 away = b.mesh.points[v];
  // Only v may move.
  std::vector<std::uint8_t> fixed(b.mesh.points.size(), 1);
  fixed[v] = 0;
  const TetMesh input = b.mesh;
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  opt.fixed = fixed;
  // Control: v alone can repair the mesh.
  const vsdm::SurfaceCorrectionReport control = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);
  REQUIRE(control.success());
  // An extra triangle (v, w, x) on the same target, positive about the
  // centre where v is now and negative where v was: the great circle
  // through w and x separates the two positions. Taking it as a surface
  // triangle forbids v to cross back.
  std::int32_t x = -1;
  for (std::size_t u = 0; u < b.mesh.points.size() && x < 0; ++u) {
    if (b.surface_of[u] != 0 || static_cast<std::int32_t>(u) == v || static_cast<std::int32_t>(u) == w) continue;
    const Point3& q = b.mesh.points[u];
    if (rational_orientation(s.centre(), away, b.mesh.points[w], q) == Sign::Positive &&
        rational_orientation(s.centre(), home, b.mesh.points[w], q) == Sign::Negative)
      x = static_cast<std::int32_t>(u);
  }
  REQUIRE(x >= 0);
  std::vector<vsdm::Triangle> fence{{v, w, x}};
  b.mesh = input;
  const vsdm::SurfaceCorrectionReport r =
      vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}, {&s, fence}}, opt);
  CHECK(r.refused_fold > 0);
  CHECK(count(oracle_folded(b.mesh.points, fence, s.centre())) == 0);
  CHECK(rational_orientation(b.mesh.points[b.mesh.tets[t][0]], b.mesh.points[b.mesh.tets[t][1]],
                             b.mesh.points[b.mesh.tets[t][2]], b.mesh.points[b.mesh.tets[t][3]]) != Sign::Positive);
  CHECK_FALSE(r.success());
  CHECK(r.after.negative + r.after.zero <= r.before.negative + r.before.zero);
}

TEST_CASE("a clean mesh is left alone by surface correction", "[surface_correction]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  BallMesh b = sphere_ball(3, s);
  const TetMesh input = b.mesh;
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);
  CHECK(r.success());
  CHECK(r.rounds == 0);
  CHECK(r.surface_moves == 0);
  for (std::size_t v = 0; v < input.points.size(); ++v) REQUIRE(same_bits(b.mesh.points[v], input.points[v]));
}

TEST_CASE("bad input to surface correction throws invalid_argument", "[surface_correction]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  BallMesh b = sphere_ball(2, s);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  const std::vector<vsdm::ConstrainedSurface> surfaces{{&s, b.boundary}};
  const auto run = [&](const vsdm::SurfaceCorrectionOptions& o, const std::vector<vsdm::ConstrainedSurface>& sf) {
    TetMesh m = b.mesh;
    return vsdm::correct_with_surfaces(m, topo, sf, o);
  };
  vsdm::SurfaceCorrectionOptions good;
  good.surface_of = b.surface_of;
  CHECK_NOTHROW(run(good, surfaces));

  vsdm::SurfaceCorrectionOptions o = good;
  o.surface_of.pop_back();
  CHECK_THROWS_AS(run(o, surfaces), std::invalid_argument);
  o = good;
  o.fixed.assign(b.mesh.points.size() + 1, 0);
  CHECK_THROWS_AS(run(o, surfaces), std::invalid_argument);
  o = good;
  o.surface_of[0] = 1;  // only surface 0 exists
  CHECK_THROWS_AS(run(o, surfaces), std::invalid_argument);
  o.surface_of[0] = -2;
  CHECK_THROWS_AS(run(o, surfaces), std::invalid_argument);
  // A vertex of a surface triangle that is free: method 1 would move it off.
  o = good;
  o.surface_of[b.boundary[0][1]] = -1;
  CHECK_THROWS_AS(run(o, surfaces), std::invalid_argument);
  o.fixed.assign(b.mesh.points.size(), 0);
  o.fixed[b.boundary[0][1]] = 1;  // fixed instead: fine
  CHECK_NOTHROW(run(o, surfaces));
  // Triangle vertex out of range, null and unsupported targets.
  std::vector<vsdm::ConstrainedSurface> bad = surfaces;
  bad[0].triangles[0][2] = static_cast<std::int32_t>(b.mesh.points.size());
  CHECK_THROWS_AS(run(good, bad), std::invalid_argument);
  bad = surfaces;
  bad[0].target = nullptr;
  CHECK_THROWS_AS(run(good, bad), std::invalid_argument);
  const vsdm::Icosphere ico = vsdm::make_icosphere(1);
  const vsdm::MeshTarget mt(ico.points, ico.triangles, Point3{0, 0, 0});
  bad = surfaces;
  bad[0].target = &mt;
  CHECK_THROWS_AS(run(good, bad), std::invalid_argument);
  // A topology of another mesh.
  const vsdm::MeshTopology other = vsdm::MeshTopology::build(sphere_ball(3, s).mesh);
  TetMesh m = b.mesh;
  CHECK_THROWS_AS(vsdm::correct_with_surfaces(m, other, surfaces, good), std::invalid_argument);
}

TEST_CASE("descent steps along the surface repair what single moves cannot", "[surface_correction]") {
  // Surface moves only, jitter 0.6 of a cell: without descent some tets
  // with four constrained vertices stay; with it, never more stay, fewer
  // in all, and the exact rules still hold (oracle count, folds, on target).
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  std::size_t left_with = 0, left_without = 0, descents = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    std::size_t left[2] = {0, 0};
    for (const bool descend : {false, true}) {
      BallMesh b = sphere_ball(8, s);
      jitter_on_sphere(b, s, 0.6, seed);
      const std::vector<std::uint8_t> folded_before = oracle_folded(b.mesh.points, b.boundary, s.centre());
      const std::vector<std::uint8_t> fixed = free_vertices_fixed(b);
      const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
      vsdm::SurfaceCorrectionOptions opt;
      opt.surface_of = b.surface_of;
      opt.fixed = fixed;
      opt.descend = descend;
      opt.jam.max_left = 0;  // the descent alone (the jam breaker would clear some of what it leaves)
      const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(b.mesh, topo, {{&s, b.boundary}}, opt);
      left[descend] = oracle_non_positive(b.mesh);
      CHECK(left[descend] == r.after.total() - r.after.positive);
      if (!descend) CHECK(r.descent_moves == 0);
      descents += r.descent_moves;
      const std::vector<std::uint8_t> folded_after = oracle_folded(b.mesh.points, b.boundary, s.centre());
      for (std::size_t i = 0; i < folded_after.size(); ++i)
        if (!folded_before[i]) REQUIRE(!folded_after[i]);
      for (std::size_t v = 0; v < b.mesh.points.size(); ++v)
        if (!fixed[v]) REQUIRE(sphere_distance(s, b.mesh.points[v]) <= 1e-12L);
    }
    INFO("seed " << seed);
    CHECK(left[1] <= left[0]);
    left_without += left[0];
    left_with += left[1];
  }
  CHECK(left_without > 0);  // the case needs it
  CHECK(left_with < left_without);
  CHECK(descents > 0);
}

TEST_CASE("a growing budget takes method 2 further within its cap, and says how often it grew", "[surface_correction]") {
  const vsdm::SphereTarget s({0.3, -0.2, 0.1}, 2.0);
  BallMesh b = sphere_ball(8, s);
  jitter_on_sphere(b, s, 0.4, 3);
  const TetMesh input = b.mesh;
  const std::size_t tangled = oracle_non_positive(input);
  REQUIRE(tangled > 50);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of = b.surface_of;
  opt.budget.work = 20'000;
  opt.budget.heartbeat = 0;
  TetMesh fixed_budget = input;
  const vsdm::SurfaceCorrectionReport rf = vsdm::correct_with_surfaces(fixed_budget, topo, {{&s, b.boundary}}, opt);
  REQUIRE(rf.stop == vsdm::CorrectionStop::WorkBudget);
  CHECK(rf.budget_extensions == 0);
  CHECK(rf.budget_cap == opt.budget.work);
  const std::size_t left_fixed = oracle_non_positive(fixed_budget);
  REQUIRE(left_fixed > 0);

  opt.budget.max_work = 4'000'000;
  std::size_t last = tangled, beyond_first = 0;
  bool monotone = true;
  opt.progress = [&](const vsdm::SurfaceCorrectionProgress& p) {
    monotone = monotone && p.non_positive <= last;
    last = p.non_positive;
    beyond_first += p.work > opt.budget.work;
  };
  TetMesh grown = input;
  const vsdm::SurfaceCorrectionReport rg = vsdm::correct_with_surfaces(grown, topo, {{&s, b.boundary}}, opt);
  CHECK(monotone);
  CHECK(rg.budget_extensions > 0);
  CHECK(beyond_first > 0);
  CHECK(rg.budget_cap == opt.budget.max_work);
  CHECK(rg.work <= opt.budget.max_work + 400'000);
  const std::size_t left = oracle_non_positive(grown);
  CHECK(left == rg.after.zero + rg.after.negative);
  CHECK(left < left_fixed);
  for (std::size_t v = 0; v < grown.points.size(); ++v)
    if (b.surface_of[v] >= 0) REQUIRE(sphere_distance(s, grown.points[v]) <= 1e-12L * s.radius());
  CHECK(grown.tets == input.tets);
}
