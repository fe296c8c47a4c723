// vsdm map end to end, run as a user runs it: phantoms with one and two
// inner structures onto the unit sphere, checked against independent
// evidence (the GMP rational orientation of every tet of the file, the
// distances of its vertices to the targets) and against recorded baselines;
// determinism; bad input with clear errors and distinct exit codes.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/run_vsdm.h"
#include "tests/support/temp_dir.h"

#include "tests/support/exact_oracle.h"
#include "tests/support/labelled_cube.h"
#include "io/common/file_util.h"
#include "io/mesh/mesh_io.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"

namespace fs = std::filesystem;

using vsdm::test::Run;
using vsdm::test::TempDir;
using vsdm::test::run;

namespace {

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Every number of "key": [...] or "key": x occurrences, in order.
std::vector<double> json_numbers_of(const std::string& json, const std::string& key) {
  std::vector<double> out;
  const std::regex re("\"" + key + "\"\\s*:\\s*(-?[0-9.eE+-]+)");
  for (auto it = std::sregex_iterator(json.begin(), json.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[1]));
  return out;
}

double json_number(const std::string& json, const std::string& key) {
  const std::vector<double> v = json_numbers_of(json, key);
  REQUIRE(!v.empty());
  return v.front();
}

// The r_angle / r_vol after v8 in a report (the second occurrence: the
// first is before v8).
double after_v8(const std::string& json, const std::string& key) {
  const std::vector<double> v = json_numbers_of(json, key);
  REQUIRE(v.size() >= 2);
  return v[1];
}

const char* kTwoAuto =
    "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
    " \"inner\": [{\"label\": 12, \"shape\": \"auto\"}, {\"label\": 51, \"shape\": \"auto\"}]}\n";

// The independent checks of a certified map: the same tets and labels as
// the model, every tet positive by GMP rationals, every boundary vertex on
// the unit sphere.
void check_map_file(const std::string& model_path, const std::string& out_path) {
  const vsdm::TetMesh model = vsdm::read_mesh(model_path);
  const vsdm::TetMesh out = vsdm::read_mesh(out_path);
  REQUIRE(out.points.size() == model.points.size());
  CHECK(out.tets == model.tets);
  CHECK(out.labels == model.labels);
  std::size_t not_positive = 0;
  for (const auto& t : out.tets)
    not_positive += vsdm::test::rational_orientation(out.points[t[0]], out.points[t[1]], out.points[t[2]],
                                                      out.points[t[3]]) != vsdm::Sign::Positive;
  CHECK(not_positive == 0);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(out);
  double worst = 0;
  for (std::size_t v = 0; v < out.points.size(); ++v)
    if (topo.on_boundary(static_cast<std::int32_t>(v))) {
      const vsdm::Point3& p = out.points[v];
      worst = std::max(worst, std::fabs(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1.0));
    }
  CHECK(worst <= 1e-12);
}

}  // namespace

