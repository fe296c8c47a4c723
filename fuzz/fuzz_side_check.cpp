// libFuzzer harness for v6's side check (mapping/volume/side_check.h) on
// star-shaped surfaces with adversarial vertices, checked exactly: which
// side of the surface a point is on is decided by the kernel's exact ray
// predicate (the face the ray from the centre crosses, ray_triangle_crossing,
// itself fuzzed against GMP in fuzz_surface_predicates) and GMP's rational
// orientation of that face against the point (tests/support/exact_oracle.h):
//   - fixed vertices, and every vertex the report does not count as moved,
//     keep their bits; the report's moved count is the number that changed;
//   - a moved vertex stays on its ray from the centre (binary64, relative
//     1e-9) and beyond the centre;
//   - where the surface is certified a radial bijection (exact), every
//     vertex ends on its own side, exactly, except those the report calls
//     undecided and those within 1e-9 (relative) of the surface before or
//     after: binary64 cannot place them, and v7's exact census judges
//     what they do;
//   - a second run on the result moves nothing that the oracle says is on
//     its side.
//
// The bytes choose an icosphere (12, 42 or 162 vertices), its centre, a
// radius per vertex (star-shaped about the centre by construction, but
// rounded; a zero radius puts a vertex on the centre), up to 48 free
// vertices (random in a box, on a surface vertex, on an edge, on a face, on
// the centre, or a copy of another), each's side and whether it is fixed,
// the offset, and whether the surface is the outer boundary (every tet
// inner). Missing bytes read as 0. VSDM_FUZZ_VERBOSE=1 prints each case.

#include <gmpxx.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/fuzz_bytes.h"
#include "kernel/exact/surface_predicates.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/icosphere.h"
#include "mapping/volume/side_check.h"
#include "tests/support/exact_oracle.h"

namespace {

using vsdm::Point3;
using vsdm::Sign;
using vsdm::TetMesh;
using vsdm::Triangle;
using vsdm::fuzz::Bytes;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm side check failed: %s\n", what.c_str());
  __builtin_trap();
}

enum class Side { Inner, Outer, Unknown };

// The exact side of p: the face the ray from o through p crosses (Front),
// and p against its plane. Unknown when the ray is not generic (it meets
// an edge or a vertex first), p is o, or p is on the surface.
Side exact_side(const std::vector<Point3>& x, const std::vector<Triangle>& tris, const Point3& o, const Point3& p) {
  if (p == o) return Side::Unknown;
  int front = -1;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const vsdm::RayCrossing c = vsdm::ray_triangle_crossing(o, p, x[tris[t][0]], x[tris[t][1]], x[tris[t][2]]);
    if (c == vsdm::RayCrossing::Degenerate || c == vsdm::RayCrossing::EdgeOn) return Side::Unknown;
    if (c == vsdm::RayCrossing::Front) {
      if (front >= 0) return Side::Unknown;  // not a bijection along this ray
      front = static_cast<int>(t);
    }
  }
  if (front < 0) return Side::Unknown;
  const Triangle& f = tris[static_cast<std::size_t>(front)];
  // orientation(o, a, b, c) > 0 for a crossed front face: p is on o's side
  // when orientation(p, a, b, c) > 0 too.
  const Sign s = vsdm::test::rational_orientation(p, x[f[0]], x[f[1]], x[f[2]]);
  if (s == Sign::Zero) return Side::Unknown;
  return s == Sign::Positive ? Side::Inner : Side::Outer;
}

