// Differential libFuzzer harness for kernel/exact/inversion_margin.h against
// GMP rationals. Four adversarial points (fuzz/adversarial_points.h) make a
// tet; the margin eps must be
//   - 0 when the tet is not strictly positive (exact sign),
//   - in [0, 1) otherwise, and sound: the tet with every coordinate c_s
//     replaced by c_s (1 + delta_s) stays strictly positive, by exact
//     arithmetic, for the first-order worst direction delta_s =
//     -eps sign(c_s dD/dc_s) and for fuzzer-chosen delta in [-eps, eps]^12
//     (corners included),
//   - unchanged when every coordinate is scaled by a power of two exactly.
// Any failure traps, so libFuzzer keeps the input.

#include <gmpxx.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "fuzz/adversarial_points.h"
#include "kernel/exact/inversion_margin.h"

namespace {

using vsdm::Point3;

[[noreturn]] void fail(const std::string& what, const Point3 (&p)[4]) {
  std::fprintf(stderr, "\nvsdm inversion margin check failed: %s\n", what.c_str());
  for (const Point3& q : p) std::fprintf(stderr, "  (%a, %a, %a)\n", q[0], q[1], q[2]);
  __builtin_trap();
}

// D of the tet with c_s (1 + scale * delta_s), exactly.
mpq_class det(const Point3 (&p)[4], const double (&delta)[4][3], double scale) {
  mpq_class q[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) q[i][k] = mpq_class(p[i][k]) * (1 + mpq_class(delta[i][k]) * mpq_class(scale));
  mpq_class m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m[i][k] = q[i + 1][k] - q[0][k];
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vsdm::fuzz::Bytes in(data, size);
  std::vector<Point3> pts;
  Point3 p[4];
  for (Point3& q : p) {
    q = vsdm::fuzz::make_point(in, pts);
    pts.push_back(q);
  }
  const double eps = vsdm::inversion_margin(p[0], p[1], p[2], p[3]);
  const double zero[4][3] = {};
  const int s = sgn(det(p, zero, 0.0));
  if (s <= 0) {
    if (eps != 0.0) fail("a non-positive tet has margin " + std::to_string(eps), p);
    return 0;
  }
  if (!(eps >= 0.0 && eps < 1.0)) fail("margin out of [0, 1): " + std::to_string(eps), p);
  if (eps > 0) {
    // The first-order worst direction (D is affine in each coordinate, so
    // doubling c_s changes D by exactly c_s dD/dc_s).
    const mpq_class d0 = det(p, zero, 0.0);
    double dir[4][3];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) {
        double e[4][3] = {};
        e[i][k] = 1.0;
        const int g = sgn(det(p, e, 1.0) - d0);
        dir[i][k] = g > 0 ? -1.0 : g < 0 ? 1.0 : 0.0;
      }
    if (sgn(det(p, dir, eps)) <= 0) fail("the worst direction at eps = " + std::to_string(eps) + " flips the tet", p);
    for (int trial = 0; trial < 4; ++trial) {
      double d[4][3];
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) {
          const std::uint8_t b = in.u8();
          d[i][k] = (b & 1) ? ((b & 2) ? 1.0 : -1.0) : (static_cast<double>(b) - 127.5) / 127.5;
        }
      if (sgn(det(p, d, eps)) <= 0) fail("a perturbation within eps = " + std::to_string(eps) + " flips the tet", p);
    }
  }
  // Scale invariance, when the scaling is exact.
  const int k = static_cast<int>(in.u8() % 64) - 32;
  Point3 q[4];
  bool exact = true;
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c) {
      q[i][c] = std::ldexp(p[i][c], k);
      exact = exact && std::isfinite(q[i][c]) && std::ldexp(q[i][c], -k) == p[i][c];
    }
  if (exact && vsdm::inversion_margin(q[0], q[1], q[2], q[3]) != eps)
    fail("the margin changed under scaling by 2^" + std::to_string(k), p);
  // The contract for non-finite input.
  if (in.u8() & 1) {
    Point3 r[4] = {p[0], p[1], p[2], p[3]};
    r[in.u8() % 4][in.u8() % 3] = (in.u8() & 1) ? std::nan("") : HUGE_VAL;
    try {
      vsdm::inversion_margin(r[0], r[1], r[2], r[3]);
      fail("no std::invalid_argument for a non-finite coordinate", p);
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
