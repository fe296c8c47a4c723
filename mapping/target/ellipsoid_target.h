#pragma once
// The ellipsoid target: centre c, semi-axes (a, b, c) > 0 and a rotation R
// (3x3, row-major, orthonormal, det +1): the points c + R y with
// (y0/a)^2 + (y1/b)^2 + (y2/c)^2 = 1. The projection phi is the exact-enough
// closest point by Eberly's robust method ("Distance from a Point to an
// Ellipse, an Ellipsoid, or a Hyperellipsoid", Geometric Tools, 2013): the
// closest point x satisfies x_i = e_i^2 y_i / (t + e_i^2) for the unique root
// t > -min e_i^2 of a convex decreasing function, bracketed and found by
// safeguarded Newton steps with bisection; the cases where the query lies on
// a coordinate plane are solved in lower dimension or in closed form.

#include "mapping/target/target_surface.h"

namespace vsdm {

using Matrix3 = std::array<std::array<double, 3>, 3>;

/// The point of the axis-aligned ellipsoid sum (x_i / axes_i)^2 = 1 closest
/// to y (local frame; any axis order, any octant; for a query with several
/// closest points, one of them). Binary64; the result satisfies the
/// ellipsoid equation to a few ulps.
Point3 closest_point_on_ellipsoid(const std::array<double, 3>& axes, const Point3& y);

class EllipsoidTarget final : public TargetSurface {
 public:
  /// std::invalid_argument for non-finite values, axes that are not
  /// positive, or a rotation that is not orthonormal with determinant +1
  /// (each entry of R R^T within 1e-9 of the identity's).
  EllipsoidTarget(const Point3& centre, const std::array<double, 3>& axes, const Matrix3& rotation);

  const char* kind() const override { return "ellipsoid"; }
  std::string describe() const override;
  Point3 project(const Point3& p) const override;
  double distance(const Point3& p) const override;
  Point3 normal(const Point3& p) const override;
  Point3 sample(Rng& rng) const override;
  double size() const override;
  double thickness() const override;
  Frame principal_frame() const override;
  std::array<Point3, 2> bounds() const override;
  std::optional<Point3> star_centre() const override { return centre_; }

  const Point3& centre() const { return centre_; }
  const std::array<double, 3>& axes() const { return axes_; }
  const Matrix3& rotation() const { return rotation_; }
  /// R^T (p - c): the local frame.
  Point3 to_local(const Point3& p) const;
  /// c + R y.
  Point3 to_world(const Point3& y) const;

 private:
  Point3 centre_;
  std::array<double, 3> axes_;
  Matrix3 rotation_;
};

}  // namespace vsdm
