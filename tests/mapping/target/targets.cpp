// mapping/target/sphere_target.h, ellipsoid_target.h, mesh_target.h: projections
// against brute force, known answers, area-uniform sampling against the
// exact area share, star-shapedness of mesh targets.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "mapping/target/ellipsoid_target.h"
#include "mapping/target/mesh_target.h"
#include "mapping/target/sphere_target.h"
#include "tests/mapping/test_surfaces.h"

using namespace vsdm;

namespace {

constexpr double kPi = 3.14159265358979323846;

double dist(const Point3& a, const Point3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

Point3 ellipsoid_point(const std::array<double, 3>& e, double th, double ph) {
  return {e[0] * std::cos(th) * std::cos(ph), e[1] * std::cos(th) * std::sin(ph), e[2] * std::sin(th)};
}

// The same parametrisation with its poles on axis `pole` (the refinement
// stalls near a pole, so the reference takes the best of all three).
Point3 ellipsoid_point(const std::array<double, 3>& e, double th, double ph, int pole) {
  const int a = (pole + 1) % 3, b = (pole + 2) % 3;
  Point3 p{};
  p[a] = e[a] * std::cos(th) * std::cos(ph);
  p[b] = e[b] * std::cos(th) * std::sin(ph);
  p[pole] = e[pole] * std::sin(th);
  return p;
}

// Brute force: the best points of a parameter grid, each refined by
// shrinking grids (several, so that a near tie between two basins of the
// coarse grid cannot hide the global minimum).
double brute_force_distance(const std::array<double, 3>& e, const Point3& y, int pole) {
  const int nt = 120, np = 240;
  std::vector<std::array<double, 3>> coarse;  // distance, theta, phi
  for (int i = 0; i <= nt; ++i)
    for (int j = 0; j < np; ++j) {
      const double th = -kPi / 2 + kPi * i / nt, ph = -kPi + 2 * kPi * j / np;
      coarse.push_back({dist(ellipsoid_point(e, th, ph, pole), y), th, ph});
    }
  std::partial_sort(coarse.begin(), coarse.begin() + 12, coarse.end());
  double overall = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 12; ++c) {
    double best = coarse[c][0], bt = coarse[c][1], bp = coarse[c][2];
    double wt = 2 * kPi / nt, wp = 4 * kPi / np;
    for (int round = 0; round < 30; ++round) {
      const double ct = bt, cp = bp;
      for (int i = -10; i <= 10; ++i)
        for (int j = -10; j <= 10; ++j) {
          const double th = std::clamp(ct + wt * i / 10, -kPi / 2, kPi / 2), ph = cp + wp * j / 10;
          const double d = dist(ellipsoid_point(e, th, ph, pole), y);
          if (d < best) {
            best = d;
            bt = th;
            bp = ph;
          }
        }
      wt *= 0.3;
      wp *= 0.3;
    }
    overall = std::min(overall, best);
  }
  return overall;
}

double brute_force_distance(const std::array<double, 3>& e, const Point3& y) {
  return std::min({brute_force_distance(e, y, 0), brute_force_distance(e, y, 1), brute_force_distance(e, y, 2)});
}

double ellipsoid_residual(const std::array<double, 3>& e, const Point3& x) {
  return std::fabs((x[0] / e[0]) * (x[0] / e[0]) + (x[1] / e[1]) * (x[1] / e[1]) + (x[2] / e[2]) * (x[2] / e[2]) - 1);
}

// The closest point on triangle (a, b, c) to p, by brute force on the plane
// and the three edges.
double point_triangle_distance(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  auto seg = [&](const Point3& u, const Point3& v) {
    const Point3 d{v[0] - u[0], v[1] - u[1], v[2] - u[2]};
    const double l2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double t = ((p[0] - u[0]) * d[0] + (p[1] - u[1]) * d[1] + (p[2] - u[2]) * d[2]) / l2;
    t = std::clamp(t, 0.0, 1.0);
    return dist(p, {u[0] + t * d[0], u[1] + t * d[1], u[2] + t * d[2]});
  };
  double best = std::min({seg(a, b), seg(b, c), seg(c, a)});
  // Barycentric coordinates of the projection onto the plane.
  const Point3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const Point3 w{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const double wu = w[0] * u[0] + w[1] * u[1] + w[2] * u[2], wv = w[0] * v[0] + w[1] * v[1] + w[2] * v[2];
  const double den = uu * vv - uv * uv;
  const double s = (wu * vv - wv * uv) / den, t = (wv * uu - wu * uv) / den;
  if (s >= 0 && t >= 0 && s + t <= 1)
    best = std::min(best, dist(p, {a[0] + s * u[0] + t * v[0], a[1] + s * u[1] + t * v[1], a[2] + s * u[2] + t * v[2]}));
  return best;
}

}  // namespace

TEST_CASE("ellipsoid closest point: known answers", "[targets]") {
  const std::array<double, 3> e{3.0, 1.0, 0.6};
  CHECK(closest_point_on_ellipsoid(e, {5, 0, 0}) == Point3{3, 0, 0});
  CHECK(closest_point_on_ellipsoid(e, {-5, 0, 0}) == Point3{-3, 0, 0});
  CHECK(closest_point_on_ellipsoid(e, {0, 0, -2}) == Point3{0, 0, -0.6});
  // From the centre the nearest points are the ends of the smallest axis.
  const Point3 c = closest_point_on_ellipsoid(e, {0, 0, 0});
  CHECK(std::fabs(std::fabs(c[2]) - 0.6) < 1e-15);
  CHECK(c[0] == 0.0);
  CHECK(c[1] == 0.0);
  // A point on the surface is its own projection (within rounding).
  const Point3 on = ellipsoid_point(e, 0.3, 1.1);
  CHECK(dist(closest_point_on_ellipsoid(e, on), on) < 1e-15);
  // In the plane of the two largest axes, inside the evolute, the closest
  // point leaves that plane (the y2 = 0 case of Eberly's method).
  const Point3 q = closest_point_on_ellipsoid(e, {0.1, 0.05, 0.0});
  CHECK(std::fabs(q[2]) > 0.5);
  CHECK(dist(q, {0.1, 0.05, 0.0}) < 0.6);
}

TEST_CASE("ellipsoid closest point against brute force", "[targets]") {
  const std::vector<std::array<double, 3>> shapes = {{3.0, 1.0, 0.6}, {1.0, 1.0, 1.0}, {2.0, 2.0, 0.5},
                                                     {0.7, 2.5, 0.7}, {1.0, 1e-3, 2.0}};
  Rng rng(7);
  std::size_t checked = 0;
  double worst = 0.0;
  for (const auto& e : shapes) {
    const double size = std::max({e[0], e[1], e[2]});
    for (int k = 0; k < 40; ++k) {
      Point3 y{rng.uniform(-2, 2) * e[0], rng.uniform(-2, 2) * e[1], rng.uniform(-2, 2) * e[2]};
      if (k % 5 == 1) y[2] = 0.0;               // on a coordinate plane
      if (k % 5 == 2) y[k % 3] = 0.0;
      if (k % 5 == 3) for (double& v : y) v *= 0.05;  // near the centre
      const Point3 x = closest_point_on_ellipsoid(e, y);
      CHECK(ellipsoid_residual(e, x) < 1e-13);
      const double d = dist(x, y);
      const double ref = brute_force_distance(e, y);
      INFO("axes " << e[0] << " " << e[1] << " " << e[2] << " query " << y[0] << " " << y[1] << " " << y[2] << " closest "
                   << x[0] << " " << x[1] << " " << x[2] << " d " << d << " ref " << ref);
      // Never worse than the brute force, and the same minimum.
      CHECK(d <= ref + 1e-12 * size);
      CHECK(std::fabs(d - ref) <= 1e-9 * size);
      worst = std::max(worst, std::fabs(d - ref) / size);
      ++checked;
    }
  }
  CHECK(checked == 200);
  INFO("worst relative difference " << worst);
  CHECK(worst < 1e-9);
}

TEST_CASE("ellipsoid target: rotation, centre, normals, bounds", "[targets]") {
  const double c = std::cos(0.5), s = std::sin(0.5);
  const Matrix3 r{{{c, -s, 0}, {s * 0.8, c * 0.8, -0.6}, {s * 0.6, c * 0.6, 0.8}}};
  const EllipsoidTarget t({1, 2, 3}, {3.0, 1.0, 0.6}, r);
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const Point3 p{rng.uniform(-4, 6), rng.uniform(-2, 6), rng.uniform(-1, 7)};
    const Point3 q = t.project(p);
    CHECK(ellipsoid_residual(t.axes(), t.to_local(q)) < 1e-13);
    CHECK(std::fabs(t.distance(p) - dist(p, q)) < 1e-12);
    // p - q is along the normal at q.
    const Point3 n = t.normal(q);
    const double d = dist(p, q);
    if (d > 1e-6) {
      const double along = ((p[0] - q[0]) * n[0] + (p[1] - q[1]) * n[1] + (p[2] - q[2]) * n[2]) / d;
      CHECK(std::fabs(std::fabs(along) - 1.0) < 1e-9);
    }
    const auto box = t.bounds();
    for (int i = 0; i < 3; ++i) {
      CHECK(q[i] >= box[0][i] - 1e-12);
      CHECK(q[i] <= box[1][i] + 1e-12);
    }
  }
  CHECK(t.star_centre() == Point3{1, 2, 3});
  CHECK(t.size() == 3.0);
  CHECK_THROWS_AS(EllipsoidTarget({0, 0, 0}, {1, 1, 1}, Matrix3{{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(EllipsoidTarget({0, 0, 0}, {1, 1, 1}, Matrix3{{{1, 0.1, 0}, {0, 1, 0}, {0, 0, 1}}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(EllipsoidTarget({0, 0, 0}, {1, -1, 1}, Matrix3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}),
                  std::invalid_argument);
}

TEST_CASE("ellipsoid sampling is uniform by area", "[targets]") {
  // The share of the area of the ellipsoid (3, 1, 0.6) with |x0| < 1.5, by
  // quadrature of the area element of the (theta, phi) parametrisation.
  const std::array<double, 3> e{3.0, 1.0, 0.6};
  double total = 0, part = 0;
  const int n = 1500;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = -kPi / 2 + kPi * (i + 0.5) / n, ph = -kPi + 2 * kPi * (j + 0.5) / (2 * n);
      const Point3 xt{-e[0] * std::sin(th) * std::cos(ph), -e[1] * std::sin(th) * std::sin(ph), e[2] * std::cos(th)};
      const Point3 xp{-e[0] * std::cos(th) * std::sin(ph), e[1] * std::cos(th) * std::cos(ph), 0.0};
      const Point3 cr{xt[1] * xp[2] - xt[2] * xp[1], xt[2] * xp[0] - xt[0] * xp[2], xt[0] * xp[1] - xt[1] * xp[0]};
      const double da = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
      total += da;
      if (std::fabs(e[0] * std::cos(th) * std::cos(ph)) < 1.5) part += da;
    }
  const double exact = part / total;
  const EllipsoidTarget t({0, 0, 0}, e, Matrix3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
  Rng rng(11);
  const int samples = 200000;
  int inside = 0;
  for (int k = 0; k < samples; ++k) {
    const Point3 p = t.sample(rng);
    CHECK(ellipsoid_residual(e, p) < 1e-13);
    if (std::fabs(p[0]) < 1.5) ++inside;
  }
  const double share = static_cast<double>(inside) / samples;
  INFO("exact area share " << exact << ", sampled " << share);
  // 200k samples: standard error about 0.0011.
  CHECK(std::fabs(share - exact) < 0.005);
  // Uniform in the parameters instead of by area would give about 1/3 here.
  CHECK(exact > 0.45);
}

TEST_CASE("sphere target", "[targets]") {
  const SphereTarget t({1, -2, 0.5}, 2.0);
  CHECK(t.project({5, -2, 0.5}) == Point3{3, -2, 0.5});
  CHECK(t.distance({1, -2, 0.5}) == 2.0);
  CHECK(t.project({1, -2, 0.5}) == Point3{3, -2, 0.5});  // the centre: a fixed choice
  Rng rng(5);
  double zsum = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const Point3 p = t.sample(rng);
    CHECK(std::fabs(t.distance(p)) < 1e-14);
    zsum += p[2] - 0.5;
  }
  CHECK(std::fabs(zsum / 20000) < 0.05);
  CHECK_THROWS_AS(SphereTarget({0, 0, 0}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(SphereTarget({0, 0, std::nan("")}, 1.0), std::invalid_argument);
}

TEST_CASE("mesh target: projection against brute force, star-shapedness", "[targets]") {
  Icosphere ico = make_icosphere(3);
  for (Point3& p : ico.points) p = {2 * p[0] + 1, p[1], 0.5 * p[2]};
  const MeshTarget t(ico.points, ico.triangles);
  CHECK_FALSE(t.flipped());
  REQUIRE(t.star_centre().has_value());
  CHECK(t.star_certificate().bijective());
  CHECK(std::fabs((*t.star_centre())[0] - 1.0) < 1e-9);  // the volume centroid
  Rng rng(9);
  for (int k = 0; k < 100; ++k) {
    const Point3 p{rng.uniform(-2, 4), rng.uniform(-2, 2), rng.uniform(-1, 1)};
    double ref = std::numeric_limits<double>::infinity();
    for (const Triangle& f : ico.triangles)
      ref = std::min(ref, point_triangle_distance(p, ico.points[f[0]], ico.points[f[1]], ico.points[f[2]]));
    CHECK(std::fabs(t.distance(p) - ref) < 1e-12);
    CHECK(std::fabs(dist(p, t.project(p)) - ref) < 1e-12);
  }
  // Samples lie on the surface.
  for (int k = 0; k < 100; ++k) CHECK(t.distance(t.sample(rng)) < 1e-12);

  // The same mesh inward: reversed.
  std::vector<Triangle> inward = ico.triangles;
  for (Triangle& f : inward) std::swap(f[1], f[2]);
  const MeshTarget ti(ico.points, inward);
  CHECK(ti.flipped());
  CHECK(ti.star_centre().has_value());

  // A C-shaped surface is not star-shaped about its volume centroid.
  const Icosphere bent = test::bumpy_surface(3, 1);
  const MeshTarget tb(bent.points, bent.triangles);
  CHECK_FALSE(tb.star_centre().has_value());
  CHECK(tb.star_certificate().verdict != StarVerdict::Bijective);

  const Icosphere torus = test::torus_surface(16, 8);
  CHECK_THROWS_AS(MeshTarget(torus.points, torus.triangles), std::invalid_argument);
}
