// mapping/surface/moving_point_grid.h: the nearest point after random moves, against
// brute force, including points and queries outside the grid's box.
#include <limits>

#include <catch2/catch.hpp>

#include "mapping/surface/moving_point_grid.h"
#include "mapping/rng.h"

using namespace vsdm;

namespace {

double d2(const Point3& a, const Point3& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
}

}  // namespace

TEST_CASE("moving point grid: nearest equals brute force after moves", "[moving_point_grid]") {
  Rng rng(17);
  std::vector<Point3> pts(3000);
  for (Point3& p : pts) p = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.2, 0.2)};
  MovingPointGrid grid({-1, -1, -0.2}, {1, 1, 0.2}, pts, 1.0);
  std::size_t outside_queries = 0;
  for (int round = 0; round < 4000; ++round) {
    // Move a few points, some far outside the box.
    for (int k = 0; k < 5; ++k) {
      const auto id = static_cast<std::int32_t>(rng.below(pts.size()));
      const double reach = (round % 50 == 0) ? 4.0 : 1.0;
      pts[id] = {rng.uniform(-reach, reach), rng.uniform(-reach, reach), rng.uniform(-reach, reach) * 0.3};
      grid.move(id, pts[id]);
    }
    const double reach = (round % 7 == 0) ? 3.0 : 1.0;
    const Point3 q{rng.uniform(-reach, reach), rng.uniform(-reach, reach), rng.uniform(-reach, reach)};
    if (std::fabs(q[0]) > 1 || std::fabs(q[1]) > 1 || std::fabs(q[2]) > 0.2) ++outside_queries;
    const std::int32_t got = grid.nearest(q);
    double best = std::numeric_limits<double>::infinity();
    for (const Point3& p : pts) best = std::min(best, d2(p, q));
    REQUIRE(got >= 0);
    CHECK(d2(pts[got], q) == best);
    CHECK(grid.position(got) == pts[got]);
  }
  CHECK(outside_queries > 500);
}

TEST_CASE("moving point grid: degenerate boxes and a single point", "[moving_point_grid]") {
  std::vector<Point3> one{{0.5, 0.5, 0.5}};
  MovingPointGrid flat({0, 0, 0}, {1, 1, 0}, one);  // zero extent along z
  CHECK(flat.nearest({10, -3, 7}) == 0);
  flat.move(0, {-5, -5, -5});
  CHECK(flat.nearest({1, 1, 1}) == 0);
  CHECK(flat.position(0) == Point3{-5, -5, -5});
  std::vector<Point3> none;
  MovingPointGrid empty({0, 0, 0}, {1, 1, 1}, none);
  CHECK(empty.nearest({0, 0, 0}) == -1);
  std::vector<Point3> bad{{0, 0, std::numeric_limits<double>::infinity()}};
  CHECK_THROWS_AS(MovingPointGrid({0, 0, 0}, {1, 1, 1}, bad), std::invalid_argument);
}
