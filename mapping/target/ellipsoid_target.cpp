#include "mapping/target/ellipsoid_target.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vsdm {
namespace {

// The root s of F(s) = sum_i (a_i / (s + r_i))^2 - 1 on [lo, hi], where F is
// convex and decreasing, F(lo) >= 0 >= F(hi) (n = 2 or 3 terms, r_i >= 1,
// lo > -1). Newton steps kept inside the bracket, with a bisection step
// whenever Newton would leave it or is not shrinking fast enough; it ends
// when the iterate no longer changes in binary64 (or after 400 steps, far
// more than bisection alone needs between two doubles of this range).
double decreasing_root(const double* a, const double* r, int n, double lo, double hi) {
  auto eval = [&](double s, double& fp) {
    double f = -1.0;
    fp = 0.0;
    for (int i = 0; i < n; ++i) {
      const double q = a[i] / (s + r[i]);
      f += q * q;
      fp -= 2.0 * q * q / (s + r[i]);
    }
    return f;
  };
  if (!(hi > lo)) return lo;
  double s = 0.5 * (lo + hi);
  double dx_old = hi - lo, dx = dx_old;
  double fp;
  double f = eval(s, fp);
  for (int iter = 0; iter < 400; ++iter) {
    if (f == 0.0) return s;
    if (f > 0.0) lo = s;
    else hi = s;
    const bool newton_leaves = !(fp < 0.0) || ((s - hi) * fp - f) * ((s - lo) * fp - f) > 0.0;
    if (newton_leaves || std::fabs(2.0 * f) > std::fabs(dx_old * fp)) {
      dx_old = dx;
      dx = 0.5 * (hi - lo);
      const double next = lo + dx;
      if (next == s || next == lo || next == hi) return s;
      s = next;
    } else {
      dx_old = dx;
      dx = f / fp;
      const double next = s - dx;
      if (next == s) return s;
      s = next;
    }
    f = eval(s, fp);
  }
  return s;
}

// Closest point of the ellipse (x0/e0)^2 + (x1/e1)^2 = 1, e0 >= e1 > 0, to
// (y0, y1) with y0, y1 >= 0.
void ellipse_closest(double e0, double e1, double y0, double y1, double& x0, double& x1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = y0 / e0, z1 = y1 / e1;
      const double g = z0 * z0 + z1 * z1 - 1.0;
      if (g != 0.0) {
        const double r[2] = {(e0 / e1) * (e0 / e1), 1.0};
        const double a[2] = {r[0] * z0, z1};
        const double lo = z1 - 1.0;
        const double hi = g < 0.0 ? 0.0 : std::hypot(a[0], a[1]) - 1.0;
        const double s = decreasing_root(a, r, 2, lo, hi);
        x0 = r[0] * y0 / (s + r[0]);
        x1 = y1 / (s + 1.0);
      } else {
        x0 = y0;
        x1 = y1;
      }
    } else {
      x0 = 0.0;
      x1 = e1;
    }
    return;
  }
  // y1 = 0: off the minor axis's pole only when y0 is inside the evolute.
  const double n0 = e0 * y0, d0 = e0 * e0 - e1 * e1;
  if (n0 < d0) {
    const double q = n0 / d0;
    x0 = e0 * q;
    x1 = e1 * std::sqrt(std::max(0.0, 1.0 - q * q));
  } else {
    x0 = e0;
    x1 = 0.0;
  }
}

