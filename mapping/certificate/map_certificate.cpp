#include "mapping/certificate/map_certificate.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "mapping/short_number.h"

namespace vsdm {
namespace {

double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Point3& a) { return std::sqrt(dot(a, a)); }

std::string id_list(const std::vector<std::int32_t>& ids, std::size_t first = 10) {
  std::string s;
  for (std::size_t k = 0; k < ids.size() && k < first; ++k) s += (k ? ", " : "") + std::to_string(ids[k]);
  if (ids.size() > first) s += ", ...";
  return s;
}

// A surface given by global ids, on its own: the points it uses (ascending
// global id) and its triangles renumbered into them.
struct CompactSurface {
  std::vector<Point3> points;
  std::vector<Triangle> triangles;
  std::vector<std::int32_t> global;  // local -> mesh vertex id
};

CompactSurface compact(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                       const std::string& what) {
  std::vector<std::int32_t> local(points.size(), -1);
  for (const Triangle& t : triangles)
    for (const std::int32_t v : t) {
      if (v < 0 || static_cast<std::size_t>(v) >= points.size())
        throw std::invalid_argument("certify_volume_map: " + what + " has vertex " + std::to_string(v) +
                                    ", out of range [0, " + std::to_string(points.size()) + ")");
      local[v] = 0;
    }
  CompactSurface c;
  for (std::size_t v = 0; v < points.size(); ++v)
    if (local[v] == 0) {
      local[v] = static_cast<std::int32_t>(c.points.size());
      c.points.push_back(points[v]);
      c.global.push_back(static_cast<std::int32_t>(v));
    }
  c.triangles.reserve(triangles.size());
  for (const Triangle& t : triangles) c.triangles.push_back({local[t[0]], local[t[1]], local[t[2]]});
  return c;
}

// certify_surface_map wants every point used: certify the compact copy and
// translate its vertex id back to the mesh's (face ids keep their order).
SurfaceCertificate certify_compact(const CompactSurface& s, const TargetSurface& target, double relative_tolerance) {
  // Both the boundary (topo.boundary_triangles) and label_set_surface are
  // oriented outwards, as certify_surface_map expects with triangles_inward
  // false.
  SurfaceCertificate c = certify_surface_map(s.points, s.triangles, target, false, relative_tolerance);
  if (c.farthest_vertex >= 0) c.farthest_vertex = s.global[c.farthest_vertex];
  return c;
}

// A triangle up to rotation (orientation kept): smallest id first.
Triangle canonical(const Triangle& t) {
  const int k = t[0] <= t[1] && t[0] <= t[2] ? 0 : t[1] <= t[2] ? 1 : 2;
  return {t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
}

bool same_surface(std::vector<Triangle> a, std::vector<Triangle> b) {
  if (a.size() != b.size()) return false;
  for (Triangle& t : a) t = canonical(t);
  for (Triangle& t : b) t = canonical(t);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

double level(const EllipsoidTarget& e, const Point3& p) {
  const Point3 y = e.to_local(p);
  const auto& a = e.axes();
  return std::sqrt((y[0] / a[0]) * (y[0] / a[0]) + (y[1] / a[1]) * (y[1] / a[1]) + (y[2] / a[2]) * (y[2] / a[2]));
}

// Gilbert's algorithm for the point of the convex hull of w nearest the
// origin: x moves towards the support point s = argmin w.x along the
// segment [x, s]. Returns the direction x / |x| for which min over w of
// w.x / |x| was largest (the widest slab found), or zero when the hull
// seems to hold the origin.
Point3 widest_slab_direction(const std::vector<Point3>& w) {
  std::size_t first = 0;
  for (std::size_t k = 1; k < w.size(); ++k)
    if (dot(w[k], w[k]) < dot(w[first], w[first])) first = k;
  Point3 x = w[first], best{0.0, 0.0, 0.0};
  double best_value = -HUGE_VAL;
  for (int step = 0; step < 64; ++step) {
    const double xx = dot(x, x);
    if (!(xx > 0.0)) break;
    std::size_t s = 0;
    for (std::size_t k = 1; k < w.size(); ++k)
      if (dot(w[k], x) < dot(w[s], x)) s = k;
    const double xs = dot(x, w[s]);
    const double value = xs / std::sqrt(xx);
    if (value > best_value) {
      best_value = value;
      best = x;
    }
    if (xx - xs <= 1e-12 * xx) break;  // duality gap closed: x is the nearest point
    const Point3 d{w[s][0] - x[0], w[s][1] - x[1], w[s][2] - x[2]};
    const double lambda = std::clamp(-dot(x, d) / dot(d, d), 0.0, 1.0);
    for (int i = 0; i < 3; ++i) x[i] += lambda * d[i];
  }
  return best;
}

std::string structure_name(std::size_t i, const InnerCheck& c) {
  std::string s = "IMS " + std::to_string(i) + " (labels ";
  for (std::size_t k = 0; k < c.labels.size(); ++k) s += (k ? ", " : "") + std::to_string(c.labels[k]);
  return s + ")";
}

// The failure lines of a surface certificate: `what` names the surface
// ("OMS", "IMS 1 (labels 51)"), `where` its target ("the OTS", "inner
// target 1").
void surface_lines(const SurfaceCertificate& c, const std::string& what, const std::string& where,
                   std::vector<std::string>& out) {
  if (!c.genus0) {
    out.push_back(what + " is not certifiable as a surface: " + c.topology_problem);
    return;
  }
  if (!c.on_target)
    out.push_back(what + " vertex " + std::to_string(c.farthest_vertex) + " is " + short_number(c.max_distance) +
                  " from " + where + " (tolerance " + short_number(c.tolerance) + ")");
  if (!c.exact) {
    out.push_back(where + " has no star centre: no exact bijectivity test applies to " + what +
                  " (approximate foldover test: " + std::to_string(c.approximate_folds.folded()) + " folded faces)");
    return;
  }
  const std::string about = " about the centre " + point_text(c.centre) + " of " + where;
  switch (c.star.verdict) {
    case StarVerdict::Bijective: break;
    case StarVerdict::FoldedFaces: {
      std::vector<std::int32_t> ids = c.star.faces.negative_ids;
      ids.insert(ids.end(), c.star.faces.zero_ids.begin(), c.star.faces.zero_ids.end());
      std::sort(ids.begin(), ids.end());
      out.push_back(what + ": " + std::to_string(c.star.faces.negative) + " folded and " +
                    std::to_string(c.star.faces.zero) + " edge-on faces" + about + " (exact; first face ids: " +
                    id_list(ids) + ")");
      break;
    }
    case StarVerdict::WrongDegree:
      out.push_back(what + ": every face is positive" + about + " but a generic ray crosses it " +
                    std::to_string(c.star.crossings) + " times (it covers " + where + " that many times)");
      break;
    case StarVerdict::NoGenericRay:
      out.push_back(what + ": no generic ray found among " + std::to_string(c.star.rays_tried) + " tried" + about);
      break;
    case StarVerdict::Empty: out.push_back(what + " is empty"); break;
  }
}

}  // namespace

SeparatingPlane separate_from_ellipsoid(const std::vector<Point3>& points, const EllipsoidTarget& e) {
  SeparatingPlane plane;
  if (points.empty()) return plane;
  // A non-finite point separates from nothing (std::min and std::max below
  // would skip a NaN, and the answer would depend on the order).
  for (const Point3& p : points)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) return plane;
  const Point3& c = e.centre();
  const auto& a = e.axes();
  const Matrix3& r = e.rotation();
  const double a_max = std::max({a[0], a[1], a[2]});

  // The margin. Rounding of n.x, n.c and |diag(a) R^T n| for a unit n is a
  // few tens of ulps of |x| + |c| + a_max; 1e-12 of that is far above it.
  // The ellipsoid is the set to_local describes, whose support function
  // has R^{-1} where this uses R^T: with R^T R = I + E, the difference is
  // at most about a_max ||E|| <= 3 a_max max|E_ij|; 4 x covers it.
  double departure = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double g = r[0][i] * r[0][j] + r[1][i] * r[1][j] + r[2][i] * r[2][j];
      departure = std::max(departure, std::abs(g - (i == j ? 1.0 : 0.0)));
    }
  departure += 4.0 * std::numeric_limits<double>::epsilon();
  double x_max = 0.0;
  Point3 centroid{0.0, 0.0, 0.0};
  for (const Point3& p : points) {
    x_max = std::max(x_max, norm(p));
    for (int i = 0; i < 3; ++i) centroid[i] += p[i] / static_cast<double>(points.size());
  }
  plane.margin = 1e-12 * (x_max + norm(c) + a_max) + 4.0 * departure * a_max;

