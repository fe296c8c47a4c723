// mapping/volume/quality_optimization.h: v9 raises crushed tets and
// triangles above the floors while keeping what the certificate needs,
// checked by independent oracles: GMP rational orientation of every tet and
// of every boundary triangle about the centre, long-double distances to the
// sphere, the figures of mapping/metrics/tet_quality.h, bit-identity of
// fixed vertices.
#include "mapping/volume/quality_optimization.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <catch2/catch.hpp>

#include "kernel/exact/census.h"
#include "kernel/mesh/topology.h"
#include "mapping/metrics/tet_quality.h"
#include "mapping/metrics/volume_distortion.h"
#include "mapping/rng.h"
#include "tests/support/ball_mesh.h"
#include "tests/support/crushed_ball.h"
#include "tests/support/distortion_oracle.h"
#include "tests/support/exact_oracle.h"

using vsdm::Point3;
using vsdm::TetMesh;
using vsdm::test::BallMesh;

using vsdm::test::ball_positive;
using vsdm::test::crushed_ball;
using vsdm::test::Crushed;
using vsdm::test::folded;
using vsdm::test::min_area_share;
using vsdm::test::min_tet_score;

TEST_CASE("v9 raises crushed tets and triangles above the floors and keeps the certificate's conditions",
          "[quality_optimization]") {
  const vsdm::SphereTarget s({0.3, -0.2, 0.1}, 2.0);
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    Crushed c = crushed_ball(s, 6, seed);
    TetMesh& m = c.mapped.mesh;
    REQUIRE(vsdm::exact_census(m).all_positive());
    const double before = min_tet_score(c.model.mesh, m);
    REQUIRE(before < 1e-3);  // some tet really is crushed
    std::vector<vsdm::ConstrainedSurface> surfaces{{&s, c.model.boundary}};
    vsdm::QualityOptimizationOptions o;
    o.surface_of = c.model.surface_of;
    const vsdm::QualityOptimizationReport r = vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, o);
    INFO("seed " << seed << ": " << r.before.tets_below_floor << " -> " << r.after.tets_below_floor);
    // Certificate conditions, by independent oracles.
    for (const vsdm::Tet& k : m.tets)
      CHECK(vsdm::test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) ==
            vsdm::Sign::Positive);
    CHECK(folded(m.points, c.model.boundary, s.centre()) == 0);
    for (std::size_t v = 0; v < m.points.size(); ++v)
      if (c.model.surface_of[v] == 0) CHECK(vsdm::test::sphere_distance(s, m.points[v]) <= 1e-12L * 2);
    // The floors are met, by the metrics' own figures.
    const double after = min_tet_score(c.model.mesh, m);
    CHECK(after >= 1.0);
    CHECK(after > before);
    CHECK(min_area_share(c.model.mesh, m, c.model.boundary) >= 0.01);
    CHECK(r.after.tets_below_floor == 0);
    CHECK(r.after.triangles_below_floor == 0);
    CHECK(r.before.tets_below_floor > 0);
    CHECK(r.raised_tets.size() == r.before.tets_below_floor);
    CHECK(r.surface_moves > 0);
    CHECK(r.free_moves > 0);
    CHECK(r.after.min_tet_score == Approx(after).epsilon(1e-9));
  }
}

TEST_CASE("v9: fixed vertices stay bit-identical, the budget is kept, and the smallest score never falls",
          "[quality_optimization]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  Crushed c = crushed_ball(s, 5, 7);
  std::vector<vsdm::ConstrainedSurface> surfaces{{&s, c.model.boundary}};
  vsdm::QualityOptimizationOptions o;
  o.surface_of = c.model.surface_of;
  // Every boundary vertex fixed: only free vertices may move.
  o.fixed.assign(c.mapped.mesh.points.size(), 0);
  for (std::size_t v = 0; v < o.fixed.size(); ++v) o.fixed[v] = c.model.surface_of[v] == 0;
  TetMesh m = c.mapped.mesh;
  const double before = min_tet_score(c.model.mesh, m);
  vsdm::QualityOptimizationReport r = vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, o);
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (o.fixed[v]) CHECK(std::memcmp(&m.points[v], &c.mapped.mesh.points[v], sizeof(Point3)) == 0);
  CHECK(r.surface_moves == 0);
  CHECK(min_tet_score(c.model.mesh, m) >= before);
  // A budget of three visits: stops early, says so, leaves a valid state.
  o.fixed.clear();
  o.max_visits = 3;
  o.polish_sweeps = 0;
  m = c.mapped.mesh;
  r = vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, o);
  CHECK(r.visits == 3);
  CHECK(r.budget_exhausted);
  CHECK(vsdm::exact_census(m).all_positive());
  CHECK(min_tet_score(c.model.mesh, m) >= before);
}

