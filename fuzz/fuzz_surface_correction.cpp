// libFuzzer harness for mapping/volume/surface_correction.h (Correction methods 1
// and 2, steps v3 and v7) against what its header promises, checked with
// GMP rationals (tests/support/exact_oracle.h), independent of CGAL's
// filtered predicates:
//   - the report's censuses equal rational censuses of the input and of
//     the output, and the count of non-positive tets never rises;
//   - connectivity never changes; fixed vertices keep their bits;
//   - a constrained vertex that moved is within on_target_tolerance x size
//     of its own target;
//   - no surface triangle that was strictly positive about its target's
//     centre stops being so (the surface maps stay fold-free where they
//     were).
//
// The bytes choose a ball: a Kuhn cube of 4 cells a side on
// [-1, 1]^3 mapped radially onto the unit ball (p |p|_inf / |p|_2), so its
// boundary lies on the unit sphere and, when asked, the surface of its
// middle cells (|p|_inf = 1/2) on the sphere of radius 1/2, a structure.
// Then they move vertices: free ones anywhere nearby, constrained ones
// along their sphere (re-projected), some fixed; and the options (descent,
// method 1 first, rounds). Missing bytes read as 0. VSDM_FUZZ_VERBOSE=1
// in the environment prints what each input did.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/sphere_target.h"
#include "mapping/volume/surface_correction.h"
#include "fuzz/correction_checks.h"

namespace {

using vsdm::Point3;
using vsdm::Sign;
using vsdm::TetMesh;
using vsdm::Triangle;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm surface correction check failed: %s\n", what.c_str());
  __builtin_trap();
}

using vsdm::fuzz::Bytes;
using vsdm::fuzz::rational_non_positive;

// Strictly positive about the centre c: orientation(c, a, b, d) of the
// outward triangle (a, b, d) seen from inside.
bool positive_about(const Point3& c, const Point3& a, const Point3& b, const Point3& d) {
  return vsdm::test::rational_orientation(c, a, b, d) == Sign::Positive;
}

