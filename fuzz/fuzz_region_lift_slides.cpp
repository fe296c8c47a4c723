// libFuzzer harness for v9's region lift with sliding vertices
// (mapping/volume/region_lift.h, RegionLiftSurfaces) on crushed balls of a
// sphere whose boundary vertices slide along it, checked with GMP rationals
// (tests/support/exact_oracle.h, tests/support/ball_mesh.h), independent of
// CGAL's filtered predicates:
//   - a tet positive before is positive after, and the count of
//     non-positive tets never rises;
//   - a boundary triangle positive about the centre before (not folded) is
//     so after;
//   - every boundary vertex that moved is on the sphere (long double
//     distance within 1e-12 x the radius), and only vertices of role 1
//     (free) or 2 (sliding) move; a vertex the rules refuse keeps its bits;
//   - `moved` and the report's moved and slid counts are exactly the
//     vertices whose bits changed; connectivity never changes;
//   - no tet or triangle at or above the floors falls below them, and on an
//     all-positive input (v9's) the smallest score never falls (v9's scores
//     with the totals held at their values before, as the lift holds them);
//   - at most max_seeds regions; a second run gives the same bits.
//
// The bytes choose the ball (3 to 5 cells a side, the sphere's centre and
// radius), vertices pulled towards a link vertex by up to all the way or
// jittered, boundary ones projected back onto the sphere (the input may be
// tangled and its boundary folded), the roles
// (fixed, free, sliding), the vertices whose slides the rules refuse, and
// the lift's floors, goal, seeds, steps, softness and direction. Missing
// bytes read as 0. VSDM_FUZZ_VERBOSE=1 prints what each input did.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/correction_checks.h"
#include "kernel/mesh/topology.h"
#include "mapping/volume/region_lift.h"
#include "tests/support/ball_mesh.h"
#include "tests/support/crushed_ball.h"

namespace {

using vsdm::Point3;
using vsdm::TetMesh;
using vsdm::fuzz::Bytes;
using vsdm::fuzz::rational_non_positive;
using vsdm::fuzz::rational_positive;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm region lift (slides) check failed: %s\n", what.c_str());
  __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  const int n = 3 + b.u8() % 3;
  const Point3 centre{b.unit(), b.unit(), b.unit()};
  const double radius = std::ldexp(1.0 + b.u8() / 256.0, b.s8() % 8);
  const vsdm::SphereTarget sphere(centre, radius);
  vsdm::test::Crushed c;
  c.model = vsdm::test::sphere_ball(n, sphere);
  c.mapped = c.model;
  c.topo = vsdm::MeshTopology::build(c.model.mesh);
  TetMesh& m = c.mapped.mesh;
  const std::size_t nv = m.points.size();
  // Crushes: a vertex pulled towards a link vertex by up to all the way
  // (crushed, flat, or past it: tangled), a boundary one projected back
  // onto the sphere (its triangles may fold); or jittered.
  const double cell = 2 * radius / n;
  for (int k = 0; k < 8 && !b.done(); ++k) {
    const auto v = static_cast<std::int32_t>(b.u16() % nv);
    const int how = b.u8() % 4;
    Point3& p = m.points[v];
    if (how < 3) {
      const std::vector<std::int32_t> link = vsdm::link_vertices(m, c.topo, v);
      const Point3 y = m.points[link[b.u8() % link.size()]];
      const double f = how == 0 ? 1.0 - std::ldexp(1.0, -(1 + b.u8() % 50)) : b.u8() / 200.0;
      p = {p[0] + f * (y[0] - p[0]), p[1] + f * (y[1] - p[1]), p[2] + f * (y[2] - p[2])};
    } else {
      for (double& x : p) x += 0.3 * cell * b.unit();
    }
    if (c.model.surface_of[v] >= 0) p = sphere.project(p);
  }
  std::vector<std::uint8_t> role = vsdm::test::roles(c, true);
  vsdm::test::SphereSlides slides(sphere, c, m);
  for (std::size_t v = 0; v < nv && !b.done(); ++v) {
    const int r = b.u8() % 16;
    if (r == 0) role[v] = 0;                                                                        // fixed
    if (r == 1 && role[v] == 2) slides.refuse.push_back(static_cast<std::int32_t>(v));  // refused
  }
  vsdm::RegionLiftOptions opt;
  opt.volume_share_floor = std::ldexp(1.0, -(1 + b.u8() % 12));
  opt.shape_floor = std::ldexp(1.0, -(1 + b.u8() % 6));
  opt.goal = 1.0 + b.u8() / 64.0;
  opt.max_seeds = 1 + b.u8() % 12;
  opt.max_steps = 1 + b.u8() % 24;
  opt.softness = 0.5 + b.u8() / 4.0;
  opt.maxmin_direction = b.u8() % 4 != 0;

