// mapping/volume/region_lift.h: v9's region lift raises tets below the
// floors by moving the free vertices around them together. Checked against
// a hand-computed octahedron (the volume shares of its eight tets are
// 1 - |c|_1 at centre c), and on crushed balls by independent oracles: GMP
// rational orientation of every tet, the figures of
// mapping/metrics/tet_quality.h, bit-identity of the vertices that may not
// move.
#include "mapping/volume/region_lift.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "kernel/exact/census.h"
#include "kernel/exact/orientation.h"
#include "kernel/mesh/topology.h"
#include "mapping/metrics/surface_distortion.h"
#include "mapping/metrics/tet_quality.h"
#include "mapping/volume/quality_optimization.h"
#include "tests/support/crushed_ball.h"
#include "tests/support/exact_oracle.h"

using vsdm::Point3;
using vsdm::TetMesh;

namespace {

// The octahedron |x|_1 <= 1 as eight tets around a centre vertex (index 6).
TetMesh octahedron(const Point3& centre) {
  TetMesh m;
  m.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, centre};
  for (const std::int32_t x : {0, 1})
    for (const std::int32_t y : {2, 3})
      for (const std::int32_t z : {4, 5}) {
        vsdm::Tet t{6, x, y, z};
        // Positive orientation: odd sign flips swap two vertices.
        if (((x == 1) + (y == 3) + (z == 5)) % 2 == 1) std::swap(t[2], t[3]);
        m.tets.push_back(t);
        m.labels.push_back(1);
      }
  return m;
}

// v9 on a crushed ball with no pass and no polish: what moves, the lift
// moves.
vsdm::QualityOptimizationOptions lift_only(const vsdm::test::Crushed& c) {
  vsdm::QualityOptimizationOptions o;
  o.surface_of = c.model.surface_of;
  o.max_passes = 0;
  o.polish_sweeps = 0;
  o.max_polish_sweeps = 0;
  return o;
}

}  // namespace

TEST_CASE("the region lift raises an octahedron's crushed tet to the hand-computed floor", "[region_lift]") {
  // Each tet is the cone from the centre c over a face s . x = 1 (s a sign
  // vector): its volume is (1 - s . c) / 6, so with the model's centre at
  // the origin its volume share ratio is 1 - s . c, the smallest 1 - |c|_1.
  const TetMesh model = octahedron({0, 0, 0});
  TetMesh m = octahedron({0.985, 0.006, 0.004});
  REQUIRE(vsdm::exact_census(model).all_positive());
  REQUIRE(vsdm::exact_census(m).all_positive());
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const vsdm::test::V9Inputs s = vsdm::test::v9_inputs(model, m);
  const double l1_before = std::fabs(m.points[6][0]) + std::fabs(m.points[6][1]) + std::fabs(m.points[6][2]);
  REQUIRE(1 - l1_before < 0.01);  // below the volume-share floor, by the formula
  std::vector<std::uint8_t> movable(7, 0), moved;
  movable[6] = 1;
  const TetMesh before = m;
  const vsdm::RegionLiftReport r =
      vsdm::lift_regions(m, topo, s.share0, s.eta0, s.inv_total, movable, s.scores, {}, &moved);
  const Point3 c = m.points[6];
  const double l1 = std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[2]);
  INFO("centre " << c[0] << " " << c[1] << " " << c[2] << ", steps " << r.steps);
  CHECK(1 - l1 >= 0.01);  // every tet at or above the floor, by the formula
  CHECK(l1 < l1_before);
  CHECK(r.seeds == 1);  // the one crushed tet; the lift raised it
  CHECK(r.kept == 1);
  CHECK(r.moved == 1);
  CHECK(moved[6] == 1);
  for (std::size_t v = 0; v < 6; ++v) CHECK(std::memcmp(&m.points[v], &before.points[v], sizeof(Point3)) == 0);
  CHECK(vsdm::test::oracle_non_positive(m) == 0);
  CHECK(r.evaluations > 0);
  CHECK(vsdm::lift_note(r).find("region lift: 1 of 1 regions kept") == 0);
}

