// mapping/metrics/map_quality.h: the floors and the float32 census on maps
// whose answers are known.
#include "mapping/metrics/map_quality.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/exact/inversion_margin.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/metrics/tet_quality.h"

TEST_CASE("a similarity meets every floor and a crushed tet does not", "[map_quality]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  const vsdm::TetMesh model = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(model);
  const std::vector<vsdm::SurfaceInput> surfaces{{"OMS", topo.boundary_triangles()}};
  vsdm::TetMesh mapped = model;
  for (vsdm::Point3& p : mapped.points)
    for (double& x : p) x = 0.5 * x + 0.25;  // exact in binary64 and float32
  vsdm::MapQuality q = vsdm::map_quality(model, mapped, surfaces);
  CHECK(q.volume_share_ok);
  CHECK(q.area_share_ok);
  CHECK(q.mean_ratio_ok);
  CHECK(q.float32_ok);
  CHECK(q.usable());
  CHECK(q.volume_share_summary.min == Approx(1.0));
  CHECK(q.mapped.mean_ratio_summary.min == Approx(q.model_mean_ratio.min));
  CHECK(q.mapped.below_float32_margin == 0);
  CHECK(q.floor_lines().size() == 4);  // volume, OMS area, mean ratio, float32

  // Move one interior vertex almost onto a face of its ball: its tets go flat.
  std::int32_t inner = -1;
  const vsdm::VertexClasses vc = vsdm::classify_vertices(model, topo, {});
  for (std::size_t v = 0; v < model.points.size(); ++v)
    if (vc.cls[v] == vsdm::VertexClass::Inner) inner = static_cast<std::int32_t>(v);
  REQUIRE(inner >= 0);
  vsdm::TetMesh crushed = model;
  crushed.points[inner][2] += (1.0 / 3) * (1 - 1e-9);  // up to one cell, less a sliver
  q = vsdm::map_quality(model, crushed, surfaces);
  CHECK_FALSE(q.volume_share_ok);
  CHECK_FALSE(q.mean_ratio_ok);
  CHECK(q.area_share_ok);  // the boundary did not move
  CHECK_FALSE(q.usable());
  CHECK(q.volume_share_summary.count_below(0.01) > 0);
  // The worst tets contain the moved vertex.
  const vsdm::Tet& w = crushed.tets[q.volume_share_summary.min_id];
  CHECK(std::find(w.begin(), w.end(), inner) != w.end());
}

TEST_CASE("a thin slab far from the origin is positive in binary64 but not in float32", "[map_quality]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  const vsdm::TetMesh model = vsdm::make_cube_mesh(o);
  vsdm::TetMesh mapped = model;
  for (vsdm::Point3& p : mapped.points) p[2] = 100 + 1e-6 * p[2] + 1e-7 * std::sin(37 * p[0] + 11 * p[1]);
  const vsdm::MeshQuality q = vsdm::mesh_quality(mapped);
  REQUIRE(vsdm::exact_census(mapped).all_positive());
  CHECK_FALSE(q.float32.certified());
  // Every tet that flips in float32 has a margin below 2^-24 (the bound's promise).
  for (const std::int32_t t : q.float32.census.negative_ids) CHECK(q.margin[t] < vsdm::kFloat32UnitRoundoff);
  for (const std::int32_t t : q.float32.census.zero_ids) CHECK(q.margin[t] < vsdm::kFloat32UnitRoundoff);
  CHECK(q.below_float32_margin >= q.float32.census.negative + q.float32.census.zero);
}

TEST_CASE("map_quality gives the same figures at 1, 2 and 4 threads", "[map_quality]") {
  vsdm::CubeMeshOptions o;
  o.n = 4;
  const vsdm::TetMesh model = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(model);
  const std::vector<vsdm::SurfaceInput> surfaces{{"OMS", topo.boundary_triangles()}};
  vsdm::TetMesh mapped = model;
  for (vsdm::Point3& p : mapped.points) p = {p[0] + 0.05 * std::sin(7 * p[1]), p[1] + 0.05 * std::cos(5 * p[2]), p[2]};
  const vsdm::MapQuality a = vsdm::map_quality(model, mapped, surfaces, {}, 10, 1);
  for (const unsigned threads : {2u, 4u}) {
    const vsdm::MapQuality b = vsdm::map_quality(model, mapped, surfaces, {}, 10, threads);
    CHECK(b.volume_share == a.volume_share);
    CHECK(b.mapped.mean_ratio == a.mapped.mean_ratio);
    CHECK(b.mapped.margin == a.mapped.margin);
    CHECK(b.mapped.margin_summary.worst == a.mapped.margin_summary.worst);
    CHECK(b.model_mean_ratio.min == a.model_mean_ratio.min);
    REQUIRE(b.surfaces.size() == 1);
    CHECK(b.surfaces[0].name == "OMS");
    CHECK(b.surfaces[0].area_share == a.surfaces[0].area_share);
    CHECK(b.mapped.float32.census.positive == a.mapped.float32.census.positive);
    CHECK(b.floor_lines() == a.floor_lines());
  }
  // The figures are those of the parts computed one by one.
  CHECK(a.mapped.mean_ratio == vsdm::mean_ratios(mapped));
  CHECK(a.mapped.margin == vsdm::inversion_margins(mapped));
}
