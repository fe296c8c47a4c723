// The distortion of a vertex's ball as Table 1 counts it (see the header).
#include "mapping/volume/ball_distortion.h"

#include <algorithm>
#include <cmath>

#include "kernel/exact/orientation.h"

namespace vsdm {
namespace {

double over_threshold(double x) { return 1.0 / (1.0 + std::exp(-8.0 * (x - 1.0))); }

// The corner angles of a triangle from one cross product and two atan2
// (the third is pi minus the others), as in the preserving map.
void fast_angles(const Point3& a, const Point3& b, const Point3& c, double out[3]) {
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double bc[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
  const double cr[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
  const double sn = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
  out[0] = std::atan2(sn, ab[0] * ac[0] + ab[1] * ac[1] + ab[2] * ac[2]);
  out[1] = std::atan2(sn, -(ab[0] * bc[0] + ab[1] * bc[1] + ab[2] * bc[2]));
  out[2] = std::max(0.0, 3.14159265358979323846 - out[0] - out[1]);
}

}  // namespace

void cache_ball_distortion(const TetMesh& mesh, const TetMesh& model, const MeshTopology& topo, std::int32_t v,
                           BallDistortionCache& c) {
  c.tets.clear();
  for (const std::int32_t t : topo.one_ball(v)) {
    const Tet& k = mesh.tets[t];
    BallDistortionCache::TetTerms x;
    x.at = 0;
    while (k[x.at] != v) ++x.at;
    for (int f = 0; f < 4; ++f) {
      const int* q = kFaceOpposite[f];
      fast_angles(model.points[k[q[0]]], model.points[k[q[1]]], model.points[k[q[2]]], x.model[f]);
    }
    const int* q = kFaceOpposite[x.at];
    double b[3];
    fast_angles(mesh.points[k[q[0]]], mesh.points[k[q[1]]], mesh.points[k[q[2]]], b);
    const double* a = x.model[x.at];
    x.opposite_err = std::fabs(b[0] - a[0]) + std::fabs(b[1] - a[1]) + std::fabs(b[2] - a[2]);
    c.tets.push_back(x);
  }
}

double ball_distortion(const TetMesh& mesh, const MeshTopology& topo, const std::vector<double>& share0,
                       double inv_total, std::int32_t v, const BallDistortionCache& c, double bound, double* parts) {
  const double angle_unit = 0.3 * 3.14159265358979323846 / 3, vol_unit = 0.3 / static_cast<double>(mesh.tets.size());
  double e = 0;
  if (parts) parts[0] = parts[1] = 0;
  std::size_t i = 0;
  for (const std::int32_t t : topo.one_ball(v)) {
    const Tet& k = mesh.tets[t];
    const BallDistortionCache::TetTerms& x = c.tets[i++];
    double err = 0;
    for (int f = 0; f < 4; ++f) {
      if (f == x.at) {
        err += x.opposite_err;
        continue;
      }
      const int* q = kFaceOpposite[f];
      const double* a = x.model[f];
      double b[3];
      fast_angles(mesh.points[k[q[0]]], mesh.points[k[q[1]]], mesh.points[k[q[2]]], b);
      err += std::fabs(b[0] - a[0]) + std::fabs(b[1] - a[1]) + std::fabs(b[2] - a[2]);
    }
    const double share =
        signed_volume_approx(mesh.points[k[0]], mesh.points[k[1]], mesh.points[k[2]], mesh.points[k[3]]) * inv_total;
    const double a = over_threshold(err / 12 / angle_unit), b = over_threshold(std::fabs(share - share0[t]) / vol_unit);
    e += a + b;
    if (parts) parts[0] += a, parts[1] += b;
    if (e >= bound) return e;
  }
  return e;
}

}  // namespace vsdm
