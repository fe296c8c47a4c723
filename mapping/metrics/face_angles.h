#pragma once
// The angles of a triangle, fast, for the loops that evaluate them millions
// of times (the trial positions of steps v4/v8, Eq. (8)). Each corner angle
// is atan2(|cross|, dot) (robust for tiny and obtuse angles, as
// triangle_angles in volume_distortion.h), with atan2 written out: the
// argument is reduced to |x| <= tan(pi/8) and Cephes' rational
// approximation of atan is evaluated there. Within 2 ulp of std::atan2
// (tests/mapping/metrics/face_angles.cpp); libm's correctly rounded atan2
// costs about twice as much, and was most of the time of v4/v8.
// Binary64 figures, never decisions.

#include <algorithm>
#include <cmath>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// atan2(s, d) in [0, pi] for 0 <= s and finite s, d with max(s, |d|) <=
/// 1e300 (num + den must not overflow).
inline double corner_angle(double s, double d) {
  const double ad = std::fabs(d);
  const bool swap = s > ad;
  const double num = swap ? ad : s, den = swap ? s : ad;  // atan(num / den) in [0, pi/4]
  const bool reduce = num > 0.41421356237309504880 * den;  // beyond tan(pi/8): atan(t) = pi/4 + atan((t-1)/(t+1))
  const double q = reduce ? num + den : den;
  const double x = q > 0 ? (reduce ? num - den : num) / q : 0.0;
  const double z = x * x;
  const double p = z * ((((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
                          7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z -
                        6.485021904942025371773e1) /
                   (((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
                      4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z +
                    1.945506571482613964425e2);
  double a = x * p + x;
  // pi/4, pi/2 and pi each as a double plus the next 53 bits.
  if (reduce) a += 0.78539816339744830962 + 3.061616997868382943065e-17;
  if (swap) a = (1.57079632679489661923 - a) + 6.123233995736765886130e-17;
  if (d < 0) a = (3.14159265358979323846 - a) + 1.2246467991473532e-16;
  return a;
}

/// The angles of triangle (a, b, c) at a, b and c (radians): one |cross|
/// (the same at every corner), two corner angles, the third pi minus the
/// others. Returns that |(b - a) x (c - a)|, twice the triangle's area.
inline double face_angles(const Point3& a, const Point3& b, const Point3& c, double out[3]) {
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double bc[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
  const double cr[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
  const double s = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
  out[0] = corner_angle(s, ab[0] * ac[0] + ab[1] * ac[1] + ab[2] * ac[2]);
  out[1] = corner_angle(s, -(ab[0] * bc[0] + ab[1] * bc[1] + ab[2] * bc[2]));
  out[2] = std::max(0.0, 3.14159265358979323846 - out[0] - out[1]);
  return s;
}

}  // namespace vsdm
