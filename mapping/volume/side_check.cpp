#include "mapping/volume/side_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vsdm {

namespace {

using Vec = std::array<double, 3>;

Vec sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec& a) { return std::sqrt(dot(a, a)); }

// The cube map of directions: face 0-5 (axis, sign) and a cell of a g x g
// grid on it (gnomonic coordinates). False for the zero direction.
struct CubeCell {
  int face = 0;
  double u = 0, v = 0;  // in [-1, 1]
};
bool cube_coords(const Vec& d, CubeCell& c) {
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(d[i]) > std::abs(d[axis])) axis = i;
  const double m = std::abs(d[axis]);
  if (!(m > 0) || !std::isfinite(m)) return false;
  c.face = 2 * axis + (d[axis] < 0 ? 1 : 0);
  c.u = d[(axis + 1) % 3] / m;
  c.v = d[(axis + 2) % 3] / m;
  return true;
}

class RayIndex {
 public:
  RayIndex(const std::vector<Point3>& x, const SideSurface& s) : x_(x), s_(s) {
    const std::size_t n = s.triangles.size();
    g_ = static_cast<int>(std::clamp(std::sqrt(static_cast<double>(n) / 6.0), 1.0, 256.0));
    const std::size_t cells = 6 * static_cast<std::size_t>(g_) * static_cast<std::size_t>(g_);
    // Each triangle goes into the cells of every cube face whose cone its
    // own cone meets: the triangle (about the centre) clipped by the face's
    // four planes q_a >= +-q_b, q_a >= +-q_c, its clipped corners projected
    // (u, v) = (q_b, q_c) / q_a, their box widened by a cell. A triangle
    // whose clipped corners reach the centre (degenerate) is tested by every
    // ray.
    struct Box { std::int32_t t; int face, u0, u1, v0, v1; };
    std::vector<Box> boxes;
    std::vector<std::size_t> count(cells + 1, 0);
    crossable_.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
      crossable_[t] = crossable(s.triangles[t]);
      const Triangle& tri = s.triangles[t];
      std::vector<Vec> poly;
      for (int i = 0; i < 3; ++i) {
        poly.push_back(sub(x[tri[i]], s.centre));
        r_max_ = std::max(r_max_, norm(poly.back()));
      }
      const Vec nrm = cross(sub(x[tri[1]], x[tri[0]]), sub(x[tri[2]], x[tri[0]]));
      const double len = norm(nrm);
      r_min_ = std::min(r_min_, len > 0 ? std::abs(dot(nrm, sub(s.centre, x[tri[0]]))) / len : 0.0);
      bool degenerate = false;
      for (int face = 0; face < 6 && !degenerate; ++face) {
        const int a = face / 2, b = (a + 1) % 3, c = (a + 2) % 3;
        const double sign = face % 2 ? -1.0 : 1.0;
        std::vector<Vec> q = poly;
        for (int k = 0; k < 4 && !q.empty(); ++k) {
          Vec h{0, 0, 0};  // the half-space h . q >= 0
          h[a] = sign;
          h[k < 2 ? b : c] = k % 2 ? -1.0 : 1.0;
          q = clip(q, h);
        }
        if (q.empty()) continue;
        int u0 = g_, u1 = -1, v0 = g_, v1 = -1;
        for (const Vec& corner : q) {
          const double m = sign * corner[a];
          if (!(m > 0)) { degenerate = true; break; }
          const int cu = cell(corner[b] / m), cv = cell(corner[c] / m);
          u0 = std::min(u0, cu - 1); u1 = std::max(u1, cu + 1);
          v0 = std::min(v0, cv - 1); v1 = std::max(v1, cv + 1);
        }
        if (degenerate) break;
        Box box{static_cast<std::int32_t>(t), face, std::max(u0, 0), std::min(u1, g_ - 1), std::max(v0, 0), std::min(v1, g_ - 1)};
        for (int i = box.u0; i <= box.u1; ++i)
          for (int j = box.v0; j <= box.v1; ++j) ++count[index(face, i, j) + 1];
        boxes.push_back(box);
      }
      if (degenerate) degenerate_.push_back(static_cast<std::int32_t>(t));
    }
    for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
    start_ = count;
    items_.resize(count[cells]);
    for (const Box& box : boxes)
      for (int i = box.u0; i <= box.u1; ++i)
        for (int j = box.v0; j <= box.v1; ++j) items_[count[index(box.face, i, j)]++] = box.t;
    if (s.triangles.empty()) r_min_ = 0;
  }

  double r_min() const { return r_min_; }
  double r_max() const { return r_max_; }

  // The crossing of the ray centre + s (p - centre), s > 0: s and the
  // crossed triangle's mean edge. False when no triangle is crossed, or
  // when the crossings are at different distances.
  bool cross_ray(const Point3& p, double& s_hit, double& edge) const {
    const Vec d = sub(p, s_.centre);
    CubeCell c;
    if (!cube_coords(d, c)) return false;
    bool any = false;
    double s_lo = 0, s_hi = 0;
    std::int32_t first = -1;  // the crossed triangle of smallest index gives the edge: the same in any order
    auto test = [&](std::int32_t t) {
      double s;
      if (!crossable_[static_cast<std::size_t>(t)] || !hit(s_.triangles[t], d, s)) return;
      if (!any || t < first) first = t;
      if (!any) { s_lo = s_hi = s; any = true; return; }
      s_lo = std::min(s_lo, s);
      s_hi = std::max(s_hi, s);
    };
    const std::size_t k = index(c.face, cell(c.u), cell(c.v));
    for (std::size_t i = start_[k]; i < start_[k + 1]; ++i) test(items_[i]);
    for (const std::int32_t t : degenerate_) test(t);
    if (!any || s_hi - s_lo > 1e-9 * s_hi) return false;
    s_hit = s_lo;
    edge = mean_edge(s_.triangles[first]);
    return true;
  }

 private:
  // The grid column of u in [-1, 1]; clamped before the cast (a NaN or an
  // infinity from overflowing input gives an end cell, not undefined
  // behaviour).
  int cell(double u) const {
    const double f = std::floor((u + 1.0) * 0.5 * g_);
    if (!(f > 0)) return 0;
    return f >= g_ - 1 ? g_ - 1 : static_cast<int>(f);
  }
  std::size_t index(int face, int a, int b) const {
    return (static_cast<std::size_t>(face) * g_ + static_cast<std::size_t>(a)) * g_ + static_cast<std::size_t>(b);
  }
  double mean_edge(const Triangle& t) const {
    return (norm(sub(x_[t[0]], x_[t[1]])) + norm(sub(x_[t[1]], x_[t[2]])) + norm(sub(x_[t[2]], x_[t[0]]))) / 3.0;
  }
  // Sutherland-Hodgman: the convex polygon cut to h . q >= 0.
  static std::vector<Vec> clip(const std::vector<Vec>& poly, const Vec& h) {
    std::vector<Vec> out;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec& p = poly[i];
      const Vec& q = poly[(i + 1) % n];
      const double dp = dot(h, p), dq = dot(h, q);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) {
        const double t = dp / (dp - dq);
        out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])});
      }
    }
    return out;
  }
  // A triangle whose plane passes within 1e-12 of its reach from the
  // centre is crossed by no ray: it is no face of a star about the centre,
  // and a crossing at the centre would send a vertex there. Per triangle,
  // once (the surface's vertices are fixed: the check moves free ones).
  bool crossable(const Triangle& t) const {
    const Point3& a = x_[t[0]];
    const Vec n = cross(sub(x_[t[1]], a), sub(x_[t[2]], a));
    const double reach = std::max({norm(sub(a, s_.centre)), norm(sub(x_[t[1]], s_.centre)), norm(sub(x_[t[2]], s_.centre))});
    return std::abs(dot(n, sub(a, s_.centre))) > 1e-12 * norm(n) * reach;
  }
  // Moller-Trumbore with the edges of the triangle included (a ray through
  // an edge crosses both triangles at the same s).
  bool hit(const Triangle& t, const Vec& d, double& s) const {
    const Point3& a = x_[t[0]];
    const Vec e1 = sub(x_[t[1]], a), e2 = sub(x_[t[2]], a);
    const Vec h = cross(d, e2);
    const double det = dot(e1, h);
    if (!(std::abs(det) > 0)) return false;
    const double inv = 1.0 / det;
    const Vec o = sub(s_.centre, a);
    const double u = inv * dot(o, h);
    constexpr double tol = 1e-12;
    if (u < -tol || u > 1 + tol) return false;
    const Vec q = cross(o, e1);
    const double w = inv * dot(d, q);
    if (w < -tol || u + w > 1 + tol) return false;
    s = inv * dot(e2, q);
    return s > 0 && std::isfinite(s);
  }

  const std::vector<Point3>& x_;
  const SideSurface& s_;
  int g_ = 1;
  std::vector<std::size_t> start_;
  std::vector<std::int32_t> items_, degenerate_;
  std::vector<std::uint8_t> crossable_;  // per triangle (crossable())
  double r_min_ = INFINITY, r_max_ = 0;
};

}  // namespace

