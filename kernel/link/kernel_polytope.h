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

/// The binary64 twin of the exact LP of exact_lp.h: a point of the box
/// that (approximately) maximises the smallest distance n_i . p - d_i over
/// the half-spaces (unit normals): the LP of exact_lp.h solved in binary64
/// by an active-set simplex. For an empty kernel it is the least-violating
/// position, for a thin one a point deep inside: a proposal, never a
/// decision (exact orientation tests accept or reject it). Degenerate faces
/// are left out (no position helps them).
///
/// With `weight` (one positive finite weight per half-space, else
/// std::invalid_argument) it maximises the smallest weighted distance
/// weight_i (n_i . p - d_i) instead. With w_i the area of face i over a
/// share, this is the position of a vertex that maximises the smallest
/// volume share of its ball (a tet's volume is its link face's area times
/// the distance over 3): step v9's volume-share trial.
struct ApproxMaximin {
  Point3 point{0, 0, 0};
  double margin = 0.0;      ///< the smallest (weighted) distance at `point` (binary64; > 0: probably inside)
  std::size_t work = 0;     ///< rows visited (simplex iterations times rows): the work done
};
ApproxMaximin approx_maximin_point(const std::vector<HalfSpace3>& hs, const Box3& box,
                                   const std::vector<double>& weight = {});

/// Volume and volume centroid of a polytope (binary64); volume 0 for an
/// empty or degenerate one.
double approx_volume_centroid(const ApproxPolytope& p, Point3& centroid);

}  // namespace vsdm
