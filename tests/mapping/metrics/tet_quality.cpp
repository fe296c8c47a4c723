// mapping/metrics/tet_quality.h: mean ratio, volume and area shares on hand
// cases and under similarities.
#include "mapping/metrics/tet_quality.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"

using vsdm::Point3;

TEST_CASE("mean ratio: 1 for the regular tet, invariant under similarities, 0 when flat", "[tet_quality]") {
  const double s = 1.0 / std::sqrt(2.0);
  const Point3 a{-1, 0, -s}, b{1, 0, -s}, c{0, 1, s}, d{0, -1, s};
  CHECK(vsdm::mean_ratio_magnitude(a, b, c, d) == Approx(1.0).epsilon(1e-12));
  // Scaled by 1e-5, rotated about z by 30 degrees, moved by 1e3.
  const double co = std::cos(0.5235987755982988), si = std::sin(0.5235987755982988);
  auto f = [&](const Point3& p) {
    return Point3{1e-5 * (co * p[0] - si * p[1]) + 1e3, 1e-5 * (si * p[0] + co * p[1]) + 1e3, 1e-5 * p[2] + 1e3};
  };
  CHECK(vsdm::mean_ratio_magnitude(f(a), f(b), f(c), f(d)) == Approx(1.0).epsilon(1e-6));
  // The corner tet: V = 1/6, sum of squared edges 3 + 3 x 2 = 9:
  // 12 (1/2)^(2/3) / 9.
  CHECK(vsdm::mean_ratio_magnitude({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}) ==
        Approx(12 * std::pow(0.5, 2.0 / 3.0) / 9));
  CHECK(vsdm::mean_ratio_magnitude({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}) == 0.0);
  CHECK(vsdm::mean_ratio_magnitude({0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}) == 0.0);
}

TEST_CASE("mean_ratios carry the exact sign", "[tet_quality]") {
  vsdm::TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}};
  m.tets = {{0, 1, 2, 3}, {1, 0, 2, 3}, {0, 1, 2, 4}};
  m.labels = {1, 1, 1};
  const std::vector<double> q = vsdm::mean_ratios(m);
  CHECK(q[0] > 0.8);
  CHECK(q[1] == Approx(-q[0]));
  CHECK(q[2] == 0.0);
}

TEST_CASE("volume share ratios: 1 under a similarity, the shrink factor of one tet", "[tet_quality]") {
  vsdm::CubeMeshOptions o;
  o.n = 2;
  const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  vsdm::TetMesh s = m;
  for (Point3& p : s.points)
    for (double& x : p) x = 3 * x - 7;
  for (const double r : vsdm::volume_share_ratios(m, s)) CHECK(r == Approx(1.0));
  // Two tets: the second shrinks by 10 (its apex moves towards its base).
  vsdm::TetMesh a;
  a.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
  a.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  a.labels = {1, 1};
  vsdm::TetMesh b = a;
  b.points[4] = {0, 0, -0.1};
  const std::vector<double> r = vsdm::volume_share_ratios(a, b);
  // Shares: model 1/2, 1/2; mapped 1/1.1, 0.1/1.1.
  CHECK(r[0] == Approx(2 / 1.1));
  CHECK(r[1] == Approx(0.2 / 1.1));
  b.tets[0] = {0, 1, 3, 2};
  CHECK_THROWS_AS(vsdm::volume_share_ratios(a, b), std::invalid_argument);
}

TEST_CASE("triangle ratios: area shares and the smallest angle ratio", "[tet_quality]") {
  const std::vector<Point3> model{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::vector<vsdm::Triangle> tris{{0, 1, 2}, {1, 3, 2}};
  std::vector<Point3> mapped = model;
  mapped[3] = {0.55, 0.55, 0};  // the second triangle shrinks to a sliver
  const vsdm::TriangleRatios r = vsdm::triangle_ratios(model, mapped, tris);
  // Areas: model 1/2, 1/2; mapped 1/2, 0.05 (base sqrt 2, height 0.05 sqrt 2... = 0.1 / 2).
  const double a2 = 0.5 * std::fabs((0 - 1) * (0.55 - 0) - (1 - 0) * (0.55 - 1));
  CHECK(r.area_share[0] == Approx((0.5 / (0.5 + a2)) / 0.5));
  CHECK(r.area_share[1] == Approx((a2 / (0.5 + a2)) / 0.5));
  CHECK(r.angle[0] == Approx(1.0));
  // The corner at vertex 1 of the second triangle: 45 degrees in the
  // model, atan(0.05 / 0.45 ...) mapped; the ratio is the smallest of three.
  CHECK(r.angle[1] < 0.3);
  CHECK(r.angle[1] > 0.0);
}