TEST_CASE("v9 gives the same bits at 1, 2 and 4 threads, and at each keeps every tet positive",
          "[quality_optimization]") {
  // The colours of a pass and of a polish sweep move concurrently; a visit
  // that read a neighbour moved at the same time would show here as
  // different bits (or, with a torn position, a tet the oracle refuses).
  const vsdm::SphereTarget s({0.1, 0.2, -0.1}, 1.5);
  Crushed c = crushed_ball(s, 6, 5);
  std::vector<vsdm::ConstrainedSurface> surfaces{{&s, c.model.boundary}};
  vsdm::QualityOptimizationOptions o;
  o.surface_of = c.model.surface_of;
  std::vector<TetMesh> out;
  std::vector<vsdm::QualityOptimizationReport> reps;
  for (const unsigned threads : {1u, 2u, 4u}) {
    o.threads = threads;
    TetMesh m = c.mapped.mesh;
    reps.push_back(vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, o));
    for (const vsdm::Tet& k : m.tets)
      CHECK(vsdm::test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) ==
            vsdm::Sign::Positive);
    CHECK(folded(m.points, c.model.boundary, s.centre()) == 0);
    out.push_back(std::move(m));
  }
  // Both kinds of sweep ran and moved vertices, free and constrained.
  CHECK(reps[0].free_moves > 0);
  CHECK(reps[0].surface_moves > 0);
  CHECK(reps[0].polish_moves > 0);
  for (std::size_t i = 1; i < out.size(); ++i) {
    INFO("threads " << (1u << i));
    REQUIRE(out[i].points.size() == out[0].points.size());
    CHECK(std::memcmp(out[i].points.data(), out[0].points.data(), out[0].points.size() * sizeof(Point3)) == 0);
    CHECK(reps[i].visits == reps[0].visits);
    CHECK(reps[i].free_moves == reps[0].free_moves);
    CHECK(reps[i].polish_moves == reps[0].polish_moves);
    CHECK(reps[i].after.min_tet_score == reps[0].after.min_tet_score);
  }
}

TEST_CASE("v9 stops early only above the floors, when a pass gains less than min_gain", "[quality_optimization]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  Crushed c = crushed_ball(s, 6, 2);
  std::vector<vsdm::ConstrainedSurface> surfaces{{&s, c.model.boundary}};
  vsdm::QualityOptimizationOptions o;
  o.surface_of = c.model.surface_of;
  o.polish_sweeps = 0;
  o.goal = 50;     // far above the floors: the passes go on above them
  o.min_gain = 0;  // passes until one moves nothing or max_passes
  // Elements below the floors and the smallest score after each pass of
  // the full run.
  std::vector<std::size_t> below;
  std::vector<double> smallest;
  o.progress = [&](const vsdm::QualityOptimizationOptions::Progress& p) {
    if (p.done && !p.polish && !p.lift) below.push_back(p.below_floor), smallest.push_back(p.min_score);
  };
  TetMesh full = c.mapped.mesh;
  const vsdm::QualityOptimizationReport rf = vsdm::optimize_quality(full, c.model.mesh, c.topo, surfaces, o);
  REQUIRE(below.size() == rf.passes);
  // Any gain is too small: the run stops after the first pass that ends
  // above the floors and started from a positive smallest score (a crushed
  // tet's binary64 score can be zero or below), with the same passes as the
  // full run up to there, and ends above the floors by the metrics' figures.
  std::size_t expected = 0;
  for (std::size_t p = 0; p < below.size() && expected == 0; ++p) {
    const double start = p == 0 ? std::min(rf.before.min_tet_score, rf.before.min_triangle_score) : smallest[p - 1];
    if (below[p] == 0 && start > 0) expected = p + 1;
  }
  REQUIRE(expected > 0);
  REQUIRE(expected < rf.passes);
  o.min_gain = 1e300;
  o.progress = nullptr;
  TetMesh early = c.mapped.mesh;
  const vsdm::QualityOptimizationReport re = vsdm::optimize_quality(early, c.model.mesh, c.topo, surfaces, o);
  CHECK(re.converged);
  CHECK(!re.budget_exhausted);
  CHECK(re.passes == expected);
  CHECK(min_tet_score(c.model.mesh, early) >= 1.0);
  CHECK(min_area_share(c.model.mesh, early, c.model.boundary) >= 0.01);
}

