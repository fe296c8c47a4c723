// mapping/volume/jam_breaker.h: regions of free and sliding vertices
// untangled together, checked against the GMP rational oracle, long-double
// distances to the target, and bit-identity of what must not move.
#include "mapping/volume/jam_breaker.h"

#include <cstring>
#include <random>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "tests/support/ball_mesh.h"
#include "tests/support/exact_oracle.h"
#include "mapping/volume/surface_correction.h"

using vsdm::JamRole;
using vsdm::Point3;
using vsdm::TetMesh;

using vsdm::test::oracle_non_positive;

namespace {

std::vector<JamRole> boundary_fixed(const TetMesh& m, const vsdm::MeshTopology& t) {
  std::vector<JamRole> r(m.points.size(), JamRole::Free);
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (t.on_boundary(static_cast<std::int32_t>(v))) r[v] = JamRole::Fixed;
  return r;
}

// The cube of the jam below: n cells a side, every interior vertex jittered,
// every third interior vertex (by a seeded draw) fixed besides the boundary.
struct Jam {
  TetMesh mesh;
  std::vector<JamRole> role;
};

Jam cube_jam(int n, double jitter, std::uint64_t seed) {
  vsdm::CubeMeshOptions o;
  o.n = n;
  o.jitter = jitter;
  o.seed = seed;
  Jam j{vsdm::make_cube_mesh(o), {}};
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(j.mesh);
  j.role = boundary_fixed(j.mesh, topo);
  std::uint64_t r = seed * 2654435761u;
  for (JamRole& x : j.role) {
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    if (x == JamRole::Free && (r >> 33) % 3 == 0) x = JamRole::Fixed;
  }
  return j;
}

std::vector<std::uint8_t> fixed_of(const std::vector<JamRole>& role) {
  std::vector<std::uint8_t> f(role.size());
  for (std::size_t v = 0; v < role.size(); ++v) f[v] = role[v] == JamRole::Fixed;
  return f;
}

// Tets that are non-positive (oracle) and have no movable vertex.
std::size_t oracle_unreachable(const TetMesh& m, const std::vector<JamRole>& role) {
  std::size_t n = 0;
  for (const vsdm::Tet& k : m.tets) {
    if (vsdm::test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) ==
        vsdm::Sign::Positive)
      continue;
    bool movable = false;
    for (std::int32_t v : k) movable |= role[v] != JamRole::Fixed;
    n += !movable;
  }
  return n;
}

bool same_bits(const Point3& a, const Point3& b) { return std::memcmp(&a, &b, sizeof(Point3)) == 0; }

// A jittered 3-cell cube with a tet glued onto its first boundary
// triangle, the apex `height` along the outward normal (below 0: inverted).
TetMesh cube_with_glued_tet(double height) {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  o.jitter = 0.2;
  TetMesh m = vsdm::make_cube_mesh(o);
  vsdm::glue_tet(m, vsdm::MeshTopology::build(m).boundary_triangles()[0], height, 1);
  return m;
}

// The boundary triangles at each vertex of a ball.
std::vector<std::vector<std::size_t>> triangles_around(const vsdm::test::BallMesh& b) {
  std::vector<std::vector<std::size_t>> around(b.mesh.points.size());
  for (std::size_t f = 0; f < b.boundary.size(); ++f)
    for (std::int32_t v : b.boundary[f]) around[v].push_back(f);
  return around;
}

// Method 2's slide rules on the sphere as a test writes them, but for
// `accept` (each test's own): project and normal of the sphere, and the
// positive boundary triangles around a vertex (by the rational oracle) as
// the fold barrier. b, s and around must outlive the rules.
vsdm::JamSlideRules sphere_rules(const vsdm::test::BallMesh& b, const vsdm::SphereTarget& s,
                                 const std::vector<std::vector<std::size_t>>& around) {
  vsdm::JamSlideRules rules;
  rules.project = [&s](std::int32_t, const Point3& p) { return s.project(p); };
  rules.normal = [&s](std::int32_t, const Point3& p) { return s.normal(p); };
  rules.faces = [&b, &s, &around](std::int32_t v, std::vector<vsdm::JamFace>& out) {
    for (std::size_t f : around[v]) {
      const vsdm::Triangle& t = b.boundary[f];
      if (vsdm::test::rational_orientation(s.centre(), b.mesh.points[t[0]], b.mesh.points[t[1]], b.mesh.points[t[2]]) ==
          vsdm::Sign::Positive)
        out.push_back({s.centre(), t});
    }
  };
  return rules;
}

}  // namespace

