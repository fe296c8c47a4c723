#pragma once
// A tangent frame of a target surface at a point, for the steps that slide
// a constrained vertex along its target (Correction method 2's descent, v9).

#include <array>
#include <cmath>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// Two unit vectors t1, t2 with (t1, t2, n) right-handed and orthonormal,
/// for a unit vector n (binary64). t1 is n x a, a the first of the x and y
/// axes not nearly parallel to n.
inline std::array<Point3, 2> tangent_basis(const Point3& n) {
  const Point3 a = std::fabs(n[0]) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0};
  Point3 t1{n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]};
  const double l = std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
  for (double& x : t1) x /= l;
  return {t1, Point3{n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]}};
}

}  // namespace vsdm
