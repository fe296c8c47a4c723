// kernel/link/kernel_polytope.h: the binary64 clipper against hand-computed
// volumes and centroids.
#include "kernel/link/kernel_polytope.h"

#include <catch2/catch.hpp>

using vsdm::Box3;
using vsdm::HalfSpace3;
using vsdm::Point3;

TEST_CASE("the unit box clipped to x + y + z < 1 is the unit simplex", "[kernel_polytope]") {
  // (e1, e3, e2) has the origin on its positive side: the region x+y+z < 1.
  const std::vector<HalfSpace3> hs = {{{1, 0, 0}, {0, 0, 1}, {0, 1, 0}}};
  const Box3 box{{0, 0, 0}, {1, 1, 1}};
  bool touches = false;
  const vsdm::ApproxPolytope p = vsdm::approx_kernel_polytope(hs, box, &touches);
  CHECK(p.face_count() == 4);
  CHECK(touches);
  Point3 c;
  CHECK(vsdm::approx_volume_centroid(p, c) == Approx(1.0 / 6.0));
  CHECK(c[0] == Approx(0.25));
  CHECK(c[1] == Approx(0.25));
  CHECK(c[2] == Approx(0.25));
}

TEST_CASE("a box and a slab: volume and centroid", "[kernel_polytope]") {
  // x > 0.25 and x < 0.5 within [0,1]^3: volume 0.25, centroid (0.375, 0.5, 0.5).
  const std::vector<HalfSpace3> hs = {{{0.25, 0, 0}, {0.25, 1, 0}, {0.25, 0, 1}}, {{0.5, 0, 0}, {0.5, 0, 1}, {0.5, 1, 0}}};
  const vsdm::ApproxPolytope p = vsdm::approx_kernel_polytope(hs, Box3{{0, 0, 0}, {1, 1, 1}});
  Point3 c;
  CHECK(vsdm::approx_volume_centroid(p, c) == Approx(0.25));
  CHECK(c[0] == Approx(0.375));
  CHECK(c[1] == Approx(0.5));
  CHECK(c[2] == Approx(0.5));
}

TEST_CASE("opposite half-spaces leave nothing", "[kernel_polytope]") {
  const std::vector<HalfSpace3> hs = {{{0.6, 0, 0}, {0.6, 1, 0}, {0.6, 0, 1}}, {{0.4, 0, 0}, {0.4, 0, 1}, {0.4, 1, 0}}};
  const vsdm::ApproxPolytope p = vsdm::approx_kernel_polytope(hs, Box3{{0, 0, 0}, {1, 1, 1}});
  Point3 c;
  CHECK(vsdm::approx_volume_centroid(p, c) == 0.0);
}

TEST_CASE("the box alone: volume, centroid, touches", "[kernel_polytope]") {
  bool touches = false;
  const vsdm::ApproxPolytope p = vsdm::approx_kernel_polytope({}, Box3{{-1, 0, 2}, {1, 4, 3}}, &touches);
  Point3 c;
  CHECK(vsdm::approx_volume_centroid(p, c) == Approx(8.0));
  CHECK(c[0] == Approx(0.0).margin(1e-12));
  CHECK(c[1] == Approx(2.0));
  CHECK(c[2] == Approx(2.5));
  CHECK(touches);
}
