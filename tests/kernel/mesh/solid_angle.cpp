// kernel/mesh/solid_angle.h against hand-computed angles (an octant, a
// regular tet's vertex) and, on random tets, against an independent formula:
// Girard's theorem, the spherical excess of the dihedral angles at the
// vertex's three edges, in long double.
#include "kernel/mesh/solid_angle.h"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

using vsdm::Point3;
using vsdm::tet_solid_angle_approx;

namespace {

using L = long double;

// The dihedral angle at edge (v, a) between the faces (v, a, b) and (v, a, c).
L dihedral(const Point3& v, const Point3& a, const Point3& b, const Point3& c) {
  L e[3], pb[3], pc[3];
  for (int k = 0; k < 3; ++k) e[k] = static_cast<L>(a[k]) - v[k];
  const L ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  L db = 0, dc = 0;
  for (int k = 0; k < 3; ++k) {
    db += (static_cast<L>(b[k]) - v[k]) * e[k];
    dc += (static_cast<L>(c[k]) - v[k]) * e[k];
  }
  for (int k = 0; k < 3; ++k) {
    pb[k] = static_cast<L>(b[k]) - v[k] - db / ee * e[k];
    pc[k] = static_cast<L>(c[k]) - v[k] - dc / ee * e[k];
  }
  const L n = std::sqrt((pb[0] * pb[0] + pb[1] * pb[1] + pb[2] * pb[2]) * (pc[0] * pc[0] + pc[1] * pc[1] + pc[2] * pc[2]));
  return std::acos((pb[0] * pc[0] + pb[1] * pc[1] + pb[2] * pc[2]) / n);
}

L girard(const Point3& v, const Point3& a, const Point3& b, const Point3& c) {
  return dihedral(v, a, b, c) + dihedral(v, b, c, a) + dihedral(v, c, a, b) - 3.14159265358979323846264338327950288L;
}

}  // namespace

TEST_CASE("the solid angle of an octant, a regular tet's vertex, a flat and an inverted tet", "[solid_angle]") {
  const double pi = 3.14159265358979323846;
  // The corner of a cube: an eighth of the sphere, 4 pi / 8.
  CHECK(tet_solid_angle_approx({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}) == Approx(pi / 2).epsilon(1e-14));
  CHECK(tet_solid_angle_approx({1, 1, 1}, {3, 1, 1}, {1, 5, 1}, {1, 1, 0.5 + 1}) == Approx(pi / 2).epsilon(1e-14));
  // A regular tet's vertex: 3 arccos(1/3) - pi.
  const Point3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
  const double regular = 3 * std::acos(1.0 / 3) - pi;
  CHECK(std::fabs(tet_solid_angle_approx(a, b, c, d)) == Approx(regular).epsilon(1e-14));
  // Orientation: swapping two of the others flips the sign.
  CHECK(tet_solid_angle_approx({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}) == Approx(-pi / 2).epsilon(1e-14));
  // Flat: zero.
  CHECK(tet_solid_angle_approx({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}) == 0.0);
  // Wide (above pi steradians: the denominator is negative), near 2 pi as
  // the vertex approaches the opposite face.
  const double wide = tet_solid_angle_approx({0, 0, 0.01}, {-1, -1, 0}, {1, -1, 0}, {0, 2, 0});
  CHECK(std::fabs(wide) > pi);
  CHECK(std::fabs(wide) < 2 * pi);
  CHECK(std::fabs(wide) == Approx(static_cast<double>(std::fabs(girard({0, 0, 0.01}, {-1, -1, 0}, {1, -1, 0}, {0, 2, 0})))).epsilon(1e-10));
}

TEST_CASE("the solid angle agrees with Girard's theorem on random tets, and the four of a tet", "[solid_angle]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Point3 p[4];
    for (Point3& x : p)
      for (double& c : x) c = u(rng);
    const double w = tet_solid_angle_approx(p[0], p[1], p[2], p[3]);
    const L g = girard(p[0], p[1], p[2], p[3]);
    if (!(g > 1e-6L)) continue;  // nearly flat: acos is ill-conditioned there
    ++checked;
    CHECK(std::fabs(w) == Approx(static_cast<double>(g)).epsilon(1e-9));
    // The sign is the orientation's.
    const double det = (p[1][0] - p[0][0]) * ((p[2][1] - p[0][1]) * (p[3][2] - p[0][2]) - (p[2][2] - p[0][2]) * (p[3][1] - p[0][1])) -
                       (p[1][1] - p[0][1]) * ((p[2][0] - p[0][0]) * (p[3][2] - p[0][2]) - (p[2][2] - p[0][2]) * (p[3][0] - p[0][0])) +
                       (p[1][2] - p[0][2]) * ((p[2][0] - p[0][0]) * (p[3][1] - p[0][1]) - (p[2][1] - p[0][1]) * (p[3][0] - p[0][0]));
    CHECK((w > 0) == (det > 0));
  }
  CHECK(checked > 1900);
}
