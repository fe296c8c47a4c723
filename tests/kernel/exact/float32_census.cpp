// kernel/exact/float32_census.h: the rounding is float32's (against the
// hardware cast and hand cases at the range limits), and the census is the
// exact census of the rounded mesh (against the GMP rational oracle).
#include "kernel/exact/float32_census.h"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"
#include "tests/support/exact_oracle.h"

using vsdm::TetMesh;

TEST_CASE("round_to_float32 rounds to nearest, ties to even, and overflows to infinity", "[float32]") {
  TetMesh m;
  const double fmax = std::numeric_limits<float>::max();
  m.points = {{1.0 + 0x1p-24, 1.0 + 0x1p-24 + 0x1p-50, 1.0 + 3 * 0x1p-24},
              {fmax, std::nextafter(0x1p128 - 0x1p103, 0.0), 0x1p128 - 0x1p103},
              {-1e300, 1e-50, 0.1}};
  const TetMesh r = vsdm::round_to_float32(m);
  CHECK(r.points[0][0] == 1.0);                // a tie: to the even float 1
  CHECK(r.points[0][1] == 1.0 + 0x1p-23);      // just above the tie: up
  CHECK(r.points[0][2] == 1.0 + 0x1p-22);      // a tie between odd and even: to even
  CHECK(r.points[1][0] == fmax);
  CHECK(r.points[1][1] == fmax);               // below the overflow midpoint
  CHECK(std::isinf(r.points[1][2]));           // the midpoint rounds to 2^128: infinity
  CHECK(r.points[2][0] == -std::numeric_limits<double>::infinity());
  CHECK(r.points[2][1] == 0.0);
  CHECK(r.points[2][2] == static_cast<double>(0.1f));
}

TEST_CASE("float32_census is the exact census of the rounded mesh", "[float32]") {
  std::mt19937_64 rng(5);
  vsdm::CubeMeshOptions o;
  o.n = 5;
  TetMesh m = vsdm::make_cube_mesh(o);
  // Squash the cube into a slab thin enough that float32 rounding of a
  // large offset flips some tets, and jitter it.
  std::uniform_real_distribution<double> u(-1, 1);
  for (vsdm::Point3& p : m.points) {
    p[2] = 3.0 + 4e-7 * p[2] + 1e-8 * u(rng);
    p[0] += 1e-3 * u(rng);
  }
  const vsdm::Float32Census f = vsdm::float32_census(m);
  REQUIRE(f.census_ran);
  CHECK(f.overflow == 0);
  CHECK(f.changed > 0);
  const TetMesh r = vsdm::round_to_float32(m);
  std::size_t positive = 0;
  std::vector<std::int32_t> negative, zero;
  for (std::size_t t = 0; t < r.tets.size(); ++t) {
    const auto& k = r.tets[t];
    const vsdm::Sign s = vsdm::test::rational_orientation(r.points[k[0]], r.points[k[1]], r.points[k[2]], r.points[k[3]]);
    if (s == vsdm::Sign::Positive) ++positive;
    else (s == vsdm::Sign::Zero ? zero : negative).push_back(static_cast<std::int32_t>(t));
  }
  CHECK(f.census.positive == positive);
  CHECK(f.census.negative_ids == negative);
  CHECK(f.census.zero_ids == zero);
  CHECK(f.census.positive < m.tets.size());  // the slab is too thin for float32
  CHECK_FALSE(f.certified());
  // The binary64 mesh itself is fine.
  CHECK(vsdm::exact_census(m).all_positive());
}

TEST_CASE("float32_census: a clean cube certifies and out-of-range coordinates do not", "[float32]") {
  vsdm::CubeMeshOptions o;
  o.n = 4;
  TetMesh m = vsdm::make_cube_mesh(o);
  vsdm::Float32Census f = vsdm::float32_census(m);
  CHECK(f.certified());
  CHECK(f.changed == 0);  // multiples of 1/4 are floats
  m.points[0][0] = 1e39;
  f = vsdm::float32_census(m);
  CHECK(f.overflow == 1);
  CHECK_FALSE(f.census_ran);
  CHECK_FALSE(f.certified());
  m.points[0][0] = 1e-42;
  f = vsdm::float32_census(m);
  CHECK(f.subnormal == 1);
  m.points[0][0] = std::nan("");
  CHECK_THROWS_AS(vsdm::float32_census(m), std::invalid_argument);
}
