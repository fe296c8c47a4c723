// Tests of mapping/pipeline/vsdm_pipeline.h: each step's contract, determinism, and
// bad input. The models are cube meshes (no Mesh_3 here) with blocks of
// cells labelled as internal structures; the end-to-end runs on phantoms
// are in tests/cli (they need the mesher).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "kernel/exact/census.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/certificate/map_certificate.h"
#include "mapping/metrics/tet_quality.h"
#include "mapping/metrics/volume_distortion.h"
#include "kernel/repair/chords.h"
#include "mapping/target/sphere_target.h"
#include "mapping/pipeline/vsdm_pipeline.h"

using namespace vsdm;

namespace {

// An n^3-cell cube in [0, 1]^3, bulk label 1, the cells of each block
// (i0..i1, j0..j1, k0..k1, inclusive) labelled 12, 51, ...
struct Block {
  int i0, i1, j0, j1, k0, k1;
  std::int32_t label;
};

TetMesh block_model(int n, const std::vector<Block>& blocks) {
  CubeMeshOptions c;
  c.n = n;
  TetMesh m = make_cube_mesh(c);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    Point3 g{0, 0, 0};
    for (const std::int32_t v : m.tets[t])
      for (int k = 0; k < 3; ++k) g[k] += m.points[v][k] / 4;
    const int ci = static_cast<int>(g[0] * n), cj = static_cast<int>(g[1] * n), ck = static_cast<int>(g[2] * n);
    for (const Block& b : blocks)
      if (ci >= b.i0 && ci <= b.i1 && cj >= b.j0 && cj <= b.j1 && ck >= b.k0 && ck <= b.k1) m.labels[t] = b.label;
  }
  return m;
}

VolumeTargetSpec unit_ball(std::vector<std::vector<std::int32_t>> inner) {
  VolumeTargetSpec s;
  s.sphere = true;
  s.outer.centre = {0, 0, 0};
  s.outer.axes = {1, 1, 1};
  for (auto& l : inner) {
    InnerTargetSpec in;
    in.labels = l;
    s.inner.push_back(in);
  }
  return s;
}

bool same_bits(const Point3& a, const Point3& b) { return std::memcmp(&a, &b, sizeof(Point3)) == 0; }

VsdmOptions quick_options() {
  VsdmOptions o;
  o.preserving_sweeps = 6;
  return o;
}

// The C-shaped structure: tets in its gap have four IMS vertices, so v7
// cannot repair them all.
TetMesh c_shaped_model() {
  return block_model(6, {{1, 1, 2, 3, 2, 4, 12}, {3, 3, 2, 3, 2, 4, 12}, {2, 2, 2, 3, 4, 4, 12}});
}

// What each stage of a run left: its name, title, count, moves and
// positions (and that the stage's census is the census of what it left).
struct StageLog {
  std::vector<std::string> names, titles;
  std::vector<std::size_t> bad, moves;
  std::vector<std::vector<Point3>> points;
  void attach(VsdmOptions& o) {
    o.on_stage = [this](const VsdmStage& st, const TetMesh& m) {
      names.push_back(st.name);
      titles.push_back(st.title);
      bad.push_back(st.census.zero + st.census.negative);
      moves.push_back(st.moves);
      points.push_back(m.points);
      const vsdm::Census c = vsdm::exact_census(m);
      CHECK(c.zero + c.negative == bad.back());
    };
  }
};

}  // namespace