  const vsdm::test::V9Inputs in = vsdm::test::v9_inputs(c.model.mesh, m, opt.volume_share_floor, opt.shape_floor);
  vsdm::RegionLiftSurfaces surfaces = slides.surfaces();
  // The seeds' scores, and the triangles' before, by the slides' own scores
  // (the mapped total area held at its value now, as the lift holds it).
  std::vector<double> tri_before;
  for (std::size_t f = 0; f < c.model.boundary.size(); ++f) tri_before.push_back(slides.score(static_cast<std::int32_t>(f)));
  const TetMesh input = m;
  const std::size_t bad_before = rational_non_positive(input);
  const std::vector<std::uint8_t> folded_before = vsdm::test::oracle_folded(input.points, c.model.boundary, centre);
  std::vector<std::uint8_t> moved;
  const vsdm::RegionLiftReport r =
      vsdm::lift_regions(m, c.topo, in.share0, in.eta0, in.inv_total, role, in.scores, opt, &moved, &surfaces);
  static const bool verbose = std::getenv("VSDM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "n=%d, %zu non-positive: %s\n", n, bad_before, vsdm::lift_note(r).c_str());

  if (m.tets != input.tets || m.labels != input.labels) fail("connectivity changed");
  if (rational_non_positive(m) > bad_before) fail("the count of non-positive tets rose");
  for (const vsdm::Tet& k : m.tets)
    if (rational_positive(input, k) && !rational_positive(m, k)) fail("a positive tet stopped being positive");
  const std::vector<std::uint8_t> folded_after = vsdm::test::oracle_folded(m.points, c.model.boundary, centre);
  for (std::size_t f = 0; f < folded_after.size(); ++f)
    if (!folded_before[f] && folded_after[f]) fail("boundary triangle " + std::to_string(f) + " folded");
  if (moved.size() != nv) fail("moved has not one entry per vertex");
  std::size_t changed = 0, slid = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const bool same = std::memcmp(&m.points[v], &input.points[v], sizeof(Point3)) == 0;
    if (!same && role[v] == 0) fail("vertex " + std::to_string(v) + " moved though it is fixed");
    if (!same && std::find(slides.refuse.begin(), slides.refuse.end(), static_cast<std::int32_t>(v)) != slides.refuse.end())
      fail("vertex " + std::to_string(v) + " moved though the rules refuse it");
    if (!same && role[v] == 2 && !(vsdm::test::sphere_distance(sphere, m.points[v]) <= 1e-12L * radius))
      fail("sliding vertex " + std::to_string(v) + " left the sphere");
    if (moved[v] != !same) fail("moved[" + std::to_string(v) + "] is not whether its bits changed");
    changed += !same;
    slid += !same && role[v] == 2;
  }
  if (changed != r.moved || slid != r.slid) fail("the report's moved or slid count differs from the bits");
  if (r.kept == 0 && changed > 0) fail("a vertex moved though no region was kept");
  if (r.seeds > opt.max_seeds || r.kept > r.seeds) fail("more regions than max_seeds, or kept than tried");
  // No element at or above the floors before is below them after, and the
  // smallest score never falls (the lift's leximin over both, capped at the
  // goal), by the lift's scores: slides change the mapped total volume and
  // area, which the lift holds at their values before (as v9's passes do).
  const auto tet_score = [&](const TetMesh& x, std::size_t t) {
    const vsdm::Tet& k = x.tets[t];
    const Point3 &p0 = x.points[k[0]], &p1 = x.points[k[1]], &p2 = x.points[k[2]], &p3 = x.points[k[3]];
    return vsdm::v9_tet_score(vsdm::signed_volume_approx(p0, p1, p2, p3), in.inv_total, in.share0[t],
                              vsdm::mean_ratio_magnitude(p0, p1, p2, p3), in.eta0[t], opt.volume_share_floor,
                              opt.shape_floor);
  };
  double lo = opt.goal, hi = opt.goal;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const double before = in.scores[t], after = tet_score(m, t);
    if (before >= 1 && !(after >= 1)) fail("tet " + std::to_string(t) + " fell below the floors");
    lo = std::min(lo, before), hi = std::min(hi, after);
  }
  for (std::size_t f = 0; f < tri_before.size(); ++f) {
    const double after = slides.score(static_cast<std::int32_t>(f));
    if (tri_before[f] >= 1 && !(after >= 1)) fail("triangle " + std::to_string(f) + " fell below the floors");
    lo = std::min(lo, tri_before[f]), hi = std::min(hi, after);
  }
  if (bad_before == 0 && hi < lo - 1e-8 * std::fabs(lo)) fail("the smallest score fell");
  TetMesh again = input;
  vsdm::test::SphereSlides slides2(sphere, c, again);
  slides2.refuse = slides.refuse;
  vsdm::RegionLiftSurfaces surfaces2 = slides2.surfaces();
  vsdm::lift_regions(again, c.topo, in.share0, in.eta0, in.inv_total, role, in.scores, opt, nullptr, &surfaces2);
  if (std::memcmp(again.points.data(), m.points.data(), nv * sizeof(Point3)) != 0)
    fail("a second run on the same input differs");
  return 0;
}
