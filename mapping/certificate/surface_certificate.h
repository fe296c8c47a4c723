#pragma once
// The certificate of a surface map, to be computed on the doubles of the
// file written (write, read back, certify; see docs/surface_mapping.md):
//
//   1. the surface is one closed, manifold, oriented genus-0 surface
//      (combinatorial, kernel/mesh/surface_topology.h);
//   2. every vertex lies on the target: distance at most 1e-9 times the
//      target's size (binary64 distance to the binary64 closest point; a
//      figure with a tolerance, not a predicate);
//   3. the target is star-shaped about a known centre o, and the radial
//      projection from o of the mapped surface is certified bijective by
//      exact predicates: every face strictly positive about o and a generic
//      ray from o crossing it exactly once (kernel/exact/surface_predicates.h).
//      Then no face is folded and the surface is an embedded sphere that
//      meets each ray from o once, like the target itself.
//
// For a target with no star centre (a mesh not certified star-shaped) the
// map is never certified: only the approximate foldover count is reported.

#include <string>
#include <vector>

#include "kernel/exact/surface_predicates.h"
#include "mapping/surface/fold_test.h"
#include "mapping/target/target_surface.h"

namespace vsdm {

struct SurfaceCertificate {
  bool genus0 = false;             ///< 1. holds
  std::string topology_problem;    ///< why not, when not
  double max_distance = 0.0;       ///< largest vertex distance to the target (absolute)
  std::int32_t farthest_vertex = -1;
  double tolerance = 0.0;          ///< relative_tolerance x target size
  bool on_target = false;          ///< 2. holds
  bool exact = false;              ///< the target has a star centre
  Point3 centre{};                 ///< that centre
  StarCertificate star;            ///< 3., when exact and 1. holds
  FoldCensus approximate_folds;    ///< when not exact: the binary64 foldover test
  /// 1, 2 and 3 hold.
  bool certified() const { return genus0 && on_target && exact && star.bijective(); }
  /// One line starting with CERTIFIED or NOT CERTIFIED.
  std::string verdict() const;
};

/// Certifies the map (points, triangles) onto target. triangles_inward:
/// the triangles are oriented inwards (as the model's were, per
/// check_genus0_surface); they are reversed for the test, since a map that
/// keeps the model's orientation keeps them inwards.
SurfaceCertificate certify_surface_map(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                       const TargetSurface& target, bool triangles_inward,
                                       double relative_tolerance = 1e-9);

}  // namespace vsdm