  // Candidate normals (world frame), all pointing from the ellipsoid to the points.
  std::vector<Point3> candidates;
  const Point3 offset{centroid[0] - c[0], centroid[1] - c[1], centroid[2] - c[2]};
  candidates.push_back(offset);
  {
    // The gradient of the level function at the centroid: R diag(1/a^2) R^T (x - c).
    Point3 y = e.to_local(centroid), g{};
    for (int j = 0; j < 3; ++j) y[j] /= a[j] * a[j];
    for (int i = 0; i < 3; ++i) g[i] = r[i][0] * y[0] + r[i][1] * y[1] + r[i][2] * y[2];
    candidates.push_back(g);
  }
  {
    // In the frame w = diag(1/a) R^T (x - c) the ellipsoid is the unit ball,
    // and the best plane is normal to the hull's nearest point m; back in
    // the world, m.w = (R diag(1/a) m).(x - c).
    std::vector<Point3> w;
    w.reserve(points.size());
    for (const Point3& p : points) {
      Point3 y = e.to_local(p);
      for (int j = 0; j < 3; ++j) y[j] /= a[j];
      w.push_back(y);
    }
    const Point3 m = widest_slab_direction(w);
    Point3 n{};
    for (int i = 0; i < 3; ++i) n[i] = r[i][0] * m[0] / a[0] + r[i][1] * m[1] / a[1] + r[i][2] * m[2] / a[2];
    candidates.push_back(n);
  }

