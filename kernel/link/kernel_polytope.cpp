#include "kernel/link/kernel_polytope.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace vsdm {
namespace {

struct Plane {  // n . p >= d, |n| = 1
  double n[3];
  double d;
};

double dot(const double* n, const Point3& p) { return n[0] * p[0] + n[1] * p[1] + n[2] * p[2]; }

bool near(const Point3& p, const Point3& q, double tol) {
  return std::fabs(p[0] - q[0]) <= tol && std::fabs(p[1] - q[1]) <= tol && std::fabs(p[2] - q[2]) <= tol;
}

// A convex polytope as face loops in flat storage: face f is
// pts[start[f] .. start[f+1]), with the index of the plane it came from
// (negative: a side of the box).
struct FlatPolytope {
  std::vector<Point3> pts;
  std::vector<std::size_t> start{0};
  std::vector<int> source;
  std::size_t faces() const { return source.size(); }
  void clear() {
    pts.clear();
    start.assign(1, 0);
    source.clear();
  }
  void close_face(int src) {
    start.push_back(pts.size());
    source.push_back(src);
  }
};

// One clip by the closed half-space n . p >= d. Returns false when the
// plane cuts nothing (every point inside): then `out` is not written.
bool clip(const FlatPolytope& in, const Plane& pl, int id, double tol, FlatPolytope& out, std::vector<Point3>& cap,
          std::vector<double>& side) {
  // The signed distance of every point, once.
  side.resize(in.pts.size());
  double lo = INFINITY;
  for (std::size_t i = 0; i < in.pts.size(); ++i) {
    side[i] = dot(pl.n, in.pts[i]) - pl.d;
    lo = std::min(lo, side[i]);
  }
  if (lo >= -tol) return false;  // redundant plane: nothing to cut
  out.clear();
  cap.clear();
  for (std::size_t f = 0; f < in.faces(); ++f) {
    const std::size_t b = in.start[f], e = in.start[f + 1], n = e - b;
    const std::size_t first = out.pts.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = b + (i + 1) % n;
      const Point3& p = in.pts[b + i];
      const Point3& q = in.pts[j];
      const double sp = side[b + i], sq = side[j];
      const bool pin = sp >= -tol, qin = sq >= -tol;
      if (pin) {
        if (out.pts.size() == first || !near(out.pts.back(), p, tol)) out.pts.push_back(p);
        if (std::fabs(sp) <= tol) cap.push_back(p);
      }
      if (pin != qin && std::fabs(sp - sq) > 0) {
        const double t = sp / (sp - sq);
        const Point3 x{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])};
        if (out.pts.size() == first || !near(out.pts.back(), x, tol)) out.pts.push_back(x);
        cap.push_back(x);
      }
    }
    // Drop repeated points (a vertex on the plane is also an intersection
    // point): a face reduced to an edge or a point is gone.
    while (out.pts.size() > first + 1 && near(out.pts[first], out.pts.back(), tol)) out.pts.pop_back();
    if (out.pts.size() >= first + 3) out.close_face(in.source[f]);
    else out.pts.resize(first);
  }
  if (out.faces() == 0) return true;
  // The cap: the points on the plane, deduplicated, ordered counter-clockwise
  // seen from outside (from the -n side).
  std::size_t k = 0;
  for (std::size_t i = 0; i < cap.size(); ++i) {
    bool dup = false;
    for (std::size_t j = 0; j < k && !dup; ++j) dup = near(cap[i], cap[j], tol);
    if (!dup) cap[k++] = cap[i];
  }
  cap.resize(k);
  if (cap.size() < 3) return true;
  Point3 m{0, 0, 0};
  for (const Point3& p : cap)
    for (int c = 0; c < 3; ++c) m[c] += p[c] / static_cast<double>(cap.size());
  // Basis (u, w) of the plane with u x w = -n.
  const double* n = pl.n;
  double a[3] = {1, 0, 0};
  if (std::fabs(n[0]) > 0.6) a[0] = 0, a[1] = 1;
  double u[3] = {a[1] * n[2] - a[2] * n[1], a[2] * n[0] - a[0] * n[2], a[0] * n[1] - a[1] * n[0]};
  const double ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (double& x : u) x /= ul;
  // w = (-n) x u, so that u x w = -n.
  const double w[3] = {-(n[1] * u[2] - n[2] * u[1]), -(n[2] * u[0] - n[0] * u[2]), -(n[0] * u[1] - n[1] * u[0])};
  std::pair<double, std::size_t> ang[64];
  std::vector<std::pair<double, std::size_t>> big;
  std::pair<double, std::size_t>* order = ang;
  if (cap.size() > 64) {
    big.resize(cap.size());
    order = big.data();
  }
  for (std::size_t i = 0; i < cap.size(); ++i) {
    const double d[3] = {cap[i][0] - m[0], cap[i][1] - m[1], cap[i][2] - m[2]};
    order[i] = {std::atan2(d[0] * w[0] + d[1] * w[1] + d[2] * w[2], d[0] * u[0] + d[1] * u[1] + d[2] * u[2]), i};
  }
  std::sort(order, order + cap.size());
  for (std::size_t i = 0; i < cap.size(); ++i) out.pts.push_back(cap[order[i].second]);
  out.close_face(id);
  return true;
}