TEST_CASE("vsdm map certifies the default phantom with two automatic inner targets", "[cli][map]") {
  TempDir d;
  REQUIRE(run("phantom " + (d / "p.mesh") + " --quiet").status == 0);
  write(d / "t.json", kTwoAuto);
  const Run r = run("map " + (d / "p.mesh") + " --target " + (d / "t.json") + " -o " + (d / "m.mesh") + " --report " +
                    (d / "r.json") + " --vtu " + (d / "m.vtu"));
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("Table 1") != std::string::npos);
  CHECK(r.output.find("verdict    CERTIFIED") != std::string::npos);
  check_map_file(d / "p.mesh", d / "m.mesh");
  CHECK(run("check " + (d / "m.mesh") + " --quiet").status == 0);
  const std::string rep = vsdm::read_file(d / "r.json");
  CHECK(json_number(rep, "it_after_v8") == 0);
  // Baselines recorded on this phantom (seed 1, 12 sweeps, chords split):
  // r_angle 80.9 %, r_vol 80.9 % after v8, e_d 0.22 and 0.27 mm. The paper:
  // 78.1 % and 75.7 %.
  const double ra = after_v8(rep, "r_angle_percent"), rv = after_v8(rep, "r_vol_percent");
  CHECK(ra >= 78.1);
  CHECK(rv >= 75.7);
  CHECK(ra == Approx(80.9).margin(3.0));
  CHECK(rv == Approx(80.9).margin(3.0));
  const std::vector<double> ed = json_numbers_of(rep, "e_d");
  REQUIRE(ed.size() == 2);
  for (const double e : ed) {
    CHECK(e > 0);
    CHECK(e < 1.0);  // mm; the phantom's cells are about 13 mm
  }
  // The .vtu carries the per-tet fields.
  const std::string vtu = vsdm::read_file(d / "m.vtu");
  for (const char* f : {"e_angle", "e_vol", "label", "class"}) CHECK(vtu.find(std::string("Name=\"") + f + "\"") != std::string::npos);

  // The same map, read as a labelled target tet mesh: its boundary is the
  // unit sphere and its putamen regions the two ellipsoids.
  const Run t = run("map " + (d / "p.mesh") + " --target " + (d / "m.mesh") + " -o " + (d / "m2.mesh") + " --quiet");
  INFO(t.output);
  CHECK(t.status == 0);
  check_map_file(d / "p.mesh", d / "m2.mesh");
}

TEST_CASE("vsdm map with one inner structure gives the same bytes at 1 2 and 4 threads and certifies each", "[cli][map]") {
  TempDir d;
  REQUIRE(run("phantom " + (d / "p.mesh") + " --seed 3 --quiet").status == 0);
  write(d / "t.json", "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
                      " \"inner\": [{\"label\": 51, \"shape\": \"auto\"}]}\n");
  const std::string base = "map " + (d / "p.mesh") + " --target " + (d / "t.json") + " --quiet --seed 7 -o ";
  // The default (every core), then 1, 2 and 4 threads: certified each time
  // (exit 0, the file checked here independently) and the same bytes.
  const Run a = run(base + (d / "a.mesh") + " --report " + (d / "a.json"));
  CHECK(a.status == 0);
  check_map_file(d / "p.mesh", d / "a.mesh");
  const std::string bytes = vsdm::read_file(d / "a.mesh");
  // v9 ran and moved vertices (its colours are among what must not depend
  // on the threads).
  std::smatch v9;
  const std::string report = vsdm::read_file(d / "a.json");
  REQUIRE(std::regex_search(report, v9, std::regex("\"name\": \"v9\"[^{]*\"moves\": ([0-9]+)")));
  CHECK(std::stoul(v9[1]) > 0);
  for (const int threads : {1, 2, 4}) {
    const std::string out = d / ("t" + std::to_string(threads) + ".mesh");
    const std::string rep = d / ("t" + std::to_string(threads) + ".json");
    const Run r = run(base + out + " --threads " + std::to_string(threads) + " --report " + rep);
    INFO(threads << " threads: " << r.output);
    CHECK(r.status == 0);
    check_map_file(d / "p.mesh", out);
    CHECK(vsdm::read_file(out) == bytes);
    // The report names the threads used.
    CHECK(json_number(vsdm::read_file(rep), "threads") == threads);
  }
  // The same seed twice: the same bytes (the determinism of one thread count).
  const Run again = run(base + (d / "again.mesh") + " --threads 2");
  CHECK(again.status == 0);
  CHECK(vsdm::read_file(d / "again.mesh") == bytes);
}

