// mapping/volume/correction.h: Correction method 1 against the rational oracle.
#include "mapping/volume/correction.h"

#include <cstring>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"

using vsdm::TetMesh;

using vsdm::test::oracle_non_positive;

namespace {

std::vector<std::uint8_t> boundary_fixed(const TetMesh& m) {
  const vsdm::MeshTopology t = vsdm::MeshTopology::build(m);
  std::vector<std::uint8_t> f(m.points.size(), 0);
  for (std::size_t v = 0; v < m.points.size(); ++v) f[v] = t.on_boundary(static_cast<std::int32_t>(v));
  return f;
}

// A 10-cell cube with every interior vertex jittered by up to 1.5 cells:
// far beyond what single moves fix quickly.
TetMesh deep_tangle() {
  vsdm::CubeMeshOptions o;
  o.n = 10;
  o.jitter = 1.5;
  return vsdm::make_cube_mesh(o);
}

}  // namespace

TEST_CASE("a tangled cube is untangled, the boundary stays bit-identical", "[correction]") {
  for (std::uint64_t seed : {1u, 2u}) {
    vsdm::CubeMeshOptions o;
    o.n = 8;
    o.jitter = 0.7;
    o.seed = seed;
    TetMesh m = vsdm::make_cube_mesh(o);
    const TetMesh input = m;
    const std::size_t tangled = oracle_non_positive(m);
    REQUIRE(tangled > m.tets.size() / 20);  // more than 5% inverted
    vsdm::CorrectionOptions opt;
    opt.fixed = boundary_fixed(m);
    std::vector<std::size_t> history;
    opt.progress = [&](const vsdm::CorrectionProgress& p) { history.push_back(p.non_positive); };
    const vsdm::CorrectionReport r = vsdm::correct_inversions(m, opt);
    CHECK(r.before.negative + r.before.zero == tangled);
    CHECK(r.success());
    CHECK(oracle_non_positive(m) == 0);
    CHECK(r.undone_moves == 0);
    CHECK(r.vertex_moves > 0);
    for (std::size_t i = 1; i < history.size(); ++i) CHECK(history[i] <= history[i - 1]);
    for (std::size_t v = 0; v < m.points.size(); ++v)
      if (opt.fixed[v]) REQUIRE(std::memcmp(&m.points[v], &input.points[v], sizeof(vsdm::Point3)) == 0);
    CHECK(m.tets == input.tets);
    CHECK(m.labels == input.labels);
  }
}

TEST_CASE("a tet with four fixed vertices is reported, not hidden", "[correction]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const std::size_t glued = vsdm::glue_tet(m, topo.boundary_triangles()[0], -0.1, 1);
  vsdm::CorrectionOptions opt;
  opt.fixed = boundary_fixed(m);
  const vsdm::CorrectionReport r = vsdm::correct_inversions(m, opt);
  CHECK_FALSE(r.success());
  CHECK(r.after.negative == 1);
  CHECK(r.after.negative_ids == std::vector<std::int32_t>{static_cast<std::int32_t>(glued)});
  REQUIRE(r.stuck.size() == 1);
  CHECK(r.stuck[0].tets_all_fixed == 1);
  CHECK(r.stuck[0].free_vertices == 0);
}

TEST_CASE("freeing the apex lets method 1 fix the glued tet", "[correction]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  vsdm::glue_tet(m, topo.boundary_triangles()[0], -0.1, 1);
  vsdm::CorrectionOptions opt;
  opt.fixed = boundary_fixed(m);
  opt.fixed.back() = 0;  // the apex is free (its kernel is the open side of the face)
  const vsdm::CorrectionReport r = vsdm::correct_inversions(m, opt);
  CHECK(r.success());
  CHECK(oracle_non_positive(m) == 0);
  CHECK(r.vertex_moves == 1);
}

TEST_CASE("a clean mesh is left alone", "[correction]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  o.jitter = 0.1;
  TetMesh m = vsdm::make_cube_mesh(o);
  const TetMesh input = m;
  vsdm::CorrectionOptions opt;
  opt.fixed = boundary_fixed(m);
  const vsdm::CorrectionReport r = vsdm::correct_inversions(m, opt);
  CHECK(r.success());
  CHECK(r.rounds == 0);
  CHECK(m.points == input.points);
  opt.fixed.pop_back();
  CHECK_THROWS_AS(vsdm::correct_inversions(m, opt), std::invalid_argument);
}