TEST_CASE("the region lift keeps every tet positive, never lowers the smallest score, moves only what may move",
          "[region_lift]") {
  const vsdm::SphereTarget sphere({0.1, 0.2, -0.3}, 1.5);
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    vsdm::test::Crushed c = vsdm::test::crushed_ball(sphere, 5, seed);
    TetMesh& m = c.mapped.mesh;
    REQUIRE(vsdm::exact_census(m).all_positive());
    const vsdm::test::V9Inputs s = vsdm::test::v9_inputs(c.model.mesh, m);
    // Free vertices may move, but not every third of them, nor the boundary.
    std::vector<std::uint8_t> movable(m.points.size(), 0);
    for (std::size_t v = 0; v < m.points.size(); ++v) movable[v] = c.model.surface_of[v] < 0 && v % 3 != 0;
    const TetMesh before = m;
    const double min_before = vsdm::test::min_tet_score(c.model.mesh, m);
    REQUIRE(min_before < 1);
    std::vector<std::uint8_t> moved;
    const vsdm::RegionLiftReport r =
        vsdm::lift_regions(m, c.topo, s.share0, s.eta0, s.inv_total, movable, s.scores, {}, &moved);
    INFO("seed " << seed << ": " << vsdm::lift_note(r));
    CHECK(vsdm::test::oracle_non_positive(m) == 0);
    const double min_after = vsdm::test::min_tet_score(c.model.mesh, m);
    // Up to the rounding of the mapped total, which the metrics sum again
    // and the lift holds fixed (a free vertex does not change it).
    INFO(std::scientific << "smallest score " << min_before << " -> " << min_after);
    CHECK(min_after >= min_before - 1e-9 * std::fabs(min_before));
    std::size_t changed = 0;
    for (std::size_t v = 0; v < m.points.size(); ++v) {
      const bool same = std::memcmp(&m.points[v], &before.points[v], sizeof(Point3)) == 0;
      if (!movable[v]) CHECK(same);
      CHECK(moved[v] == !same);
      changed += !same;
    }
    CHECK(changed == r.moved);
    CHECK(r.kept <= r.seeds);
    CHECK(r.seeds <= 64);
    if (r.kept > 0) CHECK(r.steps >= r.kept);
  }
}

TEST_CASE("the region lift raises what it can reach: crushed free vertices, their boundary fixed", "[region_lift]") {
  // Only interior vertices are crushed (the boundary is left as the model's):
  // every tet below the floors has a free vertex, and the lift raises the
  // smallest score.
  const vsdm::SphereTarget sphere({0, 0, 0}, 1.0);
  std::size_t raised = 0;
  for (const std::uint64_t seed : {5u, 6u, 7u}) {
    vsdm::test::Crushed c = vsdm::test::crushed_ball(sphere, 5, seed);
    TetMesh& m = c.mapped.mesh;
    for (std::size_t v = 0; v < m.points.size(); ++v)
      if (c.model.surface_of[v] == 0) m.points[v] = c.model.mesh.points[v];
    if (!vsdm::exact_census(m).all_positive()) continue;  // a boundary crush had made room for an interior one
    const vsdm::test::V9Inputs s = vsdm::test::v9_inputs(c.model.mesh, m);
    std::vector<std::uint8_t> movable(m.points.size(), 0);
    for (std::size_t v = 0; v < m.points.size(); ++v) movable[v] = c.model.surface_of[v] < 0;
    const double min_before = vsdm::test::min_tet_score(c.model.mesh, m);
    if (!(min_before < 1)) continue;
    const vsdm::RegionLiftReport r = vsdm::lift_regions(m, c.topo, s.share0, s.eta0, s.inv_total, movable, s.scores, {});
    const double min_after = vsdm::test::min_tet_score(c.model.mesh, m);
    INFO("seed " << seed << ": " << min_before << " -> " << min_after << "; " << vsdm::lift_note(r));
    CHECK(vsdm::test::oracle_non_positive(m) == 0);
    CHECK(r.kept > 0);
    CHECK(min_after > min_before);
    raised += min_after > min_before;
  }
  CHECK(raised > 0);  // the seeds above do crush interior tets
}