TEST_CASE("vsdm pipeline keeps each step's contract on a cube with two structures", "[vsdm_pipeline]") {
  const TetMesh model = block_model(8, {{1, 2, 2, 4, 2, 5, 12}, {5, 6, 3, 5, 2, 5, 51}});
  const VolumeTargetSpec spec = unit_ball({{12}, {51}});
  const MeshTopology topo = MeshTopology::build(model);
  const VertexClasses vc = classify_vertices(model, topo, {{12}, {51}});
  VsdmOptions opt = quick_options();
  std::vector<std::string> names;
  std::vector<TetMesh> after;
  std::vector<std::size_t> bad;
  opt.on_stage = [&](const VsdmStage& s, const TetMesh& m) {
    names.push_back(s.name);
    after.push_back(m);
    // The stage's census is the exact census of what it left.
    const Census c = exact_census(m);
    CHECK(c.zero + c.negative == s.census.zero + s.census.negative);
    bad.push_back(c.zero + c.negative);
    // Connectivity never changes.
    CHECK(m.tets == model.tets);
    CHECK(m.labels == model.labels);
  };
  const VsdmResult r = run_vsdm(model, spec, opt);
  REQUIRE(names == std::vector<std::string>{"align", "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9"});
  const SphereTarget ots({0, 0, 0}, 1.0);
  auto stage = [&](const char* n) -> const TetMesh& {
    return after[std::find(names.begin(), names.end(), n) - names.begin()];
  };
  auto bad_after = [&](const char* n) { return bad[std::find(names.begin(), names.end(), n) - names.begin()]; };
  // align: a similarity, every vertex inside the ball.
  for (const Point3& p : stage("align").points) CHECK(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) <= 0.95 + 1e-12);
  CHECK(bad_after("align") == 0);
  // v1: every OMS vertex on the OTS; nothing else moved.
  for (std::size_t v = 0; v < model.points.size(); ++v) {
    if (vc.cls[v] == VertexClass::Oms) CHECK(ots.distance(stage("v1").points[v]) <= 1e-12);
    else CHECK(same_bits(stage("v1").points[v], stage("align").points[v]));
  }
  // v2/v6: the fixed vertices stay.
  for (std::size_t v = 0; v < model.points.size(); ++v) {
    if (vc.cls[v] == VertexClass::Oms) CHECK(same_bits(stage("v2").points[v], stage("v1").points[v]));
    if (vc.cls[v] != VertexClass::Inner) CHECK(same_bits(stage("v6").points[v], stage("v5").points[v]));
  }
  // v3/v7: the census does not rise.
  CHECK(bad_after("v3") <= bad_after("v2"));
  CHECK(bad_after("v7") <= bad_after("v6"));
  // v4/v8: no positive tet becomes non-positive; fixed vertices bit-identical.
  CHECK(bad_after("v4") <= bad_after("v3"));
  CHECK(bad_after("v8") <= bad_after("v7"));
  for (std::size_t v = 0; v < model.points.size(); ++v) {
    if (vc.cls[v] == VertexClass::Oms) CHECK(same_bits(stage("v4").points[v], stage("v3").points[v]));
    if (vc.cls[v] != VertexClass::Inner) CHECK(same_bits(stage("v8").points[v], stage("v7").points[v]));
  }
  // v9: nothing non-positive, OMS and IMS still on their targets, the
  // smallest tet score (rho / 0.01 and the mean ratio against the model
  // tet's over 0.1, from the metrics) not below the smaller of its value
  // after v8 and 1.5 (the polish's keep, half way from the floors to the
  // goal), Table 1 not lower.
  CHECK(bad_after("v9") == 0);
  const auto min_score = [&](const TetMesh& m) {
    const std::vector<double> rho = volume_share_ratios(model, m), q = mean_ratios(m), q0 = mean_ratios(model);
    double s = INFINITY;
    for (std::size_t t = 0; t < rho.size(); ++t) s = std::min({s, rho[t] / 0.01, q[t] / q0[t] / 0.1});
    return s;
  };
  CHECK(min_score(stage("v9")) >= std::min(min_score(stage("v8")), 1.5));
  for (std::size_t v = 0; v < model.points.size(); ++v)
    if (vc.cls[v] == VertexClass::Oms) CHECK(ots.distance(stage("v9").points[v]) <= 1e-12);
  for (std::size_t k = 0; k < 2; ++k) {
    const EllipsoidTarget e = make_ellipsoid_target(r.inner_targets[k]);
    for (const Triangle& t : label_set_surface(model, topo, {k == 0 ? 12 : 51}))
      for (const std::int32_t v : t) CHECK(e.distance(stage("v9").points[v]) <= 1e-12 * e.size());
  }
  CHECK(r.table.final_figures.r_angle >= r.table.after_v8.r_angle);
  CHECK(r.table.final_figures.r_vol >= r.table.after_v8.r_vol);
  // The result: certified by the independent certificate, on target.
  REQUIRE(r.all_positive);
  std::vector<EllipsoidTarget> its;
  for (const EllipsoidPose& p : r.inner_targets) its.push_back(make_ellipsoid_target(p));
  std::vector<InnerStructure> inner{{{12}, label_set_surface(r.mapped, topo, {12}), &its[0]},
                                    {{51}, label_set_surface(r.mapped, topo, {51}), &its[1]}};
  const VolumeMapCertificate cert = certify_volume_map(r.mapped, topo, ots, inner);
  INFO(cert.verdict()[0]);
  CHECK(cert.certified());
  // v4/v8: the greedy moves only lower E_v (Eq. 7).
  for (const VsdmStage& s : r.stages)
    if (s.name == "v4" || s.name == "v8") {
      CHECK(s.energy_after <= s.energy_before);
      CHECK(s.energy_after > 0);
    }
  REQUIRE(r.table.e_d.size() == 2);
  for (const SurfaceDistance& e : r.table.e_d) {
    CHECK(e.e_d >= 0);
    CHECK(e.e_d < 0.5 / 8);  // well under the model's cell size (1/8)
  }
}

