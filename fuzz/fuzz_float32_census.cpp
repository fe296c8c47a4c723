// Differential libFuzzer harness for kernel/exact/float32_census.h: the
// rounding against MPFR (24-bit precision, float32's exponent range with
// subnormals, round to nearest even: an implementation independent of the
// hardware cast), the census against GMP rationals on the rounded points,
// and the counts of changed, overflowing and subnormal coordinates.
// Any failure traps, so libFuzzer keeps the input.

#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "fuzz/adversarial_points.h"
#include "kernel/exact/float32_census.h"

namespace {

using vsdm::Point3;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm float32 census check failed: %s\n", what.c_str());
  __builtin_trap();
}

// x rounded to float32 by MPFR: precision 24, exponents of float32 (values
// 0.1b x 2^e with -148 <= e <= 128), subnormals emulated.
double mpfr_float32(double x) {
  const mpfr_exp_t emin = mpfr_get_emin(), emax = mpfr_get_emax();
  mpfr_set_emin(-148);
  mpfr_set_emax(128);
  mpfr_t r;
  mpfr_init2(r, 24);
  const int t = mpfr_set_d(r, x, MPFR_RNDN);
  mpfr_subnormalize(r, t, MPFR_RNDN);
  const double y = mpfr_get_d(r, MPFR_RNDN);
  mpfr_clear(r);
  mpfr_set_emin(emin);
  mpfr_set_emax(emax);
  return y;
}

int exact_sign(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  mpq_class m[3][3];
  for (int i = 0; i < 3; ++i) {
    m[0][i] = mpq_class(b[i]) - mpq_class(a[i]);
    m[1][i] = mpq_class(c[i]) - mpq_class(a[i]);
    m[2][i] = mpq_class(d[i]) - mpq_class(a[i]);
  }
  return sgn(m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vsdm::fuzz::Bytes in(data, size);
  vsdm::TetMesh m;
  const std::size_t np = 4 + in.u8() % 5;
  for (std::size_t i = 0; i < np; ++i) {
    Point3 p = vsdm::fuzz::make_point(in, m.points);
    // Bring some points into float32's range and near its subnormals.
    if (in.u8() & 1)
      for (double& x : p) {
        int e = 0;
        x = std::ldexp(std::frexp(x, &e), static_cast<int>(in.u8()) - 160);
      }
    m.points.push_back(p);
  }
  const std::size_t nt = 1 + in.u8() % 6;
  for (std::size_t t = 0; t < nt; ++t) {
    vsdm::Tet k;
    for (std::int32_t& v : k) v = static_cast<std::int32_t>(in.u8() % np);
    m.tets.push_back(k);
    m.labels.push_back(1);
  }
  const vsdm::TetMesh r = vsdm::round_to_float32(m);
  std::size_t changed = 0, overflow = 0, subnormal = 0;
  for (std::size_t v = 0; v < np; ++v)
    for (int k = 0; k < 3; ++k) {
      const double x = m.points[v][k], y = mpfr_float32(x);
      if (!(y == r.points[v][k] || (std::isnan(y) && std::isnan(r.points[v][k]))))
        fail("rounding " + std::to_string(x) + ": MPFR says " + std::to_string(y) + ", got " +
             std::to_string(r.points[v][k]));
      changed += x != y;
      if (std::isinf(y)) ++overflow;
      else if (x != 0 && std::fabs(y) < 0x1p-126) ++subnormal;
    }
  const vsdm::Float32Census f = vsdm::float32_census(m);
  if (f.changed != changed || f.overflow != overflow || f.subnormal != subnormal)
    fail("coordinate counts differ from the oracle's");
  if (overflow > 0) {
    if (f.census_ran || f.certified()) fail("a census ran on coordinates that overflow float32");
    return 0;
  }
  if (!f.census_ran) fail("no census without overflow");
  std::size_t pos = 0;
  std::vector<std::int32_t> zero, neg;
  for (std::size_t t = 0; t < nt; ++t) {
    const vsdm::Tet& k = r.tets[t];
    const int s = exact_sign(r.points[k[0]], r.points[k[1]], r.points[k[2]], r.points[k[3]]);
    if (s > 0) ++pos;
    else (s == 0 ? zero : neg).push_back(static_cast<std::int32_t>(t));
  }
  if (f.census.positive != pos || f.census.zero_ids != zero || f.census.negative_ids != neg)
    fail("the census of the rounded mesh differs from the rational oracle's");
  if (f.certified() != (pos == nt)) fail("certified() disagrees with the counts");
  return 0;
}