TEST_CASE("v9 runs the region lift where its passes leave tets below the floors", "[region_lift]") {
  const vsdm::SphereTarget sphere({0, 0, 0}, 1.0);
  vsdm::test::Crushed c = vsdm::test::crushed_ball(sphere, 5, 7);
  std::vector<vsdm::ConstrainedSurface> surfaces{{&sphere, c.model.boundary}};
  vsdm::QualityOptimizationOptions o = lift_only(c);
  std::vector<vsdm::QualityOptimizationOptions::Progress> lifts;  // the lift's progress reports
  o.progress = [&](const vsdm::QualityOptimizationOptions::Progress& p) {
    if (p.lift) lifts.push_back(p);
  };
  TetMesh with = c.mapped.mesh, without = c.mapped.mesh;
  const vsdm::QualityOptimizationReport r = vsdm::optimize_quality(with, c.model.mesh, c.topo, surfaces, o);
  // One progress report per round, each done, their steps the report's.
  REQUIRE(r.lift.rounds >= 1);
  REQUIRE(lifts.size() == r.lift.rounds);
  std::size_t steps = 0;
  for (const auto& p : lifts) {
    CHECK(p.done);
    steps += p.moves;
  }
  CHECK(steps == r.lift.steps);
  CHECK(lifts.back().below_floor == r.after.tets_below_floor + r.after.triangles_below_floor);
  o.lift_seeds = 0;
  const vsdm::QualityOptimizationReport r0 = vsdm::optimize_quality(without, c.model.mesh, c.topo, surfaces, o);
  REQUIRE(r.before.tets_below_floor > 0);
  CHECK(r.passes == 0);
  CHECK(r.lift.seeds > 0);
  CHECK(r.lift.kept > 0);
  // The worst tets of this ball have all four vertices on the boundary, out
  // of the lift's reach; it raises others above the floors, lowers none.
  INFO(r.before.tets_below_floor << " -> " << r.after.tets_below_floor << " below the floors; " << vsdm::lift_note(r.lift));
  CHECK(r.after.tets_below_floor < r.before.tets_below_floor);
  CHECK(r.after.min_tet_score >= r.before.min_tet_score);
  CHECK(vsdm::test::min_tet_score(c.model.mesh, with) == Approx(r.after.min_tet_score).epsilon(1e-9));
  CHECK(vsdm::test::oracle_non_positive(with) == 0);
  CHECK(vsdm::quality_notes(r)[0].find("region lift: ") != std::string::npos);
  // Without the lift nothing moves, and the note says nothing of it.
  CHECK(lifts.size() == r.lift.rounds);
  CHECK(r0.lift.seeds == 0);
  CHECK(without.points == c.mapped.mesh.points);
  CHECK(vsdm::quality_notes(r0)[0].find("region lift") == std::string::npos);
}

