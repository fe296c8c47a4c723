#include "mapping/target/inner_target.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace vsdm {

double EllipsoidPose::level(const Point3& x) const {
  const double d[3] = {x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const double y = (rotation[i][0] * d[0] + rotation[i][1] * d[1] + rotation[i][2] * d[2]) / axes[i];
    s += y * y;
  }
  return std::sqrt(s);
}

Point3 EllipsoidPose::surface_point(const Point3& u) const {
  Point3 x = centre;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) x[k] += rotation[i][k] * axes[i] * u[i];
  return x;
}

EllipsoidPose fit_ellipsoid_pca(const std::vector<Point3>& pts) {
  if (pts.size() < 4) throw std::invalid_argument("fit_ellipsoid_pca: needs at least 4 points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point3& p : pts) mean += Eigen::Vector3d(p[0], p[1], p[2]);
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point3& p : pts) {
    const Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]) - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(pts.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success) throw std::invalid_argument("fit_ellipsoid_pca: eigen decomposition failed");
  const double largest = es.eigenvalues()(2);
  if (!(es.eigenvalues()(0) > 1e-12 * largest)) throw std::invalid_argument("fit_ellipsoid_pca: the points are coplanar");
  EllipsoidPose e;
  e.centre = {mean(0), mean(1), mean(2)};
  // Eigen sorts ascending: largest first here.
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    r.row(i) = es.eigenvectors().col(2 - i).transpose();
    e.axes[i] = std::sqrt(3.0 * es.eigenvalues()(2 - i));
  }
  if (r.determinant() < 0) r.row(2) = -r.row(2);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) e.rotation[i][k] = r(i, k);
  return e;
}

namespace {

// 2000 near-uniform unit directions (a Fibonacci sphere), fixed.
const std::vector<Point3>& directions() {
  static const std::vector<Point3> dirs = [] {
    std::vector<Point3> d;
    const int n = 2000;
    const double golden = std::acos(-1.0) * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / n;
      const double r = std::sqrt(1.0 - z * z);
      d.push_back({r * std::cos(golden * i), r * std::sin(golden * i), z});
    }
    return d;
  }();
  return dirs;
}

double max_level_in(const EllipsoidPose& a, const EllipsoidPose& outer) {
  double m = 0;
  for (const Point3& u : directions()) m = std::max(m, outer.level(a.surface_point(u)));
  return m;
}

double min_level_in(const EllipsoidPose& a, const EllipsoidPose& b) {
  double m = b.level(a.centre);
  for (const Point3& u : directions()) m = std::min(m, b.level(a.surface_point(u)));
  return m;
}

void shrink(EllipsoidPose& e, double f) {
  for (double& a : e.axes) a *= f;
}

}  // namespace

PlacementReport place_inner_targets(std::vector<EllipsoidPose>& inner, const EllipsoidPose& outer, double margin,
                                    const std::vector<std::uint8_t>& frozen) {
  if (!frozen.empty() && frozen.size() != inner.size())
    throw std::invalid_argument("place_inner_targets: frozen needs one entry per inner target");
  auto is_frozen = [&](std::size_t i) { return !frozen.empty() && frozen[i] != 0; };
  PlacementReport rep;
  rep.scale.assign(inner.size(), 1.0);
  const double step = 0.97;
  for (int it = 0; it < 400; ++it) {
    bool changed = false;
    for (std::size_t i = 0; i < inner.size(); ++i)
      if (max_level_in(inner[i], outer) > 1.0 - margin) {
        if (is_frozen(i)) {
          rep.ok = false;
          rep.notes.push_back("inner target " + std::to_string(i) + " (given) does not lie inside the outer target with clearance " +
                              std::to_string(margin));
          return rep;
        }
        shrink(inner[i], step);
        rep.scale[i] *= step;
        for (int k = 0; k < 3; ++k) inner[i].centre[k] += (1 - step) * (outer.centre[k] - inner[i].centre[k]);
        changed = true;
      }
    for (std::size_t i = 0; i < inner.size(); ++i)
      for (std::size_t j = i + 1; j < inner.size(); ++j)
        if (min_level_in(inner[i], inner[j]) < 1.0 + margin || min_level_in(inner[j], inner[i]) < 1.0 + margin) {
          if (is_frozen(i) && is_frozen(j)) {
            rep.ok = false;
            rep.notes.push_back("inner targets " + std::to_string(i) + " and " + std::to_string(j) +
                                " (both given) overlap or are closer than the clearance " + std::to_string(margin));
            return rep;
          }
          for (const std::size_t k : {i, j})
            if (!is_frozen(k)) {
              shrink(inner[k], step);
              rep.scale[k] *= step;
            }
          changed = true;
        }
    if (!changed) break;
    if (it == 399) rep.ok = false;
  }
  for (std::size_t i = 0; i < inner.size(); ++i)
    if (rep.scale[i] < 1.0)
      rep.notes.push_back("inner target " + std::to_string(i) + " shrunk to " + std::to_string(rep.scale[i]) +
                          " of its fitted size to lie inside the outer target and apart from the others");
  if (!rep.ok) rep.notes.push_back("the inner targets could not be made to fit");
  return rep;
}

}  // namespace vsdm

