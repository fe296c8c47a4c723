#pragma once
// The semi-static floating-point filter of the exact orientation, inline,
// for loops that test millions of tets (the trial positions of steps v4/v8)
// and already need the tet's volume in binary64: one evaluation gives both
// the volume and, in all but nearly flat cases, the certified sign.
//
// It is CGAL 5.5's own filter for Orientation_3 on binary64 input
// (CGAL/Filtered_kernel/internal/Static_filters/Orientation_3.h), written
// out with the same expression in the same order: with p the first point,
// the nine differences q - p, r - p, s - p, the 3x3 determinant by CGAL's
// expansion (determinant.h), and the bound
//
//   eps = 5.1107127829973299e-15 * maxx * maxy * maxz
//
// where maxx is the largest |x difference| and so on. CGAL derived eps by
// its Static_filter_error analysis of exactly this evaluation (translation
// rounding included); |det| > eps then has the sign of the exact
// determinant. Outside the ranges where that analysis holds (a max below
// 1e-97, where eps could underflow, or above 1e102, where det could
// overflow) and whenever |det| <= eps, the filter abstains and the exact
// predicate (orientation.h: CGAL's filtered predicate with its exact
// fallback) decides. The one shortcut CGAL also takes: a zero max means
// every difference of one coordinate is 0, so the determinant is exactly 0.
//
// The bound assumes IEEE binary64 with round-to-nearest and no fused
// multiply-add contraction: the top-level CMakeLists builds everything with
// -ffp-contract=off.

#include <cmath>
#include <utility>

#include "kernel/exact/orientation.h"

namespace vsdm {

/// det(q - p, r - p, s - p) in binary64 and, when the filter can tell, its
/// exact sign.
struct OrientationEstimate {
  double det = 0.0;        ///< six times the signed volume, binary64 (information)
  bool certain = false;    ///< `sign` is the exact sign of the determinant
  Sign sign = Sign::Zero;  ///< valid only when certain
};

/// The filter alone: never wrong when `certain`, abstains otherwise.
/// Finite input is the caller's contract (non-finite input abstains).
inline OrientationEstimate orientation_estimate(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  const double pqx = q[0] - p[0], pqy = q[1] - p[1], pqz = q[2] - p[2];
  const double prx = r[0] - p[0], pry = r[1] - p[1], prz = r[2] - p[2];
  const double psx = s[0] - p[0], psy = s[1] - p[1], psz = s[2] - p[2];
  double maxx = std::fabs(pqx), maxy = std::fabs(pqy), maxz = std::fabs(pqz);
  const double aprx = std::fabs(prx), apsx = std::fabs(psx);
  const double apry = std::fabs(pry), apsy = std::fabs(psy);
  const double aprz = std::fabs(prz), apsz = std::fabs(psz);
  if (maxx < aprx) maxx = aprx;
  if (maxx < apsx) maxx = apsx;
  if (maxy < apry) maxy = apry;
  if (maxy < apsy) maxy = apsy;
  if (maxz < aprz) maxz = aprz;
  if (maxz < apsz) maxz = apsz;
  // CGAL::determinant(a00..a22) with rows (pq, pr, ps).
  const double m01 = pqx * pry - prx * pqy;
  const double m02 = pqx * psy - psx * pqy;
  const double m12 = prx * psy - psx * pry;
  OrientationEstimate e;
  e.det = m01 * psz - m02 * prz + m12 * pqz;
  const double eps = 5.1107127829973299e-15 * maxx * maxy * maxz;
  // Sort so that maxx <= maxy <= maxz (as CGAL does before its range checks).
  if (maxx > maxz) std::swap(maxx, maxz);
  if (maxy > maxz) std::swap(maxy, maxz);
  else if (maxy < maxx) std::swap(maxx, maxy);
  if (maxx < 1e-97) {
    if (maxx == 0) {
      e.certain = true;
      e.sign = Sign::Zero;
    }
  } else if (maxz < 1e102) {
    if (e.det > eps) {
      e.certain = true;
      e.sign = Sign::Positive;
    } else if (e.det < -eps) {
      e.certain = true;
      e.sign = Sign::Negative;
    }
  }
  return e;
}

/// The exact orientation (as orientation()), the filter first.
inline Sign filtered_orientation(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  const OrientationEstimate e = orientation_estimate(p, q, r, s);
  return e.certain ? e.sign : orientation(p, q, r, s);
}

}  // namespace vsdm