TEST_CASE("v9 refuses bad input", "[quality_optimization]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  Crushed c = crushed_ball(s, 3, 1);
  std::vector<vsdm::ConstrainedSurface> surfaces{{&s, c.model.boundary}};
  vsdm::QualityOptimizationOptions o;
  o.surface_of = c.model.surface_of;
  TetMesh m = c.mapped.mesh;
  vsdm::QualityOptimizationOptions short_of = o;
  short_of.surface_of.pop_back();
  CHECK_THROWS_AS(vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, short_of), std::invalid_argument);
  vsdm::QualityOptimizationOptions free_on_surface = o;
  free_on_surface.surface_of.assign(m.points.size(), -1);
  CHECK_THROWS_AS(vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, free_on_surface), std::invalid_argument);
  vsdm::QualityOptimizationOptions negative_gain = o;
  negative_gain.min_gain = -0.5;
  CHECK_THROWS_AS(vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, negative_gain), std::invalid_argument);
  std::swap(m.tets[0][0], m.tets[0][1]);
  CHECK_THROWS_AS(vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, o), std::invalid_argument);
  m = c.mapped.mesh;
  std::int32_t inner = -1;
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (c.model.surface_of[v] < 0) inner = static_cast<std::int32_t>(v);
  REQUIRE(inner >= 0);
  m.points[inner] = {5, 5, 5};  // inverts its ball
  CHECK_THROWS_AS(vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, o), std::invalid_argument);
}

TEST_CASE("v9's pass budget grows only while the elements below the floors get fewer", "[quality_optimization]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  Crushed c = crushed_ball(s, 6, 2);
  std::vector<vsdm::ConstrainedSurface> surfaces{{&s, c.model.boundary}};
  vsdm::QualityOptimizationOptions o;
  o.surface_of = c.model.surface_of;
  o.polish_sweeps = 0;
  o.max_passes = 1;
  o.pass_stretch = 1;
  o.max_passes_cap = 8;
  // Floors this high, with the goal at them, keep elements below them for
  // several passes (120 -> 83 -> 8 -> 0 on this ball).
  o.volume_share_floor = 0.8;
  o.shape_floor = 0.8;
  o.goal = 1.0;
  std::vector<std::size_t> below;  // elements below the floors after each pass
  o.progress = [&](const vsdm::QualityOptimizationOptions::Progress& p) {
    if (p.done && !p.polish && !p.lift) below.push_back(p.below_floor);
  };
  TetMesh m = c.mapped.mesh;
  const vsdm::QualityOptimizationReport r = vsdm::optimize_quality(m, c.model.mesh, c.topo, surfaces, o);
  REQUIRE(below.size() == r.passes);
  CHECK(vsdm::exact_census(m).all_positive());
  // The rule replayed on the counts: at the end of the budget (unless the
  // run converged in that pass), another pass while some are left, fewer
  // than when the budget began, under the cap; otherwise the budget is spent.
  std::size_t limit = 1, mark = r.before.tets_below_floor + r.before.triangles_below_floor, extensions = 0;
  bool spent = false;
  for (std::size_t p = 1; p <= below.size() && !spent; ++p) {
    if (p < limit || (r.converged && p == below.size())) continue;
    const std::size_t now = below[p - 1];
    if (now == 0 || now >= mark || limit >= o.max_passes_cap) {
      spent = true;
      CHECK(p == r.passes);
    } else {
      mark = now;
      ++limit;
      ++extensions;
    }
  }
  INFO("below the floors before: " << r.before.tets_below_floor + r.before.triangles_below_floor
                                   << ", after each pass: " << [&] {
                                        std::string t;
                                        for (const std::size_t b : below) t += std::to_string(b) + " ";
                                        return t;
                                      }());
  CHECK(extensions >= 2);  // the case exercises the growth
  CHECK(r.pass_extensions == extensions);
  CHECK(r.budget_exhausted == spent);
  CHECK(r.passes <= o.max_passes_cap);
  o.progress = nullptr;
  // The cap: two passes in all, the second granted, then the budget is spent.
  o.max_passes_cap = 2;
  TetMesh capped = c.mapped.mesh;
  const vsdm::QualityOptimizationReport rc = vsdm::optimize_quality(capped, c.model.mesh, c.topo, surfaces, o);
  CHECK(rc.passes == 2);
  CHECK(rc.pass_extensions == 1);
  CHECK(rc.budget_exhausted);
  CHECK(vsdm::exact_census(capped).all_positive());
  // Half of the visits are the polish's: with more than half spent in the
  // first pass, no pass is granted.
  o.max_passes_cap = 8;
  std::size_t first_pass_visits = 0;
  o.progress = [&](const vsdm::QualityOptimizationOptions::Progress& p) {
    if (p.done && !p.polish && p.pass == 1) first_pass_visits = p.visits;
  };
  TetMesh probe = c.mapped.mesh;
  vsdm::optimize_quality(probe, c.model.mesh, c.topo, surfaces, o);
  REQUIRE(first_pass_visits > 0);
  o.progress = nullptr;
  o.max_visits = 2 * first_pass_visits - 1;
  TetMesh halved = c.mapped.mesh;
  const vsdm::QualityOptimizationReport rh = vsdm::optimize_quality(halved, c.model.mesh, c.topo, surfaces, o);
  CHECK(rh.passes == 1);
  CHECK(rh.pass_extensions == 0);
  CHECK(rh.budget_exhausted);
  o.max_visits = vsdm::QualityOptimizationOptions{}.max_visits;
  // Without stretches: one pass, and the budget said so.
  o.pass_stretch = 0;
  TetMesh one = c.mapped.mesh;
  const vsdm::QualityOptimizationReport r1 = vsdm::optimize_quality(one, c.model.mesh, c.topo, surfaces, o);
  CHECK(r1.passes == 1);
  CHECK(r1.pass_extensions == 0);
  CHECK(r1.budget_exhausted);
}

