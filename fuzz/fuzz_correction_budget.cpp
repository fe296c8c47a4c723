// libFuzzer harness for the work budget of Correction methods 1 and 2
// (mapping/volume/correction.h, mapping/volume/surface_correction.h) on hard
// tangles, checked with GMP rationals (tests/support/exact_oracle.h),
// independent of CGAL's filtered predicates:
//   - the report's censuses equal rational censuses of the input and of
//     the output;
//   - the count of non-positive tets never rises: not in the output, not in
//     any progress report (round ends and heartbeats), which also come in
//     non-decreasing work;
//   - fixed vertices keep their bits; constrained vertices stay on their
//     sphere; connectivity never changes;
//   - the work stays within the budget plus one step's overshoot
//     (kStepSlack), a run that stops for the budget has spent it, and a run
//     that has not spent it does not say so;
//   - a growing budget (CorrectionBudget::max_work) stays within its cap,
//     and grows only for a run that brought the count down;
//   - work, not time, decides: a second run on the same input gives the
//     same work and the same bits;
//   - on the ball, the jam breaker that follows methods 1 and 2 (its own
//     budget, 2e5 to about 1.2e6 units) never raises the count, its count
//     after is the run's, and its heartbeats never rise.
//
// The bytes choose a Kuhn cube of 3 to 5 cells a side, either plain
// (method 1, boundary fixed) or mapped radially onto the unit ball with its
// boundary constrained to the unit sphere (methods 1 and 2); a deep jitter
// of every interior vertex (up to 1.5 cells), big moves of single vertices
// (up to 3 cells; constrained ones re-projected onto the sphere), vertices
// made fixed, the budget (10^4 to about 4 * 10^6 units), its growth (none,
// or a cap of 2 to 8 times it, with stretches of a half to twice it) and
// heartbeat, and method 1's region share (also of the method-1 runs inside
// method 2) and first region seed.
// Missing bytes read as 0. VSDM_FUZZ_VERBOSE=1 prints what each input did.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/sphere_target.h"
#include "mapping/volume/correction.h"
#include "mapping/volume/surface_correction.h"
#include "fuzz/correction_checks.h"

namespace {

using vsdm::Point3;
using vsdm::Sign;
using vsdm::TetMesh;

// One step between two budget checks may overshoot: a few kernel searches
// and moves of one vertex (balls of at most 24 tets here) or one region's
// measure, and for method 2 one constrained vertex with its link.
constexpr std::size_t kStepSlack = 400'000;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm correction budget check failed: %s\n", what.c_str());
  __builtin_trap();
}

using vsdm::fuzz::Bytes;
using vsdm::fuzz::rational_non_positive;

using vsdm::fuzz::on_unit_sphere;

// Progress reports: non-positive counts never rise, work never falls.
struct Trace {
  std::size_t last_bad, last_work = 0, budget;
  void see(std::size_t bad, std::size_t work) {
    if (bad > last_bad) fail("a progress report has more non-positive tets than the one before");
    if (work < last_work) fail("a progress report has less work than the one before");
    if (budget > 0 && work > budget + kStepSlack) fail("a progress report is beyond the budget");
    last_bad = bad;
    last_work = work;
  }
};

struct Outcome {
  std::vector<Point3> points;
  std::size_t work = 0;
  vsdm::CorrectionStop stop = vsdm::CorrectionStop::Done;
  std::size_t before = 0, after = 0;
  std::size_t extensions = 0, cap = 0;
  std::size_t jam_work = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  vsdm::fuzz::TangledCube c = vsdm::fuzz::tangled_cube(b);  // methods 1 and 2 on a ball, or method 1 on the cube
  TetMesh& m = c.mesh;
  const vsdm::MeshTopology& topo = c.topo;
  const bool ball = c.ball;
  const double cell = c.cell;
  const std::vector<std::uint8_t>& on_boundary = c.on_boundary;

  // Big single moves after the jitter.
  std::vector<std::uint8_t> fixed(m.points.size(), 0);
  for (int k = 0; k < 8 && !b.done(); ++k) {
    const std::size_t v = (b.u8() | (b.u8() << 8)) % m.points.size();
    const double s = 3 * cell * (b.u8() % 4) / 3.0;
    Point3& p = m.points[v];
    const Point3 q{p[0] + b.unit() * s, p[1] + b.unit() * s, p[2] + b.unit() * s};
    if (!on_boundary[v]) p = q;
    else if (ball && (q[0] != 0 || q[1] != 0 || q[2] != 0)) p = on_unit_sphere(q);
    if (b.u8() % 4 == 0) fixed[v] = 1;
  }
  vsdm::CorrectionBudget budget;
  budget.work = 10'000 + (static_cast<std::size_t>(b.u8()) << 14);  // 1e4 .. 4.2e6
  budget.heartbeat = 1'000 + (static_cast<std::size_t>(b.u8()) << 10);
  budget.seconds = 0;  // work only: the result must not depend on time
  // The growth: a third of the inputs none (the cap at the budget).
  const std::uint8_t growth = b.u8();
  if (growth % 3 != 0) {
    budget.max_work = budget.work * (2 + growth % 7);
    budget.stretch = budget.work / 2 * (1 + (growth >> 4) % 4);
  }
  const std::size_t cap = std::max(budget.work, budget.max_work);
  // Method 1's region share (a fifth of the inputs unshared) and the seed its
  // first region step starts from.
  const std::uint8_t share_byte = b.u8();
  const double region_share = share_byte % 5 == 0 ? 1.0 : (1 + share_byte % 64) / 64.0;
  const std::int32_t region_start = static_cast<std::int32_t>(b.u8() % m.tets.size());
  const std::uint8_t jam_byte = b.u8();  // the jam breaker's budget (methods 1 and 2 on the ball)