TEST_CASE("v9's lift rounds: again while a round helps, never lower, never past the cap", "[region_lift]") {
  // Few seeds per round, so one round cannot reach every element below the
  // floors: rounds seeded by what is still below must leave no more of them
  // than one round, and fewer on some ball; each round keeps the lift's
  // guarantees, checked here against the GMP census and the scores of
  // tet_quality.h.
  const vsdm::SphereTarget sphere({0, 0, 0}, 1.0);
  std::size_t fewer = 0, balls = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    vsdm::test::Crushed c = vsdm::test::crushed_ball(sphere, 5, seed);
    std::vector<vsdm::ConstrainedSurface> surfaces{{&sphere, c.model.boundary}};
    vsdm::QualityOptimizationOptions o = lift_only(c);
    o.lift_seeds = 2;
    o.lift_rounds = 1;
    TetMesh one = c.mapped.mesh, many = c.mapped.mesh;
    const vsdm::QualityOptimizationReport r1 = vsdm::optimize_quality(one, c.model.mesh, c.topo, surfaces, o);
    o.lift_rounds = 40;
    std::vector<vsdm::QualityOptimizationOptions::Progress> rounds;  // one report per round
    o.progress = [&](const vsdm::QualityOptimizationOptions::Progress& p) {
      if (p.lift) rounds.push_back(p);
    };
    const vsdm::QualityOptimizationReport rn = vsdm::optimize_quality(many, c.model.mesh, c.topo, surfaces, o);
    if (r1.before.tets_below_floor + r1.before.triangles_below_floor == 0) continue;
    ++balls;
    INFO("seed " << seed << ": " << vsdm::lift_note(r1.lift) << " / " << vsdm::lift_note(rn.lift));
    CHECK(r1.lift.rounds == 1);
    CHECK(r1.lift.seeds <= 2);
    CHECK(rn.lift.rounds >= 1);
    CHECK(rn.lift.rounds <= 40);
    CHECK(rounds.size() == rn.lift.rounds);
    CHECK(rn.lift.seeds <= 2 * rn.lift.rounds);
    // The rounds start where one round does: the same first round.
    CHECK(rn.lift.seeds >= r1.lift.seeds);
    const std::size_t below1 = r1.after.tets_below_floor + r1.after.triangles_below_floor;
    const std::size_t belown = rn.after.tets_below_floor + rn.after.triangles_below_floor;
    CHECK(belown <= below1);
    fewer += belown < below1;
    CHECK(rn.after.min_tet_score >= r1.after.min_tet_score);
    CHECK(vsdm::test::oracle_non_positive(many) == 0);
    CHECK(vsdm::test::min_tet_score(c.model.mesh, many) == Approx(rn.after.min_tet_score).epsilon(1e-9));
    // The boundary stays on the sphere; the rest of the moved count is free.
    for (std::size_t v = 0; v < many.points.size(); ++v)
      if (c.model.surface_of[v] >= 0) CHECK(std::abs(sphere.distance(many.points[v])) <= 1e-12);
    std::size_t changed = 0, slid = 0;
    for (std::size_t v = 0; v < many.points.size(); ++v)
      if (std::memcmp(&many.points[v], &c.mapped.mesh.points[v], sizeof(Point3)) != 0)
        ++changed, slid += c.model.surface_of[v] >= 0;
    CHECK(changed == rn.lift.moved);
    CHECK(slid == rn.lift.slid);
    // The stop rule, from the rounds' progress reports: a round runs after
    // one that lowered the count below the floors, or raised the smallest
    // score, by min_gain (the passes' 1 %); the last did neither, kept
    // nothing (no step), left nothing below, or was the last allowed.
    std::vector<std::pair<std::size_t, double>> state{
        {rn.before.tets_below_floor + rn.before.triangles_below_floor,
         std::min(rn.before.min_tet_score, rn.before.min_triangle_score)}};
    for (const auto& p : rounds) state.emplace_back(p.below_floor, p.min_score);
    REQUIRE(state.size() == rn.lift.rounds + 1);
    const double g = o.min_gain;
    for (std::size_t i = 1; i < state.size(); ++i) {
      const auto [b0, s0] = state[i - 1];
      const auto [b1, s1] = state[i];
      const bool gained = static_cast<double>(b1) < static_cast<double>(b0) * (1 - g) ||
                          (s0 > 0 ? s1 >= s0 * (1 + g) : s1 > s0);
      const bool stopped = !gained || rounds[i - 1].moves == 0 || b1 == 0 || i == o.lift_rounds;
      INFO("round " << i << ": " << b0 << " -> " << b1 << " below, smallest " << s0 << " -> " << s1);
      CHECK(stopped == (i + 1 == state.size()));
    }
  }
  CHECK(balls >= 4);
  CHECK(fewer > 0);
}