TEST_CASE("vsdm map refuses bad input with clear errors", "[cli][map]") {
  TempDir d;
  REQUIRE(run("phantom " + (d / "p.mesh") + " --quiet").status == 0);
  const std::string p = d / "p.mesh";
  // A label that does not exist: exit 3, naming it and the labels present.
  write(d / "t99.json", "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
                        " \"inner\": [{\"label\": 99, \"shape\": \"auto\"}]}\n");
  Run r = run("map " + p + " --target " + (d / "t99.json") + " -o " + (d / "o.mesh"));
  CHECK(r.status == 3);
  CHECK(r.output.find("label 99") != std::string::npos);
  CHECK(r.output.find("labels present: 1, 12, 51") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "o.mesh"));
  // Given inner ellipsoids that overlap: exit 3.
  write(d / "over.json",
        "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n \"inner\": [\n"
        "  {\"label\": 12, \"shape\": {\"type\": \"ellipsoid\", \"center\": [-0.1, 0, 0], \"axes\": [0.3, 0.2, 0.2]}},\n"
        "  {\"label\": 51, \"shape\": {\"type\": \"ellipsoid\", \"center\": [0.1, 0, 0], \"axes\": [0.3, 0.2, 0.2]}}]}\n");
  r = run("map " + p + " --target " + (d / "over.json") + " -o " + (d / "o.mesh"));
  CHECK(r.status == 3);
  CHECK(r.output.find("do not fit") != std::string::npos);
  // A target file that is not a target: exit 4 with file:line.
  write(d / "bad.json", "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
                        " \"inner\": [{\"label\": 12, \"shape\": \"round\"}]}\n");
  r = run("map " + p + " --target " + (d / "bad.json") + " -o " + (d / "o.mesh"));
  CHECK(r.status == 4);
  CHECK(r.output.find("bad.json:2") != std::string::npos);
  write(d / "neg.json", "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": -1}}\n");
  r = run("map " + p + " --target " + (d / "neg.json") + " -o " + (d / "o.mesh"));
  CHECK(r.status == 4);
  CHECK(r.output.find("positive radius") != std::string::npos);
  // Usage: no target, output over the input.
  CHECK(run("map " + p + " -o " + (d / "o.mesh")).status == 2);
  CHECK(run("map " + p + " --target " + (d / "t99.json") + " -o " + p).status == 2);
  CHECK_FALSE(fs::exists(d / "o.mesh"));

  // An IMS touching the outer surface, and a torus: exit 3.
  vsdm::CubeMeshOptions c;
  c.n = 6;
  vsdm::TetMesh touching = vsdm::make_cube_mesh(c);
  for (std::size_t t = 0; t < touching.tets.size(); ++t) {
    double x = 0;
    for (const auto v : touching.tets[t]) x += touching.points[v][0] / 4;
    if (x < 0.34) touching.labels[t] = 12;
  }
  vsdm::write_mesh(d / "touch.mesh", touching);
  write(d / "t12.json", "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
                        " \"inner\": [{\"label\": 12, \"shape\": \"auto\"}]}\n");
  r = run("map " + (d / "touch.mesh") + " --target " + (d / "t12.json") + " -o " + (d / "o.mesh"));
  CHECK(r.status == 3);
  CHECK(r.output.find("outer") != std::string::npos);
  c.keep_cell = [](int i, int j, int) { return !(i >= 2 && i <= 3 && j >= 2 && j <= 3); };
  vsdm::write_mesh(d / "torus.mesh", vsdm::make_cube_mesh(c));
  write(d / "ball.json", "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1}}\n");
  r = run("map " + (d / "torus.mesh") + " --target " + (d / "ball.json") + " -o " + (d / "o.mesh"));
  CHECK(r.status == 3);
  CHECK(r.output.find("genus") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "o.mesh"));
}

// A jittered cube of n^3 cells holding a cube of label 2 under a shell one
// cell thick, written to d/c.mesh, and d/t.json mapping it onto the unit
// ball with an automatic inner target: the map command both tests below
// run, without v9.
static std::string cube_in_cube(const TempDir& d, int n) {
  vsdm::CubeMeshOptions c;
  c.n = n;
  c.jitter = 0.1;
  vsdm::TetMesh m = vsdm::make_cube_mesh(c);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    vsdm::Point3 g{0, 0, 0};
    for (const auto v : m.tets[t])
      for (int k = 0; k < 3; ++k) g[k] += m.points[v][k] / 4;
    if (std::min({g[0], g[1], g[2]}) > 1.0 / n && std::max({g[0], g[1], g[2]}) < (n - 1.0) / n) m.labels[t] = 2;
  }
  vsdm::write_mesh(d / "c.mesh", m);
  write(d / "t.json", "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
                      " \"inner\": [{\"label\": 2, \"shape\": \"auto\"}]}\n");
  return "map " + (d / "c.mesh") + " --target " + (d / "t.json") + " --quality-passes 0";
}

