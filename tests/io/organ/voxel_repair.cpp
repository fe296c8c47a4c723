// io/organ/voxel_repair.h: digital topology with known answers, each repair on
// small synthetic masks made here, and the distance map against brute force.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "io/organ/voxel_repair.h"

using vsdm::GridDims;
using vsdm::VoxelMask;

namespace {

struct Grid {
  GridDims d;
  VoxelMask m;
  explicit Grid(std::int64_t nx, std::int64_t ny = -1, std::int64_t nz = -1)
      : d{nx, ny < 0 ? nx : ny, nz < 0 ? nx : nz}, m(d.size(), 0) {}
  std::size_t at(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>(i + d.nx * (j + d.ny * k));
  }
  void set(std::int64_t i, std::int64_t j, std::int64_t k, std::uint8_t v = 1) { m[at(i, j, k)] = v; }
  // Fills the box [lo, hi] (inclusive).
  void box(std::int64_t i0, std::int64_t j0, std::int64_t k0, std::int64_t i1, std::int64_t j1, std::int64_t k1,
           std::uint8_t v = 1) {
    for (std::int64_t k = k0; k <= k1; ++k)
      for (std::int64_t j = j0; j <= j1; ++j)
        for (std::int64_t i = i0; i <= i1; ++i) set(i, j, k, v);
  }
  std::size_t count() const { return static_cast<std::size_t>(std::count(m.begin(), m.end(), 1)); }
};

// A 3x3x3 cube at (o, o, o) with the column through its centre removed: a
// solid torus.
Grid torus(std::int64_t n, std::int64_t o) {
  Grid g(n);
  g.box(o, o, o, o + 2, o + 2, o + 2);
  g.box(o + 1, o + 1, o, o + 1, o + 1, o + 2, 0);
  return g;
}

}  // namespace

TEST_CASE("voxel topology: known answers", "[repair]") {
  {
    const Grid g(4);
    const auto t = vsdm::voxel_topology(g.m, g.d);
    CHECK(t.voxels == 0);
    CHECK(t.components == 0);
    CHECK(t.euler == 0);
    CHECK_FALSE(t.is_ball());
  }
  {
    Grid g(5);
    g.box(1, 1, 1, 3, 3, 3);  // V 27, E 54, F 36, C 8
    const auto t = vsdm::voxel_topology(g.m, g.d);
    CHECK(t.voxels == 27);
    CHECK(t.euler == 1);
    CHECK(t.tunnels() == 0);
    CHECK(t.is_ball());
    g.set(2, 2, 2, 0);  // a one-voxel cavity: the shell is a thick sphere
    const auto h = vsdm::voxel_topology(g.m, g.d);
    CHECK(h.components == 1);
    CHECK(h.cavities == 1);
    CHECK(h.euler == 2);
    CHECK(h.tunnels() == 0);
    CHECK_FALSE(h.is_ball());
  }
  {
    const Grid g = torus(5, 1);
    const auto t = vsdm::voxel_topology(g.m, g.d);
    CHECK(t.voxels == 24);
    CHECK(t.components == 1);
    CHECK(t.cavities == 0);
    CHECK(t.euler == 0);
    CHECK(t.tunnels() == 1);
  }
  {
    Grid g(4);
    g.set(1, 1, 1);
    g.set(2, 2, 1);  // sharing an edge only: two components (6-connectivity)
    CHECK(vsdm::voxel_topology(g.m, g.d).components == 2);
    g.set(2, 1, 1);  // now face-connected
    const auto t = vsdm::voxel_topology(g.m, g.d);
    CHECK(t.components == 1);
    CHECK(t.euler == 1);
  }
  {
    // A background voxel enclosed by faces but open along an edge
    // diagonal is not a cavity: the background is 26-connected.
    Grid g(5);
    g.box(1, 1, 1, 3, 3, 3);
    g.set(2, 2, 2, 0);
    g.set(3, 3, 2, 0);  // opens the centre to the outside through an edge
    g.set(3, 3, 3, 0);
    g.set(3, 3, 1, 0);
    CHECK(vsdm::voxel_topology(g.m, g.d).cavities == 0);
  }
  CHECK_THROWS_AS(vsdm::voxel_topology(VoxelMask(7, 0), GridDims{2, 2, 2}), std::invalid_argument);
}