TEST_CASE("a tet with four fixed vertices: the breaker changes nothing and says so", "[jam_breaker]") {
  TetMesh m = cube_with_glued_tet(-0.1);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const std::vector<JamRole> role = boundary_fixed(m, topo);  // the glued tet's four vertices too
  REQUIRE(role.back() == JamRole::Fixed);
  const TetMesh input = m;
  REQUIRE(oracle_non_positive(m) == 1);
  const vsdm::JamBreakerReport r = vsdm::break_jams(m, topo, role, {}, {});
  CHECK(r.ran);
  CHECK(r.before == 1);
  CHECK(r.after == 1);
  CHECK(r.unreachable == 1);
  CHECK(r.regions_tried == 0);
  CHECK(r.regions_kept == 0);
  CHECK(std::memcmp(m.points.data(), input.points.data(), m.points.size() * sizeof(Point3)) == 0);
  CHECK(vsdm::jam_note(r).find("1 left with no movable vertex") != std::string::npos);
}


TEST_CASE("jams that Correction method 1 cannot break: the breaker lowers the count, fixed vertices keep their bits",
          "[jam_breaker]") {
  // Cubes with a third of the interior vertices fixed, on which method 1
  // stops with "no moves" or "no progress" (a search over seeds found them;
  // the test checks that it still does), and the breaker, run after it,
  // lowers the count: (seed, jitter) of a 4-cell cube.
  for (const auto& [seed, jitter] : std::vector<std::pair<std::uint64_t, double>>{{8, 0.8}, {170, 0.8}, {188, 0.8}, {106, 1.0}}) {
    INFO("seed " << seed);
    Jam j = cube_jam(4, jitter, seed);
    vsdm::CorrectionOptions co;
    co.fixed = fixed_of(j.role);
    const vsdm::CorrectionReport c = vsdm::correct_inversions(j.mesh, co);
    REQUIRE((c.stop == vsdm::CorrectionStop::NoMoves || c.stop == vsdm::CorrectionStop::Patience));
    const std::size_t left = oracle_non_positive(j.mesh);
    const std::size_t unreachable = oracle_unreachable(j.mesh, j.role);
    REQUIRE(left > unreachable);  // method 1 left tets it could move
    const TetMesh input = j.mesh;
    const vsdm::MeshTopology topo = vsdm::MeshTopology::build(j.mesh);
    const vsdm::JamBreakerReport r = vsdm::break_jams(j.mesh, topo, j.role, {}, {});
    CHECK(r.ran);
    CHECK(r.before == left);
    CHECK(r.after == oracle_non_positive(j.mesh));
    CHECK(r.after < left);
    CHECK(r.after >= unreachable);
    CHECK(r.unreachable == oracle_unreachable(j.mesh, j.role));
    CHECK(r.regions_kept >= 1);
    CHECK(r.vertices_moved >= 1);
    CHECK(r.slides == 0);
    for (std::size_t v = 0; v < j.role.size(); ++v)
      if (j.role[v] == JamRole::Fixed) REQUIRE(same_bits(j.mesh.points[v], input.points[v]));
    CHECK(j.mesh.tets == input.tets);
  }
  // Seed 188: everything method 1 left is reachable, and the breaker clears it.
  Jam j = cube_jam(4, 0.8, 188);
  vsdm::CorrectionOptions co;
  co.fixed = fixed_of(j.role);
  vsdm::correct_inversions(j.mesh, co);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(j.mesh);
  const vsdm::JamBreakerReport r = vsdm::break_jams(j.mesh, topo, j.role, {}, {});
  CHECK(r.stop == vsdm::CorrectionStop::Done);
  CHECK(oracle_non_positive(j.mesh) == 0);
}

