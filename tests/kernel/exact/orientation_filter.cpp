// kernel/exact/orientation_filter.h: the inline semi-static filter is never
// wrong when it claims a sign (against the GMP rational oracle, on random
// bit patterns, near-coplanar points at extreme scales and offsets, and the
// range edges), it abstains where it must, and filtered_orientation is the
// exact orientation everywhere.
#include "kernel/exact/orientation_filter.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"

using vsdm::Point3;
using vsdm::Sign;
using vsdm::test::rational_orientation;

namespace {

double random_finite(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) return x;
  }
}

// Checks one case; returns whether the filter was certain.
bool check(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Sign truth = rational_orientation(a, b, c, d);
  const vsdm::OrientationEstimate e = vsdm::orientation_estimate(a, b, c, d);
  if (e.certain) REQUIRE(e.sign == truth);
  REQUIRE(vsdm::filtered_orientation(a, b, c, d) == truth);
  return e.certain;
}

}  // namespace

TEST_CASE("the filter decides well-shaped tets and gives their volume", "[orientation_filter]") {
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  vsdm::OrientationEstimate e = vsdm::orientation_estimate(o, x, y, z);
  CHECK(e.certain);
  CHECK(e.sign == Sign::Positive);
  CHECK(e.det == 1.0);
  e = vsdm::orientation_estimate(o, y, x, z);
  CHECK(e.certain);
  CHECK(e.sign == Sign::Negative);
  // A zero column (every x difference 0): exactly flat, decided.
  e = vsdm::orientation_estimate({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 3, 7});
  CHECK(e.certain);
  CHECK(e.sign == Sign::Zero);
  // The plane z = x + y, no zero column: the filter abstains, the exact test says 0.
  const Point3 a{1, 0, 1}, b{0, 1, 1}, c{1, 1, 2};
  e = vsdm::orientation_estimate(o, a, b, c);
  CHECK_FALSE(e.certain);
  CHECK(vsdm::filtered_orientation(o, a, b, c) == Sign::Zero);
}

TEST_CASE("the filter agrees with the oracle on random bit patterns", "[orientation_filter]") {
  std::mt19937_64 rng(1414);
  for (int it = 0; it < 3000; ++it) {
    Point3 p[4];
    for (auto& q : p)
      for (double& c : q) c = random_finite(rng);
    check(p[0], p[1], p[2], p[3]);
  }
}

TEST_CASE("the filter agrees with the oracle on random tets and decides most", "[orientation_filter]") {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int certain = 0;
  const int n = 20000;
  for (int it = 0; it < n; ++it) {
    Point3 p[4];
    for (auto& q : p)
      for (double& c : q) c = u(rng);
    certain += check(p[0], p[1], p[2], p[3]);
  }
  CHECK(certain > n * 99 / 100);
}

TEST_CASE("the filter agrees with the oracle on points coplanar up to a few ulps", "[orientation_filter]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ulps(-40, 40);
  int certain = 0, total = 0;
  // Scales and offsets reach both ends of the filter's range (1e-97, 1e102)
  // and beyond, where it must abstain.
  const double scales[] = {1.0, 1e-300, 1e300, 1e-96, 1e-98, 1e101, 1e103, 1e-150, 1e150};
  const double offsets[] = {0.0, 1e15, -3e9, 1e-5};
  for (const double scale : scales)
    for (const double offset : offsets)
      for (int it = 0; it < 200; ++it) {
        Point3 a, b, c;
        for (int i = 0; i < 3; ++i) {
          a[i] = offset + scale * u(rng);
          b[i] = offset + scale * u(rng);
          c[i] = offset + scale * u(rng);
        }
        const double s = u(rng), t = u(rng);
        Point3 d;
        for (int i = 0; i < 3; ++i) {
          d[i] = a[i] + s * (b[i] - a[i]) + t * (c[i] - a[i]);
          if (!std::isfinite(d[i])) d[i] = a[i];
          const int k = ulps(rng);
          for (int j = 0; j < std::abs(k); ++j)
            d[i] = std::nextafter(d[i], k > 0 ? std::numeric_limits<double>::infinity()
                                              : -std::numeric_limits<double>::infinity());
        }
        certain += check(a, b, c, d);
        ++total;
      }
  // Some near-flat cases are decided (40 ulps off the plane at unit scale),
  // and not all: the filter does abstain.
  CHECK(certain > 0);
  CHECK(certain < total);
}

TEST_CASE("the filter abstains outside its range and on non-finite input", "[orientation_filter]") {
  const double tiny = std::numeric_limits<double>::denorm_min();
  // Below 1e-97 (eps could underflow): abstain, the exact test decides.
  vsdm::OrientationEstimate e = vsdm::orientation_estimate({0, 0, 0}, {tiny, 0, 0}, {0, tiny, 0}, {0, 0, tiny});
  CHECK_FALSE(e.certain);
  check({0, 0, 0}, {tiny, 0, 0}, {0, tiny, 0}, {0, 0, tiny});
  check({0, 0, 0}, {1e-98, 0, 0}, {0, 1e-98, 0}, {0, 0, 1e-98});
  // At and above 1e102 (det could overflow): abstain.
  e = vsdm::orientation_estimate({0, 0, 0}, {1e300, 0, 0}, {0, 1e300, 0}, {0, 0, -1e300});
  CHECK_FALSE(e.certain);
  check({0, 0, 0}, {1e300, 0, 0}, {0, 1e300, 0}, {0, 0, -1e300});
  check({0, 0, 0}, {1e102, 0, 0}, {0, 1e102, 0}, {0, 0, 1e102});
  // Just inside the range: decided, and right.
  e = vsdm::orientation_estimate({0, 0, 0}, {1e-96, 0, 0}, {0, 1e-96, 0}, {0, 0, 1e-96});
  CHECK(e.certain);
  CHECK(e.sign == Sign::Positive);
  // A large offset with a unit-size tet: the translation rounds, the bound covers it.
  const double off = 1e16;
  check({off, off, off}, {off + 2, off, off}, {off, off + 2, off}, {off, off, off + 2});
  // Non-finite input never gets a claimed sign.
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK_FALSE(vsdm::orientation_estimate({0, 0, 0}, {nan, 0, 0}, {0, 1, 0}, {0, 0, 1}).certain);
  CHECK_FALSE(vsdm::orientation_estimate({0, 0, 0}, {1, 0, 0}, {0, inf, 0}, {0, 0, 1}).certain);
  CHECK_THROWS_AS(vsdm::filtered_orientation({0, 0, 0}, {nan, 0, 0}, {0, 1, 0}, {0, 0, 1}), std::invalid_argument);
}
