#pragma once
// The sphere target: centre c, radius r > 0. phi(p) = c + r (p - c) / |p - c|
// (for p = c, any point is closest: c + (r, 0, 0)).

#include "mapping/target/target_surface.h"

namespace vsdm {

class SphereTarget final : public TargetSurface {
 public:
  /// std::invalid_argument for a non-finite centre or a radius that is not
  /// finite and positive.
  SphereTarget(const Point3& centre, double radius);

  const char* kind() const override { return "sphere"; }
  std::string describe() const override;
  Point3 project(const Point3& p) const override;
  double distance(const Point3& p) const override;
  Point3 normal(const Point3& p) const override;
  Point3 sample(Rng& rng) const override;
  double size() const override { return radius_; }
  double thickness() const override { return radius_; }
  Frame principal_frame() const override {
    return {centre_, {Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, 1}}, {radius_, radius_, radius_}};
  }
  std::array<Point3, 2> bounds() const override;
  std::optional<Point3> star_centre() const override { return centre_; }

  const Point3& centre() const { return centre_; }
  double radius() const { return radius_; }

 private:
  Point3 centre_;
  double radius_;
};

}  // namespace vsdm