TEST_CASE("keep_largest_component removes exactly the smaller components", "[repair]") {
  Grid g(12);
  g.box(1, 1, 1, 3, 3, 3);  // 27
  g.box(7, 7, 7, 8, 8, 8);  // 8
  g.set(4, 4, 3);           // edge-adjacent to the cube: its own component
  const auto r = vsdm::keep_largest_component(g.m, g.d);
  CHECK(r.components == 3);
  CHECK(r.kept == 27);
  CHECK(r.removed == 9);
  CHECK(g.count() == 27);
  CHECK(g.m[g.at(2, 2, 2)] == 1);
  CHECK(g.m[g.at(7, 7, 7)] == 0);
  // Equal sizes: the first in voxel order stays (deterministic).
  Grid t(10);
  t.box(6, 6, 6, 7, 7, 7);
  t.box(1, 1, 1, 2, 2, 2);
  CHECK(vsdm::keep_largest_component(t.m, t.d).removed == 8);
  CHECK(t.m[t.at(1, 1, 1)] == 1);
  CHECK(t.m[t.at(6, 6, 6)] == 0);
}

TEST_CASE("fill_cavities fills each cavity, or only the fillable ones", "[repair]") {
  Grid g(13, 7, 7);
  g.box(1, 1, 1, 11, 5, 5);
  g.box(2, 2, 2, 4, 4, 4, 0);  // cavity of 27
  g.set(8, 3, 3, 0);           // cavity of 1
  Grid copy = g;
  const auto all = vsdm::fill_cavities(copy.m, copy.d);
  CHECK(all.cavities == 2);
  CHECK(all.filled_cavities == 2);
  CHECK(all.filled_voxels == 28);
  CHECK(vsdm::voxel_topology(copy.m, copy.d).is_ball());

  VoxelMask fillable(g.d.size(), 1);
  fillable[g.at(3, 3, 3)] = 0;  // one voxel of the big cavity may not be filled
  const auto some = vsdm::fill_cavities(g.m, g.d, &fillable);
  CHECK(some.cavities == 2);
  CHECK(some.filled_cavities == 1);
  CHECK(some.filled_voxels == 1);
  CHECK(g.m[g.at(8, 3, 3)] == 1);
  CHECK(g.m[g.at(3, 3, 3)] == 0);
}

TEST_CASE("squared_distance_map agrees with brute force, anisotropic, with and without the outside", "[repair]") {
  std::mt19937 rng(7);
  const GridDims d{9, 7, 6};
  const std::array<double, 3> w{0.5, 1.25, 2.0};
  for (int round = 0; round < 20; ++round) {
    VoxelMask f(d.size(), 0);
    const int features = round % 5;  // 0: no feature at all
    for (int n = 0; n < features; ++n) f[rng() % f.size()] = 1;
    for (const bool outside : {false, true}) {
      const std::vector<float> dm = vsdm::squared_distance_map(f, d, w, outside);
      for (std::int64_t k = 0; k < d.nz; ++k)
        for (std::int64_t j = 0; j < d.ny; ++j)
          for (std::int64_t i = 0; i < d.nx; ++i) {
            double best = std::numeric_limits<double>::infinity();
            for (std::int64_t c = 0; c < d.nz; ++c)
              for (std::int64_t b = 0; b < d.ny; ++b)
                for (std::int64_t a = 0; a < d.nx; ++a)
                  if (f[static_cast<std::size_t>(a + d.nx * (b + d.ny * c))]) {
                    const double x = w[0] * (i - a), y = w[1] * (j - b), z = w[2] * (k - c);
                    best = std::min(best, x * x + y * y + z * z);
                  }
            if (outside) {
              const std::int64_t p[3] = {i, j, k}, n[3] = {d.nx, d.ny, d.nz};
              for (int a = 0; a < 3; ++a) {
                const double e = w[static_cast<std::size_t>(a)] * static_cast<double>(std::min(p[a] + 1, n[a] - p[a]));
                best = std::min(best, e * e);
              }
            }
            const float got = dm[static_cast<std::size_t>(i + d.nx * (j + d.ny * k))];
            if (std::isinf(best)) {
              CHECK(std::isinf(got));
            } else {
              CHECK(got == Approx(best).epsilon(1e-6));
            }
          }
    }
  }
}