  const TetMesh input = m;
  const std::size_t bad_before = rational_non_positive(input);
  const vsdm::SphereTarget sphere({0, 0, 0}, 1.0);
  const auto run = [&](TetMesh& mesh) {
    Outcome o;
    Trace trace{bad_before, 0, cap};
    if (!ball) {
      vsdm::CorrectionOptions opt;
      opt.fixed = fixed;
      for (std::size_t v = 0; v < mesh.points.size(); ++v) opt.fixed[v] |= on_boundary[v];
      opt.budget = budget;
      opt.region_share = region_share;
      opt.region_start = region_start;
      opt.progress = [&](const vsdm::CorrectionProgress& p) { trace.see(p.non_positive, p.work); };
      const vsdm::CorrectionReport r = vsdm::correct_inversions(mesh, opt);
      if (r.region_resume < -1 || r.region_resume >= static_cast<std::int32_t>(mesh.tets.size()))
        fail("region_resume " + std::to_string(r.region_resume) + " is no tet id");
      o.work = r.work;
      o.stop = r.stop;
      o.before = r.before.zero + r.before.negative;
      o.after = r.after.zero + r.after.negative;
      o.extensions = r.budget_extensions;
      o.cap = r.budget_cap;
    } else {
      vsdm::SurfaceCorrectionOptions opt;
      opt.surface_of.assign(mesh.points.size(), -1);
      for (std::size_t v = 0; v < mesh.points.size(); ++v)
        if (on_boundary[v]) opt.surface_of[v] = 0;
      opt.fixed = fixed;
      opt.budget = budget;
      opt.method1_region_share = region_share;
      // The jam breaker's heartbeats count its own work on top (its own
      // budget): only their counts are checked.
      opt.progress = [&](const vsdm::SurfaceCorrectionProgress& p) {
        if (!p.jam) trace.see(p.non_positive, p.work);
        else if (p.non_positive > trace.last_bad) fail("a jam breaker report has more non-positive tets than the one before");
        else trace.last_bad = p.non_positive;
      };
      opt.jam.budget.work = 200'000 + (static_cast<std::size_t>(jam_byte) << 12);
      opt.jam.budget.max_work = 2 * opt.jam.budget.work;
      opt.jam.region_work = opt.jam.budget.work / 4;
      const vsdm::SurfaceCorrectionReport r =
          vsdm::correct_with_surfaces(mesh, topo, {{&sphere, topo.boundary_triangles()}}, opt);
      o.work = r.work;
      o.stop = r.stop;
      o.before = r.before.zero + r.before.negative;
      o.after = r.after.zero + r.after.negative;
      o.extensions = r.budget_extensions;
      o.cap = r.budget_cap;
      o.jam_work = r.jam.work;
      if (r.jam.ran && r.jam.after != o.after) fail("the jam breaker's count after is not the run's");
      if (r.jam.ran && r.jam.after > r.jam.before) fail("the jam breaker raised the count");
    }
    o.points = mesh.points;
    return o;
  };
  const Outcome first = run(m);

  static const bool verbose = std::getenv("VSDM_FUZZ_VERBOSE") != nullptr;
  if (verbose)
    std::fprintf(stderr, "%s n=%d: non-positive %zu -> %zu, work %zu of %zu (cap %zu, %zu extensions), stop: %s\n",
                 ball ? "ball" : "cube", c.n, first.before, first.after, first.work, budget.work, cap,
                 first.extensions, vsdm::to_string(first.stop));
  if (first.before != bad_before) fail("the census before differs from the rational one");
  const std::size_t bad_after = rational_non_positive(m);
  if (first.after != bad_after) fail("the census after differs from the rational one");
  if (bad_after > bad_before) fail("the count of non-positive tets rose");
  if (m.tets != input.tets || m.labels != input.labels) fail("connectivity changed");
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    if (std::memcmp(&m.points[v], &input.points[v], sizeof(Point3)) == 0) continue;
    if (fixed[v] || (!ball && on_boundary[v])) fail("a fixed vertex moved");
    if (ball && on_boundary[v] && !(sphere.distance(m.points[v]) <= 1e-12)) fail("a constrained vertex left the sphere");
  }
  if (first.work > cap + kStepSlack)
    fail("work " + std::to_string(first.work) + " beyond the budget's cap " + std::to_string(cap));
  if (first.cap != cap) fail("the report's cap " + std::to_string(first.cap) + " is not the budget's");
  if (first.extensions > 0 && bad_after >= bad_before) fail("the budget grew for a run that brought nothing down");
  if (first.extensions > 0 && first.work <= budget.work) fail("the budget grew before its first stretch was spent");
  if (first.stop == vsdm::CorrectionStop::WorkBudget && first.work < budget.work)
    fail("stopped for the budget before spending it");
  if (first.stop == vsdm::CorrectionStop::TimeGuard) fail("the wall-clock guard fired with no guard set");
  if (first.stop == vsdm::CorrectionStop::Done && bad_after != 0) fail("'done' with non-positive tets left");

  TetMesh again = input;
  const Outcome second = run(again);
  if (second.work != first.work || second.stop != first.stop || second.extensions != first.extensions ||
      second.jam_work != first.jam_work ||
      std::memcmp(second.points.data(), first.points.data(), first.points.size() * sizeof(Point3)) != 0)
    fail("a second run on the same input differs (work " + std::to_string(first.work) + " vs " +
         std::to_string(second.work) + ")");
  return 0;
}