namespace vsdm {

EllipsoidPose fit_ellipsoid_to_surface(const std::vector<Point3>& pts, double& deviation) {
  if (pts.size() < 9) throw std::invalid_argument("fit_ellipsoid_to_surface: needs at least 9 points");
  // Centred and scaled for conditioning.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point3& p : pts) mean += Eigen::Vector3d(p[0], p[1], p[2]);
  mean /= static_cast<double>(pts.size());
  double scale = 0;
  for (const Point3& p : pts) scale = std::max(scale, (Eigen::Vector3d(p[0], p[1], p[2]) - mean).norm());
  if (!(scale > 0)) throw std::invalid_argument("fit_ellipsoid_to_surface: the points coincide");
  // x^T M x + 2 g^T x = 1: nine unknowns, linear least squares.
  Eigen::MatrixXd a(static_cast<Eigen::Index>(pts.size()), 9);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d x = (Eigen::Vector3d(pts[i][0], pts[i][1], pts[i][2]) - mean) / scale;
    a.row(static_cast<Eigen::Index>(i)) << x(0) * x(0), x(1) * x(1), x(2) * x(2), 2 * x(0) * x(1), 2 * x(0) * x(2),
        2 * x(1) * x(2), 2 * x(0), 2 * x(1), 2 * x(2);
  }
  const Eigen::VectorXd u = a.colPivHouseholderQr().solve(Eigen::VectorXd::Ones(a.rows()));
  Eigen::Matrix3d m;
  m << u(0), u(3), u(4), u(3), u(1), u(5), u(4), u(5), u(2);
  const Eigen::Vector3d g(u(6), u(7), u(8));
  deviation = INFINITY;
  EllipsoidPose e;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es0(m);
  if (es0.info() != Eigen::Success || !(es0.eigenvalues()(0) > 0)) return e;  // not an ellipsoid
  // (x - c)^T M (x - c) = 1 + c^T M c with c = -M^-1 g.
  const Eigen::Vector3d c = -m.ldlt().solve(g);
  const double k = 1.0 + c.dot(m * c);
  if (!(k > 0)) return e;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m / k);
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {  // largest axis first: smallest eigenvalue first
    r.row(i) = es.eigenvectors().col(i).transpose();
    e.axes[i] = scale / std::sqrt(es.eigenvalues()(i));
  }
  if (r.determinant() < 0) r.row(2) = -r.row(2);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e.rotation[i][j] = r(i, j);
  const Eigen::Vector3d centre = mean + scale * c;
  e.centre = {centre(0), centre(1), centre(2)};
  deviation = 0;
  for (const Point3& p : pts) deviation = std::max(deviation, std::fabs(e.level(p) - 1.0));
  return e;
}

}  // namespace vsdm