// The plane n . p >= d (|n| = 1) of a half-space; false when its face is
// degenerate (its open half-space is empty).
bool unit_plane(const HalfSpace3& h, Plane& pl) {
  const double u[3] = {h.b[0] - h.a[0], h.b[1] - h.a[1], h.b[2] - h.a[2]};
  const double v[3] = {h.c[0] - h.a[0], h.c[1] - h.a[1], h.c[2] - h.a[2]};
  pl = Plane{{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]}, 0.0};
  const double len = std::sqrt(pl.n[0] * pl.n[0] + pl.n[1] * pl.n[1] + pl.n[2] * pl.n[2]);
  if (!(len > 0) || !std::isfinite(len)) return false;
  for (double& x : pl.n) x /= len;
  pl.d = dot(pl.n, h.a);
  return true;
}

// The planes of all half-spaces; false when a face is degenerate (then the
// open kernel is empty).
bool unit_planes(const std::vector<HalfSpace3>& hs, std::vector<Plane>& planes) {
  planes.clear();
  Plane pl;
  for (const HalfSpace3& h : hs) {
    if (!unit_plane(h, pl)) return false;
    planes.push_back(pl);
  }
  return true;
}

// The box clipped by every plane, into `cur`.
void clip_box(const std::vector<Plane>& planes, const Box3& box, FlatPolytope& cur, FlatPolytope& next,
              std::vector<Point3>& cap, std::vector<double>& side) {
  const Point3& lo = box.lo;
  const Point3& hi = box.hi;
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double tol = 1e-12 * (diag > 0 ? diag : 1.0);
  // The box: corners by bits (x, y, z), faces counter-clockwise from outside.
  Point3 c[8];
  for (int i = 0; i < 8; ++i) c[i] = {(i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2]};
  const Point3 sides[6][4] = {
      {c[0], c[4], c[6], c[2]}, {c[1], c[3], c[7], c[5]},  // x = lo, x = hi
      {c[0], c[1], c[5], c[4]}, {c[2], c[6], c[7], c[3]},  // y = lo, y = hi
      {c[0], c[2], c[3], c[1]}, {c[4], c[5], c[7], c[6]},  // z = lo, z = hi
  };
  cur.clear();
  for (int f = 0; f < 6; ++f) {
    for (const Point3& p : sides[f]) cur.pts.push_back(p);
    cur.close_face(-1 - f);
  }
  for (std::size_t i = 0; i < planes.size() && cur.faces() > 0; ++i)
    if (clip(cur, planes[i], static_cast<int>(i), tol, next, cap, side)) std::swap(cur, next);
}

}  // namespace

ApproxPolytope approx_kernel_polytope(const std::vector<HalfSpace3>& hs, const Box3& box, bool* touches_box) {
  // Scratch buffers reused across calls: this runs once per vertex.
  thread_local FlatPolytope cur, next;
  thread_local std::vector<Point3> cap;
  thread_local std::vector<double> side;
  thread_local std::vector<Plane> planes;
  cur.clear();
  // A degenerate face: its open half-space is empty (orientation is zero
  // everywhere), so the open kernel is empty. The closed one is all space;
  // the exact path decides. Here: nothing to propose.
  if (unit_planes(hs, planes)) clip_box(planes, box, cur, next, cap, side);
  ApproxPolytope out;
  out.pts = cur.pts;
  out.start = cur.start;
  if (touches_box)
    *touches_box = std::any_of(cur.source.begin(), cur.source.end(), [](int s) { return s < 0; }) && !out.empty();
  return out;
}

