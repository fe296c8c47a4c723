// One of the few translation units that include CGAL: the filtered exact
// orientation predicate on binary64 input.
#include "kernel/exact/orientation.h"

#include <cmath>
#include <stdexcept>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace vsdm {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

bool finite(const Point3& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace

Sign orientation(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  if (!finite(a) || !finite(b) || !finite(c) || !finite(d))
    throw std::invalid_argument("orientation: non-finite coordinate");
  const Epick::Point_3 pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]), pc(c[0], c[1], c[2]),
      pd(d[0], d[1], d[2]);
  switch (CGAL::orientation(pa, pb, pc, pd)) {
    case CGAL::POSITIVE: return Sign::Positive;
    case CGAL::NEGATIVE: return Sign::Negative;
    default: return Sign::Zero;
  }
}

Sign tet_orientation(const TetMesh& mesh, std::size_t t) {
  const Tet& k = mesh.tets.at(t);
  return orientation(mesh.points.at(k[0]), mesh.points.at(k[1]), mesh.points.at(k[2]),
                     mesh.points.at(k[3]));
}

double signed_volume_approx(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return (ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx)) / 6.0;
}

}  // namespace vsdm
