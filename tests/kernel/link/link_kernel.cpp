// kernel/link/link_kernel.h: outcomes kept apart, certified points, agreement
// with an independent rational oracle on random and degenerate links.
#include "kernel/link/link_kernel.h"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/exact/orientation.h"
#include "tests/support/kernel_oracle.h"

using vsdm::Box3;
using vsdm::HalfSpace3;
using vsdm::KernelKind;
using vsdm::Point3;

namespace {

HalfSpace3 x_above(double v) { return {{v, 0, 0}, {v, 1, 0}, {v, 0, 1}}; }
HalfSpace3 x_below(double v) { return {{v, 0, 0}, {v, 0, 1}, {v, 1, 0}}; }
const Box3 kBox{{-2, -2, -2}, {2, 2, 2}};

}  // namespace

TEST_CASE("the four outcomes are kept apart", "[link_kernel]") {
  vsdm::KernelStats st;
  vsdm::KernelResult r = vsdm::analyze_kernel({x_above(0), x_below(1)}, kBox, {}, &st);
  CHECK(r.kind == KernelKind::Interior);
  CHECK(vsdm::test::oracle_strictly_inside({x_above(0), x_below(1)}, r.point));
  CHECK(r.point_is_centroid);
  CHECK(r.point[0] == Approx(0.5));
  CHECK_FALSE(r.used_exact_lp);

  r = vsdm::analyze_kernel({x_above(0.5), x_below(0.5)}, kBox, {}, &st);
  CHECK(r.kind == KernelKind::Flat);
  CHECK(r.used_exact_lp);
  r = vsdm::analyze_kernel({x_above(0.6), x_below(0.4)}, kBox, {}, &st);
  CHECK(r.kind == KernelKind::Empty);
  // Between 1 and the next double there is no double: thin.
  r = vsdm::analyze_kernel({x_above(1.0), x_below(std::nextafter(1.0, 2.0))}, kBox, {}, &st);
  CHECK(r.kind == KernelKind::Thin);
  CHECK(st.calls == 4);
  CHECK(st.interior == 1);
  CHECK(st.flat == 1);
  CHECK(st.empty == 1);
  CHECK(st.thin == 1);
  CHECK(st.exact_lp == 3);
}

TEST_CASE("a slab a few ulps thick: a certified denormal-free point", "[link_kernel]") {
  double x2 = 1.0;
  for (int i = 0; i < 4; ++i) x2 = std::nextafter(x2, 2.0);
  const std::vector<HalfSpace3> hs = {x_above(1.0), x_below(x2)};
  const vsdm::KernelResult r = vsdm::analyze_kernel(hs, kBox);
  REQUIRE(r.kind == KernelKind::Interior);
  CHECK(r.point[0] > 1.0);
  CHECK(r.point[0] < x2);
  CHECK(vsdm::test::oracle_strictly_inside(hs, r.point));
}

TEST_CASE("hints are used and checked", "[link_kernel]") {
  const std::vector<HalfSpace3> hs = {x_above(0), x_below(1)};
  vsdm::KernelOptions o;
  o.hints = {{5, 0, 0}, {0.9, 0, 0}};  // the first is outside
  o.want_centroid = false;
  vsdm::KernelStats st;
  const vsdm::KernelResult r = vsdm::analyze_kernel(hs, kBox, o, &st);
  CHECK(r.kind == KernelKind::Interior);
  CHECK(r.point == Point3{0.9, 0, 0});
  CHECK(st.hint_accepted == 1);
}

TEST_CASE("interior vertices of a mesh: kernel points make the ball positive", "[link_kernel]") {
  vsdm::CubeMeshOptions o;
  o.n = 4;
  o.jitter = 0.45;
  o.seed = 3;
  const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  int interior = 0, other = 0;
  for (std::int32_t v = 0; v < static_cast<std::int32_t>(m.points.size()); ++v) {
    if (topo.on_boundary(v)) continue;
    const auto hs = vsdm::link_halfspaces(m, topo, v);
    const vsdm::KernelResult r = vsdm::analyze_kernel(hs, vsdm::link_box(m, topo, v));
    if (r.kind != KernelKind::Interior) {
      ++other;
      continue;
    }
    ++interior;
    // Moving v to the point makes every tet of its ball positive (oracle).
    vsdm::TetMesh moved = m;
    moved.points[v] = r.point;
    for (std::int32_t t : topo.one_ball(v)) {
      const vsdm::Tet& k = moved.tets[t];
      REQUIRE(vsdm::test::rational_orientation(moved.points[k[0]], moved.points[k[1]], moved.points[k[2]],
                                               moved.points[k[3]]) == vsdm::Sign::Positive);
    }
  }
  CHECK(interior > 20);
}

