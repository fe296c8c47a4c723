#pragma once
// e_d of the paper (Eq. 11, section 4): the distance between a mapped IMS
// Phi(L) and its ITS T_l,
//
//   e_d = 1/2 ( mean over the IMS vertices v of H(Phi(v), T_l)
//             + mean over points p of T_l of H(p, Phi(L)) ),
//
// H the Euclidean distance to the closest point of the other surface: for
// T_l, TargetSurface::distance; for Phi(L), the smallest point-triangle
// distance over its triangles, found with a bounding-box tree (the same
// value a loop over every triangle gives, in O(log n) per query; 20k
// triangles and as many samples take a few tens of milliseconds). The
// points p of T_l are area-uniform samples of the target
// (TargetSurface::sample, seeded: the same seed gives the same figure), as
// many as the IMS has vertices unless stated. Binary64; a figure, not a
// decision.

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/target_surface.h"

namespace vsdm {

struct SurfaceDistance {
  double model_to_target = 0.0;   ///< mean H(Phi(v), T_l) over the IMS vertices
  double target_to_model = 0.0;   ///< mean H(p, Phi(L)) over the target samples
  double e_d = 0.0;               ///< their mean (Eq. 11)
  double max_model_to_target = 0.0, max_target_to_model = 0.0;
  std::size_t vertices = 0, samples = 0;
};

/// points: the mapped positions (global array); triangles: the IMS surface
/// (global ids; only the vertices used are counted, and only they need be
/// finite). The surface may be any triangle soup (open, folded, several
/// components). samples 0: as many as the surface's vertices.
/// std::invalid_argument for an empty surface, an index out of range or a
/// non-finite coordinate of a used vertex.
SurfaceDistance surface_distance(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                 const TargetSurface& target, std::size_t samples = 0, std::uint64_t seed = 1);

/// The distance from p to triangle (a, b, c) (binary64, any triangle,
/// degenerate ones included): the distance to its plane when p projects
/// inside it, else to the nearest of its three edges. A triangle flat to
/// rounding (height below 64 eps x its longest edge) is measured by its
/// edges alone, which it lies within that height of.
double point_triangle_distance(const Point3& p, const Point3& a, const Point3& b, const Point3& c);

}  // namespace vsdm
