#include "mapping/metrics/tet_quality.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kernel/exact/orientation.h"

namespace vsdm {
namespace {

double squared_distance(const Point3& a, const Point3& b) {
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

}  // namespace

double mean_ratio_magnitude(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double l2 = squared_distance(a, b) + squared_distance(a, c) + squared_distance(a, d) +
                    squared_distance(b, c) + squared_distance(b, d) + squared_distance(c, d);
  if (!(l2 > 0)) return 0.0;
  const double v = std::fabs(signed_volume_approx(a, b, c, d));
  return std::min(1.0, 12.0 * std::cbrt(9.0 * v * v) / l2);
}

std::vector<double> mean_ratios(const TetMesh& m) {
  std::vector<double> q(m.tets.size());
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& k = m.tets[t];
    const Point3 &a = m.points[k[0]], &b = m.points[k[1]], &c = m.points[k[2]], &d = m.points[k[3]];
    const Sign s = orientation(a, b, c, d);
    q[t] = s == Sign::Zero ? 0.0 : static_cast<double>(static_cast<int>(s)) * mean_ratio_magnitude(a, b, c, d);
  }
  return q;
}

std::vector<double> volume_share_ratios(const TetMesh& model, const TetMesh& mapped) {
  if (model.tets != mapped.tets) throw std::invalid_argument("volume_share_ratios: the meshes have different tets");
  const std::size_t n = model.tets.size();
  std::vector<double> v0(n), v1(n);
  double s0 = 0, s1 = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const Tet& k = model.tets[t];
    v0[t] = signed_volume_approx(model.points[k[0]], model.points[k[1]], model.points[k[2]], model.points[k[3]]);
    v1[t] = signed_volume_approx(mapped.points[k[0]], mapped.points[k[1]], mapped.points[k[2]], mapped.points[k[3]]);
    s0 += v0[t];
    s1 += v1[t];
  }
  if (n > 0 && !(s0 > 0)) throw std::invalid_argument("volume_share_ratios: the model's volume is not positive");
  std::vector<double> r(n);
  for (std::size_t t = 0; t < n; ++t) r[t] = v0[t] > 0 ? (v1[t] / s1) / (v0[t] / s0) : 0.0;
  return r;
}

TriangleRatios triangle_ratios(const std::vector<Point3>& model, const std::vector<Point3>& mapped,
                               const std::vector<Triangle>& triangles) {
  TriangleRatios r;
  const std::vector<FaceShape> a = face_shapes(model, triangles), b = face_shapes(mapped, triangles);
  const double sa = total_area(a), sb = total_area(b);
  r.area_share.resize(triangles.size());
  r.angle.resize(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    r.area_share[f] = a[f].area > 0 && sb > 0 ? (b[f].area / sb) / (a[f].area / sa) : 0.0;
    double m = INFINITY;
    for (int i = 0; i < 3; ++i) m = std::min(m, a[f].angle[i] > 0 ? b[f].angle[i] / a[f].angle[i] : 0.0);
    r.angle[f] = m;
  }
  return r;
}

double triangle_floor_ratio(const FaceShape& model, double model_total, const FaceShape& mapped, double mapped_total,
                            double area_floor, double angle_floor) {
  double m = INFINITY;
  if (area_floor > 0 && model.area > 0 && model_total > 0 && mapped_total > 0)
    m = (mapped.area / mapped_total) / (model.area / model_total) / area_floor;
  if (angle_floor > 0)
    for (int i = 0; i < 3; ++i)
      if (model.angle[i] > 0) m = std::min(m, mapped.angle[i] / model.angle[i] / angle_floor);
  return m;
}

}  // namespace vsdm
