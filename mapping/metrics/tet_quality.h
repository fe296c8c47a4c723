#pragma once
// Shape and size of the elements of a map, against the model's: the figures
// that say whether a certified map is also usable (issue 13, docs/quality.md).
//
//   mean ratio       eta(t) = 12 (3 |V|)^(2/3) / sum of the six squared edge
//                    lengths: 1 for the regular tet, 0 for a flat one, scale
//                    invariant (Liu and Joe, 1994). Signed here by the exact
//                    orientation: negative for an inverted tet, 0 for a
//                    degenerate one.
//   volume share     rho(t) = (V'(t) / sum V') / (V(t) / sum V): the tet's
//   ratio            share of the mapped volume over its share of the
//                    model's, 1 where the map keeps volumes (Eq. 10 compares
//                    the same shares by difference, e_vol).
//   area share       for a surface triangle f: (A'(f) / sum A') /
//   ratio            (A(f) / sum A), the same on the mapped surface.
//   angle ratio      for a surface triangle: min over its corners of the
//                    mapped angle over the model's.
//
// All binary64 figures (except the sign, which is exact): they report, they
// never decide what is certified.

#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/metrics/surface_distortion.h"

namespace vsdm {

/// Unsigned mean ratio of (a, b, c, d) from its binary64 volume (0 when the
/// edges vanish).
double mean_ratio_magnitude(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// The signed mean ratio of every tet (exact sign, binary64 magnitude).
std::vector<double> mean_ratios(const TetMesh& mesh);

/// rho(t) of every tet. model and mapped must have the same tets
/// (std::invalid_argument), and the model a positive total volume.
std::vector<double> volume_share_ratios(const TetMesh& model, const TetMesh& mapped);

/// Area-share and angle ratios of the triangles of a surface, model and
/// mapped positions indexed alike (global vertex ids).
struct TriangleRatios {
  std::vector<double> area_share;
  std::vector<double> angle;
};
TriangleRatios triangle_ratios(const std::vector<Point3>& model, const std::vector<Point3>& mapped,
                               const std::vector<Triangle>& triangles);

/// The floor of the surface stages (issue 13) for one triangle:
/// min(area-share ratio / area_floor, smallest corner-angle ratio /
/// angle_floor), from its model and mapped shapes and the total areas of
/// the model's and the mapped surface; at least 1 when the triangle is above
/// the floor. A floor of 0 is not checked (infinity when neither is).
double triangle_floor_ratio(const FaceShape& model, double model_total, const FaceShape& mapped, double mapped_total,
                            double area_floor, double angle_floor);

}  // namespace vsdm
