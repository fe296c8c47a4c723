// kernel/link/kernel_polytope.h: the binary64 clipper against hand-computed
// volumes and centroids; the binary64 maximin against hand-computed optima
// and the exact LP's sign.
#include "kernel/link/kernel_polytope.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"
#include "kernel/link/exact_lp.h"
#include "kernel/mesh/topology.h"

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

TEST_CASE("the binary64 maximin on hand-computed cases", "[kernel_polytope]") {
  const Box3 box{{0, 0, 0}, {1, 1, 1}};
  // x + y + z < 1: the margin (1 - x - y - z) / sqrt(3) is largest at the
  // origin, 1 / sqrt(3).
  const vsdm::ApproxMaximin a = vsdm::approx_maximin_point({{{1, 0, 0}, {0, 0, 1}, {0, 1, 0}}}, box);
  CHECK(a.point[0] == Approx(0).margin(1e-12));
  CHECK(a.point[1] == Approx(0).margin(1e-12));
  CHECK(a.point[2] == Approx(0).margin(1e-12));
  CHECK(a.margin == Approx(1 / std::sqrt(3.0)));
  CHECK(a.work > 0);
  // The slab 0.25 < x < 0.5: margin 0.125 at x = 0.375.
  const std::vector<HalfSpace3> slab = {{{0.25, 0, 0}, {0.25, 1, 0}, {0.25, 0, 1}}, {{0.5, 0, 0}, {0.5, 0, 1}, {0.5, 1, 0}}};
  const vsdm::ApproxMaximin b = vsdm::approx_maximin_point(slab, box);
  CHECK(b.point[0] == Approx(0.375));
  CHECK(b.margin == Approx(0.125));
  // x > 0.6 and x < 0.4: empty; the least-violating x is 0.5, margin -0.1.
  const std::vector<HalfSpace3> gap = {{{0.6, 0, 0}, {0.6, 1, 0}, {0.6, 0, 1}}, {{0.4, 0, 0}, {0.4, 0, 1}, {0.4, 1, 0}}};
  const vsdm::ApproxMaximin c = vsdm::approx_maximin_point(gap, box);
  CHECK(c.point[0] == Approx(0.5));
  CHECK(c.margin == Approx(-0.1));
  // Only degenerate faces: nothing to maximise, the box centre.
  const vsdm::ApproxMaximin d = vsdm::approx_maximin_point({{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}}, box);
  CHECK(d.point == Point3{0.5, 0.5, 0.5});
}

TEST_CASE("the binary64 maximin agrees with the exact LP's sign on mesh links", "[kernel_polytope]") {
  // Interior links of a tangled cube: a positive binary64 margin at a real
  // point proves interior; a clearly negative optimum says empty (the
  // simplex reached the optimum), so the exact sign must agree.
  vsdm::CubeMeshOptions o;
  o.n = 8;
  o.jitter = 0.6;
  const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  int positive = 0, negative = 0;
  for (std::int32_t v = 0; v < static_cast<std::int32_t>(m.points.size()); ++v) {
    if (topo.on_boundary(v)) continue;
    const std::vector<HalfSpace3> hs = vsdm::link_halfspaces(m, topo, v);
    const Box3 box = vsdm::link_box(m, topo, v);
    const vsdm::ApproxMaximin a = vsdm::approx_maximin_point(hs, box);
    const vsdm::Sign exact = vsdm::exact_kernel_lp(hs, box).t_sign;
    INFO("vertex " << v << ", margin " << a.margin);
    if (a.margin > 1e-9) {
      CHECK(exact == vsdm::Sign::Positive);
      ++positive;
    } else if (a.margin < -1e-9) {
      CHECK(exact == vsdm::Sign::Negative);
      ++negative;
    }
  }
  CHECK(positive > 50);
  CHECK(negative > 20);
}
