// kernel/exact/inversion_margin.h: the bound holds (no perturbation within
// it changes the sign, by GMP rationals), it is not absurdly loose (the
// perturbation along the first-order worst direction flips the tet not far
// above it), and float32 rounding of a tet with margin >= 2^-24 keeps it
// positive.
#include "kernel/exact/inversion_margin.h"

#include <gmpxx.h>

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"

using vsdm::Point3;

namespace {

using Tet4 = std::array<Point3, 4>;

// D with every coordinate c_s replaced by c_s (1 + delta_s), exactly.
mpq_class perturbed_det(const Tet4& t, const double delta[4][3], double scale = 1.0) {
  mpq_class q[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) q[i][k] = mpq_class(t[i][k]) * (1 + mpq_class(delta[i][k]) * mpq_class(scale));
  mpq_class m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m[i][k] = q[i + 1][k] - q[0][k];
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// The first-order worst direction: delta_s = -sign(c_s dD/dc_s), the
// derivative taken exactly by a unit change of c_s's factor.
void worst_direction(const Tet4& t, double dir[4][3]) {
  const double zero[4][3] = {};
  const mpq_class d0 = perturbed_det(t, zero);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      double e[4][3] = {};
      e[i][k] = 1.0;
      // D is affine in each coordinate: D(c_s (1 + 1)) - D(c) = c_s dD/dc_s.
      const int s = sgn(perturbed_det(t, e) - d0);
      dir[i][k] = s > 0 ? -1.0 : s < 0 ? 1.0 : 0.0;
    }
}

// The first e > 0 (to a relative 1e-6) at which the tet with
// delta = e dir is not positive, by exact signs: a geometric scan from
// `from` in steps of 1 %, then bisection in the bracket; 1 if none below 1.
double flip_along(const Tet4& t, const double dir[4][3], double from) {
  double lo = from, hi = from;
  while (sgn(perturbed_det(t, dir, hi)) > 0) {
    lo = hi;
    hi *= 1.01;
    if (hi >= 1) return 1.0;
  }
  while (hi - lo > 1e-6 * hi) {
    const double mid = 0.5 * (lo + hi);
    (sgn(perturbed_det(t, dir, mid)) > 0 ? lo : hi) = mid;
  }
  return hi;
}

double margin(const Tet4& t) { return vsdm::inversion_margin(t[0], t[1], t[2], t[3]); }

// Checks soundness on the worst direction and on random corners and
// interior points of the cube of perturbations of size eps; returns the
// ratio of the flip along the worst direction to eps.
double check_sound(const Tet4& t, std::mt19937_64& rng) {
  const double eps = margin(t);
  REQUIRE(eps > 0);
  double dir[4][3];
  worst_direction(t, dir);
  CHECK(sgn(perturbed_det(t, dir, eps)) > 0);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    double d[4][3];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) d[i][k] = trial % 2 ? (u(rng) < 0 ? -eps : eps) : eps * u(rng);
    CHECK(sgn(perturbed_det(t, d)) > 0);
  }
  return flip_along(t, dir, eps) / eps;
}

}  // namespace

TEST_CASE("inversion margin of a regular tet: sound, and within a small factor of the flip", "[margin]") {
  std::mt19937_64 rng(1);
  const double s = 1.0 / std::sqrt(2.0);
  // Regular, positive (det(b-a, c-a, d-a) > 0), centred at the origin.
  Tet4 t{{{-1, 0, -s}, {1, 0, -s}, {0, 1, s}, {0, -1, s}}};
  REQUIRE(vsdm::test::rational_orientation(t[0], t[1], t[2], t[3]) == vsdm::Sign::Positive);
  const double ratio = check_sound(t, rng);
  CHECK(ratio >= 1.0);
  CHECK(ratio < 4.0);  // the higher-order terms weigh at margins of 0.2
  // Away from the origin, relative perturbations are larger in absolute
  // terms: the margin shrinks roughly with the offset.
  Tet4 far = t;
  for (Point3& p : far) p[0] += 100;
  const double ratio_far = check_sound(far, rng);
  CHECK(ratio_far < 1.5);
  CHECK(margin(far) < margin(t) / 20);
}

TEST_CASE("inversion margin of near-flat tets is tight to first order", "[margin]") {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 40; ++trial) {
    Tet4 t;
    for (int i = 0; i < 3; ++i) t[i] = {u(rng), u(rng), 0.1 * u(rng)};
    // d near the plane of a, b, c, at a height h relative to the size.
    const double h = std::pow(10.0, -1 - (trial % 12));
    Point3 g{(t[0][0] + t[1][0] + t[2][0]) / 3, (t[0][1] + t[1][1] + t[2][1]) / 3, (t[0][2] + t[1][2] + t[2][2]) / 3};
    t[3] = {g[0] + 0.3 * u(rng), g[1] + 0.3 * u(rng), g[2]};
    // Put d on the plane (in binary64), then push it off by h along z.
    const double n[3] = {(t[1][1] - t[0][1]) * (t[2][2] - t[0][2]) - (t[1][2] - t[0][2]) * (t[2][1] - t[0][1]),
                         (t[1][2] - t[0][2]) * (t[2][0] - t[0][0]) - (t[1][0] - t[0][0]) * (t[2][2] - t[0][2]),
                         (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[1][1] - t[0][1]) * (t[2][0] - t[0][0])};
    if (std::fabs(n[2]) < 0.1) continue;
    t[3][2] = t[0][2] - (n[0] * (t[3][0] - t[0][0]) + n[1] * (t[3][1] - t[0][1])) / n[2];
    t[3][2] += (n[2] > 0 ? h : -h);
    if (vsdm::test::rational_orientation(t[0], t[1], t[2], t[3]) != vsdm::Sign::Positive) std::swap(t[0], t[1]);
    REQUIRE(vsdm::test::rational_orientation(t[0], t[1], t[2], t[3]) == vsdm::Sign::Positive);
    const double ratio = check_sound(t, rng);
    INFO("height " << h << ", margin " << margin(t));
    CHECK(ratio >= 1.0);
    CHECK(ratio < (h < 1e-3 ? 1.01 : 3.0));
  }
}