TEST_CASE("the region lift refuses sizes that do not match the mesh", "[region_lift]") {
  const TetMesh model = octahedron({0, 0, 0});
  TetMesh m = octahedron({0.5, 0, 0});
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const vsdm::test::V9Inputs s = vsdm::test::v9_inputs(model, m);
  std::vector<std::uint8_t> movable(7, 1);
  CHECK_THROWS_AS(vsdm::lift_regions(m, topo, {0.1}, s.eta0, s.inv_total, movable, s.scores, {}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::lift_regions(m, topo, s.share0, s.eta0, s.inv_total, {1, 1}, s.scores, {}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::lift_regions(m, topo, s.share0, s.eta0, s.inv_total, movable, {0.5}, {}), std::invalid_argument);
  CHECK(m.points == octahedron({0.5, 0, 0}).points);
}

TEST_CASE("the region lift slides boundary vertices along their sphere: every tet positive, no triangle folded, "
          "none off the sphere, the smallest scores never lower, and it reaches what free vertices alone cannot",
          "[region_lift]") {
  const vsdm::SphereTarget sphere({0.1, 0.2, -0.3}, 1.5);
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    vsdm::test::Crushed c = vsdm::test::crushed_ball(sphere, 5, seed);
    const TetMesh input = c.mapped.mesh;
    REQUIRE(vsdm::exact_census(input).all_positive());
    REQUIRE(vsdm::test::folded(input.points, c.model.boundary, sphere.centre()) == 0);
    const vsdm::test::V9Inputs s = vsdm::test::v9_inputs(c.model.mesh, input);
    const double tets_before = vsdm::test::min_tet_score(c.model.mesh, input);
    // Free vertices alone.
    TetMesh alone = input;
    vsdm::test::SphereSlides none(sphere, c, alone);
    vsdm::RegionLiftSurfaces ns = none.surfaces();
    const vsdm::RegionLiftReport r0 =
        vsdm::lift_regions(alone, c.topo, s.share0, s.eta0, s.inv_total, vsdm::test::roles(c, false), s.scores, {}, nullptr, &ns);
    // With the boundary sliding.
    TetMesh& m = c.mapped.mesh;
    vsdm::test::SphereSlides slides(sphere, c, m);
    const double triangles_before = slides.min_score();
    vsdm::RegionLiftSurfaces ss = slides.surfaces();
    std::vector<std::uint8_t> moved;
    const std::vector<std::uint8_t> role = vsdm::test::roles(c, true);
    const vsdm::RegionLiftReport r =
        vsdm::lift_regions(m, c.topo, s.share0, s.eta0, s.inv_total, role, s.scores, {}, &moved, &ss);
    INFO("seed " << seed << ": " << vsdm::lift_note(r) << "; alone: " << vsdm::lift_note(r0));
    CHECK(vsdm::test::oracle_non_positive(m) == 0);
    CHECK(vsdm::test::folded(m.points, c.model.boundary, sphere.centre()) == 0);
    std::size_t changed = 0, slid = 0;
    for (std::size_t v = 0; v < m.points.size(); ++v) {
      const bool same = std::memcmp(&m.points[v], &input.points[v], sizeof(Point3)) == 0;
      CHECK(moved[v] == !same);
      changed += !same;
      if (role[v] == 2 && !same) {
        ++slid;
        CHECK(sphere.distance(m.points[v]) <= 1e-12 * sphere.size());
      }
    }
    CHECK(changed == r.moved);
    CHECK(slid == r.slid);
    // The lift's leximin holds the totals fixed; the metrics sum them again.
    const double tets_after = vsdm::test::min_tet_score(c.model.mesh, m);
    vsdm::test::SphereSlides after(sphere, c, m);
    const double triangles_after = after.min_score();
    INFO(std::scientific << "tets " << tets_before << " -> " << tets_after << " (alone "
                         << vsdm::test::min_tet_score(c.model.mesh, alone) << "), triangles " << triangles_before
                         << " -> " << triangles_after);
    CHECK(std::min(tets_after, triangles_after) >=
          std::min(tets_before, triangles_before) * (1 - 1e-6));
    // Every element of these balls ends above the floors; the free vertices
    // alone leave the crushed boundary triangles (and their tets) as they are.
    CHECK(std::min(tets_after, triangles_after) >= 1);
    CHECK(std::min(vsdm::test::min_tet_score(c.model.mesh, alone), vsdm::test::SphereSlides(sphere, c, alone).min_score()) < 0.01);
    CHECK(r0.slid == 0);
  }
}

TEST_CASE("a slide that the rules refuse stays put, bit for bit, and the rest of its region still moves",
          "[region_lift]") {
  const vsdm::SphereTarget sphere({0, 0, 0}, 1.0);
  std::size_t others = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    vsdm::test::Crushed c = vsdm::test::crushed_ball(sphere, 5, seed);
    TetMesh& m = c.mapped.mesh;
    const TetMesh input = m;
    const vsdm::test::V9Inputs s = vsdm::test::v9_inputs(c.model.mesh, m);
    vsdm::test::SphereSlides slides(sphere, c, m);
    // Refused: every other boundary vertex.
    for (std::size_t v = 0; v < m.points.size(); ++v)
      if (c.model.surface_of[v] == 0 && v % 2 == 0) slides.refuse.push_back(static_cast<std::int32_t>(v));
    vsdm::RegionLiftSurfaces ss = slides.surfaces();
    const vsdm::RegionLiftReport r =
        vsdm::lift_regions(m, c.topo, s.share0, s.eta0, s.inv_total, vsdm::test::roles(c, true), s.scores, {}, nullptr, &ss);
    INFO("seed " << seed << ": " << vsdm::lift_note(r));
    for (const std::int32_t v : slides.refuse) CHECK(std::memcmp(&m.points[v], &input.points[v], sizeof(Point3)) == 0);
    CHECK(slides.accepts_asked > 0);
    CHECK(vsdm::test::oracle_non_positive(m) == 0);
    CHECK(vsdm::test::folded(m.points, c.model.boundary, sphere.centre()) == 0);
    others += r.slid;
  }
  CHECK(others > 0);  // the odd ones slid
}