  for (Point3 n : candidates) {
    const double l = norm(n);
    if (!(l > 0.0) || !std::isfinite(l)) continue;
    for (double& v : n) v /= l;
    double lowest = HUGE_VAL;
    for (const Point3& p : points) lowest = std::min(lowest, dot(n, p));
    // Support function of {c + R diag(a) u : |u| <= 1}: n.c + |diag(a) R^T n|.
    Point3 s{};
    for (int j = 0; j < 3; ++j) s[j] = a[j] * (r[0][j] * n[0] + r[1][j] * n[1] + r[2][j] * n[2]);
    const double support = dot(n, c) + norm(s);
    const double gap = lowest - support;
    if (gap > plane.gap) {
      plane.gap = gap;
      plane.normal = n;
      plane.offset = support;
    }
  }
  plane.found = plane.gap > plane.margin;
  return plane;
}

bool VolumeMapCertificate::certified() const {
  if (non_finite_vertex >= 0 || !census.all_positive() || !boundary.certified()) return false;
  for (const InnerCheck& c : inner)
    if (!c.certified()) return false;
  return true;
}

std::vector<std::string> VolumeMapCertificate::verdict() const {
  std::vector<std::string> lines(1);
  if (non_finite_vertex >= 0) {
    lines.push_back("vertex " + std::to_string(non_finite_vertex) + " has a non-finite coordinate");
  } else {
    if (census.total() == 0) lines.push_back("the mesh has no tet");
    if (census.total() > 0 && !census.all_positive()) {
      std::vector<std::int32_t> ids = census.negative_ids;
      ids.insert(ids.end(), census.zero_ids.begin(), census.zero_ids.end());
      std::sort(ids.begin(), ids.end());
      const std::size_t bad = census.negative + census.zero;
      lines.push_back(std::to_string(bad) + " non-positive tet" + (bad == 1 ? "" : "s") + " (" +
                      std::to_string(census.negative) + " inverted, " + std::to_string(census.zero) +
                      " flat; first ids: " + id_list(ids) + ")");
    }
    surface_lines(boundary, "OMS", "the OTS", lines);
    for (std::size_t i = 0; i < inner.size(); ++i) {
      const InnerCheck& c = inner[i];
      const std::string name = structure_name(i, c), target = "inner target " + std::to_string(i);
      if (!c.matches_labels) lines.push_back(name + ": the triangles given are not the surface of its labels");
      surface_lines(c.surface, name, target, lines);
      if (!c.inside_own) {
        if (c.max_level_vertex < 0)
          lines.push_back(name + " has no vertex inside " + target);
        else
          lines.push_back(name + " leaves " + target + ": vertex " + std::to_string(c.max_level_vertex) +
                          " at level 1 + " + short_number(c.max_level - 1.0) + " (tolerance 1 + " +
                          short_number(c.level_tolerance) + ")");
      }
      for (std::size_t j = 0; j < c.outside_other.size(); ++j)
        if (c.outside_other[j] == 0) {
          const SeparatingPlane& p = c.separation[j];
          lines.push_back(name + " reaches inner target " + std::to_string(j) +
                          ": no separating plane found (best candidate's gap " + short_number(p.gap) +
                          ", margin " + short_number(p.margin) + ")");
        }
    }
  }
  const std::size_t failed = lines.size() - 1;
  if (failed == 0)
    lines[0] = "CERTIFIED: all " + std::to_string(census.total()) + " tets positive (exact census); the OMS (" +
               std::to_string(boundary.star.faces.total()) +
               " faces) maps bijectively onto the OTS (exact); " + std::to_string(inner.size()) +
               " IMS on their inner targets, inside their own and separated from the others";
  else
    lines[0] = "NOT CERTIFIED: " + std::to_string(failed) + " failed check" + (failed == 1 ? "" : "s");
  return lines;
}