TEST_CASE("v9's polish guards a figure below its target: no sweep raises its smooth count", "[quality_optimization]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  for (const std::uint64_t seed : {4u, 5u, 6u}) {
    Crushed c = crushed_ball(s, 6, seed);
    // The model: the ball warped radially and stretched, so that keeping
    // volumes costs angles and the polish has something to trade.
    TetMesh model = c.model.mesh;
    const double k = 0.3 * static_cast<double>(seed);
    for (Point3& p : model.points) {
      const double l = std::pow(p[0] * p[0] + p[1] * p[1] + p[2] * p[2], 0.5 * k);
      p = {1.2 * p[0] * l, p[1] * l, 0.9 * p[2] * l};
    }
    REQUIRE(vsdm::exact_census(model).all_positive());
    std::vector<std::int32_t> all(model.tets.size());
    for (std::size_t t = 0; t < all.size(); ++t) all[t] = static_cast<std::int32_t>(t);
    std::vector<vsdm::ConstrainedSurface> surfaces{{&s, c.model.boundary}};
    vsdm::QualityOptimizationOptions o;
    o.surface_of = c.model.surface_of;
    o.min_r_angle = 100.5;  // never met: the angle stays guarded
    o.min_r_vol = 1e-9;
    for (const bool guard : {true, false}) {
      o.guard_figures = guard;
      TetMesh m = c.mapped.mesh;
      std::vector<double> counts;  // after the last pass, then after each sweep, by an independent count
      o.progress = [&](const vsdm::QualityOptimizationOptions::Progress& p) {
        if (p.done) {
          if (!p.polish && !counts.empty()) counts.pop_back();
          counts.push_back(vsdm::test::smooth_counts(model, m, all).angle);
        }
      };
      const vsdm::QualityOptimizationReport r = vsdm::optimize_quality(m, model, c.topo, surfaces, o);
      // With the guard the unguarded polish ran first, ended below the
      // target, was undone and ran again guarded from the same start: the
      // count before it, then those of the sweeps of the run kept.
      REQUIRE(counts.size() >= r.polish_sweeps + 1);
      std::vector<double> kept{counts.front()};
      kept.insert(kept.end(), counts.end() - static_cast<std::ptrdiff_t>(r.polish_sweeps), counts.end());
            double worst_rise = -INFINITY;
      for (std::size_t i = 1; i < kept.size(); ++i) worst_rise = std::max(worst_rise, kept[i] - kept[i - 1]);
      INFO("seed " << seed << (guard ? ", guarded" : ", not guarded") << ": " << r.polish_sweeps << " sweeps, "
                   << r.polish_moves << " moves, smooth count " << kept.front() << " -> " << kept.back()
                   << ", its largest rise in a sweep " << worst_rise);
      CHECK(r.polish_redone == guard);
      CHECK(counts.size() == (guard ? 2 * r.polish_sweeps + 1 : r.polish_sweeps + 1));
      CHECK(r.polish_moves > 0);
      // The report's figures are the metric's own.
      const vsdm::VolumeDistortion d = vsdm::volume_distortion(model, m, 1);
      CHECK(r.r_angle == Approx(d.r_angle).epsilon(1e-12));
      CHECK(r.below_figure_targets);
      if (guard) {
        CHECK(r.guarded_sweeps == r.polish_sweeps);
        CHECK(worst_rise <= 1e-9 * counts.front());
      } else {
        // Unguarded, the same polish trades angles for volumes: the guard
        // is what holds the count.
        CHECK(r.guarded_sweeps == 0);
        CHECK(worst_rise > 0.1);
      }
    }
  }
}