TEST_CASE("after random tangles the count never rises, and the same input gives the same bits", "[jam_breaker]") {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 12; ++trial) {
    INFO("trial " << trial);
    Jam j = cube_jam(3 + trial % 3, 0.5 + 0.1 * (trial % 7), 1000 + static_cast<std::uint64_t>(trial));
    // Big single moves on top of the jitter.
    std::uniform_int_distribution<std::size_t> pick(0, j.mesh.points.size() - 1);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int k = 0; k < 4; ++k) {
      const std::size_t v = pick(rng);
      if (j.role[v] == JamRole::Free)
        for (double& c : j.mesh.points[v]) c += u(rng);
    }
    const TetMesh input = j.mesh;
    const std::size_t bad = oracle_non_positive(j.mesh);
    const vsdm::MeshTopology topo = vsdm::MeshTopology::build(j.mesh);
    vsdm::JamBreakerOptions jo;
    jo.max_left = 100000;
    jo.budget.work = 2'000'000;
    jo.budget.max_work = 4'000'000;
    std::vector<std::size_t> seen;
    const vsdm::JamBreakerReport r = vsdm::break_jams(j.mesh, topo, j.role, {}, jo, [&](const vsdm::JamBreakerProgress& p) {
      seen.push_back(p.non_positive);
    });
    CHECK(r.before == bad);
    CHECK(r.after == oracle_non_positive(j.mesh));
    CHECK(r.after <= bad);
    CHECK(r.work <= jo.budget.max_work + jo.region_work);
    for (std::size_t i = 0; i < seen.size(); ++i) CHECK(seen[i] <= (i == 0 ? bad : seen[i - 1]));
    if (r.regions_kept == 0) CHECK(std::memcmp(j.mesh.points.data(), input.points.data(), input.points.size() * sizeof(Point3)) == 0);
    for (std::size_t v = 0; v < j.role.size(); ++v)
      if (j.role[v] == JamRole::Fixed) REQUIRE(same_bits(j.mesh.points[v], input.points[v]));
    TetMesh again = input;
    const vsdm::JamBreakerReport r2 = vsdm::break_jams(again, topo, j.role, {}, jo);
    CHECK(r2.work == r.work);
    CHECK(std::memcmp(again.points.data(), j.mesh.points.data(), input.points.size() * sizeof(Point3)) == 0);
  }
}

