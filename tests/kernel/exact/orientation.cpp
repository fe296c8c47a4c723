// kernel/exact/orientation.h: the sign convention and exactness against a GMP
// rational oracle, on random and adversarial near-degenerate input.
#include "kernel/exact/orientation.h"

#include <algorithm>
#include <array>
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

int permutation_parity(std::array<int, 4> p) {
  int swaps = 0;
  for (int i = 0; i < 4; ++i)
    while (p[i] != i) {
      std::swap(p[i], p[p[i]]);
      ++swaps;
    }
  return swaps % 2;
}

double random_finite(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) return x;
  }
}

}  // namespace

TEST_CASE("the unit tet is positive, its mirror negative", "[orientation]") {
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK(vsdm::orientation(o, x, y, z) == Sign::Positive);
  CHECK(vsdm::orientation(o, y, x, z) == Sign::Negative);
  CHECK(vsdm::orientation(o, x, y, Point3{1, 1, 0}) == Sign::Zero);
  CHECK(vsdm::signed_volume_approx(o, x, y, z) == Approx(1.0 / 6.0));
}

TEST_CASE("all 24 permutations of the unit tet follow the parity", "[orientation]") {
  const Point3 pts[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::array<int, 4> p{0, 1, 2, 3};
  int seen = 0;
  do {
    const Sign expected = permutation_parity(p) == 0 ? Sign::Positive : Sign::Negative;
    CHECK(vsdm::orientation(pts[p[0]], pts[p[1]], pts[p[2]], pts[p[3]]) == expected);
    ++seen;
  } while (std::next_permutation(p.begin(), p.end()));
  CHECK(seen == 24);
}

TEST_CASE("non-finite input is a contract violation", "[orientation]") {
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0};
  const Point3 bad{std::numeric_limits<double>::quiet_NaN(), 0, 0};
  CHECK_THROWS_AS(vsdm::orientation(o, x, y, bad), std::invalid_argument);
  const Point3 inf{0, std::numeric_limits<double>::infinity(), 0};
  CHECK_THROWS_AS(vsdm::orientation(inf, x, y, o), std::invalid_argument);
}

TEST_CASE("agrees with the rational oracle on random bit patterns", "[orientation]") {
  std::mt19937_64 rng(20261213);
  int nonzero = 0;
  for (int it = 0; it < 3000; ++it) {
    Point3 p[4];
    for (auto& q : p)
      for (double& c : q) c = random_finite(rng);
    const Sign s = vsdm::orientation(p[0], p[1], p[2], p[3]);
    REQUIRE(s == rational_orientation(p[0], p[1], p[2], p[3]));
    nonzero += s != Sign::Zero;
  }
  CHECK(nonzero > 2000);  // the test is not trivially all-zero
}

TEST_CASE("agrees with the oracle on points coplanar up to a few ulps", "[orientation]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ulps(-3, 3);
  int zeros = 0, pos = 0, neg = 0;
  const double scales[] = {1.0, 1e-300, 1e300, 1e-150, 1e150};
  const double offsets[] = {0.0, 1e15, -3e9, 1e-5};
  for (double scale : scales)
    for (double offset : offsets)
      for (int it = 0; it < 300; ++it) {
        Point3 a, b, c;
        for (int i = 0; i < 3; ++i) {
          a[i] = offset + scale * u(rng);
          b[i] = offset + scale * u(rng);
          c[i] = offset + scale * u(rng);
        }
        // d on the plane of a, b, c in real arithmetic, then nudged by 0..3 ulps.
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
        const Sign got = vsdm::orientation(a, b, c, d);
        REQUIRE(got == rational_orientation(a, b, c, d));
        zeros += got == Sign::Zero;
        pos += got == Sign::Positive;
        neg += got == Sign::Negative;
      }
  // Near-degenerate cases must exercise all three outcomes.
  CHECK(pos > 100);
  CHECK(neg > 100);
  CHECK(zeros > 0);
}

TEST_CASE("exactly coplanar grid points and denormals", "[orientation]") {
  const double tiny = std::numeric_limits<double>::denorm_min();
  // Four points on the plane z = 0 (exactly), at denormal scale.
  CHECK(vsdm::orientation({0, 0, 0}, {tiny, 0, 0}, {0, tiny, 0}, {3 * tiny, 5 * tiny, 0}) == Sign::Zero);
  // A unit tet at denormal scale: the determinant underflows in binary64,
  // the exact answer is still positive.
  CHECK(vsdm::orientation({0, 0, 0}, {tiny, 0, 0}, {0, tiny, 0}, {0, 0, tiny}) == Sign::Positive);
  CHECK(rational_orientation({0, 0, 0}, {tiny, 0, 0}, {0, tiny, 0}, {0, 0, tiny}) == Sign::Positive);
  // Huge magnitudes: the determinant overflows binary64, the sign is exact.
  const double big = 1e300;
  CHECK(vsdm::orientation({0, 0, 0}, {big, 0, 0}, {0, big, 0}, {0, 0, -big}) == Sign::Negative);
  // A large offset with a unit-size tet: cancellation in binary64.
  const double off = 1e16;
  CHECK(vsdm::orientation({off, off, off}, {off + 2, off, off}, {off, off + 2, off}, {off, off, off + 2}) ==
        Sign::Positive);
}
