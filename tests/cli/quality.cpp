// Quality of maps, run as a user runs vsdm (issue 13, docs/quality.md): the
// default phantom's map meets the usable-map floors, and what vsdm check
// --quality --model reports agrees with figures computed here independently
// of the library's metrics (volumes from GMP rational determinants, the
// float32 rounding by the hardware cast and the signs of the rounded tets by
// GMP rationals).
#include <cmath>
#include <regex>
#include <string>

#include <catch2/catch.hpp>

#include "io/common/file_util.h"
#include "io/mesh/mesh_io.h"
#include "kernel/mesh/topology.h"
#include "tests/support/exact_oracle.h"
#include "tests/support/run_vsdm.h"
#include "tests/support/temp_dir.h"

using vsdm::Point3;
using vsdm::TetMesh;
using vsdm::test::run;
using vsdm::test::TempDir;

namespace {

const char* kTwoAuto =
    "{\"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
    " \"inner\": [{\"label\": 12, \"shape\": \"auto\"}, {\"label\": 51, \"shape\": \"auto\"}]}\n";

// The figures of the floors, computed here.
struct Floors {
  double min_volume_share = INFINITY;   // over the tets
  double min_area_share = INFINITY;     // over the outer and both structure surfaces
  double min_mean_ratio = INFINITY, model_min_mean_ratio = INFINITY;
  std::size_t float32_non_positive = 0;
};

double volume(const TetMesh& m, const vsdm::Tet& t) {
  return vsdm::test::rational_det(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]).get_d() / 6;
}

double mean_ratio(const TetMesh& m, const vsdm::Tet& t) {
  double l2 = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int k = 0; k < 3; ++k) l2 += std::pow(m.points[t[i]][k] - m.points[t[j]][k], 2);
  return 12 * std::pow(3 * std::fabs(volume(m, t)), 2.0 / 3.0) / l2;
}

double area(const std::vector<Point3>& p, const vsdm::Triangle& f) {
  const Point3 &a = p[f[0]], &b = p[f[1]], &c = p[f[2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return 0.5 * std::sqrt(std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) +
                         std::pow(u[0] * v[1] - u[1] * v[0], 2));
}

Floors floors(const TetMesh& model, const TetMesh& map) {
  Floors f;
  double w0 = 0, w1 = 0;
  for (const vsdm::Tet& t : model.tets) w0 += volume(model, t), w1 += volume(map, t);
  for (const vsdm::Tet& t : model.tets) {
    f.min_volume_share = std::min(f.min_volume_share, (volume(map, t) / w1) / (volume(model, t) / w0));
    f.min_mean_ratio = std::min(f.min_mean_ratio, mean_ratio(map, t));
    f.model_min_mean_ratio = std::min(f.model_min_mean_ratio, mean_ratio(model, t));
  }
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(map);
  for (const auto& tris : {topo.boundary_triangles(), vsdm::label_set_surface(map, topo, {12}),
                           vsdm::label_set_surface(map, topo, {51})}) {
    double a0 = 0, a1 = 0;
    for (const vsdm::Triangle& t : tris) a0 += area(model.points, t), a1 += area(map.points, t);
    for (const vsdm::Triangle& t : tris)
      f.min_area_share = std::min(f.min_area_share, (area(map.points, t) / a1) / (area(model.points, t) / a0));
  }
  TetMesh r = map;
  for (Point3& p : r.points)
    for (double& x : p) x = static_cast<float>(x);
  for (const vsdm::Tet& t : r.tets)
    f.float32_non_positive += vsdm::test::rational_orientation(r.points[t[0]], r.points[t[1]], r.points[t[2]],
                                                                r.points[t[3]]) != vsdm::Sign::Positive;
  return f;
}

// The first number after "key": in a JSON text.
double json_first(const std::string& json, const std::string& key) {
  std::smatch m;
  REQUIRE(std::regex_search(json, m, std::regex("\"" + key + "\"\\s*:\\s*(-?[0-9.eE+-]+)")));
  return std::stod(m[1]);
}

}  // namespace