// e0 >= e1 >= e2 > 0, y_i >= 0.
void ellipsoid_closest_sorted(const double e[3], const double y[3], double x[3]) {
  if (y[2] > 0.0) {
    if (y[1] > 0.0) {
      if (y[0] > 0.0) {
        const double z[3] = {y[0] / e[0], y[1] / e[1], y[2] / e[2]};
        const double g = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] - 1.0;
        if (g == 0.0) {
          std::copy(y, y + 3, x);
          return;
        }
        const double r[3] = {(e[0] / e[2]) * (e[0] / e[2]), (e[1] / e[2]) * (e[1] / e[2]), 1.0};
        const double a[3] = {r[0] * z[0], r[1] * z[1], z[2]};
        const double lo = z[2] - 1.0;
        const double hi = g < 0.0 ? 0.0 : std::hypot(a[0], a[1], a[2]) - 1.0;
        const double s = decreasing_root(a, r, 3, lo, hi);
        x[0] = r[0] * y[0] / (s + r[0]);
        x[1] = r[1] * y[1] / (s + r[1]);
        x[2] = y[2] / (s + 1.0);
      } else {
        x[0] = 0.0;
        ellipse_closest(e[1], e[2], y[1], y[2], x[1], x[2]);
      }
    } else {
      x[1] = 0.0;
      if (y[0] > 0.0) {
        ellipse_closest(e[0], e[2], y[0], y[2], x[0], x[2]);
      } else {
        x[0] = 0.0;
        x[2] = e[2];
      }
    }
    return;
  }
  // y2 = 0: the closest point leaves the plane x2 = 0 only for queries
  // inside the region bounded by the evolute, where t = -e2^2.
  const double d0 = e[0] * e[0] - e[2] * e[2], d1 = e[1] * e[1] - e[2] * e[2];
  const double n0 = e[0] * y[0], n1 = e[1] * y[1];
  if (n0 < d0 && n1 < d1) {
    const double q0 = n0 / d0, q1 = n1 / d1;
    const double disc = 1.0 - q0 * q0 - q1 * q1;
    if (disc > 0.0) {
      x[0] = e[0] * q0;
      x[1] = e[1] * q1;
      x[2] = e[2] * std::sqrt(disc);
      return;
    }
  }
  x[2] = 0.0;
  ellipse_closest(e[0], e[1], y[0], y[1], x[0], x[1]);
}

bool finite3(const Point3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

}  // namespace

Point3 closest_point_on_ellipsoid(const std::array<double, 3>& axes, const Point3& y) {
  // Sort the axes in decreasing order and reflect the query into the first
  // octant; undo both at the end.
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return axes[i] > axes[j] || (axes[i] == axes[j] && i < j); });
  double e[3], ys[3], xs[3];
  for (int k = 0; k < 3; ++k) {
    e[k] = axes[order[k]];
    ys[k] = std::fabs(y[order[k]]);
  }
  ellipsoid_closest_sorted(e, ys, xs);
  Point3 x{};
  for (int k = 0; k < 3; ++k) x[order[k]] = std::signbit(y[order[k]]) ? -xs[k] : xs[k];
  return x;
}

EllipsoidTarget::EllipsoidTarget(const Point3& centre, const std::array<double, 3>& axes, const Matrix3& rotation)
    : centre_(centre), axes_(axes), rotation_(rotation) {
  if (!finite3(centre)) throw std::invalid_argument("ellipsoid target: the centre must be finite");
  for (const double a : axes)
    if (!std::isfinite(a) || !(a > 0.0))
      throw std::invalid_argument("ellipsoid target: every semi-axis must be finite and positive");
  for (const auto& row : rotation)
    if (!finite3(row)) throw std::invalid_argument("ellipsoid target: the rotation must be finite");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = 0.0;
      for (int k = 0; k < 3; ++k) d += rotation[i][k] * rotation[j][k];
      if (std::fabs(d - (i == j ? 1.0 : 0.0)) > 1e-9)
        throw std::invalid_argument("ellipsoid target: the rotation is not orthonormal (R R^T differs from I by more "
                                    "than 1e-9)");
    }
  const Matrix3& r = rotation;
  const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
                     r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                     r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
  if (!(det > 0.0)) throw std::invalid_argument("ellipsoid target: the rotation has determinant -1 (a reflection)");
}

std::string EllipsoidTarget::describe() const {
  std::string s = "ellipsoid, centre " + point_text(centre_) + ", axes " + point_text(axes_) + ", rotation [";
  for (int i = 0; i < 3; ++i) s += (i ? ", " : "") + point_text(rotation_[i]);
  return s + "]";
}