TEST_CASE("vsdm pipeline is deterministic for a seed and independent of threads", "[vsdm_pipeline]") {
  const TetMesh model = block_model(6, {{1, 2, 2, 3, 2, 3, 12}, {4, 4, 2, 3, 2, 3, 51}});
  const VolumeTargetSpec spec = unit_ball({{12}, {51}});
  VsdmOptions a = quick_options();
  const VsdmResult r1 = run_vsdm(model, spec, a);
  a.threads = 2;
  const VsdmResult r2 = run_vsdm(model, spec, a);
  REQUIRE(r1.mapped.points.size() == r2.mapped.points.size());
  bool same = true;
  for (std::size_t v = 0; v < r1.mapped.points.size(); ++v) same = same && same_bits(r1.mapped.points[v], r2.mapped.points[v]);
  CHECK(same);
  a.seed = 2;
  const VsdmResult r3 = run_vsdm(model, spec, a);
  bool differs = false;
  for (std::size_t v = 0; v < r1.mapped.points.size(); ++v) differs = differs || !same_bits(r1.mapped.points[v], r3.mapped.points[v]);
  CHECK(differs);
}

TEST_CASE("vsdm pipeline refuses labels that do not exist", "[vsdm_pipeline]") {
  const TetMesh model = block_model(6, {{2, 3, 2, 3, 2, 3, 12}});
  CHECK_THROWS_WITH(run_vsdm(model, unit_ball({{99}}), quick_options()),
                    Catch::Contains("label 99") && Catch::Contains("labels present: 1, 12"));
}

TEST_CASE("vsdm pipeline refuses a structure touching the outer surface", "[vsdm_pipeline]") {
  const TetMesh model = block_model(6, {{0, 2, 2, 3, 2, 3, 12}});
  CHECK_THROWS_AS(run_vsdm(model, unit_ball({{12}}), quick_options()), VsdmInputError);
  CHECK_THROWS_WITH(run_vsdm(model, unit_ball({{12}}), quick_options()),
                    Catch::Contains("vsdm prepare repairs the structures' surfaces"));
}

TEST_CASE("vsdm pipeline names vsdm prepare for a mirrored or mixed vertex order", "[vsdm_pipeline]") {
  TetMesh mirrored = block_model(6, {{2, 4, 2, 4, 2, 4, 12}});
  for (std::size_t t = 0; t < mirrored.tets.size(); ++t) flip_tet(mirrored, t);
  CHECK_THROWS_WITH(run_vsdm(mirrored, unit_ball({{12}}), quick_options()),
                    Catch::Contains("mirrored; vsdm prepare reorients it"));
  TetMesh mixed = block_model(6, {{2, 4, 2, 4, 2, 4, 12}});
  flip_tet(mixed, 7);
  CHECK_THROWS_WITH(run_vsdm(mixed, unit_ball({{12}}), quick_options()),
                    Catch::Contains("vsdm prepare makes the vertex order consistent"));
}

TEST_CASE("vsdm pipeline refuses structures that touch each other", "[vsdm_pipeline]") {
  const TetMesh model = block_model(8, {{2, 3, 2, 5, 2, 5, 12}, {4, 5, 2, 5, 2, 5, 51}});
  CHECK_THROWS_WITH(run_vsdm(model, unit_ball({{12}, {51}}), quick_options()), Catch::Contains("touches structure 12"));
  CHECK_THROWS_WITH(run_vsdm(model, unit_ball({{12}, {51}}), quick_options()), Catch::Contains("vsdm prepare repairs"));
}

