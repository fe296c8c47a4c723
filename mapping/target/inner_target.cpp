#include "mapping/target/inner_target.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "mapping/short_number.h"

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

ShellRoom model_shell_room(const TetMesh& model, const std::vector<std::array<std::int32_t, 3>>& outer,
                           const std::vector<std::int32_t>& ims, const std::vector<std::int32_t>& labels,
                           const std::vector<Point3>& mapped) {
  if (ims.size() != mapped.size()) throw std::invalid_argument("model_shell_room: one mapped position per IMS vertex");
  if (outer.empty()) throw std::invalid_argument("model_shell_room: no outer surface");
  const std::vector<Point3>& x = model.points;
  auto sub = [](const Point3& a, const Point3& b) { return Point3{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto cross = [](const Point3& u, const Point3& w) {
    return Point3{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  };
  double area = 0;
  std::vector<std::uint8_t> on_outer(x.size(), 0);
  for (const auto& t : outer) {
    const Point3 c = cross(sub(x[t[1]], x[t[0]]), sub(x[t[2]], x[t[0]]));
    area += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    for (const std::int32_t v : t) on_outer[v] = 1;
  }
  double volume = 0, inside = 0;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Tet& k = model.tets[t];
    const Point3 c = cross(sub(x[k[2]], x[k[0]]), sub(x[k[3]], x[k[0]]));
    const Point3 u = sub(x[k[1]], x[k[0]]);
    const double v = std::fabs(u[0] * c[0] + u[1] * c[1] + u[2] * c[2]) / 6.0;
    volume += v;
    if (std::find(labels.begin(), labels.end(), model.labels[t]) != labels.end()) inside += v;
  }
  std::vector<Point3> sites, queries;
  for (std::size_t v = 0; v < x.size(); ++v)
    if (on_outer[v]) sites.push_back(x[v]);
  for (const std::int32_t v : ims) queries.push_back(x[v]);
  const std::vector<double> d = nearest_distances(queries, sites);
  ShellRoom room;
  room.points = mapped;
  for (std::size_t i = 0; i < ims.size(); ++i) room.need.push_back(on_outer[ims[i]] ? 0.0 : d[i] * area / volume);
  room.volume_share = inside / volume;
  return room;
}

ShellRoomFigures shell_room(const EllipsoidPose& target, const EllipsoidPose& outer, const ShellRoom& room) {
  if (room.need.size() != room.points.size()) throw std::invalid_argument("shell_room: one need per point");
  ShellRoomFigures f;
  const double outer_volume = outer.axes[0] * outer.axes[1] * outer.axes[2];
  f.structure = target.axes[0] * target.axes[1] * target.axes[2] / outer_volume / room.volume_share;
  for (std::size_t i = 0; i < room.points.size(); ++i) {
    if (!(room.need[i] > 0)) continue;  // on the outer surface: no shell above it
    const Point3& p = room.points[i];
    const double l = target.level(p);
    if (!(l > 0)) continue;  // the centre itself lands nowhere in particular
    Point3 q;
    for (int k = 0; k < 3; ++k) q[k] = target.centre[k] + (p[k] - target.centre[k]) / l;
    const double ratio = 3.0 * (1.0 - outer.level(q)) / room.need[i];
    if (ratio < f.columns) {
      f.columns = ratio;
      f.thinnest = i;
    }
  }
  return f;
}

std::vector<double> nearest_distances(const std::vector<Point3>& queries, const std::vector<Point3>& sites) {
  if (sites.empty()) throw std::invalid_argument("nearest_distances: no sites");
  std::vector<Point3> s = sites;
  std::sort(s.begin(), s.end(), [](const Point3& a, const Point3& b) { return a[0] < b[0]; });
  std::vector<double> out(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Point3& q = queries[i];
    auto sq = [&](const Point3& a) {
      const double dx = a[0] - q[0], dy = a[1] - q[1], dz = a[2] - q[2];
      return dx * dx + dy * dy + dz * dz;
    };
    const std::size_t start = static_cast<std::size_t>(
        std::lower_bound(s.begin(), s.end(), q[0], [](const Point3& a, double x) { return a[0] < x; }) - s.begin());
    double best = INFINITY;
    // Outwards in x from the query's place, until the x gap alone exceeds the best.
    for (std::size_t j = start; j < s.size(); ++j) {
      const double dx = s[j][0] - q[0];
      if (dx * dx >= best) break;
      best = std::min(best, sq(s[j]));
    }
    for (std::size_t j = start; j-- > 0;) {
      const double dx = q[0] - s[j][0];
      if (dx * dx >= best) break;
      best = std::min(best, sq(s[j]));
    }
    out[i] = std::sqrt(best);
  }
  return out;
}

PlacementReport fit_inner_targets_to_shell(std::vector<EllipsoidPose>& inner, const EllipsoidPose& outer,
                                           const std::vector<ShellRoom>& rooms, double margin,
                                           const std::vector<std::uint8_t>& frozen) {
  if (rooms.size() != inner.size()) throw std::invalid_argument("fit_inner_targets_to_shell: one room per inner target");
  if (!frozen.empty() && frozen.size() != inner.size())
    throw std::invalid_argument("fit_inner_targets_to_shell: frozen needs one entry per inner target");
  PlacementReport rep;
  rep.scale.assign(inner.size(), 1.0);
  const double size = (outer.axes[0] + outer.axes[1] + outer.axes[2]) / 3.0;
  const int max_evaluations = 3000;
  for (std::size_t i = 0; i < inner.size(); ++i) {
    if ((!frozen.empty() && frozen[i] != 0) || rooms[i].points.empty()) continue;
    // The placement's rules, as place_inner_targets checks them.
    auto fits = [&](const EllipsoidPose& e) {
      if (max_level_in(e, outer) > 1.0 - margin) return false;
      for (std::size_t j = 0; j < inner.size(); ++j)
        if (j != i && (min_level_in(e, inner[j]) < 1.0 + margin || min_level_in(inner[j], e) < 1.0 + margin))
          return false;
      return true;
    };
    const EllipsoidPose start = inner[i];
    if (!fits(start)) continue;  // place_inner_targets said so already
    // The column estimate is a thin shell's: for a ball's column of need n
    // the exact share is 1 - (1 - n / 3)^3, within 20 % of n up to n = 0.5.
    // A structure whose columns are mostly thicker lies deep inside the
    // organ (the putamina of a brain: median need 1.1-1.2), and its room is
    // all around it, not a shell: it keeps its target.
    std::vector<double> needs;
    for (const double n : rooms[i].need)
      if (n > 0) needs.push_back(n);
    if (needs.empty()) continue;
    std::nth_element(needs.begin(), needs.begin() + static_cast<std::ptrdiff_t>(needs.size() / 2), needs.end());
    const double median_need = needs[needs.size() / 2];
    if (median_need > 0.5) {
      rep.notes.push_back("inner target " + std::to_string(i) + " kept: its structure lies deep inside (median shell " +
                          short_number(median_need) + " > 0.5 volume-to-surface ratios), not under a thin shell");
      continue;
    }
    // mSDM maps the IMS from where it lies among its tets (v5): the target
    // stays near its placement, its centre within a quarter of its smallest
    // semi-axis and each semi-axis within a factor 1.5.
    const double max_shift = 0.25 * std::min({start.axes[0], start.axes[1], start.axes[2]});
    auto near_start = [&](const EllipsoidPose& e) {
      double shift = 0;
      for (int k = 0; k < 3; ++k) {
        shift += (e.centre[k] - start.centre[k]) * (e.centre[k] - start.centre[k]);
        if (!(e.axes[k] <= 1.5 * start.axes[k] && e.axes[k] >= start.axes[k] / 1.5)) return false;
      }
      return shift <= max_shift * max_shift;
    };
    const ShellRoomFigures before = shell_room(start, outer, rooms[i]);
    // x: the centre's shift in the target's own frame (its rows), in units of
    // the outer target's size, and the log semi-axes.
    std::array<double, 6> x{};
    for (int k = 0; k < 3; ++k) x[3 + k] = std::log(start.axes[k]);
    auto pose = [&](const std::array<double, 6>& y) {
      EllipsoidPose e = start;
      for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 3; ++j) e.centre[j] += start.rotation[k][j] * y[k] * size;
        e.axes[k] = std::exp(y[3 + k]);
      }
      return e;
    };
    // The directions of the search: each parameter alone; all three axes
    // together (a uniform scaling); and a shift along an axis with that axis
    // grown or shrunk (one end of the axis moves, the other stays), since at
    // a kink of the max-min (the thinnest column on one side, the structure's
    // share or a clearance on the other) no single parameter gains.
    std::vector<std::array<double, 6>> dirs;
    for (int k = 0; k < 6; ++k) {
      std::array<double, 6> d{};
      d[k] = 1;
      dirs.push_back(d);
    }
    dirs.push_back({0, 0, 0, 1, 1, 1});
    for (int k = 0; k < 3; ++k)
      for (const double sign : {1.0, -1.0}) {
        std::array<double, 6> d{};
        d[k] = sign * start.axes[k] / size;
        d[3 + k] = 1;
        dirs.push_back(d);
      }
    double best = before.worst();
    int evaluations = 0;
    // Compass search: each direction both ways, the first strict gain taken;
    // the step halves when none gains.
    for (double step = 0.05; step >= 1e-3 && evaluations < max_evaluations;) {
      bool gained = false;
      for (std::size_t k = 0; k < dirs.size() && !gained && evaluations < max_evaluations; ++k)
        for (const double sign : {1.0, -1.0}) {
          std::array<double, 6> y = x;
          for (int j = 0; j < 6; ++j) y[j] += sign * step * dirs[k][j];
          const EllipsoidPose e = pose(y);
          ++evaluations;
          const double w = shell_room(e, outer, rooms[i]).worst();
          if (w > best && near_start(e) && fits(e)) {
            best = w;
            x = y;
            gained = true;
            break;
          }
        }
      if (!gained) step *= 0.5;
    }
    if (!(best >= 1.01 * before.worst())) {
      rep.notes.push_back("inner target " + std::to_string(i) + " kept: its shell room " +
                          short_number(before.worst()) + " (thinnest column " + short_number(before.columns) +
                          ", structure " + short_number(before.structure) +
                          ") rises by less than 1 % by moving or resizing it");
      continue;
    }
    inner[i] = pose(x);
    const ShellRoomFigures after = shell_room(inner[i], outer, rooms[i]);
    double shift = 0;
    for (int k = 0; k < 3; ++k)
      shift += (inner[i].centre[k] - start.centre[k]) * (inner[i].centre[k] - start.centre[k]);
    rep.scale[i] = std::cbrt(inner[i].axes[0] * inner[i].axes[1] * inner[i].axes[2] /
                             (start.axes[0] * start.axes[1] * start.axes[2]));
    rep.notes.push_back(
        "inner target " + std::to_string(i) + " fitted to the model's shell (" + std::to_string(evaluations) +
        " evaluations): centre moved by " + short_number(std::sqrt(shift)) + ", semi-axes x " +
        short_number(inner[i].axes[0] / start.axes[0]) + ", " + short_number(inner[i].axes[1] / start.axes[1]) + ", " +
        short_number(inner[i].axes[2] / start.axes[2]) + "; shell room (volume-share ratios) thinnest column " +
        short_number(before.columns) + " -> " + short_number(after.columns) + ", structure " +
        short_number(before.structure) + " -> " + short_number(after.structure));
  }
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
