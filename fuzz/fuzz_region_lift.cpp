// libFuzzer harness for v9's region lift (mapping/volume/region_lift.h) on
// crushed and tangled Kuhn cubes, checked with GMP rationals
// (tests/support/exact_oracle.h), independent of CGAL's filtered predicates:
//   - a tet positive before is positive after, and the count of
//     non-positive tets never rises;
//   - vertices that may not move keep their bits; `moved` and the report's
//     count are exactly the vertices whose bits changed; a run that kept no
//     region changes no bit; connectivity never changes;
//   - no tet at or above the floors falls below them;
//   - on an all-positive input (v9's), the smallest score, from
//     mapping/metrics (volume share ratios, mean ratios with the exact
//     sign), never falls;
//   - at most max_seeds regions; a second run gives the same bits.
//
// The bytes choose a cube of 3 to 5 cells a side (the model), the mapped
// copy's interior vertices pulled towards a link vertex by up to all the
// way (crushed, flat, or past it: tangled) or jittered, vertices made
// immovable, and the lift's floors, goal, seeds, steps and softness.
// Missing bytes read as 0. VSDM_FUZZ_VERBOSE=1 prints what each input did.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/correction_checks.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/volume/region_lift.h"
#include "tests/support/crushed_ball.h"

namespace {

using vsdm::Point3;
using vsdm::TetMesh;
using vsdm::fuzz::Bytes;
using vsdm::fuzz::rational_non_positive;
using vsdm::fuzz::rational_positive;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm region lift check failed: %s\n", what.c_str());
  __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  vsdm::CubeMeshOptions co;
  co.n = 3 + b.u8() % 3;
  const TetMesh model = vsdm::make_cube_mesh(co);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(model);
  TetMesh m = model;
  const std::size_t nv = m.points.size();
  std::vector<std::uint8_t> interior(nv, 1), movable(nv, 0);
  for (const vsdm::Triangle& t : topo.boundary_triangles())
    for (const std::int32_t v : t) interior[v] = 0;
  for (std::size_t v = 0; v < nv; ++v) movable[v] = interior[v];
  const double cell = co.size / co.n;
  for (int k = 0; k < 10 && !b.done(); ++k) {
    const auto v = static_cast<std::int32_t>(b.u16() % nv);
    const int how = b.u8() % 4;
    if (interior[v] && how < 3) {
      const std::vector<std::int32_t> link = vsdm::link_vertices(m, topo, v);
      const Point3 y = m.points[link[b.u8() % link.size()]];
      const double f = how == 0 ? 1.0 - std::ldexp(1.0, -(1 + b.u8() % 50)) : b.u8() / 200.0;  // up to past it
      Point3& p = m.points[v];
      p = {p[0] + f * (y[0] - p[0]), p[1] + f * (y[1] - p[1]), p[2] + f * (y[2] - p[2])};
    } else if (interior[v]) {
      for (double& x : m.points[v]) x += 0.3 * cell * b.unit();
    }
    if (b.u8() % 5 == 0) movable[v] = 0;
  }
  vsdm::RegionLiftOptions opt;
  opt.volume_share_floor = std::ldexp(1.0, -(1 + b.u8() % 12));
  opt.shape_floor = std::ldexp(1.0, -(1 + b.u8() % 6));
  opt.goal = 1.0 + b.u8() / 64.0;
  opt.max_seeds = 1 + b.u8() % 12;
  opt.max_steps = 1 + b.u8() % 24;
  opt.softness = 0.5 + b.u8() / 4.0;

  const vsdm::test::V9Inputs in = vsdm::test::v9_inputs(model, m, opt.volume_share_floor, opt.shape_floor);
  const TetMesh input = m;
  const std::size_t bad_before = rational_non_positive(input);
  std::vector<std::uint8_t> moved;
  const vsdm::RegionLiftReport r =
      vsdm::lift_regions(m, topo, in.share0, in.eta0, in.inv_total, movable, in.scores, opt, &moved);
  static const bool verbose = std::getenv("VSDM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "n=%d, %zu non-positive: %s\n", co.n, bad_before, vsdm::lift_note(r).c_str());

  if (m.tets != input.tets || m.labels != input.labels) fail("connectivity changed");
  if (rational_non_positive(m) > bad_before) fail("the count of non-positive tets rose");
  for (const vsdm::Tet& k : m.tets)
    if (rational_positive(input, k) && !rational_positive(m, k)) fail("a positive tet stopped being positive");
  if (moved.size() != nv) fail("moved has not one entry per vertex");
  std::size_t changed = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const bool same = std::memcmp(&m.points[v], &input.points[v], sizeof(Point3)) == 0;
    if (!same && !movable[v]) fail("vertex " + std::to_string(v) + " moved though it may not");
    if (moved[v] != !same) fail("moved[" + std::to_string(v) + "] is not whether its bits changed");
    changed += !same;
  }
  if (changed != r.moved) fail("the report's moved count differs from the vertices whose bits changed");
  if (r.kept == 0 && changed > 0) fail("a vertex moved though no region was kept");
  if (r.seeds > opt.max_seeds || r.kept > r.seeds) fail("more regions than max_seeds, or kept than tried");
  // No tet at or above the floors before is below them after (the lift's
  // scores, the mapped total summed again: up to its rounding).
  const vsdm::test::V9Inputs out = vsdm::test::v9_inputs(model, m, opt.volume_share_floor, opt.shape_floor);
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (in.scores[t] >= 1 && !(out.scores[t] >= 1 - 1e-9)) fail("tet " + std::to_string(t) + " fell below the floors");
  if (bad_before == 0) {
    const double before = vsdm::test::min_tet_score(model, input, opt.volume_share_floor, opt.shape_floor);
    const double after = vsdm::test::min_tet_score(model, m, opt.volume_share_floor, opt.shape_floor);
    // The lift ranks by its own binary64 scores with a relative 1e-9 tie.
    if (after < before - 1e-8 * std::fabs(before)) fail("the smallest score fell");
  }
  TetMesh again = input;
  vsdm::lift_regions(again, topo, in.share0, in.eta0, in.inv_total, movable, in.scores, opt);
  if (std::memcmp(again.points.data(), m.points.data(), nv * sizeof(Point3)) != 0)
    fail("a second run on the same input differs");
  return 0;
}
