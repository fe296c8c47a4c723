// kernel/link/kernel_polytope.h: the binary64 clipper against hand-computed
// volumes and centroids; the binary64 maximin against hand-computed optima
// and the exact LP's sign; the weighted maximin against a hand-computed
// optimum and, as v9's volume-share trial, against random positions.
#include "kernel/link/kernel_polytope.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"
#include "kernel/link/exact_lp.h"
#include "kernel/mesh/topology.h"
#include "kernel/exact/orientation.h"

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

TEST_CASE("the weighted maximin on a hand-computed case, and its refusals", "[kernel_polytope]") {
  const Box3 box{{0, 0, 0}, {1, 1, 1}};
  // The slab 0 < x < 1, the distance to x = 1 weighing 3: max of
  // min(x, 3 (1 - x)) is at x = 3/4, where both are 3/4.
  const std::vector<HalfSpace3> slab = {{{0, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{1, 0, 0}, {1, 0, 1}, {1, 1, 0}}};
  const vsdm::ApproxMaximin a = vsdm::approx_maximin_point(slab, box, {1.0, 3.0});
  CHECK(a.point[0] == Approx(0.75));
  CHECK(a.margin == Approx(0.75));
  // Weights scale the margin, not the optimum, when all are equal.
  const vsdm::ApproxMaximin b = vsdm::approx_maximin_point(slab, box, {2.0, 2.0});
  CHECK(b.point[0] == Approx(0.5));
  CHECK(b.margin == Approx(1.0));
  CHECK_THROWS_AS(vsdm::approx_maximin_point(slab, box, {1.0}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::approx_maximin_point(slab, box, {1.0, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::approx_maximin_point(slab, box, {1.0, NAN}), std::invalid_argument);
}

TEST_CASE("weighted by area over share, the maximin is the ball's max-min volume share", "[kernel_polytope]") {
  // v9's trial (mapping/volume/quality_optimization.cpp): weights area(face)
  // / share make the LP maximise min_t volume(t) / share(t) over v's ball.
  // Checked against random positions of v in its box: none does better.
  vsdm::CubeMeshOptions o;
  o.n = 5;
  o.jitter = 0.3;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (std::int32_t v = 0; v < static_cast<std::int32_t>(m.points.size()); ++v) {
    if (topo.on_boundary(v)) continue;
    const auto ball = topo.one_ball(v);
    const std::vector<HalfSpace3> hs = vsdm::link_halfspaces(m, topo, v);
    std::vector<double> share, weight;
    for (std::size_t i = 0; i < hs.size(); ++i) share.push_back(0.01 + unit(rng));
    for (std::size_t i = 0; i < hs.size(); ++i) {
      const HalfSpace3& h = hs[i];
      const double u[3] = {h.b[0] - h.a[0], h.b[1] - h.a[1], h.b[2] - h.a[2]};
      const double w[3] = {h.c[0] - h.a[0], h.c[1] - h.a[1], h.c[2] - h.a[2]};
      const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      weight.push_back(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / share[i]);
    }
    const Box3 box = vsdm::link_box(m, topo, v);
    const vsdm::ApproxMaximin a = vsdm::approx_maximin_point(hs, box, weight);
    const auto worst_ratio = [&](const Point3& p) {
      const Point3 keep = m.points[v];
      m.points[v] = p;
      double r = INFINITY;
      std::size_t i = 0;
      for (const std::int32_t t : ball) {
        const vsdm::Tet& k = m.tets[t];
        r = std::min(r, vsdm::signed_volume_approx(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) /
                            share[i++]);
      }
      m.points[v] = keep;
      return r;
    };
    const double best = worst_ratio(a.point);
    // volume = area x distance / 3 and weight = 2 area / share: margin = 6 best.
    CHECK(a.margin == Approx(6 * best).epsilon(1e-9));
    for (int k = 0; k < 300; ++k) {
      Point3 p;
      for (int c = 0; c < 3; ++c) p[c] = box.lo[c] + (box.hi[c] - box.lo[c]) * unit(rng);
      CHECK(worst_ratio(p) <= best * (1 + 1e-9) + 1e-15);
    }
    ++checked;
  }
  CHECK(checked >= 20);
}