TEST_CASE("close_mask plugs the torus hole with one voxel and never removes any", "[repair]") {
  Grid g = torus(7, 2);
  const Grid before = g;
  // Radius 1: only the middle voxel of the hole has its whole 6-neighbourhood
  // in the dilation (the end voxels see the open space above and below).
  CHECK(vsdm::close_mask(g.m, g.d, {1, 1, 1}, 1.0) == 1);
  CHECK(g.m[g.at(3, 3, 3)] == 1);
  CHECK(g.m[g.at(3, 3, 2)] == 0);
  CHECK(vsdm::voxel_topology(g.m, g.d).tunnels() == 0);
  // Nothing fillable: nothing added.
  Grid h = before;
  const VoxelMask none(h.d.size(), 0);
  CHECK(vsdm::close_mask(h.m, h.d, {1, 1, 1}, 1.0, &none) == 0);
  CHECK(h.m == before.m);
  // A box is closed already.
  Grid b(10);
  b.box(2, 2, 2, 6, 6, 6);
  CHECK(vsdm::close_mask(b.m, b.d, {1, 1, 1}, 2.0) == 0);
  // Extensive on random masks, with anisotropic voxels.
  std::mt19937 rng(3);
  for (int round = 0; round < 10; ++round) {
    Grid r(12, 10, 8);
    for (std::size_t v = 0; v < r.m.size(); ++v) r.m[v] = (rng() % 3) == 0;
    const VoxelMask orig = r.m;
    const std::size_t added = vsdm::close_mask(r.m, r.d, {0.7, 1.0, 1.6}, 1.5);
    std::size_t grown = 0;
    for (std::size_t v = 0; v < orig.size(); ++v) {
      REQUIRE(r.m[v] >= orig[v]);
      grown += r.m[v] != orig[v];
    }
    CHECK(grown == added);
  }
}

TEST_CASE("close_to_ball picks the smallest radius that leaves a ball", "[repair]") {
  Grid g = torus(9, 3);
  const auto r = vsdm::close_to_ball(g.m, g.d, {1, 1, 1}, 8);
  CHECK(r.radius == 1);
  CHECK(r.radius_mm == 1.0);
  CHECK(r.closed_voxels == 1);
  CHECK(r.ball);
  CHECK(r.before.tunnels() == 1);
  CHECK(r.after.tunnels() == 0);
  CHECK(r.after.voxels == 25);

  // A slab of 7 x 7 x 3 voxels around a 3 x 3 hole. The hole's centre c is
  // 2 voxels from the slab in x and y; a ball of radius r around c reaches
  // c + (0, 0, r), at distance sqrt(2^2 + (r - 1)^2) from the slab, which
  // is within r (in the dilation) only from r = 2.5 on: radius 3.
  Grid ring(17);
  ring.box(5, 5, 7, 11, 11, 9);
  ring.box(7, 7, 7, 9, 9, 9, 0);
  Grid small = ring;
  const auto one = vsdm::close_to_ball(small.m, small.d, {1, 1, 1}, 1);
  CHECK(one.radius == 1);
  CHECK_FALSE(one.ball);
  CHECK(one.after.tunnels() == 1);
  Grid two = ring;
  CHECK(vsdm::close_to_ball(two.m, two.d, {1, 1, 1}, 8, nullptr, 2).after.tunnels() == 1);
  const auto three = vsdm::close_to_ball(ring.m, ring.d, {1, 1, 1}, 8);
  CHECK(three.radius == 3);
  CHECK(three.ball);
  CHECK(ring.m[ring.at(8, 8, 8)] == 1);   // the hole's centre is plugged
  CHECK(ring.m[ring.at(8, 8, 9)] == 0);   // its ends stay open: dimples
  // Spacing counts in mm: with 0.5 mm voxels the radius is 3 voxels = 1.5 mm.
  Grid half(17);
  half.box(5, 5, 7, 11, 11, 9);
  half.box(7, 7, 7, 9, 9, 9, 0);
  const auto h3 = vsdm::close_to_ball(half.m, half.d, {0.5, 0.5, 0.5}, 8);
  CHECK(h3.radius == 3);
  CHECK(h3.radius_mm == 1.5);

  // A cavity alone needs no closing: radius 0, filled.
  Grid hollow(7);
  hollow.box(1, 1, 1, 5, 5, 5);
  hollow.box(2, 2, 2, 4, 4, 4, 0);
  const auto f = vsdm::close_to_ball(hollow.m, hollow.d, {1, 1, 1}, 8);
  CHECK(f.radius == 0);
  CHECK(f.filled_voxels == 27);
  CHECK(f.filled_cavities == 1);
  CHECK(f.before.cavities == 1);
  CHECK(f.ball);
  // A fixed radius is used as given.
  Grid t = torus(9, 3);
  CHECK(vsdm::close_to_ball(t.m, t.d, {1, 1, 1}, 8, nullptr, 0).radius == 0);
  CHECK(vsdm::voxel_topology(t.m, t.d).tunnels() == 1);
}