TEST_CASE("a work budget stops a deep tangle early, never worse, at the same place every time", "[correction]") {
  const TetMesh input = deep_tangle();
  const std::size_t tangled = oracle_non_positive(input);
  REQUIRE(tangled > input.tets.size() / 5);
  vsdm::CorrectionOptions opt;
  opt.fixed = boundary_fixed(input);
  opt.budget.work = 2'000'000;
  opt.budget.heartbeat = 200'000;
  std::size_t beats = 0, last = tangled;
  bool monotone = true;
  opt.progress = [&](const vsdm::CorrectionProgress& p) {
    beats += p.in_round;
    monotone = monotone && p.non_positive <= last;
    last = p.non_positive;
    CHECK(p.work <= opt.budget.work + 200'000);
  };
  TetMesh a = input, b = input;
  const vsdm::CorrectionReport ra = vsdm::correct_inversions(a, opt);
  CHECK(monotone);
  last = tangled;
  const vsdm::CorrectionReport rb = vsdm::correct_inversions(b, opt);
  CHECK(ra.stop == vsdm::CorrectionStop::WorkBudget);
  CHECK(std::string(vsdm::to_string(ra.stop)) == "work budget spent");
  // The budget is checked between steps: one step (a kernel search, a move,
  // a region's measure) may overshoot, by far less than the budget.
  CHECK(ra.work >= opt.budget.work);
  CHECK(ra.work <= opt.budget.work + 200'000);
  CHECK(beats >= 5);
  CHECK(monotone);
  const std::size_t left = oracle_non_positive(a);
  CHECK(left == ra.after.negative + ra.after.zero);
  CHECK(left <= tangled);
  CHECK(ra.before.negative + ra.before.zero == tangled);
  for (std::size_t v = 0; v < a.points.size(); ++v)
    if (opt.fixed[v]) REQUIRE(std::memcmp(&a.points[v], &input.points[v], sizeof(vsdm::Point3)) == 0);
  // Work, not time, decides where it stops: two runs give the same bits.
  CHECK(rb.work == ra.work);
  CHECK(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(vsdm::Point3)) == 0);
  // Without a budget the same tangle gets further.
  opt.budget.work = 0;
  opt.progress = nullptr;
  opt.max_rounds = 6;
  TetMesh c = input;
  const vsdm::CorrectionReport rc = vsdm::correct_inversions(c, opt);
  CHECK(rc.stop != vsdm::CorrectionStop::WorkBudget);
  CHECK(rc.after.negative + rc.after.zero <= left);
}

TEST_CASE("a round's region step keeps to its share of the budget and says where to resume", "[correction]") {
  const TetMesh input = deep_tangle();
  const std::size_t tangled = oracle_non_positive(input);
  vsdm::CorrectionOptions opt;
  opt.fixed = boundary_fixed(input);
  // Every third vertex fixed too: single-vertex moves stall, regions run.
  for (std::size_t v = 0; v < input.points.size(); v += 3) opt.fixed[v] = 1;
  opt.patience = 1000;
  opt.budget.work = 20'000'000;
  opt.budget.heartbeat = 0;
  // A share of 0.1 %: a round's regions stop after about one attempt, the
  // next round's start from the seed where they stopped.
  opt.region_share = 0.001;
  std::vector<std::size_t> history;
  opt.progress = [&](const vsdm::CorrectionProgress& p) { history.push_back(p.non_positive); };
  TetMesh shared = input;
  const vsdm::CorrectionReport rs = vsdm::correct_inversions(shared, opt);
  REQUIRE(rs.region_attempts > 0);
  CHECK(rs.work <= opt.budget.work + 400'000);
  for (std::size_t i = 1; i < history.size(); ++i) CHECK(history[i] <= history[i - 1]);
  const std::size_t left = oracle_non_positive(shared);
  CHECK(left == rs.after.negative + rs.after.zero);
  CHECK(left < tangled);
  CHECK(rs.region_resume >= -1);
  CHECK(rs.region_resume < static_cast<std::int32_t>(input.tets.size()));
  for (std::size_t v = 0; v < shared.points.size(); ++v)
    if (opt.fixed[v]) REQUIRE(std::memcmp(&shared.points[v], &input.points[v], sizeof(vsdm::Point3)) == 0);
  // A run that resumes where the last one stopped never makes things worse.
  CAPTURE(rs.region_resume, left);
  REQUIRE(left > 0);
  REQUIRE(rs.region_resume >= 0);
  {
    opt.region_start = rs.region_resume;
    opt.progress = nullptr;
    const vsdm::CorrectionReport rr = vsdm::correct_inversions(shared, opt);
    CHECK(rr.before.negative + rr.before.zero == left);
    CHECK(oracle_non_positive(shared) == rr.after.negative + rr.after.zero);
    CHECK(rr.after.negative + rr.after.zero <= left);
  }
}

TEST_CASE("round limits: rounds first, then patience", "[correction]") {
  CHECK(vsdm::round_limit(3, 3, 0, 5) == vsdm::CorrectionStop::MaxRounds);
  CHECK(vsdm::round_limit(3, 3, 5, 5) == vsdm::CorrectionStop::MaxRounds);
  CHECK(vsdm::round_limit(2, 3, 5, 5) == vsdm::CorrectionStop::Patience);
  CHECK_FALSE(vsdm::round_limit(2, 3, 4, 5).has_value());
}

TEST_CASE("the work budget grows by a stretch while the count falls, and stops at its cap", "[correction]") {
  vsdm::CorrectionBudget b;
  b.work = 100;
  b.max_work = 350;
  b.heartbeat = 0;
  {
    vsdm::WorkMeter m(b);
    CHECK_FALSE(m.spent(0, 50));  // the first stretch begins at 50
    CHECK(m.limit() == 100);
    CHECK(m.cap() == 350);
    CHECK_FALSE(m.spent(99, 40));
    // Spent with fewer tets than at its start: another stretch, from where it is.
    CHECK_FALSE(m.spent(104, 40));
    CHECK(m.extensions() == 1);
    CHECK(m.limit() == 204);
    // The next stretch ends as it began (40): the run stops.
    CHECK(m.spent(204, 40));
    CHECK(m.stop() == vsdm::CorrectionStop::WorkBudget);
    CHECK(m.extensions() == 1);
    CHECK(m.spent(0, 0));  // stays stopped
  }
  {
    vsdm::WorkMeter m(b);
    std::size_t bad = 1000, work = 0;
    while (!m.spent(work, bad)) {
      work += 7;
      --bad;  // always progress: only the cap ends it
    }
    CHECK(m.stop() == vsdm::CorrectionStop::WorkBudget);
    CHECK(m.limit() == 350);
    CHECK(work >= 350);
    CHECK(work < 350 + 7);
    CHECK(m.extensions() == 3);  // 100 -> 200 -> 300 -> 350 (capped)
  }
  {
    // A separate stretch size, and no cap above `work`: no growth at all.
    b.stretch = 10;
    vsdm::WorkMeter m(b);
    CHECK_FALSE(m.spent(0, 5));
    CHECK_FALSE(m.spent(100, 4));
    CHECK(m.limit() == 110);
    b.max_work = 0;
    vsdm::WorkMeter fixed(b);
    CHECK_FALSE(fixed.spent(0, 5));
    CHECK(fixed.spent(100, 0));
    CHECK(fixed.extensions() == 0);
  }
  {
    // No work bound: never spent, whatever the cap says.
    vsdm::CorrectionBudget u;
    u.max_work = 10;
    vsdm::WorkMeter m(u);
    CHECK_FALSE(m.spent(1'000'000'000, 5));
    CHECK(m.limit() == 0);
  }
}

TEST_CASE("a growing budget goes further on a deep tangle, never worse, within its cap, the same every time",
          "[correction]") {
  const TetMesh input = deep_tangle();
  const std::size_t tangled = oracle_non_positive(input);
  vsdm::CorrectionOptions opt;
  opt.fixed = boundary_fixed(input);
  opt.budget.work = 2'000'000;
  opt.budget.heartbeat = 0;
  TetMesh fixed_budget = input;
  const vsdm::CorrectionReport rf = vsdm::correct_inversions(fixed_budget, opt);
  REQUIRE(rf.stop == vsdm::CorrectionStop::WorkBudget);
  CHECK(rf.budget_extensions == 0);
  opt.budget.max_work = 20'000'000;
  std::size_t last = tangled;
  bool monotone = true;
  std::size_t beyond_first = 0;
  opt.progress = [&](const vsdm::CorrectionProgress& p) {
    monotone = monotone && p.non_positive <= last;
    last = p.non_positive;
    beyond_first += p.work > opt.budget.work;
  };
  TetMesh a = input, b = input;
  const vsdm::CorrectionReport ra = vsdm::correct_inversions(a, opt);
  CHECK(monotone);
  CHECK(ra.budget_extensions > 0);
  CHECK(beyond_first > 0);
  CHECK(ra.budget_cap == opt.budget.max_work);
  CHECK(ra.work <= opt.budget.max_work + 400'000);
  const std::size_t left = oracle_non_positive(a);
  CHECK(left == ra.after.negative + ra.after.zero);
  CHECK(left < rf.after.negative + rf.after.zero);
  for (std::size_t v = 0; v < a.points.size(); ++v)
    if (opt.fixed[v]) REQUIRE(std::memcmp(&a.points[v], &input.points[v], sizeof(vsdm::Point3)) == 0);
  opt.progress = nullptr;
  const vsdm::CorrectionReport rb = vsdm::correct_inversions(b, opt);
  CHECK(rb.work == ra.work);
  CHECK(rb.budget_extensions == ra.budget_extensions);
  CHECK(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(vsdm::Point3)) == 0);
}
