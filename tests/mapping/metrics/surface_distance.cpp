// mapping/metrics/surface_distance.h: the point-triangle distance against hand
// computed answers in each Voronoi region of a triangle (face, edges,
// vertices, degenerate triangles) and against dense sampling of random
// triangles; the tree-accelerated H(p, Phi(L)) against a brute-force loop
// over every triangle; e_d of inscribed icospheres against the chord
// sagitta bound, and of a scaled one against the known offset.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "mapping/target/ellipsoid_target.h"
#include "mapping/target/icosphere.h"
#include "mapping/rng.h"
#include "mapping/target/sphere_target.h"
#include "mapping/metrics/surface_distance.h"
#include "tests/mapping/test_surfaces.h"

using namespace vsdm;

namespace {

double distance(const Point3& a, const Point3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// The distance from the centre to the plane of the nearest face: every ray
// from the centre meets the surface at least that far out.
double smallest_face_plane_distance(const Icosphere& s, const Point3& o) {
  double r = HUGE_VAL;
  for (const Triangle& t : s.triangles) {
    const Point3 &a = s.points[t[0]], &b = s.points[t[1]], &c = s.points[t[2]];
    const Point3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Point3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    r = std::min(r, std::abs(n[0] * (a[0] - o[0]) + n[1] * (a[1] - o[1]) + n[2] * (a[2] - o[2])) / l);
  }
  return r;
}

Matrix3 rotation_about_z(double a) {
  return Matrix3{{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}};
}

}  // namespace

TEST_CASE("point-triangle distance in each region of a right triangle", "[surface_distance]") {
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  struct Case {
    Point3 p;
    double d;
  };
  const Case cases[] = {
      {{0.2, 0.2, 3.0}, 3.0},                        // face, above
      {{0.2, 0.3, -0.5}, 0.5},                       // face, below
      {{0.25, 0.25, 0.0}, 0.0},                      // in the triangle
      {{-1, -1, 0}, std::sqrt(2.0)},                 // vertex a
      {{-1, -2, 2}, 3.0},                            // vertex a, off the plane
      {{2, -1, 0}, std::sqrt(2.0)},                  // vertex b
      {{-0.5, 3, 0}, std::sqrt(0.25 + 4.0)},         // vertex c
      {{0.5, -2, 0}, 2.0},                           // edge ab
      {{0.5, -3, 4}, 5.0},                           // edge ab, off the plane
      {{-3, 0.5, 4}, 5.0},                           // edge ca
      {{1, 1, 0}, std::sqrt(0.5)},                   // edge bc (the hypotenuse)
      {{1, 1, 1}, std::sqrt(1.5)},                   // edge bc, off the plane
      {{0.5, 0.5, 2}, 2.0},                          // on bc's foot: face and edge agree
  };
  for (const Case& k : cases) {
    INFO("p = " << k.p[0] << ", " << k.p[1] << ", " << k.p[2]);
    CHECK(point_triangle_distance(k.p, a, b, c) == Approx(k.d).margin(1e-15));
    // The same triangle, rotated or reversed: the same set.
    CHECK(point_triangle_distance(k.p, b, c, a) == Approx(k.d).margin(1e-15));
    CHECK(point_triangle_distance(k.p, c, b, a) == Approx(k.d).margin(1e-15));
  }
}

TEST_CASE("point-triangle distance of degenerate triangles", "[surface_distance]") {
  // Collinear: the triangle is its longest edge.
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{2, 0, 0};
  CHECK(point_triangle_distance({1, 1, 0}, a, b, c) == Approx(1.0));
  CHECK(point_triangle_distance({1.5, 0, -2}, a, c, b) == Approx(2.0));
  CHECK(point_triangle_distance({3, 0, 0}, a, b, c) == Approx(1.0));
  CHECK(point_triangle_distance({-1, 0, 1}, b, c, a) == Approx(std::sqrt(2.0)));
  // Two vertices at one point: a segment.
  CHECK(point_triangle_distance({1, 0, 1}, {0, 0, 0}, {0, 0, 0}, {0, 0, 2}) == Approx(1.0));
  CHECK(point_triangle_distance({0, 3, 4}, {0, 0, 0}, {0, 0, 2}, {0, 0, 0}) == Approx(std::sqrt(9.0 + 4.0)));
  // A point triangle.
  CHECK(point_triangle_distance({1, 2, 4}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}) == Approx(1.0));
  CHECK(point_triangle_distance({1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}) == 0.0);
  // A needle 1e-20 high: within rounding of its long edge, never NaN.
  const double d = point_triangle_distance({0.5, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0.5, 1e-20, 0});
  CHECK(d == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("point-triangle distance agrees with dense sampling of the triangle", "[surface_distance]") {
  Rng rng(7);
  const int n = 160;  // samples per edge: (n + 1)(n + 2) / 2 points of the triangle
  for (int trial = 0; trial < 150; ++trial) {
    Point3 v[3];
    for (Point3& x : v)
      for (double& c : x) c = rng.uniform(-1, 1);
    if (trial % 5 == 0)  // a sliver: the third vertex near the first edge
      for (int i = 0; i < 3; ++i) v[2][i] = 0.3 * v[0][i] + 0.7 * v[1][i] + 1e-4 * rng.uniform(-1, 1);
    Point3 p;
    for (double& c : p) c = rng.uniform(-2, 2);
    double sampled = HUGE_VAL;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double s = double(i) / n, t = double(j) / n;
        Point3 q;
        for (int k = 0; k < 3; ++k) q[k] = v[0][k] + s * (v[1][k] - v[0][k]) + t * (v[2][k] - v[0][k]);
        sampled = std::min(sampled, distance(p, q));
      }
    const double longest = std::max({distance(v[0], v[1]), distance(v[1], v[2]), distance(v[2], v[0])});
    const double exact = point_triangle_distance(p, v[0], v[1], v[2]);
    INFO("trial " << trial);
    // A minimum over the triangle: below every sample, and the samples are
    // at most one grid step (longest / n) from any point of the triangle.
    CHECK(exact <= sampled + 1e-12);
    CHECK(sampled <= exact + longest / n);
  }
}

TEST_CASE("the tree search returns the brute-force nearest triangle", "[surface_distance]") {
  const Icosphere bent = test::bumpy_surface(3, 2);  // twisted C: 1280 triangles
  // Targets inside, around and far outside the surface's box.
  const SphereTarget near({0.1, 0.2, 0.3}, 1.5);
  const SphereTarget far({20, -5, 3}, 2.0);
  const EllipsoidTarget flat({0, 0, 0.5}, {4.0, 1.0, 0.2}, Matrix3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
  for (const TargetSurface* target : {static_cast<const TargetSurface*>(&near), static_cast<const TargetSurface*>(&far),
                                      static_cast<const TargetSurface*>(&flat)}) {
    INFO(target->describe());
    const SurfaceDistance d = surface_distance(bent.points, bent.triangles, *target, 500, 11);
    // The same samples, every triangle.
    Rng rng(11);
    double sum = 0.0, worst = 0.0;
    for (int s = 0; s < 500; ++s) {
      const Point3 p = target->sample(rng);
      double best = HUGE_VAL;
      for (const Triangle& t : bent.triangles)
        best = std::min(best, point_triangle_distance(p, bent.points[t[0]], bent.points[t[1]], bent.points[t[2]]));
      sum += best;
      worst = std::max(worst, best);
    }
    CHECK(d.samples == 500);
    CHECK(d.max_target_to_model == worst);  // the same minimum: the same double
    CHECK(d.target_to_model == Approx(sum / 500).epsilon(1e-14));
    double vsum = 0.0;
    for (const Point3& p : bent.points) vsum += target->distance(p);
    CHECK(d.model_to_target == Approx(vsum / bent.points.size()).epsilon(1e-14));
    CHECK(d.e_d == Approx(0.5 * (d.model_to_target + d.target_to_model)));
  }
}

TEST_CASE("e_d of icospheres inscribed in their sphere is within the sagitta", "[surface_distance]") {
  const Point3 o{1.0, -2.0, 0.5};
  const double radius = 3.0;
  const SphereTarget sphere(o, radius);
  double previous = HUGE_VAL;
  for (const int k : {2, 3, 5}) {
    Icosphere s = make_icosphere(k);
    for (Point3& p : s.points)
      for (int i = 0; i < 3; ++i) p[i] = o[i] + radius * p[i];
    const double inscribed = smallest_face_plane_distance(s, o);
    const SurfaceDistance d = surface_distance(s.points, s.triangles, sphere);
    INFO("subdivisions " << k);
    CHECK(d.vertices == s.points.size());
    CHECK(d.samples == s.points.size());
    // Vertices on the sphere, to rounding.
    CHECK(d.max_model_to_target < 1e-14 * radius);
    // A point of the sphere is at most R - r_inscribed from the surface
    // (along its ray from the centre) and generically not on it.
    CHECK(d.max_target_to_model <= radius - inscribed);
    CHECK(d.target_to_model > 0.0);
    CHECK(d.target_to_model < d.max_target_to_model);
    CHECK(d.e_d < previous);  // finer is closer
    previous = d.e_d;
    if (k == 5) CHECK(d.e_d < 1e-4 * radius);
  }
}

TEST_CASE("e_d of an icosphere scaled by 1.1 is about a tenth of the radius", "[surface_distance]") {
  const SphereTarget sphere({0, 0, 0}, 2.0);
  Icosphere s = make_icosphere(4);
  const double inscribed = smallest_face_plane_distance(s, {0, 0, 0});  // of the unit icosphere
  for (Point3& p : s.points)
    for (double& x : p) x *= 2.2;
  const SurfaceDistance d = surface_distance(s.points, s.triangles, sphere, 0, 3);
  CHECK(d.model_to_target == Approx(0.2).epsilon(1e-12));
  CHECK(d.max_model_to_target == Approx(0.2).epsilon(1e-12));
  // Points of the sphere are between 2.2 r_inscribed - 2 and 0.2 from it.
  CHECK(d.target_to_model <= 0.2 + 1e-12);
  CHECK(d.target_to_model >= 2.2 * inscribed - 2.0);
  CHECK(d.e_d == Approx(0.2).epsilon(0.01));
}

TEST_CASE("e_d counts only the vertices of the surface and follows its seed", "[surface_distance]") {
  const SphereTarget sphere({0, 0, 0}, 1.0);
  const Icosphere s = make_icosphere(2);
  std::vector<Point3> padded = s.points;
  padded.push_back({50, 50, 50});  // used by no triangle
  padded.insert(padded.begin(), {-7, 0, 0});
  std::vector<Triangle> shifted = s.triangles;
  for (Triangle& t : shifted)
    for (std::int32_t& v : t) ++v;
  const SurfaceDistance plain = surface_distance(s.points, s.triangles, sphere, 0, 5);
  const SurfaceDistance extra = surface_distance(padded, shifted, sphere, 0, 5);
  CHECK(extra.vertices == s.points.size());
  CHECK(extra.samples == s.points.size());
  CHECK(extra.model_to_target == plain.model_to_target);
  CHECK(extra.target_to_model == plain.target_to_model);
  CHECK(extra.max_model_to_target < 1e-15);
  // The seed decides the samples.
  CHECK(surface_distance(s.points, s.triangles, sphere, 0, 5).target_to_model == plain.target_to_model);
  CHECK(surface_distance(s.points, s.triangles, sphere, 0, 6).target_to_model != plain.target_to_model);
  CHECK(surface_distance(s.points, s.triangles, sphere, 37, 5).samples == 37);
}

TEST_CASE("e_d of a 20k-triangle surface is far from quadratic time", "[surface_distance]") {
  // 20480 triangles and 10242 samples: a loop over every triangle takes
  // about 5 s on the development machine, the tree about 25 ms. The bound
  // leaves a factor 60 for a slow or busy machine and still catches the
  // quadratic path.
  Icosphere s = make_icosphere(5);
  const EllipsoidTarget e({1, 2, 3}, {14, 9, 6}, rotation_about_z(0.3));
  for (Point3& p : s.points) p = e.to_world({14 * p[0], 9 * p[1], 6 * p[2]});
  const auto start = std::chrono::steady_clock::now();
  const SurfaceDistance d = surface_distance(s.points, s.triangles, e);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(d.samples == 10242);
  CHECK(d.max_model_to_target < 1e-12);
  CHECK(d.e_d < 1e-3);
  CHECK(seconds < 1.5);
}

TEST_CASE("e_d rejects an empty surface and bad indices", "[surface_distance]") {
  const SphereTarget sphere({0, 0, 0}, 1.0);
  const std::vector<Point3> points{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  CHECK_THROWS_AS(surface_distance(points, {}, sphere), std::invalid_argument);
  CHECK_THROWS_AS(surface_distance(points, {{0, 1, 3}}, sphere), std::invalid_argument);
  CHECK_THROWS_AS(surface_distance(points, {{0, -1, 2}}, sphere), std::invalid_argument);
  std::vector<Point3> nan = points;
  nan[1][2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(surface_distance(nan, {{0, 1, 2}}, sphere), std::invalid_argument);
  // One triangle is a surface too: its vertices are on the sphere.
  const SurfaceDistance one = surface_distance(points, {{0, 1, 2}}, sphere, 100);
  CHECK(one.max_model_to_target < 1e-15);
  CHECK(one.max_target_to_model <= 2.0);
  CHECK(one.target_to_model > 0.3);
}