TEST_CASE("vsdm pipeline refuses a non-genus-0 organ", "[vsdm_pipeline]") {
  CubeMeshOptions c;
  c.n = 6;
  c.keep_cell = [](int i, int j, int) { return !(i >= 2 && i <= 3 && j >= 2 && j <= 3); };  // a tunnel along z
  const TetMesh torus = make_cube_mesh(c);
  CHECK_THROWS_WITH(run_vsdm(torus, unit_ball({}), quick_options()), Catch::Contains("cannot be mapped to a ball"));
}

TEST_CASE("vsdm pipeline refuses given inner ellipsoids that do not fit", "[vsdm_pipeline]") {
  const TetMesh model = block_model(8, {{1, 2, 2, 4, 2, 5, 12}, {5, 6, 3, 5, 2, 5, 51}});
  VolumeTargetSpec spec = unit_ball({{12}, {51}});
  for (InnerTargetSpec& in : spec.inner) {
    in.automatic = false;
    in.pose.axes = {0.4, 0.3, 0.3};
  }
  spec.inner[0].pose.centre = {-0.2, 0, 0};
  spec.inner[1].pose.centre = {0.2, 0, 0};  // overlaps the first
  CHECK_THROWS_WITH(run_vsdm(model, spec, quick_options()), Catch::Contains("do not fit"));
  spec.inner[0].pose.centre = {-0.8, 0, 0};  // reaches out of the ball
  spec.inner[1].pose.centre = {0.45, 0, 0};
  CHECK_THROWS_WITH(run_vsdm(model, spec, quick_options()), Catch::Contains("inside the outer target"));
}

TEST_CASE("vsdm pipeline refuses a model with an inverted tet", "[vsdm_pipeline]") {
  TetMesh model = block_model(6, {});
  const std::vector<Triangle> b = MeshTopology::build(model).boundary_triangles();
  glue_tet(model, b[0], -0.05, 1);
  CHECK_THROWS_WITH(run_vsdm(model, unit_ball({}), quick_options()), Catch::Contains("untangle"));
}

TEST_CASE("vsdm pipeline maps onto a given ellipsoid at any position and scale", "[vsdm_pipeline]") {
  const TetMesh model = block_model(6, {{2, 3, 2, 3, 2, 3, 12}});
  VolumeTargetSpec spec = unit_ball({{12}});
  spec.sphere = false;
  spec.outer.centre = {100, -50, 7};
  spec.outer.axes = {80, 60, 50};
  const VsdmResult r = run_vsdm(model, spec, quick_options());
  CHECK(r.alignment.to == spec.outer.centre);
  REQUIRE(r.all_positive);
  const std::unique_ptr<TargetSurface> outer = make_outer_target(spec);
  const MeshTopology topo = MeshTopology::build(model);
  const VertexClasses vc = classify_vertices(model, topo, {{12}});
  for (std::size_t v = 0; v < model.points.size(); ++v)
    if (vc.cls[v] == VertexClass::Oms) CHECK(outer->distance(r.mapped.points[v]) <= 1e-9 * 80);
  // e_d in the model's units (the cube has size 1, the target ~100).
  REQUIRE(r.table.e_d.size() == 1);
  CHECK(r.table.e_d[0].e_d < 0.1);
}

TEST_CASE("outside tets with four vertices on a structure's surface are counted", "[vsdm_pipeline]") {
  // A convex block has none; a C-shaped one has them in its gap: the cells
  // between its two arms touch the structure on both sides.
  // Independent rule: a vertex is on the structure's surface when it is in
  // a tet of the structure and in a tet outside it (the block does not
  // reach the boundary).
  auto direct = [](const TetMesh& m) {
    std::vector<std::uint8_t> in(m.points.size(), 0), out(m.points.size(), 0);
    for (std::size_t t = 0; t < m.tets.size(); ++t)
      for (const std::int32_t v : m.tets[t]) (m.labels[t] == 12 ? in : out)[v] = 1;
    std::size_t n = 0;
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
      if (m.labels[t] == 12) continue;
      bool all = true;
      for (const std::int32_t v : m.tets[t]) all = all && in[v] && out[v];
      n += all;
    }
    return n;
  };
  const TetMesh convex = block_model(6, {{2, 3, 2, 3, 2, 3, 12}});
  CHECK(vsdm::find_chords(convex, MeshTopology::build(convex), {{12}}).four_ims_outside == std::vector<std::size_t>{0});
  CHECK(direct(convex) == 0);
  const TetMesh c = c_shaped_model();
  const std::vector<std::size_t> n = vsdm::find_chords(c, MeshTopology::build(c), {{12}}).four_ims_outside;
  CHECK(n[0] >= 24);  // at least the 6 tets of each of the 4 gap cells
  CHECK(n[0] == direct(c));
}