// cube_in_cube(d, n) mapped twice, with the default options (a.mesh, a.json)
// and with `flag` added (b.mesh, b.json): each run and its report.
struct MapPair {
  std::string common;  // the map command without -o, --report and the flag
  Run plain, flagged;
  std::string plain_json, flagged_json;
};
static MapPair map_with_and_without(const TempDir& d, int n, const std::string& flag) {
  MapPair m;
  const std::string& common = m.common = cube_in_cube(d, n);
  m.plain = run(common + " -o " + (d / "a.mesh") + " --report " + (d / "a.json"));
  m.flagged = run(common + " -o " + (d / "b.mesh") + " --report " + (d / "b.json") + " " + flag);
  m.plain_json = vsdm::read_file(d / "a.json");
  m.flagged_json = vsdm::read_file(d / "b.json");
  return m;
}

TEST_CASE("vsdm map --no-shell-fit keeps the inner target where PCA places it", "[cli][map]") {
  // A cube holding a cube under a shell one cell thick: shallow (the
  // shell's need, distance x S/V = 1 x 6 / 14, below 0.5), so v5 fits the
  // automatic target to the shell's room unless told not to.
  TempDir d;
  const MapPair m = map_with_and_without(d, 16, "--no-shell-fit");
  const Run &fit = m.plain, &pca = m.flagged;
  INFO(fit.output);
  INFO(pca.output);
  const std::string &rf = m.plain_json, &rp = m.flagged_json;
  CHECK(rf.find("\"inner_shell_fit\": true") != std::string::npos);
  CHECK(rp.find("\"inner_shell_fit\": false") != std::string::npos);
  // Both start from the same PCA placement (v5's first note); the fit moves
  // the target, --no-shell-fit keeps it.
  const std::regex pca_centre("LT 0 \\(labels 2\\): PCA of [0-9]+ IMS vertices, centre \\(([-0-9.e]+), ([-0-9.e]+), ([-0-9.e]+)\\)");
  std::smatch a, b;
  REQUIRE(std::regex_search(fit.output, a, pca_centre));
  REQUIRE(std::regex_search(pca.output, b, pca_centre));
  CHECK(a[1] == b[1]);
  CHECK(fit.output.find("centre moved by") != std::string::npos);
  CHECK(pca.output.find("centre moved by") == std::string::npos);
  // The poses in the reports differ (the fit moved the centre by 0.03 and
  // changed a semi-axis by 0.78 when this was written).
  const auto poses = [](const std::string& json) {
    const std::size_t at = json.find("\"inner_targets\"");
    REQUIRE(at != std::string::npos);
    return json.substr(at, json.find(']', json.find("\"axes\"", at)) - at);
  };
  CHECK(poses(rf) != poses(rp));
}

TEST_CASE("vsdm map --no-side-check is in the report's options and turns the side check off", "[cli][map]") {
  TempDir d;
  const MapPair m = map_with_and_without(d, 12, "--no-side-check");
  INFO(m.plain.output);
  INFO(m.flagged.output);
  const std::string &ron = m.plain_json, &roff = m.flagged_json;
  CHECK(ron.find("\"side_check\": true") != std::string::npos);
  CHECK(roff.find("\"side_check\": false") != std::string::npos);
  // The side check runs only where v7 leaves tets (tests/mapping/pipeline
  // checks that); with the flag it never does.
  CHECK(roff.find("side check") == std::string::npos);
}

