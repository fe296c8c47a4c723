#include "kernel/mesh/solid_angle.h"

#include <cmath>

namespace vsdm {

double tet_solid_angle_approx(const Point3& v, const Point3& pa, const Point3& pb, const Point3& pc) {
  const double a[3] = {pa[0] - v[0], pa[1] - v[1], pa[2] - v[2]};
  const double b[3] = {pb[0] - v[0], pb[1] - v[1], pb[2] - v[2]};
  const double c[3] = {pc[0] - v[0], pc[1] - v[1], pc[2] - v[2]};
  const auto dot = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                     a[2] * (b[0] * c[1] - b[1] * c[0]);
  const double la = std::sqrt(dot(a, a)), lb = std::sqrt(dot(b, b)), lc = std::sqrt(dot(c, c));
  const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  // atan2 keeps the quadrant: the denominator is negative where the angle
  // is above pi (a wide tet seen from a vertex near its opposite face);
  // the numerator's sign is the orientation's.
  return 2.0 * std::atan2(det, den);
}

double tet_solid_angle_approx(const TetMesh& mesh, std::size_t t, int at) {
  // (at, o[0], o[1], o[2]) an even permutation of (0, 1, 2, 3): the tet
  // (v, ...) is oriented as t.
  static constexpr int kOthers[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  const Tet& k = mesh.tets[t];
  const int* o = kOthers[at];
  return tet_solid_angle_approx(mesh.points[k[at]], mesh.points[k[o[0]]], mesh.points[k[o[1]]], mesh.points[k[o[2]]]);
}

std::vector<double> solid_angle_shares_approx(const TetMesh& mesh, const std::vector<std::uint8_t>& in) {
  std::vector<double> share(mesh.points.size(), 0.0);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    if (in[t])
      for (int at = 0; at < 4; ++at) share[mesh.tets[t][at]] += tet_solid_angle_approx(mesh, t, at);
  for (double& s : share) s /= 4 * 3.14159265358979323846;
  return share;
}

}  // namespace vsdm