TEST_CASE("v5-v7 are attempted again while v7 leaves non-positive tets, and the best attempt is kept",
          "[vsdm_pipeline]") {
  // The C-shaped structure: v7 cannot repair it, so every attempt runs.
  const TetMesh model = c_shaped_model();
  const VolumeTargetSpec spec = unit_ball({{12}});
  VsdmOptions o = quick_options();
  o.inner_attempts = 3;
  StageLog log;
  log.attach(o);
  const auto& [names, titles, bad, moves, points] = log;
  const VsdmResult r = run_vsdm(model, spec, o);
  std::vector<std::size_t> v5;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == "v5") v5.push_back(i);
  REQUIRE(!v5.empty());
  REQUIRE(names.size() > v5[0] + 2);
  REQUIRE(bad[v5[0] + 2] > 0);  // the first attempt's v7 fails here, or this test tests nothing
  // Three attempts unless one certified; each starts from the state after v4.
  // Within one: v6, v7; when v7 leaves tets, the side check (a v6 of its
  // own, from the first v6's positions) and v7 again, and when that leaves
  // no fewer, a v7 entry restoring the first v7.
  const std::size_t i4 = static_cast<std::size_t>(std::find(names.begin(), names.end(), "v4") - names.begin());
  const MeshTopology model_topo = MeshTopology::build(model);
  std::size_t best = SIZE_MAX;
  std::vector<std::size_t> ends;  // each attempt's last stage
  for (std::size_t a = 0; a < v5.size(); ++a) {
    const std::size_t i = v5[a];
    REQUIRE(names.size() > i + 2);
    CHECK(names[i + 1] == "v6");
    CHECK(names[i + 2] == "v7");
    std::size_t end = i + 2, left = bad[i + 2];
    if (bad[i + 2] > 0) {
      REQUIRE(names.size() > i + 4);
      CHECK(names[i + 3] == "v6");
      CHECK(titles[i + 3].rfind("side check", 0) == 0);
      // It starts from the first v6's positions: what differs is what it moved.
      std::size_t differ = 0;
      for (std::size_t v = 0; v < points[i + 1].size(); ++v) differ += points[i + 1][v] != points[i + 3][v];
      CHECK(differ == moves[i + 3]);
      CHECK(names[i + 4] == "v7");
      end = i + 4;
      left = std::min(bad[i + 2], bad[i + 4]);
      if (bad[i + 4] >= bad[i + 2]) {
        REQUIRE(names.size() > i + 5);
        CHECK(names[i + 5] == "v7");
        CHECK(titles[i + 5].rfind("kept: v7 from v6 without the side check", 0) == 0);
        CHECK(points[i + 5] == points[i + 2]);
        end = i + 5;
      }
    }
    CHECK(bad[end] == left);
    ends.push_back(end);
    best = std::min(best, left);
  }
  CHECK((v5.size() == 3 || bad[ends.back()] == 0));
  CHECK(v5.size() >= 2);
  // Attempts differ (other mSDM seeds) but start alike: the PCA targets
  // after v4 are the same.
  CHECK(points[v5[0]] != points[v5[1]]);
  // What v8 starts from is the best attempt's v7 (restored when an earlier
  // attempt was better: then a last "v7" entry holds it).
  const std::size_t i8 = static_cast<std::size_t>(std::find(names.begin(), names.end(), "v8") - names.begin());
  REQUIRE(i8 < names.size());
  CHECK(names[i8 - 1] == "v7");
  CHECK(bad[i8 - 1] == best);
  bool from_an_attempt = false;
  for (const std::size_t e : ends) from_an_attempt |= points[e] == points[i8 - 1] && bad[e] == best;
  CHECK(from_an_attempt);
  // After a v8 at `k` - 1 that leaves tets, the final corrections: per round
  // v7 from the last v8's output; when it lowers nothing, a "v8" entry
  // holding that output again; then v8 in another order (not after the
  // last round's undone correction). The count never rises, and the map
  // handed on is a v8 output. Returns the index past the last round.
  std::size_t rounds = 0, last_bad = 0;
  std::vector<Point3> last_v8;
  // A stage entry at `k` that puts an earlier state back: its name, the
  // start of its title, the positions and the count.
  const auto restores = [&](std::size_t k, const std::string& name, const std::string& title,
                            const std::vector<Point3>& p, std::size_t count) {
    REQUIRE(k < names.size());
    CHECK(names[k] == name);
    CHECK(titles[k].rfind(title, 0) == 0);
    CHECK(points[k] == p);
    CHECK(bad[k] == count);
  };
  const auto finals = [&](std::size_t k) {
    rounds = 0;
    last_bad = bad[k - 1];
    last_v8 = points[k - 1];
    while (k < names.size() && titles[k].find("again from v8's output") != std::string::npos) {
      REQUIRE(names[k] == "v7");
      CHECK(bad[k] <= last_bad);
      ++rounds;
      const bool undone = bad[k] >= last_bad;
      ++k;
      if (undone) {
        restores(k, "v8", "kept: v8's output", last_v8, last_bad);
        ++k;
        if (rounds == o.final_corrections) break;
      }
      REQUIRE(k < names.size());
      CHECK(names[k] == "v8");
      CHECK(titles[k].find("again, after the correction of round " + std::to_string(rounds)) != std::string::npos);
      CHECK(bad[k] <= bad[k - 1]);
      last_bad = bad[k];
      last_v8 = points[k];
      ++k;
      if (last_bad == 0) break;
    }
    return k;
  };
  REQUIRE(bad[i8] > 0);
  std::size_t k = finals(i8 + 1);
  CHECK(rounds == o.final_corrections);  // the gap's tets cannot all go: every round runs
  const std::size_t first_left = last_bad;
  const std::vector<Point3> first_map = last_v8;
  // Then, as tets are left, the global untangling from each attempt in
  // turn: a v7 entry holding the attempt's end state again, the untangling
  // (a v6 of its own, from that attempt's v6 positions, moving free
  // vertices only and never raising v6's count) and v7 again, and when that
  // leaves no fewer, a v7 entry restoring the attempt's end state.
  std::size_t untangled_best = SIZE_MAX;
  std::vector<std::size_t> untangled_ends;
  for (std::size_t a = 0; a < v5.size() && k < names.size() && names[k] == "v7" &&
                          titles[k].rfind("global untangling from attempt", 0) == 0;
       ++a) {
    restores(k, "v7", "global untangling from attempt " + std::to_string(a + 1) + " ", points[ends[a]], bad[ends[a]]);
    const std::size_t u = k + 1, v6 = v5[a] + 1;
    REQUIRE(names.size() > u + 1);
    CHECK(names[u] == "v6");
    CHECK(titles[u].rfind("global untangling", 0) == 0);
    CHECK(bad[u] <= bad[v6]);
    if (moves[u] == 0) CHECK(points[u] == points[v6]);  // not kept: v6's positions, bit for bit
    else CHECK(bad[u] < bad[v6]);
    std::size_t moved_oms = 0;
    for (std::size_t v = 0; v < points[v6].size(); ++v)
      moved_oms += model_topo.on_boundary(static_cast<std::int32_t>(v)) && points[v6][v] != points[u][v];
    CHECK(moved_oms == 0);
    CHECK(names[u + 1] == "v7");
    std::size_t end = u + 1, left = bad[u + 1];
    if (bad[u + 1] >= bad[ends[a]]) {
      restores(u + 2, "v7", "kept: v7 without the global untangling", points[ends[a]], bad[ends[a]]);
      end = u + 2;
      left = bad[ends[a]];
    }
    untangled_ends.push_back(end);
    untangled_best = std::min(untangled_best, left);
    k = end + 1;
    if (left == 0) break;
  }
  REQUIRE(!untangled_ends.empty());  // tets were left, so the untangling ran
  CHECK((untangled_ends.size() == ends.size() || bad[untangled_ends.back()] == 0));
  // Then v8 from the best of them (a v7 entry holding it when it was not
  // the last), the final corrections again, and the map that leaves fewer.
  REQUIRE(k < names.size());
  if (names[k] == "v7") {
    CHECK(titles[k].find("untangled attempts of v5-v7 kept") != std::string::npos);
    ++k;
  }
  REQUIRE(k < names.size());
  CHECK(names[k] == "v8");
  CHECK(bad[k - 1] == untangled_best);
  bool from_untangled = false;
  for (const std::size_t e : untangled_ends) from_untangled |= points[e] == points[k - 1] && bad[e] == untangled_best;
  CHECK(from_untangled);
  const std::size_t j8 = k;
  k = finals(k + 1);
  const bool untangled_kept = last_bad < first_left;
  const std::size_t second_left = last_bad, second_from = bad[j8];
  if (!untangled_kept) {
    restores(k, "v8", "kept: the map without the global untangling", first_map, first_left);
    ++k;
    last_bad = first_left;
  }
  CHECK(k == names.size());
  CHECK(names.back() == "v8");
  CHECK(r.table.inverted == last_bad);
  CHECK(r.mapped.points == points.back());
  // Table 1: "before v8" is the state the kept map's first v8 started from
  // (after v7), "after v8" its last v8's, whatever the rounds between. The figures are
  // shares of tets and of the total volume, so the alignment's similarity
  // does not change them; one tet's share of slack for rounding at the
  // thresholds.
  const auto figures = [&](const std::vector<Point3>& p) {
    TetMesh m = model;
    m.points = p;
    return vsdm::volume_distortion(model, m);
  };
  const double one_tet = 100.0 / static_cast<double>(model.tets.size());
  const vsdm::VolumeDistortion after_v7 = figures(points[(untangled_kept ? j8 : i8) - 1]), last = figures(points.back());
  CHECK(std::abs(r.table.before_v8.r_angle - after_v7.r_angle) <= one_tet);
  CHECK(std::abs(r.table.before_v8.r_vol - after_v7.r_vol) <= one_tet);
  CHECK(std::abs(r.table.after_v8.r_angle - last.r_angle) <= one_tet);
  CHECK(std::abs(r.table.after_v8.r_vol - last.r_vol) <= one_tet);
  CHECK(i4 < v5[0]);
  CHECK(!r.all_positive);  // and it says so, naming the tool that removes the cause
  CHECK(r.chords.four_ims_outside[0] >= 24);
  CHECK(r.failure.find("vsdm prepare removes them") != std::string::npos);
  CHECK(r.failure.find("and " + std::to_string(o.final_corrections) + " rounds of final corrections (" +
                       std::to_string(untangled_kept ? second_from : bad[i8]) + " -> " + std::to_string(last_bad) +
                       ";") != std::string::npos);
  CHECK(r.failure.find(untangled_kept ? "; then the global untangling from each attempt's v6 took them from " +
                                            std::to_string(first_left) + " to " + std::to_string(second_left)
                                      : "; then the global untangling from each attempt's v6 left " +
                                            std::to_string(second_left) + ", no fewer than the " +
                                            std::to_string(first_left) + " without it, so the map without it is kept") !=
                   std::string::npos);
  bool noted = false;
  for (const std::string& n : r.stages.front().notes) noted |= n.find("vsdm prepare removes both") != std::string::npos;
  CHECK(noted);
  // One attempt: one v5. No final corrections and no untangling: nothing after v8.
  VsdmOptions one = quick_options();
  one.inner_attempts = 1;
  one.final_corrections = 0;
  one.global_untangle = false;
  std::size_t n5 = 0;
  std::vector<std::string> after_v8;
  one.on_stage = [&](const VsdmStage& st, const TetMesh&) {
    n5 += st.name == "v5";
    if (!after_v8.empty() || st.name == "v8") after_v8.push_back(st.name);
  };
  run_vsdm(model, spec, one);
  CHECK(n5 == 1);
  CHECK(after_v8 == std::vector<std::string>{"v8"});
  // Without the side check: v5, v6, v7 per attempt, and no side check.
  VsdmOptions paper = quick_options();
  paper.inner_attempts = 2;
  paper.side_check = false;
  paper.global_untangle = false;
  std::vector<std::string> seq;
  paper.on_stage = [&](const VsdmStage& st, const TetMesh&) {
    if (st.name == "v5" || st.name == "v6" || st.name == "v7") seq.push_back(st.name);
    CHECK(st.title.find("side check") == std::string::npos);
    CHECK(st.title.find("global untangling") == std::string::npos);
  };
  run_vsdm(model, spec, paper);
  REQUIRE(seq.size() >= 3);
  for (std::size_t k = 0; k + 2 < seq.size() && seq[k] == "v5"; k += 3) {
    CHECK(seq[k + 1] == "v6");
    CHECK(seq[k + 2] == "v7");
  }
}

