#pragma once
// The inversion margin of a tet: how far its coordinates may move, each by
// a relative amount, before its sign can change. A certified lower bound,
// so that "positive, and stays positive under any relative perturbation up
// to eps" is a statement about the doubles, like the census (docs/quality.md).
//
// The determinant D = det(b-a, c-a, d-a) is, up to sign, the 4x4 determinant
// of the rows (x_i, y_i, z_i, 1): a polynomial of degree one in each of the
// twelve coordinates, so its Taylor expansion in the perturbations
// Delta_s = delta_s * c_s stops at order three:
//
//   D(c + Delta) - D(c) = sum over sets S of 1 to 3 coordinates (distinct
//                         vertices, distinct axes) of d_S D(c) prod_S Delta_s
//
// With |delta_s| <= eps, |D(c + Delta) - D(c)| <= eps G1 + eps^2 G2 + eps^3 G3,
// G_k = sum over |S| = k of |d_S D(c)| prod_S |c_s|:
//   G1: the twelve |c_s| |cofactor of c_s| (a 3x3 minor),
//   G2: the 36 |x_i| |y_j| |z_k - z_l| over ordered vertex pairs i != j (k, l
//       the other two) and the three pairs of axes,
//   G3: the 24 |x_i| |y_j| |z_k| over distinct i, j, k.
// So the tet stays strictly positive for every perturbation with
// max |delta_s| <= eps whenever eps G1 + eps^2 G2 + eps^3 G3 < D. The bound is
// tight to first order: delta_s = -eps sign(c_s dD/dc_s) changes D by
// -eps G1 + O(eps^2).
//
// Rigour: D, G1, G2, G3 are enclosed in binary64 intervals, every operation
// rounded to nearest and then widened outwards by one ulp (valid for normal,
// subnormal and overflowing results, without changing the rounding mode);
// the returned eps is checked against the enclosures (upper bound of the
// left side strictly below the lower bound of D). When the enclosure of D
// does not exclude zero, or anything is not finite, D and the G_k are
// computed exactly in GMP rationals and eps is checked exactly. The bound is
// scale invariant (every term is homogeneous of degree 3); the coordinates
// are scaled by a power of two when that is exact, to keep the arithmetic
// in range.
//
// Float32: rounding a binary64 x in float32's normal range to the nearest
// float changes it by at most 2^-24 |x|, so a tet whose margin is at least
// 2^-24 stays positive when every coordinate in that range is rounded
// (kernel/exact/float32_census.h rounds and counts exactly).

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// 2^-24, float32's unit roundoff.
inline constexpr double kFloat32UnitRoundoff = 5.9604644775390625e-08;

/// A certified lower bound eps >= 0 on the smallest relative perturbation of
/// the twelve coordinates of tet (a, b, c, d) that can make it non-positive:
/// for every delta with max |delta_s| <= eps, the tet with coordinates
/// c_s (1 + delta_s) is strictly positive. 0 when the tet is not strictly
/// positive (or no positive bound could be certified). At most 1.
/// std::invalid_argument for a non-finite coordinate.
double inversion_margin(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// inversion_margin of every tet of the mesh (indices must be valid:
/// std::invalid_argument otherwise).
std::vector<double> inversion_margins(const TetMesh& mesh);

}  // namespace vsdm
