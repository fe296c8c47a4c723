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

namespace {

void check_kernel_input(const char* who, const std::vector<HalfSpace3>& hs, const Box3& box) {
  if (!finite(box.lo) || !finite(box.hi)) throw std::invalid_argument(std::string(who) + ": non-finite box");
  for (int k = 0; k < 3; ++k)
    if (box.lo[k] > box.hi[k]) throw std::invalid_argument(std::string(who) + ": inverted box");
  for (const HalfSpace3& h : hs)
    if (!finite(h.a) || !finite(h.b) || !finite(h.c)) throw std::invalid_argument(std::string(who) + ": non-finite point");
}

// Steps 1 and 2 of both searches: the caller's hints, then the binary64
// polytope's centroid (and the walk from a certified hint towards it, and
// the polytope's vertex average). True when `point` is certified.
struct FastSearch {
  FastSearch(const std::vector<HalfSpace3>& h, const Box3& b) : hs(h), box(b) {}
  const std::vector<HalfSpace3>& hs;
  const Box3& box;
  ApproxPolytope poly;
  Point3 centroid{0, 0, 0};
  double volume = 0;
  bool touches_box = false;
  std::size_t tests = 0;  // half-spaces tested (work)

  bool in_box(const Point3& p) const {
    for (int k = 0; k < 3; ++k)
      if (!(p[k] >= box.lo[k] && p[k] <= box.hi[k])) return false;
    return true;
  }
  bool certified(const Point3& p) {
    tests += hs.size();
    return finite(p) && in_box(p) && min_side(hs, p) == Sign::Positive;
  }

  bool run(const KernelOptions& opt, KernelStats& st, Point3& point, bool& is_centroid) {
    const Point3* hint_ok = nullptr;
    for (const Point3& h : opt.hints)
      if (certified(h)) {
        hint_ok = &h;
        break;
      }
    if (hint_ok && !opt.want_centroid) {
      ++st.hint_accepted;
      point = *hint_ok;
      return true;
    }
    poly = approx_kernel_polytope(hs, box, &touches_box);
    tests += kClipWorkPerPlane * hs.size();
    volume = approx_volume_centroid(poly, centroid);
    if (volume > 0 && certified(centroid)) {
      ++st.fast_path;
      point = centroid;
      is_centroid = true;
      return true;
    }
    if (hint_ok) {
      // The centroid failed (rounding near a thin region): walk from the
      // certified hint towards it and keep the last certified point.
      ++st.hint_accepted;
      point = *hint_ok;
      if (volume > 0)
        for (double t = 0.5; t > 1e-6; t *= 0.5) {
          const Point3 q = lerp(*hint_ok, centroid, t);
          if (certified(q)) {
            point = q;
            break;
          }
        }
      return true;
    }
    // Another proposal of the polytope: its vertex average.
    if (!poly.empty()) {
      Point3 avg{0, 0, 0};
      for (const Point3& q : poly.pts)
        for (int k = 0; k < 3; ++k) avg[k] += q[k] / static_cast<double>(poly.pts.size());
      if (certified(avg)) {
        ++st.fast_path;
        point = avg;
        return true;
      }
    }
    return false;
  }

  // The exact LP's optimum (rounded), points from it towards the centroid,
  // and its neighbouring doubles: the first certified one.
  bool certify_near(const Point3& opt_point, Point3& point) {
    std::vector<Point3> tries{opt_point};
    if (volume > 0)
      for (double t : {0.5, 0.25, 0.125, 0.0625}) tries.push_back(lerp(opt_point, centroid, t));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          Point3 q = opt_point;
          const int d[3] = {dx, dy, dz};
          for (int k = 0; k < 3; ++k)
            if (d[k]) q[k] = std::nextafter(q[k], d[k] > 0 ? INFINITY : -INFINITY);
          tries.push_back(q);
        }
    for (const Point3& q : tries)
      if (certified(q)) {
        point = q;
        return true;
      }
    return false;
  }
};

}  // namespace

KernelResult analyze_kernel(const std::vector<HalfSpace3>& hs, const Box3& box, const KernelOptions& opt,
                            KernelStats* stats) {
  check_kernel_input("analyze_kernel", hs, box);
  KernelStats local;
  KernelStats& st = stats ? *stats : local;
  ++st.calls;
  KernelResult r;
  FastSearch fs(hs, box);
  const auto finish = [&](KernelKind k) {
    r.kind = k;
    switch (k) {
      case KernelKind::Interior: ++st.interior; break;
      case KernelKind::Thin: ++st.thin; break;
      case KernelKind::Flat: ++st.flat; break;
      case KernelKind::Empty: ++st.empty; break;
    }
    r.touches_box = fs.touches_box;
    r.centroid_approx = fs.centroid;
    r.volume_approx = fs.volume;
    st.work += fs.tests + (r.used_exact_lp ? kExactLpWorkPerRow * (hs.size() + 1) : 0);
    return r;
  };
  // 1 and 2: the caller's hints and the fast path.
  if (fs.run(opt, st, r.point, r.point_is_centroid)) return finish(KernelKind::Interior);
  // 3. The exact decision.
  ++st.exact_lp;
  r.used_exact_lp = true;
  const ExactLpResult lp = exact_kernel_lp(hs, box);
  r.lp_point = lp.point;
  if (lp.t_sign == Sign::Negative) return finish(KernelKind::Empty);
  if (lp.t_sign == Sign::Zero) return finish(KernelKind::Flat);
  // Interior exists in exact arithmetic: look for a binary64 point in it.
  if (fs.certify_near(lp.point, r.point)) return finish(KernelKind::Interior);
  return finish(KernelKind::Thin);
}

KernelPoint find_kernel_point(const std::vector<HalfSpace3>& hs, const Box3& box, const KernelOptions& opt,
                              KernelStats* stats) {
  check_kernel_input("find_kernel_point", hs, box);
  KernelStats local;
  KernelStats& st = stats ? *stats : local;
  ++st.calls;
  KernelPoint r;
  FastSearch fs(hs, box);
  std::size_t clips = 0;  // rows visited by the binary64 simplex
  const auto finish = [&](bool certified) {
    r.certified = certified;
    if (certified) ++st.interior;
    else ++st.no_point;
    r.work = fs.tests + clips + (r.used_exact_lp ? kExactLpWorkPerRow * (hs.size() + 1) : 0);
    st.work += r.work;
    return r;
  };
  if (fs.run(opt, st, r.point, r.point_is_centroid)) {
    r.least_violating = r.point;
    return finish(true);
  }
  // 3. The binary64 maximin: deep inside a thin kernel, or the
  // least-violating position of an empty one.
  ++st.approx_lp;
  const ApproxMaximin mm = approx_maximin_point(hs, box);
  clips = mm.work;
  r.least_violating = mm.point;
  r.margin_approx = mm.margin;
  if (fs.certified(mm.point)) {
    ++st.fast_path;
    r.point = mm.point;
    return finish(true);
  }
  // 4. The exact LP, only to certify: when the binary64 margin is not
  // clearly negative, K may have interior that rounding hides.
  double span = 0;
  for (int k = 0; k < 3; ++k) span = std::max(span, box.hi[k] - box.lo[k]);
  if (mm.margin > -1e-9 * span) {
    ++st.exact_lp;
    r.used_exact_lp = true;
    const ExactLpResult lp = exact_kernel_lp(hs, box);
    r.least_violating = lp.point;
    if (lp.t_sign == Sign::Positive && fs.certify_near(lp.point, r.point)) return finish(true);
  }
  return finish(false);
}

}  // namespace vsdm
