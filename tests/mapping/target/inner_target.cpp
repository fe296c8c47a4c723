// mapping/target/inner_target.h: PCA pose on known ellipsoids, placement rules.
#include "mapping/target/inner_target.h"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

TEST_CASE("PCA recovers a rotated ellipsoid from its surface points", "[inner_target]") {
  vsdm::EllipsoidPose truth;
  truth.centre = {1, -2, 3};
  truth.axes = {5, 3, 1.5};
  const double c = std::cos(0.5), s = std::sin(0.5);
  truth.rotation = {{{c, s, 0}, {-s, c, 0}, {0, 0, 1}}};
  // Area-uniform-ish surface points: uniform directions mapped to the surface.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g;
  std::vector<vsdm::Point3> pts;
  for (int i = 0; i < 40000; ++i) {
    vsdm::Point3 u{g(rng), g(rng), g(rng)};
    const double l = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& x : u) x /= l;
    pts.push_back(truth.surface_point(u));
  }
  const vsdm::EllipsoidPose e = vsdm::fit_ellipsoid_pca(pts);
  for (int k = 0; k < 3; ++k) CHECK(e.centre[k] == Approx(truth.centre[k]).margin(0.05));
  // Uniform directions are not area-uniform on an elongated ellipsoid, so
  // the fitted axes are close, not equal.
  CHECK(e.axes[0] == Approx(5).epsilon(0.1));
  CHECK(e.axes[1] == Approx(3).epsilon(0.1));
  CHECK(e.axes[2] == Approx(1.5).epsilon(0.1));
  // The major axis direction (up to sign).
  CHECK(std::fabs(e.rotation[0][0] * c + e.rotation[0][1] * s) == Approx(1).margin(0.01));
  CHECK(e.level(truth.surface_point({1, 0, 0})) == Approx(1).epsilon(0.1));
  CHECK_THROWS_AS(vsdm::fit_ellipsoid_pca({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), std::invalid_argument);
}

TEST_CASE("placement keeps targets inside the outer one and apart", "[inner_target]") {
  vsdm::EllipsoidPose outer;
  outer.axes = {1, 1, 1};
  vsdm::EllipsoidPose a, b;
  a.centre = {0.3, 0, 0};
  a.axes = {0.5, 0.3, 0.3};  // pokes out of the unit ball and overlaps b
  b.centre = {-0.2, 0, 0};
  b.axes = {0.3, 0.2, 0.2};
  std::vector<vsdm::EllipsoidPose> in{a, b};
  const vsdm::PlacementReport r = vsdm::place_inner_targets(in, outer, 0.05);
  CHECK(r.ok);
  CHECK(r.scale[0] < 1.0);
  CHECK_FALSE(r.notes.empty());
  for (int i = 0; i < 2000; ++i) {
    const double t = i * 0.01;
    const vsdm::Point3 u{std::cos(t) * std::cos(3 * t), std::sin(t) * std::cos(3 * t), std::sin(3 * t)};
    CHECK(outer.level(in[0].surface_point(u)) < 1.0);
    CHECK(in[1].level(in[0].surface_point(u)) > 1.0);
    CHECK(in[0].level(in[1].surface_point(u)) > 1.0);
  }
  // Targets that already fit are left alone.
  std::vector<vsdm::EllipsoidPose> fine{b};
  CHECK(vsdm::place_inner_targets(fine, outer).scale[0] == 1.0);
}

TEST_CASE("fit_ellipsoid_to_surface recovers a rotated, offset ellipsoid from surface points", "[inner_target]") {
  vsdm::EllipsoidPose truth;
  truth.centre = {3, -2, 5};
  truth.axes = {4, 2.5, 1};
  const double c = std::cos(0.7), s = std::sin(0.7);
  truth.rotation = {{{c, s, 0}, {-s, c, 0}, {0, 0, 1}}};
  std::vector<vsdm::Point3> pts;
  for (int i = 0; i < 400; ++i) {  // uneven: denser towards one pole
    const double z = -1 + 2 * std::pow((i + 0.5) / 400, 1.5), r = std::sqrt(1 - z * z), phi = 2.399963 * i;
    pts.push_back(truth.surface_point({r * std::cos(phi), r * std::sin(phi), z}));
  }
  double dev = 1;
  const vsdm::EllipsoidPose e = vsdm::fit_ellipsoid_to_surface(pts, dev);
  CHECK(dev < 1e-9);
  for (int k = 0; k < 3; ++k) {
    CHECK(e.centre[k] == Approx(truth.centre[k]).margin(1e-8));
    CHECK(e.axes[k] == Approx(truth.axes[k]).epsilon(1e-8));
    // Same axis up to sign.
    double d = 0;
    for (int j = 0; j < 3; ++j) d += e.rotation[k][j] * truth.rotation[k][j];
    CHECK(std::fabs(d) == Approx(1).epsilon(1e-8));
  }
  // A cube's surface is not an ellipsoid: a large deviation.
  std::vector<vsdm::Point3> cube;
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; j <= 6; ++j) {
      const double a = i / 3.0 - 1, b = j / 3.0 - 1;
      for (const double f : {-1.0, 1.0}) {
        cube.push_back({f, a, b});
        cube.push_back({a, f, b});
        cube.push_back({a, b, f});
      }
    }
  vsdm::fit_ellipsoid_to_surface(cube, dev);
  CHECK(dev > 0.05);
  CHECK_THROWS_AS(vsdm::fit_ellipsoid_to_surface(std::vector<vsdm::Point3>(5, vsdm::Point3{1, 2, 3}), dev), std::invalid_argument);
}