TEST_CASE("the region lift refuses a sliding vertex without surfaces, and roles above 2", "[region_lift]") {
  const TetMesh model = octahedron({0, 0, 0});
  TetMesh m = octahedron({0.5, 0, 0});
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const vsdm::test::V9Inputs s = vsdm::test::v9_inputs(model, m);
  std::vector<std::uint8_t> role(7, 1);
  role[0] = 2;
  CHECK_THROWS_AS(vsdm::lift_regions(m, topo, s.share0, s.eta0, s.inv_total, role, s.scores, {}), std::invalid_argument);
  vsdm::RegionLiftSurfaces partial;
  partial.project = [](std::int32_t, const Point3& p) { return p; };
  CHECK_THROWS_AS(vsdm::lift_regions(m, topo, s.share0, s.eta0, s.inv_total, role, s.scores, {}, nullptr, &partial),
                  std::invalid_argument);
  role[0] = 3;
  CHECK_THROWS_AS(vsdm::lift_regions(m, topo, s.share0, s.eta0, s.inv_total, role, s.scores, {}), std::invalid_argument);
  CHECK(m.points == octahedron({0.5, 0, 0}).points);
}

TEST_CASE("the max-min direction lifts crushed balls that the soft minimum's gradient alone leaves below the floors",
          "[region_lift]") {
  // Where several elements sit near the floors, the soft minimum's
  // weighted sum of their gradients can point where the smallest falls;
  // the point of least norm in the hull of the near-smallest gradients
  // raises them all at first order. Counted over 30 crushed balls.
  const vsdm::SphereTarget sphere({0.1, 0.2, -0.3}, 1.0);
  std::size_t balls = 0, lifted = 0, lifted_by_gradient = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    vsdm::test::Crushed c = vsdm::test::crushed_ball(sphere, 4, seed);
    if (!vsdm::exact_census(c.mapped.mesh).all_positive()) continue;
    ++balls;
    const vsdm::test::V9Inputs s = vsdm::test::v9_inputs(c.model.mesh, c.mapped.mesh);
    for (const bool maxmin : {true, false}) {
      TetMesh m = c.mapped.mesh;
      vsdm::test::SphereSlides slides(sphere, c, m);
      vsdm::RegionLiftSurfaces ss = slides.surfaces();
      vsdm::RegionLiftOptions o;  // the default: the max-min direction first
      if (!maxmin) o.maxmin_direction = false;
      vsdm::lift_regions(m, c.topo, s.share0, s.eta0, s.inv_total, vsdm::test::roles(c, true), s.scores, o, nullptr, &ss);
      CHECK(vsdm::test::oracle_non_positive(m) == 0);
      CHECK(vsdm::test::folded(m.points, c.model.boundary, sphere.centre()) == 0);
      const bool above = std::min(vsdm::test::min_tet_score(c.model.mesh, m),
                                  vsdm::test::SphereSlides(sphere, c, m).min_score()) >= 1;
      (maxmin ? lifted : lifted_by_gradient) += above;
    }
  }
  INFO(balls << " balls: " << lifted << " lifted above the floors, " << lifted_by_gradient << " by the gradient alone");
  CHECK(balls >= 25);
  CHECK(lifted == balls);
  CHECK(lifted_by_gradient < lifted);
}
