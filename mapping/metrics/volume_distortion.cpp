#include "mapping/metrics/volume_distortion.h"

#include <cmath>
#include <stdexcept>

#include "kernel/exact/orientation.h"
#include "kernel/parallel/thread_pool.h"

namespace vsdm {

void triangle_angles(const Point3& a, const Point3& b, const Point3& c, double out[3]) {
  const Point3* p[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    const Point3& o = *p[i];
    const Point3& u = *p[(i + 1) % 3];
    const Point3& w = *p[(i + 2) % 3];
    const double x[3] = {u[0] - o[0], u[1] - o[1], u[2] - o[2]};
    const double y[3] = {w[0] - o[0], w[1] - o[1], w[2] - o[2]};
    const double cr[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
    const double s = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    const double d = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    out[i] = std::atan2(s, d);  // robust for tiny and obtuse angles
  }
}

namespace {

// The 12 face angles of a tet, in a fixed order (faces kFaceOpposite).
void tet_angles(const TetMesh& m, const Tet& t, double out[12]) {
  for (int f = 0; f < 4; ++f) {
    const int* q = kFaceOpposite[f];
    triangle_angles(m.points[t[q[0]]], m.points[t[q[1]]], m.points[t[q[2]]], out + 3 * f);
  }
}

double tet_volume(const TetMesh& m, const Tet& t) {
  return signed_volume_approx(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
}

}  // namespace

VolumeDistortion volume_distortion(const TetMesh& original, const TetMesh& mapped, unsigned threads) {
  if (original.tets != mapped.tets) throw std::invalid_argument("volume_distortion: the meshes have different tets");
  const std::size_t n = original.tets.size();
  VolumeDistortion d;
  d.e_angle.resize(n);
  d.e_vol.resize(n);
  if (n == 0) return d;
  // The tets in blocks, each block's sums added in block order: the same
  // figures for any number of threads.
  ThreadPool pool(threads);
  const double vw = ordered_sum(pool, n, [&](std::size_t i) { return tet_volume(original, original.tets[i]); });
  const double pvw = ordered_sum(pool, n, [&](std::size_t i) { return tet_volume(mapped, mapped.tets[i]); });
  const double pi = std::acos(-1.0);
  d.angle_threshold = 0.3 * pi / 3.0;
  d.vol_threshold = 0.3 / static_cast<double>(n);
  struct Part {
    std::size_t ok_angle = 0, ok_vol = 0;
    double sum_angle = 0, sum_vol = 0;
  };
  const std::size_t block = 4096;
  std::vector<Part> parts(ThreadPool::chunk_count(n, block));
  pool.for_chunks(n, block, [&](std::size_t begin, std::size_t end) {
    Part& p = parts[begin / block];
    for (std::size_t i = begin; i < end; ++i) {
      const Tet& t = original.tets[i];
      double a[12], b[12];
      tet_angles(original, t, a);
      tet_angles(mapped, t, b);
      double e = 0;
      for (int k = 0; k < 12; ++k) e += std::fabs(b[k] - a[k]) / 12.0;
      d.e_angle[i] = e;
      d.e_vol[i] = std::fabs(tet_volume(mapped, t) / pvw - tet_volume(original, t) / vw);
      p.ok_angle += e < d.angle_threshold;
      p.ok_vol += d.e_vol[i] < d.vol_threshold;
      p.sum_angle += e;
      p.sum_vol += d.e_vol[i];
    }
  });
  std::size_t ok_angle = 0, ok_vol = 0;
  for (const Part& p : parts) {
    ok_angle += p.ok_angle;
    ok_vol += p.ok_vol;
    d.mean_e_angle += p.sum_angle;
    d.mean_e_vol += p.sum_vol;
  }
  d.mean_e_angle /= static_cast<double>(n);
  d.mean_e_vol /= static_cast<double>(n);
  d.r_angle = 100.0 * static_cast<double>(ok_angle) / static_cast<double>(n);
  d.r_vol = 100.0 * static_cast<double>(ok_vol) / static_cast<double>(n);
  return d;
}

}  // namespace vsdm
