// libFuzzer harness for the global untangler (untangle_free_vertices in
// mapping/volume/jam_breaker.h) on hard tangles, checked with GMP
// rationals (tests/support/exact_oracle.h), independent of CGAL's
// filtered predicates:
//   - the report's counts before and after equal rational censuses of the
//     input and the output, and the count never rises;
//   - `kept` holds exactly when the count fell; a run that kept nothing
//     changes no bit;
//   - fixed vertices keep their bits; connectivity never changes;
//   - the work stays within the cap plus one step's line search and the
//     exact counts;
//   - work, not time, decides, and the threads do not: a second run on
//     another number of threads gives the same work and bits.
//
// The bytes choose a Kuhn cube of 3 to 5 cells a side (plain, or mapped
// radially onto the unit ball; its boundary fixed), a deep jitter of the
// interior, big moves of single vertices, vertices made fixed, and the
// untangler's bounds, weight and threads. The reference is the plain cube.
// Missing bytes read as 0. VSDM_FUZZ_VERBOSE=1 prints what each input did.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/correction_checks.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/volume/jam_breaker.h"

namespace {

using vsdm::Point3;
using vsdm::TetMesh;
using vsdm::fuzz::Bytes;
using vsdm::fuzz::rational_non_positive;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm untangle check failed: %s\n", what.c_str());
  __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  vsdm::fuzz::TangledCube c = vsdm::fuzz::tangled_cube(b);
  TetMesh& m = c.mesh;
  std::vector<std::uint8_t> fixed = c.on_boundary;
  for (int k = 0; k < 8 && !b.done(); ++k) {
    const std::size_t v = b.u16() % m.points.size();
    const double s = 3 * c.cell * (b.u8() % 4) / 3.0;
    const Point3 d{b.unit() * s, b.unit() * s, b.unit() * s};  // read whether or not v moves
    if (!fixed[v])
      for (int i = 0; i < 3; ++i) m.points[v][i] += d[i];
    if (b.u8() % 4 == 0) fixed[v] = 1;
  }
  vsdm::CubeMeshOptions co;
  co.n = c.n;
  co.size = 2.0;
  co.origin = {-1, -1, -1};
  TetMesh reference = vsdm::make_cube_mesh(co);
  if (reference.tets != m.tets) fail("the reference's tets are not the cube's");
  vsdm::UntangleOptions opt;
  opt.outer_iterations = 1 + b.u8() % 12;
  opt.inner_iterations = 1 + b.u8() % 40;
  opt.work = b.u8() % 4 == 0 ? 0 : 20'000 + (static_cast<std::size_t>(b.u8()) << 12);
  opt.heartbeat = 5'000 + (static_cast<std::size_t>(b.u8()) << 8);
  opt.lambda = 0.25 + (b.u8() % 8) / 4.0;
  opt.threads = 1 + b.u8() % 3;

  const TetMesh input = m;
  const std::size_t bad_before = rational_non_positive(input);
  std::size_t beats = 0;
  const vsdm::UntangleReport r =
      vsdm::untangle_free_vertices(m, c.topo, fixed, reference, opt, [&](const vsdm::UntangleProgress&) { ++beats; });

  static const bool verbose = std::getenv("VSDM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "%s n=%d: %s\n", c.ball ? "ball" : "cube", c.n, vsdm::untangle_note(r).c_str());
  if (r.before != bad_before) fail("the count before differs from the rational one");
  const std::size_t bad_after = rational_non_positive(m);
  if (r.after != bad_after) fail("the count after differs from the rational one");
  if (bad_after > bad_before) fail("the count of non-positive tets rose");
  if (r.kept != (bad_after < bad_before)) fail("kept does not say whether the count fell");
  if (m.tets != input.tets || m.labels != input.labels) fail("connectivity changed");
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    if (std::memcmp(&m.points[v], &input.points[v], sizeof(Point3)) == 0) continue;
    if (fixed[v]) fail("a fixed vertex moved");
    if (!r.kept) fail("a vertex moved though nothing was kept");
  }
  // The overshoot past the cap: one step's line search (31 evaluations of
  // every element), the set-up and the two exact counts.
  const std::size_t slack = (32 * vsdm::kEnergyWorkPerElement + 4) * m.tets.size();
  if (opt.work > 0 && r.work > opt.work + slack)
    fail("work " + std::to_string(r.work) + " beyond the cap " + std::to_string(opt.work));

  TetMesh again = input;
  vsdm::UntangleOptions other = opt;
  other.threads = opt.threads == 1 ? 2 : 1;
  const vsdm::UntangleReport r2 = vsdm::untangle_free_vertices(again, c.topo, fixed, reference, other);
  if (r2.work != r.work || r2.after != r.after ||
      std::memcmp(again.points.data(), m.points.data(), m.points.size() * sizeof(Point3)) != 0)
    fail("a run on another number of threads differs (work " + std::to_string(r.work) + " vs " +
         std::to_string(r2.work) + ")");
  return 0;
}
