// mapping/metrics/face_angles.h: corner_angle within 2 ulp of std::atan2
// over its whole domain (random magnitudes, the octant edges, zeros), and
// face_angles against triangle_angles (volume_distortion.h, libm) on random
// and needle-shaped triangles.
#include "mapping/metrics/face_angles.h"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "mapping/metrics/volume_distortion.h"

namespace {

double ulps_apart(double a, double b) {
  if (a == b) return 0;
  const double ulp = std::nextafter(std::max(a, b), INFINITY) - std::max(a, b);
  return std::fabs(a - b) / ulp;
}

}  // namespace

TEST_CASE("corner_angle is within 2 ulp of std::atan2", "[face_angles]") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-300.0, 300.0);
  double worst = 0;
  for (int it = 0; it < 200000; ++it) {
    // Magnitudes from 1e-300 to 1e300, independently for s and d.
    const double s = std::fabs(u(rng)) * std::pow(10.0, it % 2 ? e(rng) : 0.0);
    const double d = u(rng) * std::pow(10.0, it % 3 ? e(rng) : 0.0);
    worst = std::max(worst, ulps_apart(vsdm::corner_angle(s, d), std::atan2(s, d)));
  }
  CHECK(worst <= 2.0);
  // Near the reduction points (tan(pi/8), 1) and the axes.
  for (const double t : {0.41421356237309504880, 1.0, 1e-20, 1e20}) {
    for (int k = -50; k <= 50; ++k) {
      const double s = t + k * 1e-16 * t;
      for (const double d : {1.0, -1.0}) REQUIRE(ulps_apart(vsdm::corner_angle(s, d), std::atan2(s, d)) <= 2.0);
    }
  }
  CHECK(vsdm::corner_angle(0, 0) == 0.0);
  CHECK(vsdm::corner_angle(0, 1) == 0.0);
  CHECK(vsdm::corner_angle(0, -1) == std::atan2(0.0, -1.0));
  CHECK(vsdm::corner_angle(1, 0) == std::atan2(1.0, 0.0));
  CHECK(vsdm::corner_angle(1, 1) == std::atan2(1.0, 1.0));
  const double tiny = std::numeric_limits<double>::denorm_min();
  CHECK(ulps_apart(vsdm::corner_angle(tiny, 1), std::atan2(tiny, 1.0)) <= 2.0);
  CHECK(ulps_apart(vsdm::corner_angle(1, -tiny), std::atan2(1.0, -tiny)) <= 2.0);
}

TEST_CASE("face_angles agrees with triangle_angles", "[face_angles]") {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0;
  for (int it = 0; it < 20000; ++it) {
    vsdm::Point3 a, b, c;
    for (int i = 0; i < 3; ++i) {
      a[i] = u(rng);
      b[i] = u(rng);
      c[i] = it % 4 == 0 ? a[i] + 1e-7 * u(rng) : u(rng);  // a needle now and then
    }
    double f[3], t[3];
    vsdm::face_angles(a, b, c, f);
    vsdm::triangle_angles(a, b, c, t);
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(f[k] - t[k]));
    REQUIRE(std::fabs(f[0] + f[1] + f[2] - 3.14159265358979323846) <= 1e-14);
  }
  // The third angle is pi minus the others, so it carries their rounding
  // (and the cross product's): agreement to 1e-12 rad at unit scale.
  CHECK(worst <= 1e-12);
}