TEST_CASE("sliding vertices stay on their sphere and no positive boundary triangle folds", "[jam_breaker]") {
  // A ball whose boundary (on the unit sphere) was pushed along the sphere
  // at several vertices, every interior vertex fixed: only slides can help.
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  vsdm::test::BallMesh b = vsdm::test::sphere_ball(4, s);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (std::size_t v = 0; v < b.mesh.points.size(); v += 5)
    if (b.surface_of[v] == 0) {
      Point3& p = b.mesh.points[v];
      p = s.project({p[0] + u(rng), p[1] + u(rng), p[2] + u(rng)});
    }
  const std::size_t bad = oracle_non_positive(b.mesh);
  REQUIRE(bad > 0);
  const std::vector<std::uint8_t> folded_before = vsdm::test::oracle_folded(b.mesh.points, b.boundary, s.centre());
  std::vector<JamRole> role(b.mesh.points.size(), JamRole::Fixed);
  for (std::size_t v = 0; v < role.size(); ++v)
    if (b.surface_of[v] == 0) role[v] = JamRole::Slide;
  // The rules of method 2 as a test would write them: on the sphere, no
  // positive triangle folds (by the rational oracle).
  const std::vector<std::vector<std::size_t>> around = triangles_around(b);
  vsdm::JamSlideRules rules = sphere_rules(b, s, around);
  std::size_t refusals = 0;
  rules.accept = [&](const std::vector<std::int32_t>& moved, const std::vector<Point3>& old) {
    std::vector<std::int32_t> refused;
    std::vector<Point3> now(moved.size());
    for (std::size_t i = 0; i < moved.size(); ++i) now[i] = b.mesh.points[moved[i]];
    for (std::size_t i = 0; i < moved.size(); ++i) {
      if (vsdm::test::sphere_distance(s, now[i]) > 1e-12L) refused.push_back(moved[i]);
      for (std::size_t f : around[moved[i]]) {
        const vsdm::Triangle& t = b.boundary[f];
        const bool pos_now = vsdm::test::rational_orientation(s.centre(), b.mesh.points[t[0]], b.mesh.points[t[1]],
                                                              b.mesh.points[t[2]]) == vsdm::Sign::Positive;
        for (std::size_t k = 0; k < moved.size(); ++k) b.mesh.points[moved[k]] = old[k];
        const bool pos_before = vsdm::test::rational_orientation(s.centre(), b.mesh.points[t[0]], b.mesh.points[t[1]],
                                                                 b.mesh.points[t[2]]) == vsdm::Sign::Positive;
        for (std::size_t k = 0; k < moved.size(); ++k) b.mesh.points[moved[k]] = now[k];
        if (pos_before && !pos_now) refused.push_back(moved[i]);
      }
    }
    refusals += refused.size();
    return refused;
  };
  const TetMesh input = b.mesh;
  const vsdm::JamBreakerReport r = vsdm::break_jams(b.mesh, topo, role, rules, {});
  CHECK(r.ran);
  CHECK(r.after == oracle_non_positive(b.mesh));
  CHECK(r.after < bad);
  CHECK(r.slides >= 1);
  CHECK(r.slides == r.vertices_moved);
  const std::vector<std::uint8_t> folded_after = vsdm::test::oracle_folded(b.mesh.points, b.boundary, s.centre());
  for (std::size_t f = 0; f < b.boundary.size(); ++f) CHECK((!folded_after[f] || folded_before[f]));
  for (std::size_t v = 0; v < role.size(); ++v) {
    if (role[v] == JamRole::Fixed) REQUIRE(same_bits(b.mesh.points[v], input.points[v]));
    else REQUIRE(vsdm::test::sphere_distance(s, b.mesh.points[v]) <= 1e-12L);
  }
  INFO("refused slides " << refusals);
}