std::size_t SideCheckReport::moved() const {
  std::size_t n = 0;
  for (const SideCheckSurfaceReport& s : surfaces) n += s.moved_out + s.moved_in;
  return n;
}

SideCheckReport put_on_their_side(TetMesh& mesh, const MeshTopology& topo, const std::vector<std::uint8_t>& fixed,
                                  const std::vector<SideSurface>& surfaces, const SideCheckOptions& options) {
  const std::size_t nv = mesh.points.size();
  if (fixed.size() != nv || topo.num_vertices() != nv || topo.num_tets() != mesh.tets.size() ||
      mesh.labels.size() != mesh.tets.size())
    throw std::invalid_argument("put_on_their_side: fixed, topology, tets and labels sizes differ");
  if (!(options.offset > 0) || !std::isfinite(options.offset))
    throw std::invalid_argument("put_on_their_side: the offset must be positive and finite");
  for (const SideSurface& s : surfaces) {
    for (const Triangle& t : s.triangles)
      for (const std::int32_t v : t)
        if (v < 0 || static_cast<std::size_t>(v) >= nv)
          throw std::invalid_argument("put_on_their_side: surface " + s.name + ": triangle vertex " + std::to_string(v) +
                                      " out of range");
  }
  SideCheckReport r;
  for (const SideSurface& s : surfaces) {
    SideCheckSurfaceReport sr;
    sr.name = s.name;
    if (!s.triangles.empty()) {
      const RayIndex index(mesh.points, s);
      for (std::size_t v = 0; v < nv; ++v) {
        if (fixed[v]) continue;
        const IdRange ball = topo.one_ball(static_cast<std::int32_t>(v));
        if (ball.empty()) continue;
        const std::int32_t label = mesh.labels[static_cast<std::size_t>(*ball.begin())];
        const bool inner = s.labels.empty() || std::find(s.labels.begin(), s.labels.end(), label) != s.labels.end();
        Point3& p = mesh.points[v];
        const double dist = norm(sub(p, s.centre));
        if (inner ? dist < index.r_min() : dist > index.r_max()) continue;
        ++sr.tested;
        double s_hit = 0, edge = 0;
        if (!index.cross_ray(p, s_hit, edge)) { ++sr.undecided; continue; }
        const bool inside = s_hit > 1.0;  // the surface is beyond p on its ray
        if (inner == inside) continue;
        const double off = options.offset * edge / dist;
        const double to = inner ? std::max(0.5 * s_hit, s_hit - off) : s_hit + off;
        for (int i = 0; i < 3; ++i) p[i] = s.centre[i] + to * (p[i] - s.centre[i]);
        ++(inner ? sr.moved_in : sr.moved_out);
      }
    }
    r.surfaces.push_back(sr);
  }
  return r;
}

std::string side_check_note(const SideCheckReport& r) {
  std::ostringstream o;
  o << "side check (free vertices on the wrong side of a constrained surface, moved along the ray from its centre "
       "to just across it): ";
  bool first = true;
  for (const SideCheckSurfaceReport& s : r.surfaces) {
    o << (first ? "" : "; ") << s.name << ": " << s.moved_out << " moved out, " << s.moved_in << " moved in (" << s.tested
      << " rays";
    if (s.undecided) o << ", " << s.undecided << " undecided";
    o << ")";
    first = false;
  }
  return o.str();
}

}  // namespace vsdm
