#include "mapping/target/sphere_target.h"

#include <cmath>
#include <stdexcept>

namespace vsdm {
namespace {

double norm(const Point3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

SphereTarget::SphereTarget(const Point3& centre, double radius) : centre_(centre), radius_(radius) {
  for (const double x : centre)
    if (!std::isfinite(x)) throw std::invalid_argument("sphere target: the centre must be finite");
  if (!std::isfinite(radius) || !(radius > 0.0))
    throw std::invalid_argument("sphere target: the radius must be finite and positive");
}

std::string SphereTarget::describe() const {
  return "sphere, centre " + point_text(centre_) + ", radius " + shortest_decimal(radius_);
}

Point3 SphereTarget::project(const Point3& p) const {
  const Point3 d{p[0] - centre_[0], p[1] - centre_[1], p[2] - centre_[2]};
  const double l = norm(d);
  if (!(l > 0.0) || !std::isfinite(l)) return {centre_[0] + radius_, centre_[1], centre_[2]};
  const double s = radius_ / l;
  return {centre_[0] + s * d[0], centre_[1] + s * d[1], centre_[2] + s * d[2]};
}

double SphereTarget::distance(const Point3& p) const {
  return std::fabs(norm({p[0] - centre_[0], p[1] - centre_[1], p[2] - centre_[2]}) - radius_);
}

Point3 SphereTarget::normal(const Point3& p) const {
  const Point3 q = project(p);
  return {(q[0] - centre_[0]) / radius_, (q[1] - centre_[1]) / radius_, (q[2] - centre_[2]) / radius_};
}

Point3 SphereTarget::sample(Rng& rng) const {
  // A normalised Gaussian vector is uniform on the sphere.
  while (true) {
    const Point3 g{rng.normal(), rng.normal(), rng.normal()};
    const double l = norm(g);
    if (l > 1e-12) return {centre_[0] + radius_ * g[0] / l, centre_[1] + radius_ * g[1] / l, centre_[2] + radius_ * g[2] / l};
  }
}

std::array<Point3, 2> SphereTarget::bounds() const {
  return {Point3{centre_[0] - radius_, centre_[1] - radius_, centre_[2] - radius_},
          Point3{centre_[0] + radius_, centre_[1] + radius_, centre_[2] + radius_}};
}

}  // namespace vsdm
