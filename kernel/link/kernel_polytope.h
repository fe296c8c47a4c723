#pragma once
// The fast floating-point path of the kernel computation: the convex
// polytope {p in box : n_i . p > d_i} by successive clipping of the box in
// binary64. Approximate by design (the name says so): its points are
// proposals that exact predicates accept or reject, never decisions.

#include <vector>

#include "kernel/link/link_kernel.h"

namespace vsdm {

struct ApproxPolytope {
  /// Faces as vertex loops (binary64), each counter-clockwise seen from
  /// outside: face f is pts[start[f]] .. pts[start[f + 1] - 1].
  std::vector<Point3> pts;
  std::vector<std::size_t> start{0};
  std::size_t face_count() const { return start.size() - 1; }
  bool empty() const { return face_count() == 0; }
};

/// Clips the box by every half-space (in floating point, with a relative
/// tolerance). touches_box: whether a face of the original box survives.
ApproxPolytope approx_kernel_polytope(const std::vector<HalfSpace3>& hs, const Box3& box, bool* touches_box = nullptr);

/// Volume and volume centroid of a polytope (binary64); volume 0 for an
/// empty or degenerate one.
double approx_volume_centroid(const ApproxPolytope& p, Point3& centroid);

}  // namespace vsdm
