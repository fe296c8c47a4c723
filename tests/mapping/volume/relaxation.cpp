// mapping/volume/relaxation.h: the solve reaches step v2's fixed point.
#include "mapping/volume/relaxation.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/exact/census.h"
#include "kernel/generate/cube_mesh.h"

namespace {

std::vector<std::uint8_t> boundary(const vsdm::TetMesh& m, const vsdm::MeshTopology& t) {
  std::vector<std::uint8_t> f(m.points.size());
  for (std::size_t v = 0; v < f.size(); ++v) f[v] = t.on_boundary(static_cast<std::int32_t>(v));
  return f;
}

}  // namespace

TEST_CASE("relaxation undoes a jitter of a convex grid's interior", "[relaxation]") {
  vsdm::CubeMeshOptions o;
  o.n = 6;
  o.jitter = 0.45;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  REQUIRE_FALSE(vsdm::exact_census(m).all_positive());
  const vsdm::MeshTopology t = vsdm::MeshTopology::build(m);
  const std::vector<std::uint8_t> fixed = boundary(m, t);
  const vsdm::TetMesh before = m;
  const vsdm::RelaxationReport r = vsdm::relax_to_centroids(m, t, fixed);
  CHECK(r.converged);
  CHECK(r.free_vertices == 125);
  CHECK(r.fixed_point_error < 1e-8);
  CHECK(r.max_move > 0.01);
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (fixed[v]) REQUIRE(m.points[v] == before.points[v]);
  // Step v2's fixed point checked by hand: one sweep moves nothing.
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    if (fixed[v]) continue;
    std::vector<std::int32_t> nb;
    for (std::int32_t k : t.one_ball(static_cast<std::int32_t>(v)))
      for (std::int32_t w : m.tets[k])
        if (w != static_cast<std::int32_t>(v)) nb.push_back(w);
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    for (int c = 0; c < 3; ++c) {
      double avg = 0;
      for (std::int32_t w : nb) avg += m.points[w][c] / static_cast<double>(nb.size());
      REQUIRE(std::fabs(avg - m.points[v][c]) < 1e-8);
    }
  }
}

TEST_CASE("relaxation needs a fixed vertex in every component", "[relaxation]") {
  vsdm::CubeMeshOptions o;
  o.n = 2;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology t = vsdm::MeshTopology::build(m);
  CHECK_THROWS_AS(vsdm::relax_to_centroids(m, t, std::vector<std::uint8_t>(m.points.size(), 0)), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::relax_to_centroids(m, t, std::vector<std::uint8_t>(3, 0)), std::invalid_argument);
  const vsdm::RelaxationReport r = vsdm::relax_to_centroids(m, t, std::vector<std::uint8_t>(m.points.size(), 1));
  CHECK(r.free_vertices == 0);
  CHECK(r.converged);
}

TEST_CASE("relaxation gives the same positions on 1, 2 and 4 threads", "[relaxation]") {
  vsdm::CubeMeshOptions o;
  o.n = 9;
  o.jitter = 0.4;
  std::vector<vsdm::Point3> ref;
  for (const unsigned threads : {1u, 2u, 4u}) {
    vsdm::TetMesh m = vsdm::make_cube_mesh(o);
    const vsdm::MeshTopology t = vsdm::MeshTopology::build(m);
    vsdm::RelaxationOptions opt;
    opt.threads = threads;
    const vsdm::RelaxationReport r = vsdm::relax_to_centroids(m, t, boundary(m, t), opt);
    REQUIRE(r.converged);
    CHECK(r.fixed_point_error < 1e-8);
    if (ref.empty()) ref = m.points;
    else CHECK(m.points == ref);
  }
}
