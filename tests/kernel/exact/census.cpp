// kernel/exact/census.h: counts and offender ids against the rational oracle.
#include "kernel/exact/census.h"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/parallel/thread_pool.h"

using vsdm::Census;
using vsdm::TetMesh;

namespace {

Census oracle_census(const TetMesh& m) {
  Census c;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const vsdm::Tet& k = m.tets[t];
    switch (vsdm::test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]])) {
      case vsdm::Sign::Positive: ++c.positive; break;
      case vsdm::Sign::Zero: ++c.zero; c.zero_ids.push_back(static_cast<std::int32_t>(t)); break;
      case vsdm::Sign::Negative: ++c.negative; c.negative_ids.push_back(static_cast<std::int32_t>(t)); break;
    }
  }
  return c;
}

}  // namespace

TEST_CASE("a clean cube certifies, flipped tets are found by id", "[census]") {
  vsdm::CubeMeshOptions o;
  o.n = 4;
  TetMesh m = vsdm::make_cube_mesh(o);
  Census c = vsdm::exact_census(m);
  CHECK(c.positive == 384);
  CHECK(c.zero == 0);
  CHECK(c.negative == 0);
  CHECK(c.all_positive());
  CHECK_FALSE(c.mirrored());
  CHECK(c.min_abs_volume == Approx(1.0 / 64 / 6));
  vsdm::flip_tet(m, 5);
  vsdm::flip_tet(m, 300);
  c = vsdm::exact_census(m);
  CHECK(c.positive == 382);
  CHECK(c.negative_ids == std::vector<std::int32_t>{5, 300});
  CHECK_FALSE(c.all_positive());
}

TEST_CASE("a consistently mirrored mesh is recognised", "[census]") {
  vsdm::CubeMeshOptions o;
  o.n = 2;
  TetMesh m = vsdm::make_cube_mesh(o);
  for (std::size_t t = 0; t < m.tets.size(); ++t) vsdm::flip_tet(m, t);
  const Census c = vsdm::exact_census(m);
  CHECK(c.negative == m.tets.size());
  CHECK(c.mirrored());
  CHECK_FALSE(c.all_positive());
}

TEST_CASE("degenerate tets are zero, never positive", "[census]") {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}};
  m.labels = {1, 1};
  const Census c = vsdm::exact_census(m);
  CHECK(c.zero == 1);
  CHECK(c.zero_ids == std::vector<std::int32_t>{0});
  CHECK(c.positive == 1);
  CHECK(c.min_abs_volume_tet == 0);
  CHECK(c.min_abs_volume == 0.0);
  CHECK_FALSE(c.all_positive());
}

TEST_CASE("an empty mesh is not all positive", "[census]") {
  const Census c = vsdm::exact_census(TetMesh{});
  CHECK(c.total() == 0);
  CHECK_FALSE(c.all_positive());
  CHECK_FALSE(c.mirrored());
  CHECK(c.min_abs_volume_tet == -1);
}

TEST_CASE("census of heavily jittered meshes matches the oracle", "[census]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    vsdm::CubeMeshOptions o;
    o.n = 6;
    o.jitter = 0.45;
    o.seed = seed;
    const TetMesh m = vsdm::make_cube_mesh(o);
    const Census got = vsdm::exact_census(m), want = oracle_census(m);
    CHECK(got.positive == want.positive);
    CHECK(got.zero == want.zero);
    CHECK(got.negative == want.negative);
    CHECK(got.negative_ids == want.negative_ids);
    CHECK(got.zero_ids == want.zero_ids);
    CHECK(got.negative > 0);  // the jitter really tangles the mesh
  }
}

TEST_CASE("adversarial near-flat tets match the oracle", "[census]") {
  // Each tet: three random points and a fourth on their plane, rounded and
  // nudged by one ulp, at several magnitudes and offsets.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  TetMesh m;
  for (double scale : {1.0, 1e-300, 1e300, 1e-320 / 1e-10})
    for (double off : {0.0, 1e12})
      for (int it = 0; it < 200; ++it) {
        const auto base = static_cast<std::int32_t>(m.points.size());
        vsdm::Point3 a, b, c, d;
        for (int i = 0; i < 3; ++i) {
          a[i] = off + scale * u(rng);
          b[i] = off + scale * u(rng);
          c[i] = off + scale * u(rng);
        }
        const double s = u(rng), t = u(rng);
        for (int i = 0; i < 3; ++i) {
          d[i] = a[i] + s * (b[i] - a[i]) + t * (c[i] - a[i]);
          if (!std::isfinite(d[i])) d[i] = a[i];
          if (it % 3 == 1) d[i] = std::nextafter(d[i], 2 * std::fabs(d[i]) + 1);
        }
        m.points.insert(m.points.end(), {a, b, c, d});
        m.tets.push_back({base, base + 1, base + 2, base + 3});
        m.labels.push_back(0);
      }
  const Census got = vsdm::exact_census(m), want = oracle_census(m);
  CHECK(got.negative_ids == want.negative_ids);
  CHECK(got.zero_ids == want.zero_ids);
  CHECK(got.positive == want.positive);
  CHECK(want.positive > 0);
  CHECK(want.negative > 0);
}

TEST_CASE("census of a subset and contract violations", "[census]") {
  vsdm::CubeMeshOptions o;
  o.n = 2;
  TetMesh m = vsdm::make_cube_mesh(o);
  vsdm::flip_tet(m, 3);
  const Census sub = vsdm::exact_census(m, {7, 3, 1});
  CHECK(sub.total() == 3);
  CHECK(sub.negative_ids == std::vector<std::int32_t>{3});
  CHECK_THROWS_AS(vsdm::exact_census(m, {999}), std::invalid_argument);
  m.tets[0][0] = 1000;
  CHECK_THROWS_AS(vsdm::exact_census(m), std::invalid_argument);
  m.tets[0][0] = 0;
  m.points[0][1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(vsdm::exact_census(m), std::invalid_argument);
}

TEST_CASE("the pooled census equals the plain one on any number of threads", "[census]") {
  // Enough tets for several chunks of the pooled census (65,536 tets each),
  // jittered so that some invert, and flat ones made on purpose.
  vsdm::CubeMeshOptions o;
  o.n = 30;  // 162,000 tets: three chunks
  o.jitter = 0.32;
  TetMesh m = vsdm::make_cube_mesh(o);
  for (const std::size_t t : {5u, 70000u, 140000u}) {
    const vsdm::Tet k = m.tets[t];
    for (int i = 0; i < 3; ++i) m.points[k[3]][i] = m.points[k[0]][i] + m.points[k[1]][i] - m.points[k[2]][i];
  }
  const Census plain = vsdm::exact_census(m), want = oracle_census(m);
  REQUIRE(plain.negative_ids == want.negative_ids);
  REQUIRE(plain.zero_ids == want.zero_ids);
  CHECK(plain.negative > 0);
  for (const unsigned threads : {1u, 2u, 4u}) {
    vsdm::ThreadPool pool(threads);
    const Census c = vsdm::exact_census(m, pool);
    CHECK(c.positive == plain.positive);
    CHECK(c.zero == plain.zero);
    CHECK(c.negative == plain.negative);
    CHECK(c.zero_ids == plain.zero_ids);
    CHECK(c.negative_ids == plain.negative_ids);
    CHECK(c.min_abs_volume_tet == plain.min_abs_volume_tet);
    CHECK(c.min_abs_volume == plain.min_abs_volume);
  }
}
