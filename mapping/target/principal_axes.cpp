#include "mapping/target/principal_axes.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace vsdm {

TargetSurface::Frame principal_axes(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                    std::optional<Point3> centre) {
  std::vector<double> weight(points.size(), 0.0);
  for (const Triangle& t : triangles) {
    const Point3 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (const std::int32_t i : t) weight[i] += area / 3.0;
  }
  double total = 0.0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    total += weight[i];
    g += weight[i] * Eigen::Vector3d(points[i][0], points[i][1], points[i][2]);
  }
  TargetSurface::Frame f;
  if (!(total > 0.0)) {
    f.axis = {Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, 1}};
    return f;
  }
  g /= total;
  if (centre) g = Eigen::Vector3d((*centre)[0], (*centre)[1], (*centre)[2]);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(points[i][0], points[i][1], points[i][2]) - g;
    cov += weight[i] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / total);
  // Eigen sorts eigenvalues increasingly; the largest spread first here.
  std::array<Eigen::Vector3d, 3> axes{eig.eigenvectors().col(2), eig.eigenvectors().col(1), eig.eigenvectors().col(0)};
  std::array<double, 3> half{};
  for (int k = 0; k < 3; ++k)
    for (const Point3& p : points)
      half[k] = std::max(half[k], std::fabs(axes[k].dot(Eigen::Vector3d(p[0], p[1], p[2]) - g)));
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return half[a] > half[b]; });
  f.centre = {g[0], g[1], g[2]};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& a = axes[order[k]];
    f.axis[k] = {a[0], a[1], a[2]};
    f.half_extent[k] = half[order[k]];
  }
  // Right-handed.
  const Eigen::Vector3d a0(f.axis[0][0], f.axis[0][1], f.axis[0][2]), a1(f.axis[1][0], f.axis[1][1], f.axis[1][2]);
  const Eigen::Vector3d a2 = a0.cross(a1);
  f.axis[2] = {a2[0], a2[1], a2[2]};
  return f;
}

}  // namespace vsdm