Point3 on_sphere(const Point3& p, double r) {
  const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  return {p[0] * r / n, p[1] * r / n, p[2] * r / n};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  vsdm::CubeMeshOptions co;
  co.n = 4;
  co.size = 2.0;
  co.origin = {-1, -1, -1};
  TetMesh m = vsdm::make_cube_mesh(co);
  const bool with_structure = b.u8() % 2;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    double c[3] = {0, 0, 0};
    for (const std::int32_t v : m.tets[t])
      for (int a = 0; a < 3; ++a) c[a] += m.points[v][a] / 4;
    const bool middle = std::max({std::abs(c[0]), std::abs(c[1]), std::abs(c[2])}) < 0.5;
    m.labels[t] = with_structure && middle ? 12 : 1;
  }
  for (Point3& p : m.points) {
    const double inf = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
    if (inf > 0) p = on_sphere(p, inf);
  }
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const vsdm::SphereTarget outer({0, 0, 0}, 1.0), inner({0, 0, 0}, 0.5);
  std::vector<vsdm::ConstrainedSurface> surfaces{{&outer, topo.boundary_triangles()}};
  if (with_structure) surfaces.push_back({&inner, vsdm::label_set_surface(m, topo, {12})});
  vsdm::SurfaceCorrectionOptions o;
  o.surface_of.assign(m.points.size(), -1);
  for (std::size_t s = 0; s < surfaces.size(); ++s)
    for (const Triangle& t : surfaces[s].triangles)
      for (const std::int32_t v : t) o.surface_of[v] = static_cast<std::int32_t>(s);
  o.fixed.assign(m.points.size(), 0);
  o.descend = b.u8() % 2;
  o.method1_first = b.u8() % 4 == 0;
  // Bounded work per input (a tangled ball keeps method 1 busy).
  o.max_rounds = 1 + b.u8() % 4;
  o.method1_max_rounds = 1 + b.u8() % 8;
  // The jam breaker after the rounds, on a budget that fits a fuzz run: its
  // default (1e8 units, growing to 3e8) is seconds of work per call, and
  // tens of seconds under the sanitizers (a 10 s timeout found it).
  // fuzz_jam_breaker and fuzz_correction_budget fuzz its budget itself.
  o.jam.budget.work = 1'000'000;
  o.jam.budget.stretch = 1'000'000;
  o.jam.budget.max_work = 2'000'000;
  o.jam.region_work = 250'000;

  // Moves: vertex, then its displacement (in units of a cell); constrained
  // vertices go back onto their sphere; some vertices become fixed.
  const double cell = 2.0 / co.n;
  // At most 16 moves of at most half a cell: a mildly tangled ball, the
  // input of v3/v7 (deep tangles send method 1 into long exact-LP region
  // rounds, seconds each under the sanitizers; fuzz_link_kernel covers
  // those kernels).
  const double scale = cell * (b.u8() % 4 + 1) / 8.0;
  for (int k = 0; k < 16 && !b.done(); ++k) {
    const std::size_t v = (b.u8() | (b.u8() << 8)) % m.points.size();
    const Point3 d{b.unit() * scale, b.unit() * scale, b.unit() * scale};
    Point3& p = m.points[v];
    const Point3 q{p[0] + d[0], p[1] + d[1], p[2] + d[2]};
    if (o.surface_of[v] >= 0) {
      const double r = o.surface_of[v] == 0 ? 1.0 : 0.5;
      if (q[0] != 0 || q[1] != 0 || q[2] != 0) p = on_sphere(q, r);
    } else {
      p = q;
    }
    if (b.u8() % 8 == 0) o.fixed[v] = 1;
  }

  const TetMesh input = m;
  const std::size_t bad_before = rational_non_positive(input);
  std::vector<std::vector<std::uint8_t>> was_positive(surfaces.size());
  for (std::size_t s = 0; s < surfaces.size(); ++s)
    for (const Triangle& t : surfaces[s].triangles)
      was_positive[s].push_back(
          positive_about({0, 0, 0}, input.points[t[0]], input.points[t[1]], input.points[t[2]]));

  const vsdm::SurfaceCorrectionReport r = vsdm::correct_with_surfaces(m, topo, surfaces, o);

  static const bool verbose = std::getenv("VSDM_FUZZ_VERBOSE") != nullptr;
  if (verbose)
    std::fprintf(stderr, "non-positive %zu -> %zu; %zu surface moves (%zu descent), %zu method-1 moves\n",
                 r.before.zero + r.before.negative, r.after.zero + r.after.negative, r.surface_moves,
                 r.descent_moves, r.method1_moves);
  if (r.before.zero + r.before.negative != bad_before) fail("the census before differs from the rational one");
  const std::size_t bad_after = rational_non_positive(m);
  if (r.after.zero + r.after.negative != bad_after) fail("the census after differs from the rational one");
  if (bad_after > bad_before) fail("the count of non-positive tets rose");
  if (m.tets != input.tets || m.labels != input.labels || m.points.size() != input.points.size())
    fail("connectivity changed");
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    const bool moved = std::memcmp(&m.points[v], &input.points[v], sizeof(Point3)) != 0;
    if (!moved) continue;
    if (o.fixed[v]) fail("a fixed vertex moved");
    if (o.surface_of[v] >= 0) {
      const vsdm::SphereTarget& s = o.surface_of[v] == 0 ? outer : inner;
      if (!(s.distance(m.points[v]) <= o.on_target_tolerance * s.size()))
        fail("a constrained vertex left its target: " + std::to_string(s.distance(m.points[v])));
    }
  }
  for (std::size_t s = 0; s < surfaces.size(); ++s)
    for (std::size_t i = 0; i < surfaces[s].triangles.size(); ++i) {
      const Triangle& t = surfaces[s].triangles[i];
      if (was_positive[s][i] && !positive_about({0, 0, 0}, m.points[t[0]], m.points[t[1]], m.points[t[2]]))
        fail("a surface triangle folded");
    }
  return 0;
}