TEST_CASE("vsdm map --no-untangle is in the report's options and turns the global untangling off", "[cli][map]") {
  TempDir d;
  const MapPair m = map_with_and_without(d, 12, "--no-untangle");
  INFO(m.plain.output);
  INFO(m.flagged.output);
  CHECK(m.plain_json.find("\"global_untangle\": true") != std::string::npos);
  CHECK(m.flagged_json.find("\"global_untangle\": false") != std::string::npos);
  // It runs only where v7 still leaves tets after the side check
  // (tests/mapping/pipeline checks that); with the flag it never does.
  CHECK(m.flagged_json.find("global untangling") == std::string::npos);
  CHECK(m.flagged.output.find("global untangling") == std::string::npos);
}

TEST_CASE("vsdm map --final-corrections is in the report's options, and its range is checked", "[cli][map]") {
  TempDir d;
  const MapPair m = map_with_and_without(d, 12, "--final-corrections 0");
  INFO(m.plain.output);
  INFO(m.flagged.output);
  REQUIRE(m.plain.status == 0);
  REQUIRE(m.flagged.status == 0);
  CHECK(m.plain_json.find("\"final_corrections\": 4") != std::string::npos);
  CHECK(m.flagged_json.find("\"final_corrections\": 0") != std::string::npos);
  // A map that certifies after v8 runs no final correction: the same bytes.
  CHECK(vsdm::read_file(d / "a.mesh") == vsdm::read_file(d / "b.mesh"));
  const Run bad = run(m.common + " -o " + (d / "z.mesh") + " --final-corrections 101");
  INFO(bad.output);
  CHECK(bad.status == 2);
  CHECK(bad.output.find("final-corrections") != std::string::npos);
  CHECK(!fs::exists(d / "z.mesh"));
}

TEST_CASE("vsdm map says why a map does not certify, in the text and in the JSON report", "[cli][map]") {
  // A C-shaped structure (two columns and a bridge in a 6^3 cube): the tets
  // in its gap have four IMS vertices, so no stage can make them all
  // positive (the pipeline test's model), and no vertex there is sharp.
  TempDir d;
  const vsdm::TetMesh m = vsdm::test::labelled_cube(6, [](int i, int j, int k) {
    const bool column = (i == 1 || i == 3) && j >= 2 && j <= 3 && k >= 2 && k <= 4;
    const bool bridge = i == 2 && j >= 2 && j <= 3 && k == 4;
    return column || bridge ? 12 : 1;
  });
  vsdm::write_mesh(d / "c.mesh", m);
  write(d / "t.json", "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
                      " \"inner\": [{\"label\": 12, \"shape\": \"auto\"}]}\n");
  const Run r = run("map " + (d / "c.mesh") + " --target " + (d / "t.json") + " -o " + (d / "o.mesh") + " --report " +
                    (d / "r.json") + " --inner-attempts 1 --final-corrections 1");
  INFO(r.output);
  CHECK(r.status == 1);
  const std::string why = "non-positive tets are left after v8 (see the v3/v7 notes) and 1 round of final corrections";
  CHECK(r.output.find("  why        ") != std::string::npos);
  CHECK(r.output.find(why) != std::string::npos);
  CHECK(r.output.find("vsdm prepare removes them") != std::string::npos);
  CHECK(r.output.find("such tips") == std::string::npos);  // no tet left at a sharp tip
  const std::string json = vsdm::read_file(d / "r.json");
  CHECK(json.find("\"certified\": false") != std::string::npos);
  const std::size_t at = json.find("\"why\": \"");
  REQUIRE(at != std::string::npos);
  CHECK(json.find(why, at) != std::string::npos);
  CHECK(json.find("vsdm prepare removes them", at) != std::string::npos);
  CHECK(json.find("\"exit_code\": 1") != std::string::npos);
  // A certified map's report has an empty reason.
  const Run ok = run(cube_in_cube(d, 6) + " -o " + (d / "k.mesh") + " --report " + (d / "k.json"));
  INFO(ok.output);
  REQUIRE(ok.status == 0);
  CHECK(vsdm::read_file(d / "k.json").find("\"why\": \"\"") != std::string::npos);
  CHECK(ok.output.find("  why        ") == std::string::npos);
}