TEST_CASE("vertices the slide rules send back stay put, and the region is optimised again around them",
          "[jam_breaker]") {
  // A ball on the unit sphere whose boundary vertex `pushed` was slid far
  // along the sphere; the interior is free. The rules allow only `pushed`
  // to slide (a stand-in for a caller's rule the energy does not know, like
  // vsdm map's surface floor, which refused 2-6 sliding vertices of every
  // region on brain_gmsh_2): the region's first optimum slides its
  // neighbours as well, and put back alone they leave the interior placed
  // for a surface that is not there, so the count does not fall. Optimised
  // again with them frozen, the free vertices and `pushed` find a repair.
  // (Of pushes to (x, y, 1) with x in {0.3, 0.55, 0.8, 1.1}, y in {0, 0.3,
  // 0.6}, on 4 and 6 cells, this one left a tet without the second
  // optimisation; the others were repaired by the first region either way.)
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  vsdm::test::BallMesh b = vsdm::test::sphere_ball(4, s);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  std::int32_t pushed = -1;
  for (std::size_t v = 0; v < b.mesh.points.size() && pushed < 0; ++v) {
    const Point3& p = b.mesh.points[v];
    if (b.surface_of[v] == 0 && p[2] > 0.99) pushed = static_cast<std::int32_t>(v);  // the pole (0, 0, 1)
  }
  REQUIRE(pushed >= 0);
  b.mesh.points[pushed] = s.project({0.55, 0.0, 1.0});
  const std::size_t bad = oracle_non_positive(b.mesh);
  REQUIRE(bad > 0);
  const std::vector<std::uint8_t> folded_before = vsdm::test::oracle_folded(b.mesh.points, b.boundary, s.centre());
  std::vector<JamRole> role(b.mesh.points.size(), JamRole::Free);
  for (std::size_t v = 0; v < role.size(); ++v)
    if (b.surface_of[v] == 0) role[v] = JamRole::Slide;
  const std::vector<std::vector<std::size_t>> around = triangles_around(b);
  vsdm::JamSlideRules rules = sphere_rules(b, s, around);
  std::size_t asked = 0, refusals = 0;
  rules.accept = [&](const std::vector<std::int32_t>& moved, const std::vector<Point3>&) {
    ++asked;
    std::vector<std::int32_t> refused;
    for (const std::int32_t v : moved)
      if (v != pushed) refused.push_back(v);
    refusals += refused.size();
    return refused;
  };
  const TetMesh input = b.mesh;
  const vsdm::JamBreakerReport r = vsdm::break_jams(b.mesh, topo, role, rules, {});
  INFO("asked " << asked << ", refused " << refusals);
  CHECK(refusals >= 1);  // the rules did refuse some slides
  CHECK(r.rule_resolves >= 1);
  CHECK(r.after == oracle_non_positive(b.mesh));
  CHECK(oracle_non_positive(b.mesh) == 0);
  CHECK(r.stop == vsdm::CorrectionStop::Done);
  const std::vector<std::uint8_t> folded_after = vsdm::test::oracle_folded(b.mesh.points, b.boundary, s.centre());
  for (std::size_t f = 0; f < b.boundary.size(); ++f) CHECK((!folded_after[f] || folded_before[f]));
  for (std::size_t v = 0; v < role.size(); ++v) {
    if (role[v] != JamRole::Slide) continue;
    if (static_cast<std::int32_t>(v) == pushed) REQUIRE(vsdm::test::sphere_distance(s, b.mesh.points[v]) <= 1e-12L);
    else REQUIRE(same_bits(b.mesh.points[v], input.points[v]));  // refused: back bit for bit
  }
  CHECK(!same_bits(b.mesh.points[pushed], input.points[pushed]));
}

TEST_CASE("bad input to the breaker throws invalid_argument", "[jam_breaker]") {
  vsdm::CubeMeshOptions o;
  o.n = 2;
  TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::vector<JamRole> role(m.points.size() - 1, JamRole::Free);
  CHECK_THROWS_AS(vsdm::break_jams(m, topo, role, {}, {}), std::invalid_argument);
  role.assign(m.points.size(), JamRole::Slide);
  CHECK_THROWS_AS(vsdm::break_jams(m, topo, role, {}, {}), std::invalid_argument);
}

TEST_CASE("methods 1 and 2 hand their jam to the breaker and report it", "[jam_breaker]") {
  // The cube jam of seed 188 inside correct_with_surfaces (no surface: the
  // boundary and a third of the interior fixed).
  Jam j = cube_jam(4, 0.8, 188);
  vsdm::SurfaceCorrectionOptions opt;
  opt.surface_of.assign(j.mesh.points.size(), -1);
  opt.fixed = fixed_of(j.role);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(j.mesh);
  TetMesh without = j.mesh;
  opt.jam.max_left = 0;
  const vsdm::SurfaceCorrectionReport r0 = vsdm::correct_with_surfaces(without, topo, {}, opt);
  CHECK_FALSE(r0.jam.ran);
  REQUIRE(oracle_non_positive(without) > 0);
  opt.jam.max_left = 2000;
  std::size_t jam_beats = 0;
  opt.progress = [&](const vsdm::SurfaceCorrectionProgress& p) { jam_beats += p.jam; };
  const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(j.mesh, topo, {}, opt);
  CHECK(r.jam.ran);
  CHECK(r.jam.before == oracle_non_positive(without));
  CHECK(r.after.negative + r.after.zero == oracle_non_positive(j.mesh));
  CHECK(r.after.negative + r.after.zero < r.jam.before);
  CHECK(r.success());
  CHECK(r.stuck.empty());
  CHECK(jam_beats >= 1);
  CHECK(vsdm::jam_note(r.jam).find(std::to_string(r.jam.before) + " -> 0 non-positive") != std::string::npos);
}

// untangle_free_vertices: every free vertex at once, aiming at a reference.

