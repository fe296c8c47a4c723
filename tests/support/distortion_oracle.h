#pragma once
// An independent count of what mapping/volume/ball_distortion.h computes:
// per tet, S(x) = 1 / (1 + exp(-8 (x - 1))) of its mean face-angle error
// over 0.3 pi / 3 (angles by acos, not the library's atan2), and of its
// volume-share error over 0.3 / N (volumes by the scalar triple product).

#include <algorithm>
#include <cmath>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm::test {

struct SmoothCounts {
  double angle = 0, volume = 0;
};

inline double triple_volume(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
               w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6;
}

/// The counts over `tets` (ids into m.tets), with the volume shares against
/// the totals of every tet of model and m.
inline SmoothCounts smooth_counts(const TetMesh& model, const TetMesh& m, const std::vector<std::int32_t>& tets) {
  const auto angles = [](const Point3& a, const Point3& b, const Point3& c, double out[3]) {
    const Point3* p[3] = {&a, &b, &c};
    for (int i = 0; i < 3; ++i) {
      const Point3 &o = *p[i], &u = *p[(i + 1) % 3], &w = *p[(i + 2) % 3];
      double d = 0, lu = 0, lw = 0;
      for (int k = 0; k < 3; ++k)
        d += (u[k] - o[k]) * (w[k] - o[k]), lu += (u[k] - o[k]) * (u[k] - o[k]), lw += (w[k] - o[k]) * (w[k] - o[k]);
      out[i] = std::acos(std::max(-1.0, std::min(1.0, d / std::sqrt(lu * lw))));
    }
  };
  const auto vol = [](const TetMesh& x, const Tet& k) {
    return triple_volume(x.points[k[0]], x.points[k[1]], x.points[k[2]], x.points[k[3]]);
  };
  double w0 = 0, w1 = 0;
  for (const Tet& k : m.tets) w0 += vol(model, k), w1 += vol(m, k);
  static const int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  const double pi = 3.14159265358979323846;
  SmoothCounts s;
  for (const std::int32_t t : tets) {
    const Tet& k = m.tets[t];
    double err = 0;
    for (const auto& f : face) {
      double a[3], b[3];
      angles(model.points[k[f[0]]], model.points[k[f[1]]], model.points[k[f[2]]], a);
      angles(m.points[k[f[0]]], m.points[k[f[1]]], m.points[k[f[2]]], b);
      for (int i = 0; i < 3; ++i) err += std::fabs(b[i] - a[i]);
    }
    const double share_err = std::fabs(vol(m, k) / w1 - vol(model, k) / w0);
    s.angle += 1.0 / (1.0 + std::exp(-8.0 * (err / 12 / (0.3 * pi / 3) - 1.0)));
    s.volume += 1.0 / (1.0 + std::exp(-8.0 * (share_err / (0.3 / static_cast<double>(m.tets.size())) - 1.0)));
  }
  return s;
}

}  // namespace vsdm::test