TEST_CASE("agrees with the rational vertex-enumeration oracle", "[link_kernel]") {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> count(1, 7);
  int kinds[4] = {0, 0, 0, 0};
  for (int it = 0; it < 400; ++it) {
    std::vector<HalfSpace3> hs;
    const int m = count(rng);
    const int mode = it % 4;
    for (int i = 0; i < m; ++i) {
      HalfSpace3 h;
      for (Point3* p : {&h.a, &h.b, &h.c})
        for (double& x : *p) x = u(rng);
      if (mode == 1 && i > 0) {
        // Planes through one point (CGAL issue 4882's case).
        h.a = hs[0].a;
      }
      if (mode == 2 && i == 1) {
        // The reverse of the first: a flat region (or empty).
        h = {hs[0].a, hs[0].c, hs[0].b};
      }
      if (mode == 3 && i == 0) h.c = {2 * h.b[0] - h.a[0], 2 * h.b[1] - h.a[1], 2 * h.b[2] - h.a[2]};  // near-collinear
      hs.push_back(h);
    }
    const Box3 box{{-1, -1, -1}, {1, 1, 1}};
    const vsdm::KernelResult r = vsdm::analyze_kernel(hs, box);
    const KernelKind want = vsdm::test::oracle_kernel_kind(hs, box);
    INFO("case " << it);
    if (want == KernelKind::Interior) {
      REQUIRE((r.kind == KernelKind::Interior || r.kind == KernelKind::Thin));
    } else {
      REQUIRE(r.kind == want);
    }
    if (r.kind == KernelKind::Interior) REQUIRE(vsdm::test::oracle_strictly_inside(hs, r.point));
    ++kinds[static_cast<int>(r.kind)];
  }
  CHECK(kinds[static_cast<int>(KernelKind::Interior)] > 50);
  CHECK(kinds[static_cast<int>(KernelKind::Empty)] > 20);
  CHECK(kinds[static_cast<int>(KernelKind::Flat)] > 20);
}

TEST_CASE("find_kernel_point: certified points are inside by the rational oracle, empty kernels give none",
          "[link_kernel]") {
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> count(1, 7);
  int certified = 0, empty = 0, interior = 0;
  for (int it = 0; it < 400; ++it) {
    std::vector<HalfSpace3> hs;
    const int m = count(rng);
    for (int i = 0; i < m; ++i) {
      HalfSpace3 h;
      for (Point3* p : {&h.a, &h.b, &h.c})
        for (double& x : *p) x = u(rng);
      if (it % 2 == 1 && i > 0) h.a = hs[0].a;  // planes through one point
      hs.push_back(h);
    }
    const Box3 box{{-1, -1, -1}, {1, 1, 1}};
    vsdm::KernelStats st;
    const vsdm::KernelPoint r = vsdm::find_kernel_point(hs, box, {}, &st);
    const KernelKind want = vsdm::test::oracle_kernel_kind(hs, box);
    INFO("case " << it);
    CHECK(st.work == r.work);
    CHECK(r.work > 0);
    if (r.certified) {
      ++certified;
      REQUIRE(vsdm::test::oracle_strictly_inside(hs, r.point));
    }
    if (want == KernelKind::Empty || want == KernelKind::Flat) {
      ++empty;
      REQUIRE_FALSE(r.certified);
    }
    // Random regions are fat: the float path finds a point in every one.
    if (want == KernelKind::Interior) {
      ++interior;
      CHECK(r.certified);
    }
  }
  CHECK(certified > 50);
  CHECK(empty > 20);
  CHECK(interior == certified);
}

TEST_CASE("find_kernel_point on a tangled cube: every certified point makes the ball positive", "[link_kernel]") {
  vsdm::CubeMeshOptions o;
  o.n = 6;
  o.jitter = 0.6;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  int certified = 0, exact_lps = 0;
  for (std::int32_t v = 0; v < static_cast<std::int32_t>(m.points.size()); ++v) {
    if (topo.on_boundary(v)) continue;
    const std::vector<HalfSpace3> hs = vsdm::link_halfspaces(m, topo, v);
    const Box3 box = vsdm::link_box(m, topo, v);
    const vsdm::KernelPoint r = vsdm::find_kernel_point(hs, box);
    const KernelKind exact = vsdm::analyze_kernel(hs, box).kind;
    exact_lps += r.used_exact_lp;
    INFO("vertex " << v);
    if (!r.certified) {
      CHECK(exact != KernelKind::Interior);  // the float path misses no fat kernel here
      continue;
    }
    ++certified;
    CHECK(exact == KernelKind::Interior);
    const Point3 old = m.points[v];
    m.points[v] = r.point;
    for (const std::int32_t t : topo.one_ball(v)) {
      const vsdm::Tet& k = m.tets[t];
      REQUIRE(vsdm::test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) ==
              vsdm::Sign::Positive);
    }
    m.points[v] = old;
  }
  CHECK(certified > 20);
  CHECK(exact_lps < certified);  // the exact LP is the exception, not the rule
}
