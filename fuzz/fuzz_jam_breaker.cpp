// libFuzzer harness for the jam breaker (mapping/volume/jam_breaker.h) on
// hard tangles, checked with GMP rationals (tests/support/exact_oracle.h),
// independent of CGAL's filtered predicates:
//   - the report's counts before and after equal rational censuses of the
//     input and the output, and the count never rises (not in the output,
//     not in any progress report);
//   - a tet left non-positive with no movable vertex is counted as
//     unreachable, by the rational census too;
//   - fixed vertices keep their bits; sliding vertices stay on their sphere
//     (long double distance); no boundary triangle that was positive about
//     the centre (rational) stops being so; connectivity never changes;
//   - a run that kept no region changes no bit;
//   - the work stays within the budget's cap plus one region's work and
//     one step's line search;
//   - work, not time, decides: a second run gives the same work and bits.
//
// The bytes choose a Kuhn cube of 3 to 5 cells a side, either plain (free
// interior, fixed boundary) or mapped radially onto the unit ball with its
// boundary sliding on the unit sphere (the slide rules of method 2 written
// with the rational oracle: on the sphere, no positive triangle folds); a
// deep jitter of the interior, big moves of single vertices (sliding ones
// re-projected), vertices made fixed, and the breaker's bounds (rings,
// region size, passes, iterations, budget).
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
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/volume/jam_breaker.h"

namespace {

using vsdm::JamRole;
using vsdm::Point3;
using vsdm::Sign;
using vsdm::TetMesh;
using vsdm::fuzz::Bytes;
using vsdm::fuzz::rational_non_positive;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm jam breaker check failed: %s\n", what.c_str());
  __builtin_trap();
}

using vsdm::fuzz::on_unit_sphere;

long double sphere_distance(const Point3& p) {
  long double q = 0;
  for (double c : p) q += static_cast<long double>(c) * c;
  return std::fabs(std::sqrt(q) - 1.0L);
}

