#pragma once
// The paper's automatic inner targets (step v5, section 3): "by using the
// distribution of the IMS vertices, we determine the position and pose of
// the LT". Here: principal component analysis of the IMS vertices mapped by
// v1-v4 gives the centre (the centroid), the pose (the principal axes) and
// the semi-axes (sqrt(3) times the standard deviations: the variance of
// points spread over an ellipsoid's surface along a semi-axis a is a^2/3),
// so the LT covers the mapped IMS. The LTs are then kept inside the outer
// target and disjoint from one another, shrinking them about their centres
// (and pulling them towards the outer centre) where needed; what changed
// is reported. Binary64 throughout: the placement is a proposal; the final
// certificate checks each mapped IMS against its own and the other targets.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

struct EllipsoidPose {
  Point3 centre{0, 0, 0};
  std::array<double, 3> axes{1, 1, 1};                           ///< semi-axes, > 0
  std::array<std::array<double, 3>, 3> rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};  ///< rows: the axes' directions
  /// |diag(1/axes) R (x - centre)|: < 1 inside, 1 on the surface.
  double level(const Point3& x) const;
  /// The surface point for the unit direction u of the local frame.
  Point3 surface_point(const Point3& u) const;
};

/// The PCA ellipsoid of a point set (at least 4 points, not all coplanar:
/// std::invalid_argument otherwise). Axes sorted largest first; the rotation
/// is right-handed.
EllipsoidPose fit_ellipsoid_pca(const std::vector<Point3>& points);

/// The ellipsoid through a point set sampled on an ellipsoid's surface (a
/// target tet mesh's boundary, say): the algebraic least-squares quadric
/// x^T M x + 2 g^T x = 1 (any centre and pose), axes largest first.
/// deviation: the largest |level - 1| over the points (infinite when the
/// best quadric is not an ellipsoid). std::invalid_argument for fewer than
/// 9 points or coincident ones.
EllipsoidPose fit_ellipsoid_to_surface(const std::vector<Point3>& points, double& deviation);

struct PlacementReport {
  std::vector<double> scale;        ///< final axis scale per inner target (1: unchanged)
  std::vector<std::string> notes;   ///< what was changed and why
  bool ok = true;                   ///< false: could not make them fit
};

/// Shrinks/moves the inner targets so that each lies inside `outer` and
/// outside every other, with a relative clearance `margin` (checked on a
/// fixed set of 2000 surface points of each ellipsoid). Frozen targets (one
/// flag per target, or empty: none) never change: the others give way to
/// them, and a frozen one that does not fit ends the placement with ok
/// false and a note saying which.
PlacementReport place_inner_targets(std::vector<EllipsoidPose>& inner, const EllipsoidPose& outer, double margin = 0.05,
                                    const std::vector<std::uint8_t>& frozen = {});

}  // namespace vsdm
