#pragma once
// The paper's automatic inner targets (step v5, section 3): "by using the
// distribution of the IMS vertices, we determine the position and pose of
// the LT". Here: principal component analysis of the IMS vertices mapped by
// v1-v4 gives the centre (the centroid), the pose (the principal axes) and
// the semi-axes (sqrt(3) times the standard deviations: the variance of
// points spread over an ellipsoid's surface along a semi-axis a is a^2/3),
// so the LT covers the mapped IMS. The LTs are then kept inside the outer
// target and disjoint from one another, shrinking them about their centres
// (and pulling them towards the outer centre) where needed, and then moved
// and resized so that the shell between each LT and the outer target has
// room in proportion to the model's shell (issue 13: v1-v4 leave the IMS
// where the PCA target's shell is thin in places the model's is not, and
// the tets there end flat); what changed is reported. Binary64 throughout:
// the placement is a proposal; the final certificate checks each mapped IMS
// against its own and the other targets.

#include <array>
#include <cmath>
#include <cstddef>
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

/// The model's shell around one inner structure, as v5 sees it (issue 13):
/// the room a target must leave between the structure and the outer surface.
struct ShellRoom {
  std::vector<Point3> points;  ///< the IMS vertices as mapped by v1-v4 (target coordinates)
  /// Per point: its distance to the model's outer surface times S / V (the
  /// model's outer area over its volume), so the thickness of the shell above
  /// it in units of the model's volume-to-surface ratio; 0 for a point on the
  /// outer surface (no shell: not counted).
  std::vector<double> need;
  double volume_share = 0;  ///< the structure's share of the model's volume, > 0
};

/// The shell room of one structure of `model` (step v5, in the model's own
/// coordinates: the need is scale invariant): for each IMS vertex ims[i]
/// (model vertex ids) at its mapped position mapped[i], need = its distance
/// to the nearest vertex of the outer surface `outer` (triangles of model
/// vertex ids) times S / V (the outer surface's area, the tets' volume); 0
/// for a vertex of the outer surface. volume_share: the share of the volume
/// in tets with a label of `labels`. std::invalid_argument when ims and
/// mapped differ in size or `outer` is empty.
ShellRoom model_shell_room(const TetMesh& model, const std::vector<std::array<std::int32_t, 3>>& outer,
                           const std::vector<std::int32_t>& ims, const std::vector<std::int32_t>& labels,
                           const std::vector<Point3>& mapped);

/// How much room a target leaves, as volume-share ratios (1: the model's).
/// A column of the shell above an IMS point p has, in the model, a share of
/// the volume of about A d / V (A its area on the outer surface, d its
/// thickness); with the outer surface mapped area-share preserving (m4),
/// the same column in the target has A' g / V' with A' / S' = A / S, so its
/// ratio is g (S' / V') / (d S / V) = 3 g / need in the outer target's
/// normalised frame (the unit ball, where S' / V' = 3 and affine maps keep
/// volume shares). g is the level gap 1 - level_outer(q) at the point q where
/// p lands on the target, its central projection from the target's centre
/// (where mSDM's placement takes it, up to m4).
struct ShellRoomFigures {
  double columns = INFINITY;       ///< the smallest column ratio 3 g / need
  std::size_t thinnest = SIZE_MAX; ///< the point of that column
  double structure = 0;            ///< (target volume / outer volume) / volume_share
  double worst() const { return columns < structure ? columns : structure; }
};
ShellRoomFigures shell_room(const EllipsoidPose& target, const EllipsoidPose& outer, const ShellRoom& room);

/// The distance from each query to its nearest site (binary64; sites not
/// empty, std::invalid_argument otherwise). A sweep over the sites sorted by
/// x: exact nearest neighbours, deterministic.
std::vector<double> nearest_distances(const std::vector<Point3>& queries, const std::vector<Point3>& sites);

/// Fits each automatic inner target to the model's shell (issue 13): from a
/// placement that fits (place_inner_targets' output), a deterministic
/// pattern search over the centre and the three semi-axes (the pose's
/// directions kept, so mSDM places the IMS as before) maximises the worst
/// of shell_room (the thinnest column and the structure's own share), keeping
/// the target inside `outer` and apart from the others with the relative
/// clearance `margin` (the checks of place_inner_targets). Steps from 5 % of
/// the outer target's mean semi-axis down to 0.1 %, at most 3000 evaluations
/// per target; the centre moves by at most a quarter of the smallest
/// semi-axis and each semi-axis by a factor of at most 1.5; a target is
/// changed only when its worst ratio rises by at least 1 % (a well-placed
/// target is left as it is), and a structure whose median need is above 0.5
/// (deep inside the organ, where the thin-shell estimate fails) keeps its
/// target. rooms: one per inner
/// target (an empty `points` leaves that target alone); frozen as for
/// place_inner_targets. The notes say what moved and the figures before and
/// after.
PlacementReport fit_inner_targets_to_shell(std::vector<EllipsoidPose>& inner, const EllipsoidPose& outer,
                                           const std::vector<ShellRoom>& rooms, double margin = 0.05,
                                           const std::vector<std::uint8_t>& frozen = {});

}  // namespace vsdm