bool positive_about_centre(const std::vector<Point3>& x, const vsdm::Triangle& t) {
  return vsdm::test::rational_orientation({0, 0, 0}, x[t[0]], x[t[1]], x[t[2]]) == Sign::Positive;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  vsdm::fuzz::TangledCube c = vsdm::fuzz::tangled_cube(b);
  TetMesh& m = c.mesh;
  const vsdm::MeshTopology& topo = c.topo;
  const bool ball = c.ball;
  const double cell = c.cell;
  const std::vector<vsdm::Triangle> boundary = topo.boundary_triangles();
  std::vector<JamRole> role(m.points.size(), JamRole::Free);
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (c.on_boundary[v]) role[v] = ball ? JamRole::Slide : JamRole::Fixed;
  for (int k = 0; k < 8 && !b.done(); ++k) {
    const std::size_t v = b.u16() % m.points.size();
    const double s = 3 * cell * (b.u8() % 4) / 3.0;
    Point3& p = m.points[v];
    const Point3 q{p[0] + b.unit() * s, p[1] + b.unit() * s, p[2] + b.unit() * s};
    if (role[v] == JamRole::Free) p = q;
    else if (role[v] == JamRole::Slide && (q[0] != 0 || q[1] != 0 || q[2] != 0)) p = on_unit_sphere(q);
    if (b.u8() % 4 == 0) role[v] = JamRole::Fixed;
  }
  vsdm::JamBreakerOptions opt;
  opt.max_left = b.u8() % 8 == 0 ? 1 + b.u8() % 4 : 100000;
  opt.max_rings = 1 + b.u8() % 4;
  opt.max_region_vertices = 4 + b.u8() % 64;
  opt.passes = 1 + b.u8() % 3;
  opt.outer_iterations = 1 + b.u8() % 12;
  opt.inner_iterations = 1 + b.u8() % 40;
  opt.region_work = 20'000 + (static_cast<std::size_t>(b.u8()) << 12);
  opt.budget.work = 20'000 + (static_cast<std::size_t>(b.u8()) << 13);
  opt.budget.max_work = opt.budget.work * (1 + b.u8() % 4);
  opt.budget.stretch = opt.budget.work;
  opt.budget.heartbeat = 5'000 + (static_cast<std::size_t>(b.u8()) << 8);
  opt.budget.seconds = 0;  // work only

  // Method 2's slide rules, written with the rational oracle.
  std::vector<std::vector<std::size_t>> around(m.points.size());
  for (std::size_t f = 0; f < boundary.size(); ++f)
    for (const std::int32_t v : boundary[f]) around[v].push_back(f);
  TetMesh* current = &m;
  vsdm::JamSlideRules rules;
  rules.project = [](std::int32_t, const Point3& p) { return on_unit_sphere(p); };
  rules.normal = [](std::int32_t, const Point3& p) { return on_unit_sphere(p); };
  rules.faces = [&](std::int32_t v, std::vector<vsdm::JamFace>& out) {
    for (const std::size_t f : around[v])
      if (positive_about_centre(current->points, boundary[f])) out.push_back({{0, 0, 0}, boundary[f]});
  };
  rules.accept = [&](const std::vector<std::int32_t>& moved, const std::vector<Point3>& old) {
    std::vector<Point3>& x = current->points;
    std::vector<std::int32_t> refused;
    std::vector<Point3> now(moved.size());
    for (std::size_t i = 0; i < moved.size(); ++i) now[i] = x[moved[i]];
    for (std::size_t i = 0; i < moved.size(); ++i) {
      if (!(sphere_distance(now[i]) <= 1e-12L)) refused.push_back(moved[i]);
      for (const std::size_t f : around[moved[i]]) {
        const bool after = positive_about_centre(x, boundary[f]);
        for (std::size_t k = 0; k < moved.size(); ++k) x[moved[k]] = old[k];
        const bool before = positive_about_centre(x, boundary[f]);
        for (std::size_t k = 0; k < moved.size(); ++k) x[moved[k]] = now[k];
        if (before && !after) refused.push_back(moved[i]);
      }
    }
    return refused;
  };

  const TetMesh input = m;
  const std::size_t bad_before = rational_non_positive(input);
  std::vector<std::uint8_t> positive_before(boundary.size());
  for (std::size_t f = 0; f < boundary.size(); ++f) positive_before[f] = positive_about_centre(input.points, boundary[f]);
  std::size_t last = bad_before;
  const auto progress = [&](const vsdm::JamBreakerProgress& p) {
    if (p.non_positive > last) fail("a progress report has more non-positive tets than the one before");
    last = p.non_positive;
  };
  const vsdm::JamBreakerReport r = vsdm::break_jams(m, topo, role, rules, opt, progress);

  static const bool verbose = std::getenv("VSDM_FUZZ_VERBOSE") != nullptr;
  if (verbose)
    std::fprintf(stderr, "%s n=%d: %s\n", ball ? "ball" : "cube", c.n, vsdm::jam_note(r).c_str());
  if (r.before != bad_before) fail("the count before differs from the rational one");
  const std::size_t bad_after = rational_non_positive(m);
  if (r.after != bad_after) fail("the count after differs from the rational one");
  if (bad_after > bad_before) fail("the count of non-positive tets rose");
  if (r.ran != (bad_before > 0 && bad_before <= opt.max_left)) fail("ran when it should not, or did not when it should");
  std::size_t unreachable = 0;
  for (const vsdm::Tet& k : m.tets) {
    if (vsdm::test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) == Sign::Positive)
      continue;
    bool movable = false;
    for (const std::int32_t v : k) movable |= role[v] != JamRole::Fixed;
    unreachable += !movable;
  }
  if (r.unreachable != unreachable) fail("the unreachable count differs from the rational one");
  if (m.tets != input.tets || m.labels != input.labels) fail("connectivity changed");
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    if (std::memcmp(&m.points[v], &input.points[v], sizeof(Point3)) == 0) continue;
    if (role[v] == JamRole::Fixed) fail("a fixed vertex moved");
    if (r.regions_kept == 0) fail("a vertex moved though no region was kept");
    if (role[v] == JamRole::Slide && !(sphere_distance(m.points[v]) <= 1e-12L)) fail("a sliding vertex left the sphere");
  }
  for (std::size_t f = 0; f < boundary.size(); ++f)
    if (positive_before[f] && !positive_about_centre(m.points, boundary[f])) fail("a positive boundary triangle folded");
  const std::size_t cap = std::max(opt.budget.work, opt.budget.max_work);
  // The overshoot: a region's work past its start, and the line search of
  // one step (31 energy evaluations of every element) past a check.
  const std::size_t slack = opt.region_work + 32 * vsdm::kEnergyWorkPerElement * (m.tets.size() + boundary.size());
  if (r.work > cap + slack)
    fail("work " + std::to_string(r.work) + " beyond the cap " + std::to_string(cap) + " and one region");

  TetMesh again = input;
  current = &again;
  const vsdm::JamBreakerReport r2 = vsdm::break_jams(again, topo, role, rules, opt);
  if (r2.work != r.work || r2.after != r.after ||
      std::memcmp(again.points.data(), m.points.data(), m.points.size() * sizeof(Point3)) != 0)
    fail("a second run on the same input differs (work " + std::to_string(r.work) + " vs " + std::to_string(r2.work) + ")");
  return 0;
}