TEST_CASE("the default phantom's map meets the quality floors, float32 included", "[cli][quality]") {
  TempDir d;
  REQUIRE(run("phantom " + (d / "p.mesh") + " --quiet").status == 0);
  vsdm::write_file_atomic(d / "t.json", kTwoAuto);
  const vsdm::test::Run r = run("map " + (d / "p.mesh") + " --target " + (d / "t.json") + " -o " + (d / "m.mesh") +
                                " --report " + (d / "r.json") + " --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  const TetMesh model = vsdm::read_mesh(d / "p.mesh"), map = vsdm::read_mesh(d / "m.mesh");
  const Floors f = floors(model, map);
  // Before issue 13 this map had a volume share of 4.3e-15, a structure
  // triangle of area share 6e-15, a worst mean ratio of 1e-10 (the model's
  // is 0.024) and 5 tets inverted by float32 rounding.
  CHECK(f.min_volume_share >= 0.01);
  CHECK(f.min_area_share >= 0.01);
  CHECK(f.min_mean_ratio >= 0.1 * f.model_min_mean_ratio);
  CHECK(f.float32_non_positive == 0);
  // The report says the same, and v9 did not lower Table 1.
  const std::string rep = vsdm::read_file(d / "r.json");
  CHECK(rep.find("\"usable\": true") != std::string::npos);
  const std::size_t final_at = rep.find("\"final\"");
  const std::size_t v8_at = rep.find("\"after_v8\"");
  REQUIRE(final_at != std::string::npos);
  REQUIRE(v8_at != std::string::npos);
  CHECK(json_first(rep.substr(final_at), "r_angle_percent") >= json_first(rep.substr(v8_at), "r_angle_percent"));
  CHECK(json_first(rep.substr(final_at), "r_vol_percent") >= json_first(rep.substr(v8_at), "r_vol_percent"));
}

TEST_CASE("vsdm check --quality --model agrees with independent figures on a map without v9", "[cli][quality]") {
  TempDir d;
  REQUIRE(run("phantom " + (d / "p.mesh") + " --quiet").status == 0);
  vsdm::write_file_atomic(d / "t.json", kTwoAuto);
  REQUIRE(run("map " + (d / "p.mesh") + " --target " + (d / "t.json") + " -o " + (d / "m.mesh") +
              " --quality-passes 0 --quiet")
              .status == 0);
  const vsdm::test::Run c = run("check " + (d / "m.mesh") + " --quality --model " + (d / "p.mesh") +
                                " --inner 12 --inner 51 --json " + (d / "c.json"));
  INFO(c.output);
  REQUIRE(c.status == 0);  // certified: quality does not change the verdict
  const Floors f = floors(vsdm::read_mesh(d / "p.mesh"), vsdm::read_mesh(d / "m.mesh"));
  const std::string rep = vsdm::read_file(d / "c.json");
  const std::size_t f32 = rep.find("\"float32\"");
  REQUIRE(f32 != std::string::npos);
  const std::string after = rep.substr(f32);
  CHECK(json_first(after, "zero") + json_first(after, "negative") == static_cast<double>(f.float32_non_positive));
  CHECK((after.find("\"certified\": true") < after.find("\"census\"")) == (f.float32_non_positive == 0));
  const std::size_t vs = rep.find("\"volume_share_ratio\"");
  REQUIRE(vs != std::string::npos);
  CHECK(json_first(rep.substr(vs), "min") == Approx(f.min_volume_share).epsilon(1e-6).margin(1e-300));
  const bool usable = f.min_volume_share >= 0.01 && f.min_area_share >= 0.01 &&
                      f.min_mean_ratio >= 0.1 * f.model_min_mean_ratio && f.float32_non_positive == 0;
  CHECK((rep.find("\"usable\": true") != std::string::npos) == usable);
  // Without --model, --model alone, and a model with other tets.
  CHECK(run("check " + (d / "m.mesh") + " --model " + (d / "p.mesh")).status == 2);
  const vsdm::test::Run q = run("check " + (d / "m.mesh") + " --quality");
  CHECK(q.output.find("mean ratio min") != std::string::npos);
  CHECK(q.output.find("volume share") == std::string::npos);
  REQUIRE(run("phantom " + (d / "other.mesh") + " --seed 5 --quiet").status == 0);
  const vsdm::test::Run o = run("check " + (d / "m.mesh") + " --quality --model " + (d / "other.mesh"));
  CHECK(o.status == 0);
  CHECK(o.output.find("does not have the tets of the mesh checked") != std::string::npos);
}