namespace {

// A cube of n cells, the reference, and the same cube with every interior
// vertex mirrored through the plane x = 1/2 (a grid position again, so
// the tangle has a valid answer: the reference itself).
struct Mirrored {
  TetMesh reference, mesh;
  std::vector<std::uint8_t> fixed;
};

Mirrored mirrored_cube(int n, double jitter, std::uint64_t seed) {
  vsdm::CubeMeshOptions o;
  o.n = n;
  o.jitter = jitter;
  o.seed = seed;
  Mirrored m{vsdm::make_cube_mesh(o), {}, {}};
  m.mesh = m.reference;
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m.mesh);
  m.fixed.assign(m.mesh.points.size(), 0);
  for (std::size_t v = 0; v < m.mesh.points.size(); ++v) {
    m.fixed[v] = topo.on_boundary(static_cast<std::int32_t>(v));
    if (!m.fixed[v]) m.mesh.points[v][0] = 1.0 - m.mesh.points[v][0];
  }
  return m;
}

}  // namespace

TEST_CASE("the global untangler clears a mirrored cube's interior, fixed vertices keep their bits", "[jam_breaker][untangle]") {
  for (const auto& [n, jitter] : std::vector<std::pair<int, double>>{{4, 0.0}, {5, 0.1}, {6, 0.2}}) {
    INFO("n " << n << ", jitter " << jitter);
    Mirrored c = mirrored_cube(n, jitter, 7);
    REQUIRE(oracle_non_positive(c.reference) == 0);
    const std::size_t bad = oracle_non_positive(c.mesh);
    REQUIRE(bad > 0);
    const TetMesh input = c.mesh;
    const vsdm::MeshTopology topo = vsdm::MeshTopology::build(c.mesh);
    std::size_t beats = 0;
    vsdm::UntangleOptions uo;
    uo.heartbeat = 1;
    const vsdm::UntangleReport r = vsdm::untangle_free_vertices(c.mesh, topo, c.fixed, c.reference, uo,
                                                                [&](const vsdm::UntangleProgress&) { ++beats; });
    CHECK(r.before == bad);
    CHECK(r.after == oracle_non_positive(c.mesh));
    CHECK(r.after == 0);
    CHECK(r.kept);
    CHECK(beats >= 1);
    CHECK(r.free_vertices == static_cast<std::size_t>((n - 1) * (n - 1) * (n - 1)));
    for (std::size_t v = 0; v < c.fixed.size(); ++v)
      if (c.fixed[v]) REQUIRE(same_bits(c.mesh.points[v], input.points[v]));
    CHECK(c.mesh.tets == input.tets);
    CHECK(vsdm::untangle_note(r).find(std::to_string(bad) + " -> 0 non-positive tets;") != std::string::npos);
    // The same bits on three threads (the energy's chunks are combined in
    // a fixed order).
    TetMesh again = input;
    uo.threads = 3;
    const vsdm::UntangleReport r3 = vsdm::untangle_free_vertices(again, topo, c.fixed, c.reference, uo);
    CHECK(r3.work == r.work);
    CHECK(std::memcmp(again.points.data(), c.mesh.points.data(), input.points.size() * sizeof(Point3)) == 0);
  }
}

