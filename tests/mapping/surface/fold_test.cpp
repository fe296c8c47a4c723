// kernel/exact/surface_predicates.h and mapping/surface/fold_test.h: the foldover census
// and the ray-crossing test against the exact GMP rational oracle, on
// random and near-degenerate inputs; the radial-bijection certificate on
// known answers, including a surface with every face positive that covers
// the sphere twice. (These tests of a kernel header live with the mSDM
// tests that use it, in test_mapping.)
#include <cmath>

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"
#include "kernel/exact/surface_predicates.h"
#include "mapping/surface/fold_test.h"
#include "mapping/target/icosphere.h"
#include "mapping/target/sphere_target.h"

using namespace vsdm;
using test::rational_orientation;

namespace {

// The oracle's ray classification, with the same definition in rationals.
RayCrossing oracle_crossing(const Point3& o, const Point3& r, const Point3& a, const Point3& b, const Point3& c) {
  const Sign face = rational_orientation(o, a, b, c);
  if (face == Sign::Zero) return RayCrossing::EdgeOn;
  const Sign s[3] = {rational_orientation(o, a, b, r), rational_orientation(o, b, c, r), rational_orientation(o, c, a, r)};
  bool zero = false;
  for (const Sign x : s) {
    if (x == Sign::Zero) zero = true;
    else if (x != face) return RayCrossing::Miss;
  }
  if (zero) return RayCrossing::Degenerate;
  return face == Sign::Positive ? RayCrossing::Front : RayCrossing::Back;
}

// A double within a few ulps of x.
double nudge(double x, int ulps) {
  for (int i = 0; i < std::abs(ulps); ++i) x = std::nextafter(x, ulps > 0 ? HUGE_VAL : -HUGE_VAL);
  return x;
}

// The double cover: a bipyramid over a 2k-gon whose ring goes round the
// axis twice (alternating laps at slightly different heights, so no two
// vertices coincide). Every face is positive about the origin, yet every
// ray crosses it twice.
void double_cover(std::vector<Point3>& pts, std::vector<Triangle>& tris, int k) {
  const double pi = 3.14159265358979323846;
  pts = {{0, 0, 1}, {0, 0, -1}};
  const int n = 2 * k;
  for (int j = 0; j < n; ++j) {
    const double a = 2 * pi * j / k;  // two laps
    const double z = j < k ? 0.05 : -0.05;
    pts.push_back({std::cos(a), std::sin(a), z});
  }
  for (int j = 0; j < n; ++j) {
    const std::int32_t u = 2 + j, w = 2 + (j + 1) % n;
    tris.push_back({0, u, w});
    tris.push_back({1, w, u});
  }
}

}  // namespace

