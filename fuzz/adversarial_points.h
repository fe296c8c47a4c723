#pragma once
// Adversarial binary64 points, made from the fuzzer's bytes (fuzz_bytes.h),
// shared by the harnesses of
// the exact layer (fuzz_census, fuzz_inversion_margin, fuzz_float32_census):
// the places where a floating-point filter or bound can be wrong: raw 64-bit
// patterns, small integers (exact degeneracies), points within a few ulps of
// the plane of three others, magnitudes near the top of the range and down in
// the denormals, and large offsets (1e15 + small) where differences cancel.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "fuzz/fuzz_bytes.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm::fuzz {

inline double from_bits(std::uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

// A raw pattern made finite: NaN and infinities have an all-ones exponent;
// clearing its top bit keeps the other bits and gives a finite value.
inline double finite_from_bits(std::uint64_t bits) {
  const double d = from_bits(bits);
  return std::isfinite(d) ? d : from_bits(bits & ~(std::uint64_t{1} << 62));
}

inline double small_integer(Bytes& in) { return static_cast<double>(static_cast<int>(in.u8() % 9) - 4); }

inline double huge(Bytes& in) {
  const std::uint8_t kind = in.u8();
  const double sign = (kind & 1) ? -1.0 : 1.0;
  if (kind & 2) return sign * 1e300 * static_cast<double>(1 + (in.u8() % 8));
  // (1 + f) * 2^e with e in [990, 1023]: up to the largest finite doubles.
  return sign * std::ldexp(1.0 + in.u16() / 65536.0, 990 + in.u8() % 34);
}

inline double tiny(Bytes& in) {
  const std::uint8_t kind = in.u8();
  const double sign = (kind & 1) ? -1.0 : 1.0;
  switch ((kind >> 1) % 3) {
    case 0: return sign * 1e-300 * static_cast<double>(1 + (in.u8() % 8));
    case 1:  // a denormal (or zero): raw mantissa, zero exponent
      return sign * from_bits(in.u64() & ((std::uint64_t{1} << 52) - 1));
    default:  // (1 + f) * 2^e down to the smallest denormal 2^-1074
      return sign * std::ldexp(1.0 + in.u16() / 65536.0, -1074 + in.u8() % 100);
  }
}

// 1e15 + k/8: the spacing of doubles at 1e15 is 1/8, so these are exact and
// differences of them are small integers over 8: cancellation territory.
inline double offset(Bytes& in) {
  const double base = (in.u8() & 1) ? 1e15 : -1e15;
  return base + static_cast<double>(static_cast<int>(in.u8() % 17) - 8) * 0.125;
}

inline double nudge(double x, Bytes& in) {
  const std::uint8_t n = in.u8();
  const double towards = (n & 4) ? std::numeric_limits<double>::infinity()
                                 : -std::numeric_limits<double>::infinity();
  for (int i = 0; i < (n & 3); ++i) {
    const double y = std::nextafter(x, towards);
    if (!std::isfinite(y)) break;
    x = y;
  }
  return x;
}

inline double coefficient(Bytes& in) {
  const std::uint8_t kind = in.u8();
  if (kind & 1) return static_cast<double>(static_cast<int>(kind >> 1) - 32) / 16.0;  // k/16 in [-2, 6)
  return static_cast<double>(in.u16()) / 65536.0 * 3.0 - 1.0;  // in [-1, 2), inexact in general
}

inline vsdm::Point3 make_point(Bytes& in, const std::vector<vsdm::Point3>& earlier) {
  const std::uint8_t mode = in.u8() % 8;
  const auto pick = [&]() -> const vsdm::Point3& { return earlier[in.u8() % earlier.size()]; };
  vsdm::Point3 p{};
  switch (mode) {
    case 0:
      for (double& x : p) x = finite_from_bits(in.u64());
      return p;
    case 1:
      for (double& x : p) x = small_integer(in);
      return p;
    case 2: {
      // Near-coplanar: a + s (b - a) + t (c - a) rounded in double, then each
      // coordinate moved by 0..3 ulps.
      if (earlier.size() < 3) break;
      const vsdm::Point3& a = pick();
      const vsdm::Point3& b = pick();
      const vsdm::Point3& c = pick();
      const double s = coefficient(in), t = coefficient(in);
      for (int i = 0; i < 3; ++i) {
        double x = a[i] + s * (b[i] - a[i]) + t * (c[i] - a[i]);
        if (!std::isfinite(x)) x = a[i];
        p[i] = nudge(x, in);
      }
      return p;
    }
    case 3:
      for (double& x : p) x = huge(in);
      return p;
    case 4:
      for (double& x : p) x = tiny(in);
      return p;
    case 5:
      for (double& x : p) x = offset(in);
      return p;
    case 6: {
      // A duplicate of an earlier point, perhaps a few ulps off in each coordinate.
      if (earlier.empty()) break;
      p = pick();
      for (double& x : p) x = nudge(x, in);
      return p;
    }
    default:
      // Each coordinate from its own family.
      for (double& x : p) {
        switch (in.u8() % 5) {
          case 0: x = finite_from_bits(in.u64()); break;
          case 1: x = small_integer(in); break;
          case 2: x = huge(in); break;
          case 3: x = tiny(in); break;
          default: x = offset(in); break;
        }
      }
      return p;
  }
  for (double& x : p) x = small_integer(in);
  return p;
}

}  // namespace vsdm::fuzz
