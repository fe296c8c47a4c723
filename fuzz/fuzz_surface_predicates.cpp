// Differential libFuzzer harness for kernel/exact/surface_predicates.h against an
// exact rational oracle (GMP mpq; every finite binary64 converts exactly):
// ray_triangle_crossing, face_orientation_census, count_ray_crossings, and
// every claim certify_radial_bijection makes (a "bijective" verdict is
// re-checked face by face and crossing by crossing in rationals).
//
// The bytes give a centre o, a ray point r and the four corners of a
// tetrahedron's surface, each point built in one of several adversarial
// modes (raw bit patterns, small integers for exact degeneracies, a copy of
// another point, a point within ulps of the plane of o and two others, large
// offsets). Any disagreement traps.

#include <gmpxx.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/adversarial_points.h"
#include "kernel/exact/surface_predicates.h"
#include "tests/support/exact_oracle.h"

namespace {

using vsdm::Point3;
using vsdm::RayCrossing;
using vsdm::Sign;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm surface predicate check failed: %s\n", what.c_str());
  __builtin_trap();
}

using vsdm::fuzz::Bytes;
using vsdm::fuzz::finite_from_bits;

Sign oracle_orientation(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return vsdm::test::rational_orientation(a, b, c, d);
}

RayCrossing oracle_crossing(const Point3& o, const Point3& r, const Point3& a, const Point3& b, const Point3& c) {
  const Sign face = oracle_orientation(o, a, b, c);
  if (face == Sign::Zero) return RayCrossing::EdgeOn;
  const Sign s[3] = {oracle_orientation(o, a, b, r), oracle_orientation(o, b, c, r), oracle_orientation(o, c, a, r)};
  bool zero = false;
  for (const Sign x : s) {
    if (x == Sign::Zero) zero = true;
    else if (x != face) return RayCrossing::Miss;
  }
  if (zero) return RayCrossing::Degenerate;
  return face == Sign::Positive ? RayCrossing::Front : RayCrossing::Back;
}

Point3 surface_point(Bytes& in, const std::vector<Point3>& made) {
  const std::uint8_t mode = in.u8() % 6;
  switch (mode) {
    case 0: return {finite_from_bits(in.u64()), finite_from_bits(in.u64()), finite_from_bits(in.u64())};
    case 1: {
      auto small = [&] { return static_cast<double>(static_cast<int>(in.u8() % 9) - 4); };
      return {small(), small(), small()};
    }
    case 2:
      if (!made.empty()) return made[in.u8() % made.size()];
      return {0, 0, 0};
    case 3: {
      // Within a few ulps of the plane of the first three points made.
      if (made.size() < 3) return {1, 2, 3};
      const double s = static_cast<double>(in.u8()) / 64.0 - 2.0, t = static_cast<double>(in.u8()) / 64.0 - 2.0;
      Point3 p;
      for (int i = 0; i < 3; ++i) {
        p[i] = made[0][i] + s * (made[1][i] - made[0][i]) + t * (made[2][i] - made[0][i]);
        for (int k = in.u8() % 4; k > 0; --k) p[i] = std::nextafter(p[i], (in.u8() & 1) ? HUGE_VAL : -HUGE_VAL);
        if (!std::isfinite(p[i])) p[i] = 0.0;
      }
      return p;
    }
    case 4: {
      const double base = 1e15;
      auto off = [&] { return base + static_cast<double>(static_cast<int>(in.u8()) - 128); };
      return {off(), off(), off()};
    }
    default: {
      auto scaled = [&] { return std::ldexp(static_cast<double>(static_cast<int>(in.u8()) - 128), static_cast<int>(in.u8() % 64) - 32); };
      return {scaled(), scaled(), scaled()};
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  std::vector<Point3> made;
  for (int k = 0; k < 6; ++k) made.push_back(surface_point(in, made));
  const Point3 o = made[0], r = made[1];
  const std::vector<Point3> pts(made.begin() + 2, made.end());
  // The tetrahedron's surface (0,2,1) (0,1,3) (0,3,2) (1,2,3) over pts.
  const std::vector<vsdm::Triangle> tris = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

  // The face census.
  const vsdm::FaceOrientationCensus census = vsdm::face_orientation_census(pts, tris, o);
  std::size_t pos = 0, zero = 0, neg = 0;
  for (const vsdm::Triangle& t : tris) {
    const Sign s = oracle_orientation(o, pts[t[0]], pts[t[1]], pts[t[2]]);
    pos += s == Sign::Positive;
    zero += s == Sign::Zero;
    neg += s == Sign::Negative;
  }
  if (census.positive != pos || census.zero != zero || census.negative != neg) fail("face census differs from the oracle");

  // Ray crossings, one by one and counted.
  if (!(o == r)) {
    std::size_t front = 0, back = 0, degenerate = 0, edge_on = 0;
    for (const vsdm::Triangle& t : tris) {
      const RayCrossing got = vsdm::ray_triangle_crossing(o, r, pts[t[0]], pts[t[1]], pts[t[2]]);
      const RayCrossing want = oracle_crossing(o, r, pts[t[0]], pts[t[1]], pts[t[2]]);
      if (got != want) fail(std::string("ray crossing ") + vsdm::to_string(got) + ", oracle " + vsdm::to_string(want));
      front += want == RayCrossing::Front;
      back += want == RayCrossing::Back;
      degenerate += want == RayCrossing::Degenerate;
      edge_on += want == RayCrossing::EdgeOn;
    }
    const vsdm::RayCrossingCount n = vsdm::count_ray_crossings(pts, tris, o, r);
    if (n.front != front || n.back != back || n.degenerate != degenerate || n.edge_on != edge_on)
      fail("count_ray_crossings differs from the oracle");
  }

  // The certificate's claims.
  const vsdm::StarCertificate cert = vsdm::certify_radial_bijection(pts, tris, o);
  if ((cert.verdict == vsdm::StarVerdict::FoldedFaces) != (pos != tris.size()))
    fail("certificate's folded-face verdict differs from the oracle");
  if (cert.verdict == vsdm::StarVerdict::Bijective || cert.verdict == vsdm::StarVerdict::WrongDegree) {
    std::size_t front = 0;
    for (const vsdm::Triangle& t : tris) {
      const RayCrossing c = oracle_crossing(o, cert.ray_through, pts[t[0]], pts[t[1]], pts[t[2]]);
      if (c == RayCrossing::Degenerate || c == RayCrossing::EdgeOn || c == RayCrossing::Back)
        fail("the certificate's ray is not generic for the oracle");
      front += c == RayCrossing::Front;
    }
    if (front != cert.crossings) fail("the certificate's crossing count differs from the oracle");
    if ((cert.verdict == vsdm::StarVerdict::Bijective) != (front == 1)) fail("bijective verdict without one crossing");
  }
  return 0;
}