TEST_CASE("face orientation census matches the rational oracle", "[surface_predicates]") {
  Rng rng(21);
  std::vector<Point3> pts;
  std::vector<Triangle> tris;
  const Point3 o{0.1, -0.3, 0.2};
  // Random faces, many of them nearly through o (coplanar within ulps).
  for (int f = 0; f < 3000; ++f) {
    const auto base = static_cast<std::int32_t>(pts.size());
    Point3 a{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    Point3 b{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    Point3 c;
    if (f % 3 == 0) {
      // c on the plane (o, a, b) up to rounding, then nudged by a few ulps.
      const double s = rng.uniform(-1, 1), t = rng.uniform(-1, 1);
      for (int i = 0; i < 3; ++i) c[i] = nudge(o[i] + s * (a[i] - o[i]) + t * (b[i] - o[i]), static_cast<int>(rng.below(5)) - 2);
    } else if (f % 3 == 1) {
      // Exactly zero: a repeated corner, or the centre itself as a corner.
      c = rng.below(2) ? a : o;
    } else {
      c = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    }
    pts.insert(pts.end(), {a, b, c});
    tris.push_back({base, base + 1, base + 2});
  }
  const FaceOrientationCensus census = face_orientation_census(pts, tris, o);
  std::size_t pos = 0, zero = 0, neg = 0;
  std::vector<std::int32_t> neg_ids, zero_ids;
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const Sign s = rational_orientation(o, pts[tris[f][0]], pts[tris[f][1]], pts[tris[f][2]]);
    if (s == Sign::Positive) ++pos;
    else if (s == Sign::Zero) {
      ++zero;
      zero_ids.push_back(static_cast<std::int32_t>(f));
    } else {
      ++neg;
      neg_ids.push_back(static_cast<std::int32_t>(f));
    }
  }
  CHECK(census.positive == pos);
  CHECK(census.zero == zero);
  CHECK(census.negative == neg);
  CHECK(census.negative_ids == neg_ids);
  CHECK(census.zero_ids == zero_ids);
  CHECK(census.folded() == zero + neg);
  // The inputs really do exercise all three signs.
  CHECK(pos > 100);
  CHECK(neg > 100);
  CHECK(zero > 100);
}

TEST_CASE("fold test of a star-shaped target is the exact census", "[surface_predicates]") {
  Icosphere ico = make_icosphere(3);
  const SphereTarget sphere({0, 0, 0}, 1.0);
  const FoldTest fold(sphere);
  REQUIRE(fold.exact());
  // Fold a few faces by pushing vertices across their neighbours.
  Rng rng(4);
  for (int k = 0; k < 12; ++k) {
    const std::size_t v = rng.below(ico.points.size());
    Point3& p = ico.points[v];
    p = {-p[0] * 0.3 + 0.5 * p[1], p[1] * 0.9, p[2] + 0.4};
  }
  const FoldCensus c = fold.census(ico.points, ico.triangles);
  std::vector<std::int32_t> oracle;
  for (std::size_t f = 0; f < ico.triangles.size(); ++f) {
    const Triangle& t = ico.triangles[f];
    if (rational_orientation({0, 0, 0}, ico.points[t[0]], ico.points[t[1]], ico.points[t[2]]) != Sign::Positive)
      oracle.push_back(static_cast<std::int32_t>(f));
  }
  CHECK(c.exact);
  CHECK(c.folded_ids == oracle);
  CHECK(c.folded() == oracle.size());
  CHECK(fold.count(ico.points, ico.triangles) == oracle.size());
  CHECK(oracle.size() > 10);
}

TEST_CASE("ray-triangle crossing matches the rational oracle", "[surface_predicates]") {
  Rng rng(33);
  std::size_t counts[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k < 20000; ++k) {
    const Point3 o{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const Point3 a{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)};
    const Point3 b{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)};
    const Point3 c{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)};
    Point3 r;
    switch (k % 4) {
      case 0:  // through a vertex, up to ulps
        r = {nudge(o[0] + 2 * (a[0] - o[0]), static_cast<int>(rng.below(3)) - 1), o[1] + 2 * (a[1] - o[1]),
             o[2] + 2 * (a[2] - o[2])};
        break;
      case 1:  // exactly through a vertex
        r = a;
        break;
      default:
        r = {rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
    }
    if (r == o) continue;
    const RayCrossing got = ray_triangle_crossing(o, r, a, b, c);
    CHECK(got == oracle_crossing(o, r, a, b, c));
    ++counts[static_cast<int>(got)];
  }
  // Every outcome but edge-on occurs in numbers.
  CHECK(counts[static_cast<int>(RayCrossing::Miss)] > 1000);
  CHECK(counts[static_cast<int>(RayCrossing::Front)] > 100);
  CHECK(counts[static_cast<int>(RayCrossing::Back)] > 100);
  CHECK(counts[static_cast<int>(RayCrossing::Degenerate)] > 10);
  // A face whose plane holds o.
  CHECK(ray_triangle_crossing({0, 0, 0}, {1, 1, 1}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}) == RayCrossing::EdgeOn);
  CHECK_THROWS_AS(ray_triangle_crossing({0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}),
                  std::invalid_argument);
}

TEST_CASE("radial bijection certificate: known answers", "[surface_predicates]") {
  const Icosphere ico = make_icosphere(2);
  SECTION("an icosphere about its centre is bijective") {
    const StarCertificate c = certify_radial_bijection(ico.points, ico.triangles, {0, 0, 0});
    CHECK(c.verdict == StarVerdict::Bijective);
    CHECK(c.crossings == 1);
    CHECK(c.faces.positive == ico.triangles.size());
    CHECK(c.rays_tried >= 1);
    // The ray used is generic: it crosses exactly one face, exactly.
    const RayCrossingCount n = count_ray_crossings(ico.points, ico.triangles, {0, 0, 0}, c.ray_through);
    CHECK(n.front == 1);
    CHECK(n.generic());
  }
  SECTION("seen from outside, faces fold") {
    const StarCertificate c = certify_radial_bijection(ico.points, ico.triangles, {3, 0, 0});
    CHECK(c.verdict == StarVerdict::FoldedFaces);
    CHECK(c.faces.negative > 0);
  }
  SECTION("inward triangles fold everywhere") {
    std::vector<Triangle> inward = ico.triangles;
    for (Triangle& t : inward) std::swap(t[1], t[2]);
    const StarCertificate c = certify_radial_bijection(ico.points, inward, {0, 0, 0});
    CHECK(c.verdict == StarVerdict::FoldedFaces);
    CHECK(c.faces.negative == inward.size());
  }
  SECTION("every face positive, but a double cover") {
    std::vector<Point3> pts;
    std::vector<Triangle> tris;
    double_cover(pts, tris, 5);
    const StarCertificate c = certify_radial_bijection(pts, tris, {0, 0, 0});
    CHECK(c.faces.all_positive());
    CHECK(c.verdict == StarVerdict::WrongDegree);
    CHECK(c.crossings == 2);
  }
  SECTION("a ray through a vertex is not generic") {
    const RayCrossingCount n = count_ray_crossings(ico.points, ico.triangles, {0, 0, 0}, ico.points[0]);
    CHECK_FALSE(n.generic());
    CHECK(n.degenerate == 5);  // the five faces around that icosahedron vertex
  }
}