VolumeMapCertificate certify_volume_map(const TetMesh& mapped, const MeshTopology& topo, const TargetSurface& outer,
                                        const std::vector<InnerStructure>& inner, double relative_tolerance) {
  if (topo.num_vertices() != mapped.points.size() || topo.num_tets() != mapped.tets.size())
    throw std::invalid_argument("certify_volume_map: the topology was not built on this mesh");
  for (std::size_t i = 0; i < inner.size(); ++i) {
    if (inner[i].target == nullptr)
      throw std::invalid_argument("certify_volume_map: inner structure " + std::to_string(i) + " has no target");
    // The ids first, whatever the coordinates (the header's contract).
    for (const Triangle& t : inner[i].triangles)
      for (const std::int32_t v : t)
        if (v < 0 || static_cast<std::size_t>(v) >= mapped.points.size())
          throw std::invalid_argument("certify_volume_map: inner structure " + std::to_string(i) + " has vertex " +
                                      std::to_string(v) + ", out of range [0, " +
                                      std::to_string(mapped.points.size()) + ")");
  }
  VolumeMapCertificate cert;
  for (std::size_t v = 0; v < mapped.points.size(); ++v)
    for (const double x : mapped.points[v])
      if (!std::isfinite(x) && cert.non_finite_vertex < 0) cert.non_finite_vertex = static_cast<std::int32_t>(v);
  if (cert.non_finite_vertex >= 0) return cert;

  cert.census = exact_census(mapped);  // 1.
  cert.boundary = certify_compact(compact(mapped.points, topo.boundary_triangles(), "the boundary"), outer,
                                  relative_tolerance);  // 2. and 3., OMS

  std::vector<CompactSurface> surfaces;
  for (std::size_t i = 0; i < inner.size(); ++i)
    surfaces.push_back(compact(mapped.points, inner[i].triangles, "inner structure " + std::to_string(i)));
  for (std::size_t i = 0; i < inner.size(); ++i) {
    const InnerStructure& s = inner[i];
    const EllipsoidTarget& own = *s.target;
    InnerCheck c;
    c.labels = s.labels;
    c.matches_labels = same_surface(label_set_surface(mapped, topo, s.labels), s.triangles);
    c.surface = certify_compact(surfaces[i], own, relative_tolerance);  // 2. and 3., IMS i

    // 4., inside: a vertex within tolerance t of the ellipsoid lies in the
    // ellipsoid scaled by 1 + t / (smallest semi-axis) about its centre.
    c.level_tolerance = relative_tolerance * own.size() / own.thickness();
    for (std::size_t k = 0; k < surfaces[i].points.size(); ++k) {
      const double l = level(own, surfaces[i].points[k]);
      if (c.max_level_vertex < 0 || l > c.max_level) {
        c.max_level = l;
        c.max_level_vertex = surfaces[i].global[k];
      }
    }
    c.inside_own = c.max_level_vertex >= 0 && c.max_level <= 1.0 + c.level_tolerance;

    // 4., outside the other inner targets.
    c.outside_others = true;
    c.outside_other.assign(inner.size(), -1);
    c.separation.assign(inner.size(), SeparatingPlane{});
    for (std::size_t j = 0; j < inner.size(); ++j) {
      if (j == i) continue;
      c.separation[j] = separate_from_ellipsoid(surfaces[i].points, *inner[j].target);
      c.outside_other[j] = c.separation[j].found ? 1 : 0;
      c.outside_others = c.outside_others && c.separation[j].found;
    }
    cert.inner.push_back(std::move(c));
  }
  return cert;
}

}  // namespace vsdm