Point3 EllipsoidTarget::to_local(const Point3& p) const {
  const double d[3] = {p[0] - centre_[0], p[1] - centre_[1], p[2] - centre_[2]};
  Point3 y{};
  for (int j = 0; j < 3; ++j) y[j] = rotation_[0][j] * d[0] + rotation_[1][j] * d[1] + rotation_[2][j] * d[2];
  return y;
}

Point3 EllipsoidTarget::to_world(const Point3& y) const {
  Point3 p{};
  for (int i = 0; i < 3; ++i)
    p[i] = centre_[i] + rotation_[i][0] * y[0] + rotation_[i][1] * y[1] + rotation_[i][2] * y[2];
  return p;
}

Point3 EllipsoidTarget::project(const Point3& p) const { return to_world(closest_point_on_ellipsoid(axes_, to_local(p))); }

double EllipsoidTarget::distance(const Point3& p) const {
  const Point3 y = to_local(p);
  const Point3 x = closest_point_on_ellipsoid(axes_, y);
  return std::sqrt((y[0] - x[0]) * (y[0] - x[0]) + (y[1] - x[1]) * (y[1] - x[1]) + (y[2] - x[2]) * (y[2] - x[2]));
}

Point3 EllipsoidTarget::normal(const Point3& p) const {
  const Point3 x = closest_point_on_ellipsoid(axes_, to_local(p));
  Point3 n{x[0] / (axes_[0] * axes_[0]), x[1] / (axes_[1] * axes_[1]), x[2] / (axes_[2] * axes_[2])};
  const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (double& v : n) v /= l;
  Point3 w{};
  for (int i = 0; i < 3; ++i) w[i] = rotation_[i][0] * n[0] + rotation_[i][1] * n[1] + rotation_[i][2] * n[2];
  return w;
}

Point3 EllipsoidTarget::sample(Rng& rng) const {
  // Uniform by area: a uniform direction u maps to (a u0, b u1, c u2), whose
  // area element is sqrt((bc u0)^2 + (ac u1)^2 + (ab u2)^2) times the
  // sphere's; accept with probability proportional to it.
  const double a = axes_[0], b = axes_[1], c = axes_[2];
  const double gmax = std::max({b * c, a * c, a * b});
  while (true) {
    Point3 u{rng.normal(), rng.normal(), rng.normal()};
    const double l = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (!(l > 1e-12)) continue;
    for (double& x : u) x /= l;
    const double g = std::sqrt((b * c * u[0]) * (b * c * u[0]) + (a * c * u[1]) * (a * c * u[1]) +
                               (a * b * u[2]) * (a * b * u[2]));
    if (rng.uniform() * gmax < g) return to_world({a * u[0], b * u[1], c * u[2]});
  }
}

double EllipsoidTarget::size() const { return std::max({axes_[0], axes_[1], axes_[2]}); }

TargetSurface::Frame EllipsoidTarget::principal_frame() const {
  // Local axis j points along column j of R in the world.
  Frame f;
  f.centre = centre_;
  for (int j = 0; j < 3; ++j) {
    f.axis[j] = {rotation_[0][j], rotation_[1][j], rotation_[2][j]};
    f.half_extent[j] = axes_[j];
  }
  return f;
}

double EllipsoidTarget::thickness() const { return std::min({axes_[0], axes_[1], axes_[2]}); }

std::array<Point3, 2> EllipsoidTarget::bounds() const {
  std::array<Point3, 2> box{};
  for (int i = 0; i < 3; ++i) {
    double h = 0.0;
    for (int j = 0; j < 3; ++j) h += (rotation_[i][j] * axes_[j]) * (rotation_[i][j] * axes_[j]);
    h = std::sqrt(h);
    box[0][i] = centre_[i] - h;
    box[1][i] = centre_[i] + h;
  }
  return box;
}

}  // namespace vsdm
