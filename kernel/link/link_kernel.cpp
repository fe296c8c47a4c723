#include "kernel/link/link_kernel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kernel/link/exact_lp.h"
#include "kernel/link/kernel_polytope.h"
#include "kernel/exact/orientation.h"

namespace vsdm {
namespace {

bool finite(const Point3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

Point3 lerp(const Point3& a, const Point3& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

}  // namespace

const char* to_string(KernelKind k) {
  switch (k) {
    case KernelKind::Interior: return "interior";
    case KernelKind::Thin: return "thin";
    case KernelKind::Flat: return "flat";
    case KernelKind::Empty: return "empty";
  }
  return "?";
}

Sign min_side(const std::vector<HalfSpace3>& hs, const Point3& p) {
  Sign worst = Sign::Positive;
  for (const HalfSpace3& h : hs) {
    const Sign s = orientation(h.a, h.b, h.c, p);
    if (s == Sign::Negative) return Sign::Negative;
    if (s == Sign::Zero) worst = Sign::Zero;
  }
  return worst;
}

std::vector<HalfSpace3> link_halfspaces(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v) {
  std::vector<HalfSpace3> hs;
  for (const Triangle& f : topo.link_faces(mesh, v)) hs.push_back({mesh.points[f[0]], mesh.points[f[1]], mesh.points[f[2]]});
  return hs;
}

Box3 link_box(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v, double margin) {
  Box3 b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
  for (std::int32_t t : topo.one_ball(v))
    for (std::int32_t w : mesh.tets[t]) {
      if (w == v) continue;
      for (int k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], mesh.points[w][k]);
        b.hi[k] = std::max(b.hi[k], mesh.points[w][k]);
      }
    }
  if (!(b.lo[0] <= b.hi[0])) return {mesh.points[v], mesh.points[v]};  // no tet: a point box
  double size = 0;
  for (int k = 0; k < 3; ++k) size = std::max(size, b.hi[k] - b.lo[k]);
  for (int k = 0; k < 3; ++k) {
    b.lo[k] -= margin * size;
    b.hi[k] += margin * size;
  }
  return b;
}

KernelResult analyze_kernel(const std::vector<HalfSpace3>& hs, const Box3& box, const KernelOptions& opt,
                            KernelStats* stats) {
  if (!finite(box.lo) || !finite(box.hi)) throw std::invalid_argument("analyze_kernel: non-finite box");
  for (int k = 0; k < 3; ++k)
    if (box.lo[k] > box.hi[k]) throw std::invalid_argument("analyze_kernel: inverted box");
  for (const HalfSpace3& h : hs)
    if (!finite(h.a) || !finite(h.b) || !finite(h.c)) throw std::invalid_argument("analyze_kernel: non-finite point");
  KernelStats local;
  KernelStats& st = stats ? *stats : local;
  ++st.calls;
  KernelResult r;
  const auto finish = [&](KernelKind k) {
    r.kind = k;
    switch (k) {
      case KernelKind::Interior: ++st.interior; break;
      case KernelKind::Thin: ++st.thin; break;
      case KernelKind::Flat: ++st.flat; break;
      case KernelKind::Empty: ++st.empty; break;
    }
    return r;
  };
  // Only points inside the box count: the box is part of the question.
  const auto in_box = [&](const Point3& p) {
    for (int k = 0; k < 3; ++k)
      if (!(p[k] >= box.lo[k] && p[k] <= box.hi[k])) return false;
    return true;
  };
  const auto certified = [&](const Point3& p) { return finite(p) && in_box(p) && min_side(hs, p) == Sign::Positive; };

  // 1. The caller's hints.
  const Point3* hint_ok = nullptr;
  for (const Point3& h : opt.hints)
    if (certified(h)) {
      hint_ok = &h;
      break;
    }
  if (hint_ok && !opt.want_centroid) {
    ++st.hint_accepted;
    r.point = *hint_ok;
    return finish(KernelKind::Interior);
  }

  // 2. The fast path: the kernel polytope in binary64 and its centroid.
  const ApproxPolytope poly = approx_kernel_polytope(hs, box, &r.touches_box);
  r.volume_approx = approx_volume_centroid(poly, r.centroid_approx);
  if (r.volume_approx > 0 && certified(r.centroid_approx)) {
    ++st.fast_path;
    r.point = r.centroid_approx;
    r.point_is_centroid = true;
    return finish(KernelKind::Interior);
  }
  if (hint_ok) {
    // The centroid failed (rounding near a thin region): walk from the
    // certified hint towards it and keep the last certified point.
    ++st.hint_accepted;
    r.point = *hint_ok;
    if (r.volume_approx > 0)
      for (double t = 0.5; t > 1e-6; t *= 0.5) {
        const Point3 q = lerp(*hint_ok, r.centroid_approx, t);
        if (certified(q)) {
          r.point = q;
          break;
        }
      }
    return finish(KernelKind::Interior);
  }
  // Other proposals of the polytope: its vertex average and the face centres
  // pulled inwards.
  if (!poly.empty()) {
    Point3 avg{0, 0, 0};
    for (const Point3& q : poly.pts)
      for (int k = 0; k < 3; ++k) avg[k] += q[k] / static_cast<double>(poly.pts.size());
    if (certified(avg)) {
      ++st.fast_path;
      r.point = avg;
      return finish(KernelKind::Interior);
    }
  }

  // 3. The exact decision.
  ++st.exact_lp;
  r.used_exact_lp = true;
  const ExactLpResult lp = exact_kernel_lp(hs, box);
  r.lp_point = lp.point;
  if (lp.t_sign == Sign::Negative) return finish(KernelKind::Empty);
  if (lp.t_sign == Sign::Zero) return finish(KernelKind::Flat);
  // Interior exists in exact arithmetic: look for a binary64 point in it,
  // from the LP's optimum (rounded) towards the approximate centroid, and the
  // doubles next to the optimum.
  std::vector<Point3> tries{lp.point};
  if (r.volume_approx > 0)
    for (double t : {0.5, 0.25, 0.125, 0.0625}) tries.push_back(lerp(lp.point, r.centroid_approx, t));
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        Point3 q = lp.point;
        const int d[3] = {dx, dy, dz};
        for (int k = 0; k < 3; ++k)
          if (d[k]) q[k] = std::nextafter(q[k], d[k] > 0 ? INFINITY : -INFINITY);
        tries.push_back(q);
      }
  for (const Point3& q : tries)
    if (certified(q)) {
      r.point = q;
      return finish(KernelKind::Interior);
    }
  return finish(KernelKind::Thin);
}

}  // namespace vsdm
