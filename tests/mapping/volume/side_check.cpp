// mapping/volume/side_check.h: v6's side check moves the free vertices on the
// wrong side of a surface across it. Checked against a hand-computed
// octahedron |x|_1 = 1 (the ray through p crosses it at s = 1 / |p|_1, on a
// face of mean edge sqrt 2), and on random star-shaped surfaces by an
// independent oracle: the winding number of the surface about each vertex
// (the sum of its triangles' solid angles), with the moved vertices on their
// old ray from the centre and the others bit for bit where they were.
#include "mapping/volume/side_check.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "kernel/mesh/topology.h"
#include "mapping/target/icosphere.h"

using vsdm::Point3;
using vsdm::SideSurface;
using vsdm::TetMesh;
using vsdm::Triangle;

namespace {

// The octahedron's eight faces (vertices 0-5: +x, -x, +y, -y, +z, -z),
// oriented outward.
std::vector<Triangle> octahedron_faces() {
  std::vector<Triangle> f;
  for (const std::int32_t x : {0, 1})
    for (const std::int32_t y : {2, 3})
      for (const std::int32_t z : {4, 5}) {
        Triangle t{x, y, z};
        if (((x == 1) + (y == 3) + (z == 5)) % 2 == 1) std::swap(t[1], t[2]);
        f.push_back(t);
      }
  return f;
}

// A mesh whose first six vertices are the octahedron's, then `extra`; every
// extra vertex gets one tet of its own with three octahedron vertices, whose
// label says its side (1: inner). The side check reads the tets only through
// their vertices' balls.
TetMesh with_vertices(const std::vector<Point3>& extra, const std::vector<int>& inner) {
  TetMesh m;
  m.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (std::size_t i = 0; i < extra.size(); ++i) {
    m.points.push_back(extra[i]);
    m.tets.push_back({static_cast<std::int32_t>(6 + i), 0, 2, 4});
    m.labels.push_back(inner[i] ? 1 : 0);
  }
  return m;
}

SideSurface surface_of(std::vector<Triangle> tris) {
  SideSurface s;
  s.name = "test";
  s.centre = {0, 0, 0};
  s.triangles = std::move(tris);
  s.labels = {1};
  return s;
}

std::vector<std::uint8_t> surface_fixed(std::size_t n_surface, std::size_t n) {
  std::vector<std::uint8_t> f(n, 0);
  for (std::size_t i = 0; i < n_surface; ++i) f[i] = 1;
  return f;
}

double length(const Point3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }

// The winding number of a closed oriented surface about p: the sum of the
// signed solid angles of its triangles (Van Oosterom and Strackee) over 4 pi.
double winding(const std::vector<Point3>& x, const std::vector<Triangle>& tris, const Point3& p) {
  long double sum = 0;
  for (const Triangle& t : tris) {
    long double a[3], b[3], c[3];
    for (int i = 0; i < 3; ++i) {
      a[i] = x[t[0]][i] - p[i];
      b[i] = x[t[1]][i] - p[i];
      c[i] = x[t[2]][i] - p[i];
    }
    auto len = [](const long double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
    auto dot = [](const long double* u, const long double* v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
    const long double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                            a[2] * (b[0] * c[1] - b[1] * c[0]);
    const long double la = len(a), lb = len(b), lc = len(c);
    const long double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    sum += 2 * std::atan2(det, den);
  }
  return static_cast<double>(sum / (4 * 3.14159265358979323846L));
}

}  // namespace

TEST_CASE("side check: hand-computed moves across the octahedron", "[side_check]") {
  // 6: outer side, inside (|p|_1 = 0.3); 7: inner side, outside (2.5);
  // 8: outer, outside; 9: inner, inside, nearer than every face's plane;
  // 10: inner, inside, beyond that bound (a ray is cast); 11: fixed, outer, inside.
  const std::vector<Point3> extra{{0.1, 0.1, 0.1}, {2, 0.5, 0}, {2, 2, 2}, {0.2, 0, 0}, {0.5, 0.3, 0.1}, {0.1, 0, 0.1}};
  TetMesh m = with_vertices(extra, {0, 1, 0, 1, 1, 0});
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::vector<std::uint8_t> fixed = surface_fixed(6, m.points.size());
  fixed[11] = 1;
  const TetMesh before = m;
  const vsdm::SideCheckReport r = vsdm::put_on_their_side(m, topo, fixed, {surface_of(octahedron_faces())});
  REQUIRE(r.surfaces.size() == 1);
  CHECK(r.surfaces[0].moved_out == 1);
  CHECK(r.surfaces[0].moved_in == 1);
  CHECK(r.surfaces[0].undecided == 0);
  CHECK(r.surfaces[0].tested == 3);  // 6, 7 and 10; 8 and 9 are decided by the distance bounds
  CHECK(r.moved() == 2);
  const double off = 0.1 * std::sqrt(2.0);  // a tenth of the crossed face's mean edge
  // 6 crosses x + y + z = 1 at (1/3, 1/3, 1/3) and lands off beyond it.
  const double s6 = (1.0 / 3.0) * std::sqrt(3.0) + off;
  for (int i = 0; i < 3; ++i) CHECK(m.points[6][i] == Approx(s6 / std::sqrt(3.0)).epsilon(1e-12));
  // 7 crosses x + y + z = 1 at (0.8, 0.2, 0) and lands off inside it.
  const double l7 = std::sqrt(0.68) - off, n7 = std::sqrt(4.25);
  CHECK(m.points[7][0] == Approx(2 / n7 * l7).epsilon(1e-12));
  CHECK(m.points[7][1] == Approx(0.5 / n7 * l7).epsilon(1e-12));
  CHECK(m.points[7][2] == 0);
  for (const std::size_t v : {0, 1, 2, 3, 4, 5, 8, 9, 10, 11})
    for (int i = 0; i < 3; ++i) CHECK(m.points[v][i] == before.points[v][i]);
}

TEST_CASE("side check: a vertex just inside lands at most halfway to the centre", "[side_check]") {
  // Inner side, outside at |p|_1 = 1.01: the offset (0.1 sqrt 2 ~ 0.14) is
  // longer than the way back to the face, so it lands off inside the face;
  // with a huge offset it stops halfway from the face to the centre.
  TetMesh m = with_vertices({{1.01, 0, 0}}, {1});
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const std::vector<std::uint8_t> fixed = surface_fixed(6, m.points.size());
  TetMesh m2 = m;
  vsdm::put_on_their_side(m, topo, fixed, {surface_of(octahedron_faces())});
  CHECK(m.points[6][0] == Approx(1 - 0.1 * std::sqrt(2.0)).epsilon(1e-12));
  vsdm::SideCheckOptions big;
  big.offset = 100;
  vsdm::put_on_their_side(m2, topo, fixed, {surface_of(octahedron_faces())}, big);
  CHECK(m2.points[6][0] == Approx(0.5).epsilon(1e-12));
}

TEST_CASE("side check: random star-shaped surfaces, checked by the winding number", "[side_check]") {
  const vsdm::Icosphere ico = vsdm::make_icosphere(3);
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int round = 0; round < 6; ++round) {
    // The sphere with its radii perturbed by up to 40 %: star-shaped about
    // the origin, not convex.
    std::vector<Point3> extra;
    std::vector<int> inner;
    TetMesh m;
    for (const Point3& p : ico.points) {
      const double r = 1 + 0.4 * unit(rng);
      m.points.push_back({r * p[0], r * p[1], r * p[2]});
    }
    const std::size_t ns = m.points.size();
    // Random vertices in the box [-1.5, 1.5]^3, each on a random side; the
    // extra tets use three surface vertices (the check reads their labels).
    for (int i = 0; i < 400; ++i) {
      m.points.push_back({1.5 * unit(rng), 1.5 * unit(rng), 1.5 * unit(rng)});
      m.tets.push_back({static_cast<std::int32_t>(ns + i), 0, 1, 2});
      m.labels.push_back(unit(rng) > 0 ? 1 : 0);
    }
    const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
    const std::vector<std::uint8_t> fixed = surface_fixed(ns, m.points.size());
    const TetMesh before = m;
    SideSurface s;
    s.name = "star";
    s.centre = {0, 0, 0};
    s.triangles = ico.triangles;
    s.labels = {1};
    const vsdm::SideCheckReport r = vsdm::put_on_their_side(m, topo, fixed, {s});
    CHECK(r.surfaces[0].undecided == 0);
    std::size_t wrong_before = 0, moved = 0;
    for (std::size_t v = ns; v < m.points.size(); ++v) {
      const bool want_inner = m.labels[v - ns] == 1;
      const double w0 = winding(before.points, ico.triangles, before.points[v]);
      const double w1 = winding(m.points, ico.triangles, m.points[v]);
      // Random points are never on the surface: the winding number is 0 or +-1.
      REQUIRE(std::min(std::abs(w0), std::abs(std::abs(w0) - 1)) < 1e-6);
      const bool was_inner = std::abs(w0) > 0.5;
      CHECK((std::abs(w1) > 0.5) == want_inner);
      if (was_inner == want_inner) {
        for (int i = 0; i < 3; ++i) CHECK(m.points[v][i] == before.points[v][i]);
      } else {
        ++wrong_before;
        // Moved along its ray from the centre: the same direction.
        const double a = length(before.points[v]), b = length(m.points[v]);
        for (int i = 0; i < 3; ++i) CHECK(m.points[v][i] / b == Approx(before.points[v][i] / a).margin(1e-12));
        if (m.points[v] != before.points[v]) ++moved;
      }
    }
    CHECK(wrong_before > 50);  // the test means something: many start on the wrong side
    CHECK(moved == wrong_before);
    CHECK(r.moved() == wrong_before);
  }
}

TEST_CASE("side check: a face whose plane holds the centre is crossed by no ray", "[side_check]") {
  // The octahedron with its vertex +x on the centre, to rounding (found by
  // fuzz_side_check: the ray crossed such a face at s ~ 0 and the vertex
  // was sent to the centre). The ray through (0.1, 0.1, 0.1) meets only the
  // face (+x, +y, +z), now through the centre: undecided, not moved.
  TetMesh m = with_vertices({{0.1, 0.1, 0.1}}, {1});  // inner side, inside
  m.points[0] = {1e-15, 0, 0};  // within rounding of the centre: crossed at s ~ 1e-15
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const Point3 p = m.points[6];
  const vsdm::SideCheckReport r =
      vsdm::put_on_their_side(m, topo, surface_fixed(6, m.points.size()), {surface_of(octahedron_faces())});
  CHECK(r.surfaces[0].undecided == 1);
  CHECK(r.moved() == 0);
  CHECK(m.points[6] == p);
}

TEST_CASE("side check: huge and NaN positions are left where they are", "[side_check]") {
  // Inner side far outside (the products overflow) and a NaN vertex: no
  // crossing can be found, so both are undecided and keep their bits.
  TetMesh m = with_vertices({{1e308, 1e308, 0}, {std::nan(""), 0, 0}, {2, 0.5, 0}}, {1, 1, 1});
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const TetMesh before = m;
  const vsdm::SideCheckReport r =
      vsdm::put_on_their_side(m, topo, surface_fixed(6, m.points.size()), {surface_of(octahedron_faces())});
  CHECK(r.surfaces[0].undecided == 2);
  CHECK(r.surfaces[0].moved_in == 1);  // the third, as in the hand-computed case
  CHECK(m.points[6] == before.points[6]);
  CHECK(std::isnan(m.points[7][0]));
  CHECK(m.points[7][1] == 0);
}

TEST_CASE("side check: the outer boundary (every tet inner) and bad sizes", "[side_check]") {
  TetMesh m = with_vertices({{3, 0, 0}, {0.2, 0.2, 0.2}}, {0, 0});
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const std::vector<std::uint8_t> fixed = surface_fixed(6, m.points.size());
  SideSurface s = surface_of(octahedron_faces());
  s.labels.clear();  // every tet is inside: the OMS
  const vsdm::SideCheckReport r = vsdm::put_on_their_side(m, topo, fixed, {s});
  CHECK(r.surfaces[0].moved_in == 1);
  CHECK(m.points[6][0] == Approx(1 - 0.1 * std::sqrt(2.0)).epsilon(1e-12));
  CHECK(m.points[7][0] == 0.2);
  CHECK(vsdm::side_check_note(r).find("test: 0 moved out, 1 moved in") != std::string::npos);

  TetMesh short_labels = m;  // a label missing
  short_labels.labels.pop_back();
  CHECK_THROWS_AS(vsdm::put_on_their_side(short_labels, topo, fixed, {s}), std::invalid_argument);
  SideSurface bad = s;
  bad.triangles.push_back({0, 1, 99});
  CHECK_THROWS_AS(vsdm::put_on_their_side(m, topo, fixed, {bad}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::put_on_their_side(m, topo, {1, 0}, {s}), std::invalid_argument);
  for (const double off : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    vsdm::SideCheckOptions o;
    o.offset = off;
    CHECK_THROWS_AS(vsdm::put_on_their_side(m, topo, fixed, {s}, o), std::invalid_argument);
  }
}