TEST_CASE("the global untangling is a last resort after the final corrections, and its map is kept when it leaves fewer",
          "[vsdm_pipeline]") {
  // The C-shaped structure of the test above, one attempt and no final
  // rounds, with a starved correction (20,000 units, no growth, no retry):
  // v7 leaves tets from v6's output, and leaves fewer from the untangled
  // one, so the last resort's map is kept. With the default budgets it
  // leaves as many (the test above).
  const TetMesh model = c_shaped_model();
  const VolumeTargetSpec spec = unit_ball({{12}});
  VsdmOptions o = quick_options();
  o.inner_attempts = 1;
  o.final_corrections = 0;
  o.side_check = false;
  o.correction_budget.work = 20'000;
  o.correction_work_per_tet = 0;
  o.correction_retry_max_left = 0;
  StageLog log;
  log.attach(o);
  const auto& [names, titles, bad, moves, points] = log;
  const VsdmResult r = run_vsdm(model, spec, o);
  const std::size_t i8 = static_cast<std::size_t>(std::find(names.begin(), names.end(), "v8") - names.begin());
  REQUIRE(i8 + 4 < names.size());
  REQUIRE(bad[i8] > 0);
  // v7's output again, the untangling from v6's, v7, then v8.
  CHECK(names[i8 + 1] == "v7");
  CHECK(titles[i8 + 1].rfind("global untangling from attempt 1 ", 0) == 0);
  CHECK(points[i8 + 1] == points[i8 - 1]);
  CHECK(names[i8 + 2] == "v6");
  CHECK(titles[i8 + 2].rfind("global untangling", 0) == 0);
  CHECK(names[i8 + 3] == "v7");
  REQUIRE(bad[i8 + 3] < bad[i8 - 1]);  // the untangled start is better here, or this test tests nothing
  CHECK(names[i8 + 4] == "v8");
  CHECK(i8 + 5 == names.size());  // kept: no entry restores the first map
  REQUIRE(bad.back() < bad[i8]);
  CHECK(r.table.inverted == bad.back());
  CHECK(r.mapped.points == points.back());
  CHECK(r.failure.find("then the global untangling from each attempt's v6 took them from " + std::to_string(bad[i8]) +
                       " to " + std::to_string(bad.back())) != std::string::npos);
  // Table 1 is the kept map's: "before v8" from the state its v8 started
  // from, "after v8" from its output (one tet's share of slack).
  const auto figures = [&](const std::vector<Point3>& p) {
    TetMesh m = model;
    m.points = p;
    return vsdm::volume_distortion(model, m);
  };
  const double one_tet = 100.0 / static_cast<double>(model.tets.size());
  const vsdm::VolumeDistortion start = figures(points[i8 + 3]), last = figures(points.back());
  CHECK(std::abs(r.table.before_v8.r_angle - start.r_angle) <= one_tet);
  CHECK(std::abs(r.table.before_v8.r_vol - start.r_vol) <= one_tet);
  CHECK(std::abs(r.table.after_v8.r_angle - last.r_angle) <= one_tet);
  CHECK(std::abs(r.table.after_v8.r_vol - last.r_vol) <= one_tet);
  // Without it (--no-untangle) the map is the first v8's output, bit for
  // bit: the steps before the last resort do not depend on it.
  VsdmOptions off = o;
  off.global_untangle = false;
  off.on_stage = nullptr;
  const VsdmResult without = run_vsdm(model, spec, off);
  CHECK(without.mapped.points == points[i8]);
  CHECK(without.table.inverted == bad[i8]);
  CHECK(without.failure.find("global untangling") == std::string::npos);
}