// Distance from p to the surface's nearest face plane, over |p - o|: small
// means binary64 cannot say the side.
double near_surface(const std::vector<Point3>& x, const std::vector<Triangle>& tris, const Point3& o, const Point3& p) {
  double best = INFINITY;
  const double r = std::sqrt((p[0] - o[0]) * (p[0] - o[0]) + (p[1] - o[1]) * (p[1] - o[1]) + (p[2] - o[2]) * (p[2] - o[2]));
  for (const Triangle& t : tris) {
    const Point3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0)) return 0;
    const double d = std::abs(n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2])) / len;
    best = std::min(best, d);
  }
  return r > 0 ? best / r : 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  const vsdm::Icosphere ico = vsdm::make_icosphere(b.u8() % 3);
  const Point3 o{b.frac() * 0.5, b.frac() * 0.5, b.frac() * 0.5};
  TetMesh m;
  for (const Point3& p : ico.points) {
    const std::uint8_t k = b.u8();
    const double r = k == 255 ? 0.0 : 0.3 + 1.4 * k / 255.0;
    m.points.push_back({o[0] + r * p[0], o[1] + r * p[1], o[2] + r * p[2]});
  }
  const std::size_t ns = m.points.size();
  const std::size_t nf = 1 + b.u8() % 48;
  std::vector<std::uint8_t> fixed(ns, 1);
  for (std::size_t i = 0; i < nf; ++i) {
    const std::uint8_t mode = b.u8() % 8;
    Point3 p;
    const Triangle& t = ico.triangles[b.u8() % ico.triangles.size()];
    const double w1 = (b.u8() + 1) / 257.0, w2 = (1 - w1) * b.u8() / 255.0;
    if (mode == 0) p = m.points[t[0]];  // on a surface vertex
    else if (mode == 1) {               // on an edge
      for (int k = 0; k < 3; ++k) p[k] = w1 * m.points[t[0]][k] + (1 - w1) * m.points[t[1]][k];
    } else if (mode == 2) {             // on a face
      for (int k = 0; k < 3; ++k) p[k] = w1 * m.points[t[0]][k] + w2 * m.points[t[1]][k] + (1 - w1 - w2) * m.points[t[2]][k];
    } else if (mode == 3) p = o;
    else if (mode == 4 && i > 0) p = m.points[ns + b.u8() % i];
    else p = {o[0] + 2 * b.frac(), o[1] + 2 * b.frac(), o[2] + 2 * b.frac()};
    m.points.push_back(p);
    m.tets.push_back({static_cast<std::int32_t>(ns + i), t[0], t[1], t[2]});
    m.labels.push_back(b.u8() % 2);
    fixed.push_back(b.u8() % 8 == 0 ? 1 : 0);
  }
  vsdm::SideSurface s;
  s.name = "fuzz";
  s.centre = o;
  s.triangles = ico.triangles;
  const bool outer_boundary = b.u8() % 4 == 0;
  if (!outer_boundary)
    s.labels = {1};
  vsdm::SideCheckOptions opt;
  opt.offset = 0.01 + b.u8() / 255.0;

  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  const TetMesh before = m;
  const vsdm::SideCheckReport r = vsdm::put_on_their_side(m, topo, fixed, {s}, opt);
  if (r.surfaces.size() != 1) fail("one report per surface");

  std::size_t changed = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    const Point3 &p0 = before.points[v], &p1 = m.points[v];
    if (p0 == p1) continue;
    ++changed;
    if (fixed[v]) fail("fixed vertex " + std::to_string(v) + " moved");
    const double d0[3] = {p0[0] - o[0], p0[1] - o[1], p0[2] - o[2]}, d1[3] = {p1[0] - o[0], p1[1] - o[1], p1[2] - o[2]};
    const double c[3] = {d0[1] * d1[2] - d0[2] * d1[1], d0[2] * d1[0] - d0[0] * d1[2], d0[0] * d1[1] - d0[1] * d1[0]};
    const double n0 = std::sqrt(d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2]);
    const double n1 = std::sqrt(d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2]);
    if (std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) > 1e-9 * n0 * n1 ||
        d0[0] * d1[0] + d0[1] * d1[1] + d0[2] * d1[2] <= 0)
      fail("vertex " + std::to_string(v) + " left its ray from the centre");
  }
  if (changed != r.moved()) fail("the report's moved count " + std::to_string(r.moved()) + " is not the " + std::to_string(changed) + " that changed");

  // The exact sides, where the surface is certified star-shaped about o.
  bool star = false;
  try {
    star = vsdm::certify_radial_bijection(m.points, ico.triangles, o).bijective();
  } catch (const std::invalid_argument&) {
    star = false;
  }
  std::size_t judged = 0;
  if (star) {
    for (std::size_t i = 0; i < nf; ++i) {
      const std::size_t v = ns + i;
      if (fixed[v]) continue;
      const Side want = outer_boundary || m.labels[i] == 1 ? Side::Inner : Side::Outer;
      const Side now = exact_side(m.points, ico.triangles, o, m.points[v]);
      const bool near = near_surface(m.points, ico.triangles, o, before.points[v]) < 1e-9 ||
                        near_surface(m.points, ico.triangles, o, m.points[v]) < 1e-9;
      if (now == Side::Unknown || near) continue;
      if (r.surfaces[0].undecided > 0 && before.points[v] == m.points[v]) continue;  // possibly an undecided ray
      ++judged;
      if (now != want)
        fail("vertex " + std::to_string(v) + " ends on the wrong side (" + (want == Side::Inner ? "wants inner" : "wants outer") + ")");
    }
    // A second run moves nothing the oracle puts on its side.
    TetMesh again = m;
    vsdm::put_on_their_side(again, topo, fixed, {s}, opt);
    for (std::size_t i = 0; i < nf; ++i) {
      const std::size_t v = ns + i;
      if (again.points[v] == m.points[v] || fixed[v]) continue;
      const Side want = outer_boundary || m.labels[i] == 1 ? Side::Inner : Side::Outer;
      if (exact_side(m.points, ico.triangles, o, m.points[v]) == want &&
          near_surface(m.points, ico.triangles, o, m.points[v]) >= 1e-9)
        fail("a second run moved vertex " + std::to_string(v) + ", on its side already");
    }
  }
  if (std::getenv("VSDM_FUZZ_VERBOSE"))
    std::fprintf(stderr, "side check: %zu surface vertices, %zu free, star %d, %zu rays, %zu moved, %zu undecided, %zu judged\n", ns,
                 nf, star ? 1 : 0, r.surfaces[0].tested, r.moved(), r.surfaces[0].undecided, judged);
  return 0;
}
