// mapping/volume/ball_distortion.h: the smooth count of a vertex's ball
// against an independent count (tests/support/distortion_oracle.h: acos
// angles, triple-product volumes), its two parts, the bound's early return,
// and the cache taken at another position of the vertex.
#include "mapping/volume/ball_distortion.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/mesh/topology.h"
#include "mapping/rng.h"
#include "tests/support/ball_mesh.h"
#include "tests/support/distortion_oracle.h"

using vsdm::Point3;
using vsdm::TetMesh;

TEST_CASE("ball_distortion is the independent smooth count of the ball, in its two parts", "[ball_distortion]") {
  const vsdm::SphereTarget s({0, 0, 0}, 1.0);
  const vsdm::test::BallMesh b = vsdm::test::sphere_ball(4, s);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(b.mesh);
  // The model: the ball stretched and warped; the map: the ball jittered.
  TetMesh model = b.mesh, m = b.mesh;
  for (Point3& p : model.points) p = {1.4 * p[0] + 0.2 * p[1] * p[1], p[1], 0.7 * p[2] + 0.1 * p[0] * p[1]};
  vsdm::Rng rng(3);
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (b.surface_of[v] < 0)
      for (double& x : m.points[v]) x += rng.uniform(-0.04, 0.04);
  double w0 = 0, w1 = 0;
  std::vector<double> share0(m.tets.size());
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const vsdm::Tet& k = m.tets[t];
    share0[t] = vsdm::test::triple_volume(model.points[k[0]], model.points[k[1]], model.points[k[2]], model.points[k[3]]);
    w0 += share0[t];
    w1 += vsdm::test::triple_volume(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]);
  }
  for (double& x : share0) x /= w0;
  std::size_t checked = 0;
  double total_angle = 0;
  for (std::size_t v = 0; v < m.points.size(); v += 3) {
    const auto vi = static_cast<std::int32_t>(v);
    const std::vector<std::int32_t> ball(topo.one_ball(vi).begin(), topo.one_ball(vi).end());
    const vsdm::test::SmoothCounts want = vsdm::test::smooth_counts(model, m, ball);
    // The cache taken with v elsewhere: what it holds does not depend on v.
    const Point3 x = m.points[v];
    m.points[v] = {x[0] + 0.01, x[1] - 0.01, x[2]};
    vsdm::BallDistortionCache c;
    vsdm::cache_ball_distortion(m, model, topo, vi, c);
    m.points[v] = x;
    REQUIRE(c.tets.size() == ball.size());
    double parts[2];
    const double e = vsdm::ball_distortion(m, topo, share0, 1.0 / w1, vi, c, INFINITY, parts);
    CHECK(parts[0] == Approx(want.angle).epsilon(1e-6).margin(1e-9));
    CHECK(parts[1] == Approx(want.volume).epsilon(1e-6).margin(1e-9));
    CHECK(e == Approx(want.angle + want.volume).epsilon(1e-6).margin(1e-9));
    CHECK(vsdm::ball_distortion(m, topo, share0, 1.0 / w1, vi, c) == e);
    // A bound below the whole: the partial sum returned reaches it.
    if (e > 0.5) {
      const double partial = vsdm::ball_distortion(m, topo, share0, 1.0 / w1, vi, c, 0.5 * e);
      CHECK(partial >= 0.5 * e);
      CHECK(partial <= e);
    }
    total_angle += parts[0];
    ++checked;
  }
  CHECK(checked > 20);
  CHECK(total_angle > 1.0);  // the case has angle errors over the threshold to count
}