namespace {

// Solves the 4 x 4 system m x = r by Gaussian elimination with partial
// pivoting; false when m is (numerically) singular.
bool solve4(double m[4][4], double r[4], double x[4]) {
  for (int c = 0; c < 4; ++c) {
    int piv = c;
    for (int i = c + 1; i < 4; ++i)
      if (std::fabs(m[i][c]) > std::fabs(m[piv][c])) piv = i;
    if (!(std::fabs(m[piv][c]) > 1e-300)) return false;
    if (piv != c) {
      for (int k = 0; k < 4; ++k) std::swap(m[c][k], m[piv][k]);
      std::swap(r[c], r[piv]);
    }
    for (int i = c + 1; i < 4; ++i) {
      const double f = m[i][c] / m[c][c];
      for (int k = c; k < 4; ++k) m[i][k] -= f * m[c][k];
      r[i] -= f * r[c];
    }
  }
  for (int c = 3; c >= 0; --c) {
    double v = r[c];
    for (int k = c + 1; k < 4; ++k) v -= m[c][k] * x[k];
    x[c] = v / m[c][c];
  }
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]) && std::isfinite(x[3]);
}

}  // namespace

ApproxMaximin approx_maximin_point(const std::vector<HalfSpace3>& hs, const Box3& box,
                                   const std::vector<double>& weight) {
  // The LP of exact_lp.h in binary64, over x = (p, t): maximise t subject to
  // rows a_j . x >= b_j: n_i . p - t / w_i >= d_i (unit n_i; w_i the weights
  // scaled so the smallest is 1, all 1 without weights), the box, and
  // t <= span times the largest weight.
  // Active-set primal simplex: a vertex is 4 tight rows; leave the first
  // row whose multiplier says t grows off it, enter the first row the
  // step reaches (Bland's rule: no cycling on the many planes through one
  // point that every link has). Bounded by the box and t <= span.
  thread_local std::vector<Plane> planes;
  thread_local std::vector<double> ws;                   // per plane: its weight
  thread_local std::vector<std::array<double, 5>> rows;  // a (4), b
  ApproxMaximin r;
  planes.clear();
  ws.clear();
  const bool weighted = !weight.empty();
  if (weighted && weight.size() != hs.size())
    throw std::invalid_argument("approx_maximin_point: one weight per half-space expected");
  Plane pl;
  double wmin = INFINITY, wmax = 1;
  for (std::size_t i = 0; i < hs.size(); ++i) {
    const double w = weighted ? weight[i] : 1.0;
    if (!(w > 0) || !std::isfinite(w))
      throw std::invalid_argument("approx_maximin_point: weights must be positive and finite");
    if (unit_plane(hs[i], pl)) {
      planes.push_back(pl);
      ws.push_back(w);
      wmin = std::min(wmin, w);
    }
  }
  // Scaled so the smallest weight is 1: every row's t coefficient is then
  // in [-1, 0), as without weights (the simplex's tolerances assume it).
  for (double& w : ws) wmax = std::max(wmax, w /= wmin);
  double span = 0;
  for (int k = 0; k < 3; ++k) span = std::max(span, box.hi[k] - box.lo[k]);
  r.point = {0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1]), 0.5 * (box.lo[2] + box.hi[2])};
  const auto margin = [&](const Point3& p) {
    double m = INFINITY;
    for (std::size_t i = 0; i < planes.size(); ++i) m = std::min(m, (dot(planes[i].n, p) - planes[i].d) * ws[i]);
    return m * wmin;  // called only with planes: wmin is finite
  };
  if (planes.empty() || !(span > 0)) {
    r.margin = planes.empty() ? INFINITY : margin(r.point);
    return r;
  }
  rows.clear();
  for (int k = 0; k < 3; ++k) {
    std::array<double, 5> lo{0, 0, 0, 0, box.lo[k]}, hi{0, 0, 0, 0, -box.hi[k]};
    lo[k] = 1;
    hi[k] = -1;
    rows.push_back(lo);
    rows.push_back(hi);
  }
  const double tmax = span * wmax;
  rows.push_back({0, 0, 0, -1, -tmax});
  for (std::size_t i = 0; i < planes.size(); ++i)
    rows.push_back({planes[i].n[0], planes[i].n[1], planes[i].n[2], -1 / ws[i], planes[i].d});
  const std::size_t nrows = rows.size();
  const auto value = [&](std::size_t j, const double* x) {
    const auto& a = rows[j];
    return a[0] * x[0] + a[1] * x[1] + a[2] * x[2] + a[3] * x[3];
  };
  // Start: the corner box.lo, t as large as every row allows.
  double x[4] = {box.lo[0], box.lo[1], box.lo[2], tmax};
  std::size_t basis[4] = {0, 2, 4, 6};  // p_k >= lo_k, and t <= tmax
  for (std::size_t j = 7; j < nrows; ++j) {
    const double allowed = (value(j, x) - rows[j][3] * x[3] - rows[j][4]) * ws[j - 7];  // w (n . p - d)
    if (allowed < x[3]) {
      x[3] = allowed;
      basis[3] = j;
    }
  }
  const double tol = 1e-13 * span;
  for (int it = 0; it < 500; ++it) {
    r.work += nrows;
    // Multipliers y: A_B^T y = c (c = e_t); optimal when y <= 0.
    double m[4][4], rhs[4] = {0, 0, 0, 1}, y[4];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k) m[k][i] = rows[basis[i]][k];
    if (!solve4(m, rhs, y)) break;
    int leave = -1;
    for (int i = 0; i < 4; ++i)
      if (y[i] > 1e-12 && (leave < 0 || basis[i] < basis[leave])) leave = i;
    if (leave < 0) break;  // optimal
    // Direction d: A_B d = e_leave (the leaving row loosens, the others stay).
    double m2[4][4], e[4] = {0, 0, 0, 0}, d[4];
    e[leave] = 1;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k) m2[i][k] = rows[basis[i]][k];
    if (!solve4(m2, e, d)) break;
    double step = INFINITY;
    std::size_t enter = nrows;
    for (std::size_t j = 0; j < nrows; ++j) {
      if (j == basis[0] || j == basis[1] || j == basis[2] || j == basis[3]) continue;
      const double ad = value(j, d);
      if (!(ad < -1e-15)) continue;
      const double slack = std::max(0.0, value(j, x) - rows[j][4]);
      const double s = slack / -ad;
      if (s < step - tol || (s <= step + tol && j < enter)) {
        step = std::min(step, s);
        enter = j;
      }
    }
    if (enter == nrows) break;  // unbounded cannot happen (box, t <= span)
    for (int k = 0; k < 4; ++k) x[k] += step * d[k];
    basis[leave] = enter;
  }
  r.point = {std::min(box.hi[0], std::max(box.lo[0], x[0])), std::min(box.hi[1], std::max(box.lo[1], x[1])),
             std::min(box.hi[2], std::max(box.lo[2], x[2]))};
  r.margin = margin(r.point);
  return r;
}