TEST_CASE("inversion margin: the rational path for tets flat to within ulps", "[margin]") {
  std::mt19937_64 rng(3);
  // a, b, c on the plane z = 0 and d one ulp above it at a large offset: the
  // binary64 enclosure of D cannot exclude zero.
  const double off = 1e15;
  Tet4 t{{{off, off, 0}, {off + 3, off, 0}, {off, off + 2, 0}, {off + 1, off + 1, std::nextafter(0.0, 1.0)}}};
  REQUIRE(vsdm::test::rational_orientation(t[0], t[1], t[2], t[3]) == vsdm::Sign::Positive);
  const double eps = margin(t);
  CHECK(eps >= 0);
  if (eps > 0) check_sound(t, rng);
  // A tet at a height of 1e-9 at offset 1e6 in x and y, 1 in z: the z
  // coordinates decide, margin about 6e-9 (D) / 12 (G1, the z terms).
  Tet4 u{{{1e6, 1e6, 1}, {1e6 + 3, 1e6, 1}, {1e6, 1e6 + 2, 1}, {1e6 + 1, 1e6 + 1, 1 + 1e-9}}};
  const double ratio = check_sound(u, rng);
  CHECK(ratio < 1.01);
  CHECK(margin(u) > 4.9e-10);
  CHECK(margin(u) < 5e-10);
}

TEST_CASE("inversion margin is zero for non-positive tets and invariant under powers of two", "[margin]") {
  Tet4 t{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.3, 0.7}}};
  const double e = margin(t);
  CHECK(e > 0);
  Tet4 flat = t;
  flat[3][2] = 0;
  CHECK(margin(flat) == 0.0);
  Tet4 neg = t;
  std::swap(neg[0], neg[1]);
  CHECK(margin(neg) == 0.0);
  for (const int k : {-1000, -60, 7, 900}) {
    Tet4 s = t;
    for (Point3& p : s)
      for (double& x : p) x = std::ldexp(x, k);
    CHECK(margin(s) == e);
  }
  const Tet4 zero{};
  CHECK(margin(zero) == 0.0);
  Tet4 bad = t;
  bad[2][1] = std::nan("");
  CHECK_THROWS_AS(margin(bad), std::invalid_argument);
}

TEST_CASE("a margin of at least 2^-24 means the float32-rounded tet is positive", "[margin]") {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::size_t above = 0, below = 0, below_flipped = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    // Thin tets near a random offset: heights spread over the float32 scale.
    const Point3 o{10 * u(rng), 10 * u(rng), 10 * u(rng)};
    Tet4 t{{o, {o[0] + 0.01, o[1], o[2]}, {o[0], o[1] + 0.01, o[2]}, {o[0] + 0.003, o[1] + 0.003, o[2]}}};
    t[3][2] += std::ldexp(0.01, -8 - static_cast<int>(trial % 24)) * (1 + u(rng));
    if (vsdm::test::rational_orientation(t[0], t[1], t[2], t[3]) != vsdm::Sign::Positive) continue;
    Tet4 r = t;
    for (Point3& p : r)
      for (double& x : p) x = static_cast<float>(x);
    const bool positive = vsdm::test::rational_orientation(r[0], r[1], r[2], r[3]) == vsdm::Sign::Positive;
    if (margin(t) >= vsdm::kFloat32UnitRoundoff) {
      ++above;
      CHECK(positive);
    } else {
      ++below;
      below_flipped += !positive;
    }
  }
  // Both sides of the threshold were exercised, and some tets below it do
  // flip (the test would be empty otherwise).
  CHECK(above > 200);
  CHECK(below > 200);
  CHECK(below_flipped > 20);
}

TEST_CASE("inversion_margins of a mesh", "[margin]") {
  vsdm::TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.tets = {{0, 1, 2, 3}, {1, 0, 2, 3}};
  m.labels = {1, 1};
  const std::vector<double> e = vsdm::inversion_margins(m);
  REQUIRE(e.size() == 2);
  CHECK(e[0] > 0.01);
  CHECK(e[1] == 0.0);
  m.tets.push_back({0, 1, 2, 7});
  m.labels.push_back(1);
  CHECK_THROWS_AS(vsdm::inversion_margins(m), std::invalid_argument);
}
