#pragma once
// A target surface of mSDM (section 2 of the paper): where the model
// surface is mapped. It provides the projection phi of Eq. (1) (the closest
// point of the surface), area-uniform random points (the control points of
// step m1), outward normals, and whether it is star-shaped about a known
// centre, which is what makes the foldover test and the final certificate
// exact (kernel/exact/surface_predicates.h).
//
// Implementations: SphereTarget, EllipsoidTarget (any centre, axes and
// rotation) and MeshTarget (a closed genus-0 triangle mesh, CGAL AABB tree).
// Every computation here is binary64 (the projection is a construction);
// decisions about the mapped surface are made by exact predicates elsewhere.

#include <array>
#include <charconv>
#include <optional>
#include <string>

#include "kernel/mesh/tet_mesh.h"
#include "mapping/rng.h"

namespace vsdm {

class TargetSurface {
 public:
  virtual ~TargetSurface() = default;

  /// "sphere", "ellipsoid" or "mesh".
  virtual const char* kind() const = 0;
  /// One line for reports: the parameters.
  virtual std::string describe() const = 0;

  /// phi of Eq. (1): the point of the surface closest to p (binary64).
  virtual Point3 project(const Point3& p) const = 0;
  /// Distance from p to the surface (binary64, for reports and the
  /// on-target check, never for a sign).
  virtual double distance(const Point3& p) const = 0;
  /// The outward unit normal at the surface point closest to p.
  virtual Point3 normal(const Point3& p) const = 0;
  /// A random point of the surface, uniformly distributed by area.
  virtual Point3 sample(Rng& rng) const = 0;

  /// A length scale: the radius, the largest semi-axis, half the bounding
  /// box diagonal of a mesh. Tolerances are relative to it.
  virtual double size() const = 0;
  /// A length below which the surface is locally a sheet: the radius, the
  /// smallest semi-axis, half the smallest bounding-box extent of a mesh.
  /// Local deformations (the FFD lattices of step m3) stay below it, so
  /// that they never reach across the surface to its other side.
  virtual double thickness() const = 0;
  /// The principal frame used to place the model before step m1: a centre
  /// (the star centre when there is one), three orthonormal directions and
  /// the surface's half extent along each.
  struct Frame {
    Point3 centre{};
    std::array<Point3, 3> axis{};
    std::array<double, 3> half_extent{};
  };
  virtual Frame principal_frame() const = 0;
  /// Axis-aligned bounding box {min, max}.
  virtual std::array<Point3, 2> bounds() const = 0;
  /// The centre about which the surface is star-shaped, when known: every
  /// ray from it meets the surface exactly once (sphere and ellipsoid: their
  /// centre; a mesh: the centre it was certified for, exactly).
  virtual std::optional<Point3> star_centre() const = 0;
};

/// The shortest round-trip decimal of x, for describe() (the same text as
/// io/common/double_format.h, without making mapping depend on io).
inline std::string shortest_decimal(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

inline std::string point_text(const Point3& p) {
  return "(" + shortest_decimal(p[0]) + ", " + shortest_decimal(p[1]) + ", " + shortest_decimal(p[2]) + ")";
}

}  // namespace vsdm