TEST_CASE("the global untangler never raises the count, restores bit for bit, and repeats itself", "[jam_breaker][untangle]") {
  std::mt19937_64 rng(31);
  std::size_t kept = 0, bounded_stops = 0;
  for (int trial = 0; trial < 10; ++trial) {
    INFO("trial " << trial);
    Jam j = cube_jam(3 + trial % 3, 0.4 + 0.1 * (trial % 6), 2000 + static_cast<std::uint64_t>(trial));
    vsdm::CubeMeshOptions o;
    o.n = 3 + trial % 3;
    const TetMesh reference = vsdm::make_cube_mesh(o);
    std::uniform_int_distribution<std::size_t> pick(0, j.mesh.points.size() - 1);
    std::uniform_real_distribution<double> u(-0.6, 0.6);
    for (int k = 0; k < 6; ++k) {
      const std::size_t v = pick(rng);
      if (j.role[v] == JamRole::Free)
        for (double& c : j.mesh.points[v]) c += u(rng);
    }
    const std::vector<std::uint8_t> fixed = fixed_of(j.role);
    const TetMesh input = j.mesh;
    const std::size_t bad = oracle_non_positive(j.mesh);
    const vsdm::MeshTopology topo = vsdm::MeshTopology::build(j.mesh);
    vsdm::UntangleOptions uo;
    uo.work = trial % 2 ? 300'000 : 0;  // half of them bounded, most below their need
    const vsdm::UntangleReport r = vsdm::untangle_free_vertices(j.mesh, topo, fixed, reference, uo);
    CHECK(r.before == bad);
    CHECK(r.after == oracle_non_positive(j.mesh));
    CHECK(r.after <= bad);
    CHECK(r.kept == (r.after < bad));
    kept += r.kept;
    bounded_stops += r.stop.has_value();
    if (!r.kept) CHECK(std::memcmp(j.mesh.points.data(), input.points.data(), input.points.size() * sizeof(Point3)) == 0);
    // The bound is checked between L-BFGS steps: one step (up to 30 line-search
    // evaluations) and the exact counts may pass it.
    if (uo.work > 0) CHECK(r.work <= uo.work + 4 * input.tets.size() * 40);
    for (std::size_t v = 0; v < fixed.size(); ++v)
      if (fixed[v]) REQUIRE(same_bits(j.mesh.points[v], input.points[v]));
    TetMesh again = input;
    const vsdm::UntangleReport r2 = vsdm::untangle_free_vertices(again, topo, fixed, reference, uo);
    CHECK(r2.work == r.work);
    CHECK(std::memcmp(again.points.data(), j.mesh.points.data(), input.points.size() * sizeof(Point3)) == 0);
  }
  // Not vacuous: most trials lowered the count, and some bounded ones
  // stopped at their budget.
  CHECK(kept >= 5);
  CHECK(bounded_stops >= 1);
}

TEST_CASE("a tet with four fixed vertices: the untangler cannot lower the count and restores every bit",
          "[jam_breaker][untangle]") {
  TetMesh m = cube_with_glued_tet(-0.1);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::vector<std::uint8_t> fixed(m.points.size(), 0);
  for (std::size_t v = 0; v < m.points.size(); ++v) fixed[v] = topo.on_boundary(static_cast<std::int32_t>(v));
  REQUIRE(fixed.back());
  const TetMesh reference = cube_with_glued_tet(0.1);  // the apex on the outer side: a positive reference
  REQUIRE(oracle_non_positive(reference) == 0);
  REQUIRE(oracle_non_positive(m) == 1);
  const TetMesh input = m;
  const vsdm::UntangleReport r = vsdm::untangle_free_vertices(m, topo, fixed, reference, {});
  CHECK(r.before == 1);
  CHECK(r.after == 1);
  CHECK_FALSE(r.kept);
  CHECK(std::memcmp(m.points.data(), input.points.data(), m.points.size() * sizeof(Point3)) == 0);
  CHECK(vsdm::untangle_note(r).find("not kept") != std::string::npos);
}

TEST_CASE("bad input to the untangler throws invalid_argument", "[jam_breaker][untangle]") {
  vsdm::CubeMeshOptions o;
  o.n = 2;
  TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::vector<std::uint8_t> fixed(m.points.size() - 1, 0);
  CHECK_THROWS_AS(vsdm::untangle_free_vertices(m, topo, fixed, m, {}), std::invalid_argument);
  fixed.assign(m.points.size(), 0);
  TetMesh fewer = m;
  fewer.tets.pop_back();
  CHECK_THROWS_AS(vsdm::untangle_free_vertices(m, topo, fixed, fewer, {}), std::invalid_argument);
  TetMesh flat = m;
  for (Point3& p : flat.points) p[2] = 0;  // every reference tet flat
  CHECK_THROWS_AS(vsdm::untangle_free_vertices(m, topo, fixed, flat, {}), std::invalid_argument);
}
