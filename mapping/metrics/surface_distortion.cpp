#include "mapping/metrics/surface_distortion.h"

#include <algorithm>
#include <cmath>

namespace vsdm {
namespace {

constexpr double kPi = 3.14159265358979323846;

double corner_angle(const Point3& p, const Point3& q, const Point3& r) {
  // The angle at p between pq and pr, robust for small and obtuse angles.
  const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  const double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
  const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double s = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  return std::atan2(s, u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
}

}  // namespace

FaceShape face_shape(const Point3& a, const Point3& b, const Point3& c) {
  FaceShape f;
  f.angle = {corner_angle(a, b, c), corner_angle(b, c, a), corner_angle(c, a, b)};
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  f.area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  return f;
}

std::vector<FaceShape> face_shapes(const std::vector<Point3>& points, const std::vector<Triangle>& triangles) {
  std::vector<FaceShape> out;
  out.reserve(triangles.size());
  for (const Triangle& t : triangles) out.push_back(face_shape(points[t[0]], points[t[1]], points[t[2]]));
  return out;
}

double total_area(const std::vector<FaceShape>& shapes) {
  double a = 0.0;
  for (const FaceShape& f : shapes) a += f.area;
  return a;
}

double default_psi_s(std::size_t num_faces) {
  return num_faces == 0 ? 1.0 : 3.0 / (kPi * static_cast<double>(num_faces));
}

SurfaceDistortion measure_distortion(const std::vector<FaceShape>& original, const std::vector<Point3>& current,
                                     const std::vector<Triangle>& triangles, double mu_s, double psi_s) {
  SurfaceDistortion d;
  d.mu_s = mu_s;
  d.psi_s = psi_s;
  const std::size_t nf = triangles.size();
  if (nf == 0 || original.size() != nf) return d;
  const std::vector<FaceShape> now = face_shapes(current, triangles);
  const double aw0 = total_area(original), aw1 = total_area(now);
  const double angle_threshold = 0.3 * kPi / 3.0;
  const double area_threshold = 0.3 / static_cast<double>(nf);
  std::size_t good_angle = 0, good_area = 0;
  double sum_angle = 0.0, sum_area = 0.0, max_angle = 0.0, energy = 0.0;
  for (std::size_t f = 0; f < nf; ++f) {
    double face_angle = 0.0;
    bool all_small = true;
    for (int i = 0; i < 3; ++i) {
      const double e = std::fabs(now[f].angle[i] - original[f].angle[i]);
      face_angle += e;
      max_angle = std::max(max_angle, e);
      all_small = all_small && e < angle_threshold;
    }
    const double ea = std::fabs((aw1 > 0.0 ? now[f].area / aw1 : 0.0) - (aw0 > 0.0 ? original[f].area / aw0 : 0.0));
    if (all_small) ++good_angle;
    if (ea < area_threshold) ++good_area;
    sum_angle += face_angle;
    sum_area += ea;
    // Each triangle lies in the 1-ring of its three corners: Eqs. (2)-(4).
    energy += 3.0 * ((1.0 - mu_s) * psi_s * face_angle + mu_s * ea);
  }
  d.r_angle = 100.0 * static_cast<double>(good_angle) / static_cast<double>(nf);
  d.r_area = 100.0 * static_cast<double>(good_area) / static_cast<double>(nf);
  d.mean_angle_error_deg = sum_angle / (3.0 * static_cast<double>(nf)) * 180.0 / kPi;
  d.max_angle_error_deg = max_angle * 180.0 / kPi;
  d.mean_area_error = sum_area;  // mean e_area (sum / F) times F
  d.energy = energy;
  return d;
}

}  // namespace vsdm