double approx_volume_centroid(const ApproxPolytope& p, Point3& centroid) {
  centroid = {0, 0, 0};
  if (p.empty()) return 0.0;
  Point3 o{0, 0, 0};
  for (const Point3& q : p.pts)
    for (int k = 0; k < 3; ++k) o[k] += q[k];
  for (double& x : o) x /= static_cast<double>(p.pts.size());
  double vol = 0;
  Point3 acc{0, 0, 0};
  for (std::size_t f = 0; f < p.face_count(); ++f)
    for (std::size_t i = p.start[f] + 1; i + 1 < p.start[f + 1]; ++i) {
      const Point3& a = p.pts[p.start[f]];
      const Point3& b = p.pts[i];
      const Point3& c = p.pts[i + 1];
      // Face loops are counter-clockwise from outside and o is inside, so
      // d = det(b-a, c-a, o-a) is -6 times the volume of (a, b, c, o).
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double w[3] = {o[0] - a[0], o[1] - a[1], o[2] - a[2]};
      const double d = (u[1] * v[2] - u[2] * v[1]) * w[0] + (u[2] * v[0] - u[0] * v[2]) * w[1] +
                       (u[0] * v[1] - u[1] * v[0]) * w[2];
      const double tv = -d / 6.0;
      vol += tv;
      for (int k = 0; k < 3; ++k) acc[k] += tv * (a[k] + b[k] + c[k] + o[k]) / 4.0;
    }
  if (!(vol > 0) || !std::isfinite(vol)) return 0.0;
  for (int k = 0; k < 3; ++k) centroid[k] = acc[k] / vol;
  return vol;
}

}  // namespace vsdm
