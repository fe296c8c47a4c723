// Differential libFuzzer harness for mapping/certificate/map_certificate.h:
// certify_volume_map and separate_from_ellipsoid, against independent
// evidence (GMP mpq for every exact claim, long double for the binary64
// figures, with slack only for the rounding the header allows).
//
// The bytes choose one of three cases:
//   * a layered ball (icosphere directions): a core star-shaped about the
//     ball's centre whose vertices lie on ellipsoid A (structure A), one
//     prism of a middle layer whose six vertices lie on a spheroid B
//     (structure B), the outer layer on the outer target (a sphere, or an
//     ellipsoid reached along the same rays). Unperturbed, it certifies;
//   * a Kuhn cube (kernel/generate/cube_mesh.h, cells kept by the bytes) whose
//     boundary vertices are projected onto a sphere and whose structures
//     (boxes of cells) have their surface vertices projected radially onto
//     their ellipsoids: it may or may not certify;
//   * separate_from_ellipsoid alone, on points placed around an ellipsoid
//     at levels within a few margins of 1, or anywhere.
// Then the bytes perturb the map: vertices moved radially by a few
// tolerances, nudged by ulps, pushed into another ellipsoid or onto another
// vertex; a tet flipped or relabelled; coordinates made NaN or infinite;
// the structures' triangles or labels corrupted; the targets inflated,
// shifted or rotated by a hair (within the 1e-9 the target accepts); and
// contract breaches: a triangle id out of range or a missing target must
// throw std::invalid_argument (the header says so, whatever else is wrong
// with the map); a topology built on another mesh must at least not crash.
//
// What must hold (anything else traps):
//   - a non-finite coordinate is reported and nothing is certified;
//   - the census equals a rational census (long double filter, mpq when
//     the filter cannot decide); so a non-positive tet is never certified;
//   - whether each structure's triangles are the surface of its labels
//     equals an independent face count (when the mesh is consistently
//     oriented, so that "outwards" means one thing);
//   - certified() agrees with its parts and with verdict();
//   - certified implies: every tet positive (mpq); every OMS vertex within
//     the tolerance of the outer target and every IMS vertex within it of
//     its ellipsoid (long double; for an ellipsoid by the level bound
//     |level - 1| <= distance / smallest semi-axis) and at level at most
//     1 + level_tolerance; every face of each surface positive about its
//     target's centre (mpq); each surface a closed oriented manifold sphere
//     (combinatorics recounted here); the certificate's ray crossing each
//     surface once, generically (mpq);
//   - every separating plane reported found really separates, exactly:
//     n.(p - c) > |diag(axes) R^{-1} n| for every point p, in mpq with
//     R^{-1} by its adjugate (the ellipsoid is the set to_local describes,
//     whose rotation may be off orthonormal by 1e-9); its normal is unit,
//     its offset is h(n) within the margin, its gap exceeds the margin and
//     is at most the distance of every point to the ellipsoid (plus the
//     margin).
//
// VSDM_FUZZ_VERBOSE=1 in the environment prints each input's verdict (or
// its separating plane and points), to see what a seed reaches.

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/exact_oracle.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/exact/sign.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/target/icosphere.h"
#include "mapping/certificate/map_certificate.h"
#include "mapping/target/sphere_target.h"

#include "fuzz/map_certificate/cases.h"

namespace {

using namespace mcfuzz;

template <typename F>
void expect_invalid_argument(const char* what, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument&) {
    return;
  }
  fail(std::string(what) + ": no std::invalid_argument");
}

bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

// The certified claims about one surface: faces positive about o, the ray
// generic and crossing once, the combinatorics a sphere.
void check_surface_claims(const vsdm::SurfaceCertificate& c, const std::vector<Point3>& points,
                          const std::vector<Triangle>& tris, const Point3& o, const std::string& what) {
  bool degenerate = false;
  const bool sphere = is_sphere(tris, &degenerate);
  if (c.genus0 && !sphere) fail(what + ": genus0 but the triangles are not a closed oriented manifold sphere");
  if (!c.genus0 && sphere && !degenerate) fail(what + ": a closed oriented manifold sphere not recognised as genus 0");
  if (!c.genus0) return;
  if (!c.exact) fail(what + ": the target has a centre but the certificate is not exact");
  std::size_t pos = 0, zero = 0, neg = 0;
  for (const Triangle& t : tris) {
    const Sign s = orient(o, points[t[0]], points[t[1]], points[t[2]]);
    pos += s == Sign::Positive;
    zero += s == Sign::Zero;
    neg += s == Sign::Negative;
  }
  const auto& f = c.star.faces;
  if (f.positive != pos || f.zero != zero || f.negative != neg)
    fail(what + ": face census " + std::to_string(f.positive) + "/" + std::to_string(f.zero) + "/" +
         std::to_string(f.negative) + ", rational " + std::to_string(pos) + "/" + std::to_string(zero) + "/" +
         std::to_string(neg));
  if (c.star.bijective() && pos != tris.size()) fail(what + ": bijective with a face not positive");
  if (c.star.verdict == vsdm::StarVerdict::Bijective || c.star.verdict == vsdm::StarVerdict::WrongDegree) {
    std::size_t front = 0;
    for (const Triangle& t : tris) {
      const Cross x = crossing(o, c.star.ray_through, points[t[0]], points[t[1]], points[t[2]]);
      if (x == Cross::Degenerate || x == Cross::EdgeOn || x == Cross::Back)
        fail(what + ": the certificate's ray is not generic (rational)");
      front += x == Cross::Front;
    }
    if (front != c.star.crossings) fail(what + ": crossing count differs from the rational one");
    if (c.star.bijective() != (front == 1)) fail(what + ": bijective verdict without exactly one crossing");
  }
}

int run_certificate(Bytes& in, bool cube) {
  Case k;
  if (cube) build_cube(in, k);
  else build_ball(in, k);
  const Point3 centre = centre_from(in);
  const double s = scale_from(in);
  place(k, centre, s);
  for (const Point3& p : k.mesh.points)
    if (!finite3(p)) return 0;  // an overflowing placement: not a map
  for (const Spec& e : k.targets)
    if (!finite3(e.c) || !std::isfinite(e.axes[0] * e.axes[1] * e.axes[2])) return 0;
  k.rt = tolerance_from(in);

  // Which structures, in which order.
  const std::uint8_t which = in.u8();
  std::vector<int> chosen;
  switch (which % 5) {
    case 0: chosen = {0, 1}; break;
    case 1: chosen = {1, 0}; break;
    case 2: chosen = {0}; break;
    case 3: chosen = {1}; break;
    default: break;
  }
  {
    std::vector<Spec> t;
    std::vector<std::vector<std::int32_t>> l;
    for (const int c : chosen) {
      t.push_back(k.targets[c]);
      l.push_back(k.labels[c]);
    }
    if (t.empty()) t.push_back(k.targets[0]), l.push_back(k.labels[0]);  // kept for the ops; not certified
    k.targets = t;
    k.labels = l;
  }
  const bool no_structure = chosen.empty();

  // The structures' triangles and the vertex classes, before the perturbations.
  {
    const Faces faces = Faces::of(k.mesh);
    k.oms = vertices_of(faces.boundary());
    for (const auto& l : k.labels) {
      k.triangles.push_back(faces.label_surface(k.mesh, l));
      k.ims.push_back(vertices_of(k.triangles.back()));
    }
  }

  std::vector<int> null_target;
  const Contract contract = perturb(in, k, null_target);

  // The targets; a refused one (a rotation pushed beyond 1e-9, an axis
  // deflated to zero) is the constructor's documented refusal.
  std::optional<vsdm::SphereTarget> outer_sphere;
  std::optional<vsdm::EllipsoidTarget> outer_ellipsoid;
  std::vector<vsdm::EllipsoidTarget> targets;
  try {
    if (k.outer_sphere) outer_sphere.emplace(k.outer.c, k.outer.axes[0]);
    else outer_ellipsoid.emplace(k.outer.c, k.outer.axes, k.outer.r);
    for (const Spec& e : k.targets) targets.emplace_back(e.c, e.axes, e.r);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const vsdm::TargetSurface& outer =
      k.outer_sphere ? static_cast<const vsdm::TargetSurface&>(*outer_sphere) : *outer_ellipsoid;
  std::vector<vsdm::InnerStructure> inner;
  if (!no_structure)
    for (std::size_t i = 0; i < k.targets.size(); ++i) inner.push_back({k.labels[i], k.triangles[i], &targets[i]});

  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(k.mesh);

  if (contract != Contract::None) {
    bool breach = false;
    std::vector<vsdm::InnerStructure> bad = inner;
    for (const int b : null_target)
      if (!bad.empty()) {
        bad[b % bad.size()].target = nullptr;
        breach = true;
      }
    for (const auto& st : bad)
      for (const Triangle& t : st.triangles)
        for (const std::int32_t v : t) breach = breach || v < 0 || static_cast<std::size_t>(v) >= k.mesh.points.size();
    if (contract == Contract::OtherTopology) {
      // Outside the contract (the header asks for topo built on the mesh):
      // refused or not, it must not crash.
      vsdm::TetMesh other = k.mesh;
      other.points.push_back(other.points[0]);
      try {
        (void)vsdm::certify_volume_map(other, topo, outer, inner, k.rt);
      } catch (const std::invalid_argument&) {
      }
      return 0;
    }
    if (breach) {
      expect_invalid_argument("certify_volume_map with a bad structure",
                              [&] { vsdm::certify_volume_map(k.mesh, topo, outer, bad, k.rt); });
      return 0;
    }
  }

  vsdm::VolumeMapCertificate cert;
  try {
    cert = vsdm::certify_volume_map(k.mesh, topo, outer, inner, k.rt);
  } catch (const std::exception& e) {
    fail(std::string("certify_volume_map threw on a valid call: ") + e.what());
  }
  const std::vector<std::string> verdict = cert.verdict();
  if (verdict.empty()) fail("empty verdict");
  const bool certified = cert.certified();
  if (std::getenv("VSDM_FUZZ_VERBOSE") != nullptr)
    for (const std::string& line : verdict) std::fprintf(stderr, "%s\n", line.c_str());
  if (certified != starts_with(verdict[0], "CERTIFIED") || certified == starts_with(verdict[0], "NOT CERTIFIED"))
    fail("certified() is " + std::to_string(certified) + " but the verdict says: " + verdict[0]);
  if (certified != (verdict.size() == 1)) fail("the verdict's failed lines disagree with certified(): " + verdict[0]);

  // Non-finite coordinates.
  std::int32_t first_bad = -1;
  for (std::size_t v = 0; v < k.mesh.points.size() && first_bad < 0; ++v)
    if (!finite3(k.mesh.points[v])) first_bad = static_cast<std::int32_t>(v);
  if (first_bad >= 0) {
    if (cert.non_finite_vertex < 0 || static_cast<std::size_t>(cert.non_finite_vertex) >= k.mesh.points.size() ||
        finite3(k.mesh.points[cert.non_finite_vertex]))
      fail("a non-finite coordinate (vertex " + std::to_string(first_bad) + ") not reported: " +
           std::to_string(cert.non_finite_vertex));
    if (certified) fail("certified with a non-finite coordinate");
    return 0;
  }
  if (cert.non_finite_vertex != -1) fail("non_finite_vertex set on a finite mesh");

  // 1. The census against the rational one.
  const vsdm::TetMesh& m = k.mesh;
  std::size_t pos = 0;
  std::vector<std::int32_t> zero_ids, neg_ids;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& q = m.tets[t];
    const Sign sg = orient(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]);
    if (sg == Sign::Positive) ++pos;
    else if (sg == Sign::Zero) zero_ids.push_back(static_cast<std::int32_t>(t));
    else neg_ids.push_back(static_cast<std::int32_t>(t));
  }
  if (cert.census.positive != pos || cert.census.zero_ids != zero_ids || cert.census.negative_ids != neg_ids ||
      cert.census.zero != zero_ids.size() || cert.census.negative != neg_ids.size())
    fail("census " + std::to_string(cert.census.positive) + "/" + std::to_string(cert.census.zero) + "/" +
         std::to_string(cert.census.negative) + " differs from the rational " + std::to_string(pos) + "/" +
         std::to_string(zero_ids.size()) + "/" + std::to_string(neg_ids.size()));
  if (certified && (pos != m.tets.size() || m.tets.empty())) fail("certified with a non-positive tet");

  // certified() from its parts.
  bool parts = cert.census.all_positive() && cert.boundary.certified();
  for (const auto& c : cert.inner) parts = parts && c.certified();
  if (parts != certified) fail("certified() disagrees with its parts");
  if (cert.inner.size() != inner.size()) fail("one InnerCheck per structure expected");

  // 2. and 3., OMS.
  const Faces faces = Faces::of(m);
  if (!faces.manifold) fail("harness: a non-manifold mesh");
  const std::vector<Triangle> boundary = faces.boundary();
  const double tol = k.rt * (k.outer_sphere ? k.outer.axes[0] : std::max({k.outer.axes[0], k.outer.axes[1], k.outer.axes[2]}));
  if (cert.boundary.tolerance != tol) fail("OMS tolerance " + num(cert.boundary.tolerance) + ", expected " + num(tol));
  check_surface_claims(cert.boundary, m.points, boundary, k.outer.c, "OMS");
  if (cert.boundary.certified()) {
    const double a_min = std::min({k.outer.axes[0], k.outer.axes[1], k.outer.axes[2]});
    const double a_max = std::max({k.outer.axes[0], k.outer.axes[1], k.outer.axes[2]});
    for (const std::int32_t v : vertices_of(boundary)) {
      const long double r = dist_ld(m.points[v], k.outer.c);
      if (k.outer_sphere) {
        const long double d = std::fabs(r - k.outer.axes[0]);
        if (d > tol + 16.0L * DBL_EPSILON * (r + k.outer.axes[0]))
          fail("certified, but OMS vertex " + std::to_string(v) + " is " + num(d) + " from the sphere (tolerance " +
               num(tol) + ")");
      } else {
        const long double l = level_ld(k.outer, m.points[v]);
        if (a_min * std::fabs(l - 1.0L) > tol + 64.0L * DBL_EPSILON * (r + a_max))
          fail("certified, but OMS vertex " + std::to_string(v) + " is at level " + num(l) + " of the outer ellipsoid");
      }
    }
  }

  // Per structure.
  for (std::size_t i = 0; i < inner.size(); ++i) {
    const vsdm::InnerCheck& c = cert.inner[i];
    const Spec& e = k.targets[i];
    const std::string name = "IMS " + std::to_string(i);
    if (c.labels != inner[i].labels) fail(name + ": labels not copied");
    if (faces.consistent) {
      const bool match = same_triangles(faces.label_surface(m, inner[i].labels), inner[i].triangles);
      if (c.matches_labels != match)
        fail(name + ": matches_labels is " + std::to_string(c.matches_labels) + ", the face count says " +
             std::to_string(match));
    }
    const double a_min = std::min({e.axes[0], e.axes[1], e.axes[2]});
    const double a_max = std::max({e.axes[0], e.axes[1], e.axes[2]});
    const double itol = k.rt * a_max;
    if (c.surface.tolerance != itol) fail(name + ": tolerance " + num(c.surface.tolerance) + ", expected " + num(itol));
    const long double lt = static_cast<long double>(k.rt) * a_max / a_min;
    if (std::fabs(c.level_tolerance - lt) > 1e-15L * lt) fail(name + ": level_tolerance " + num(c.level_tolerance));
    if (c.inside_own != (c.max_level_vertex >= 0 && c.max_level <= 1.0 + c.level_tolerance))
      fail(name + ": inside_own disagrees with max_level");
    const std::vector<std::int32_t> verts = vertices_of(inner[i].triangles);
    // The binary64 level of p is off by a few ulps of |p - c| / a_min (the
    // rounding of R^T (p - c)) plus a few ulps of the level itself.
    auto level_slack = [&](const Point3& p, long double l) {
      return 16.0L * DBL_EPSILON * (dist_ld(p, e.c) / a_min + l);
    };
    std::vector<Point3> pts;
    long double max_level = -1.0L, max_slack = 0.0L;
    for (const std::int32_t v : verts) {
      pts.push_back(m.points[v]);
      const long double l = level_ld(e, m.points[v]);
      max_level = std::max(max_level, l);
      max_slack = std::max(max_slack, level_slack(m.points[v], l));
    }
    if (!verts.empty() && max_level < 1e300L) {
      if (std::find(verts.begin(), verts.end(), c.max_level_vertex) == verts.end())
        fail(name + ": max_level_vertex is not one of its vertices");
      // Above about 1e154 the binary64 sum of squares overflows: the level
      // may read inf (still "not inside", which is all that it decides).
      const bool overflow = max_level > 1e150L && c.max_level > 1e149;
      if (!overflow && std::fabs(c.max_level - max_level) > max_slack + 0x1p-1000L)
        fail(name + ": max_level " + num(c.max_level) + ", long double " + num(max_level));
    }
    check_surface_claims(c.surface, m.points, inner[i].triangles, e.c, name);
    if (c.surface.certified())
      for (const std::int32_t v : verts) {
        const long double l = level_ld(e, m.points[v]);
        const long double r = dist_ld(m.points[v], e.c);
        if (a_min * std::fabs(l - 1.0L) > itol + 64.0L * DBL_EPSILON * (r + a_max))
          fail("certified surface, but " + name + " vertex " + std::to_string(v) + " is at level " + num(l) +
               " (tolerance " + num(itol) + ", smallest axis " + num(a_min) + ")");
      }
    if (c.inside_own)
      for (const std::int32_t v : verts) {
        const long double l = level_ld(e, m.points[v]);
        if (l > 1.0L + c.level_tolerance + level_slack(m.points[v], l))
          fail("inside_own, but " + name + " vertex " + std::to_string(v) + " is at level " + num(l));
      }
    // 4., outside the others.
    if (c.outside_other.size() != inner.size() || c.separation.size() != inner.size())
      fail(name + ": one outside_other per structure expected");
    bool all = true;
    for (std::size_t j = 0; j < inner.size(); ++j) {
      if (j == i) {
        if (c.outside_other[j] != -1) fail(name + ": outside_other of itself is not -1");
        continue;
      }
      if (c.outside_other[j] != (c.separation[j].found ? 1 : 0)) fail(name + ": outside_other disagrees with found");
      all = all && c.separation[j].found;
      check_plane(c.separation[j], pts, k.targets[j], name + " against inner target " + std::to_string(j));
    }
    if (c.outside_others != all) fail(name + ": outside_others disagrees with the planes");
  }
  return 0;
}

// ----------------------------------------------- separate_from_ellipsoid

int run_separation(Bytes& in) {
  Spec e;
  switch (in.u8() % 4) {
    case 0: break;
    case 1: e.c = {1e6 + in.frac(), -3e5, 7.0 + in.frac()}; break;
    case 2: e.c = {static_cast<double>(in.s8()), static_cast<double>(in.s8()), static_cast<double>(in.s8())}; break;
    default: e.c = {finite_from_bits(in.u64()), finite_from_bits(in.u64()), finite_from_bits(in.u64())}; break;
  }
  const std::uint8_t axes_kind = in.u8();
  for (double& a : e.axes) {
    const std::uint8_t b = in.u8();
    switch (axes_kind % 4) {
      case 0: a = std::ldexp(1.0 + b / 256.0, static_cast<int>(in.s8()) / 16); break;       // 2^-8 .. 2^8
      case 1: a = std::ldexp(1.0 + b / 256.0, static_cast<int>(in.s8()) / 4); break;        // 2^-32 .. 2^32
      case 2: a = std::ldexp(1.0 + b / 256.0, static_cast<int>(in.s8()) * 8); break;        // very wide
      default: a = 1.0 + b / 64.0; break;
    }
  }
  e.r = rotation_from(in);
  if (const std::uint8_t d = in.u8(); d & 1) {
    const int e10 = 10 + (d >> 1) % 6;
    for (auto& row : e.r)
      for (double& x : row) x += in.frac() * std::pow(10.0, -e10);
  }
  const double whole_scale = std::ldexp(1.0, static_cast<int>(in.s8()) * 2);  // 2^-256 .. 2^254
  for (double& a : e.axes) a *= whole_scale;
  for (double& x : e.c) x *= whole_scale;
  if (!finite3(e.c) || !std::isfinite(e.axes[0] * 0.5 + e.axes[1] * 0.5 + e.axes[2] * 0.5)) return 0;
  std::optional<vsdm::EllipsoidTarget> target;
  try {
    target.emplace(e.c, e.axes, e.r);
  } catch (const std::invalid_argument&) {
    return 0;
  }

  static const double levels[16] = {1.0,         1.0 + 1e-15, 1.0 + 1e-13, 1.0 + 1e-12, 1.0 + 2e-12, 1.0 + 1e-11,
                                    1.0 + 1e-10, 1.0 + 1e-9,  1.0 + 1e-6,  1.01,        1.5,         2.0,
                                    1e3,         0.5,         1.0 - 1e-12, 0.0};
  // (R^T)^{-1} in long double: points placed at a level of the set to_local
  // describes even when R is off orthonormal (to_world uses R, which is
  // off by the same hair).
  long double inv[3][3];
  {
    long double mt[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) mt[i][j] = e.r[j][i];
    long double cof[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        cof[i][j] = mt[i1][j1] * mt[i2][j2] - mt[i1][j2] * mt[i2][j1];
      }
    const long double det = mt[0][0] * cof[0][0] + mt[0][1] * cof[0][1] + mt[0][2] * cof[0][2];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) inv[i][j] = cof[j][i] / det;
  }
  auto at_local = [&](const Point3& y, bool true_frame) {
    if (!true_frame) return target->to_world(y);
    Point3 p{};
    for (int i = 0; i < 3; ++i)
      p[i] = static_cast<double>(e.c[i] + inv[i][0] * y[0] + inv[i][1] * y[1] + inv[i][2] * y[2]);
    return p;
  };
  const int count = in.u8() % 13;
  std::vector<Point3> pts;
  const double a_max = std::max({e.axes[0], e.axes[1], e.axes[2]});
  for (int k = 0; k < count; ++k) {
    const std::uint8_t mode = in.u8();
    Point3 p{};
    switch (mode % 6) {
      case 0:
      case 5: {  // at a level along a direction (the first direction reused often: a cluster)
        Point3 u{1.0 + in.frac(), in.frac(), in.frac()};
        u = unit(u);
        const std::uint8_t lb = in.u8();
        const double l = levels[lb % 16];
        p = at_local({e.axes[0] * u[0] * l, e.axes[1] * u[1] * l, e.axes[2] * u[2] * l}, lb & 0x10);
        if (mode % 6 == 5)
          for (double& x : p) x = nudge_ulps(x, in.s8() / 16);
        break;
      }
      case 1:  // near an earlier point
        if (!pts.empty()) {
          p = pts[in.u8() % pts.size()];
          const double s = a_max * std::pow(10.0, -(in.u8() % 16));
          for (double& x : p) x += s * in.frac();
          break;
        }
        [[fallthrough]];
      case 2:
        p = {finite_from_bits(in.u64()), finite_from_bits(in.u64()), finite_from_bits(in.u64())};
        break;
      case 3:
        p = {static_cast<double>(in.s8()), static_cast<double>(in.s8()), static_cast<double>(in.s8())};
        break;
      default: {  // far along the ellipsoid's local axis, scaled
        const int axis = in.u8() % 3;
        Point3 y{0, 0, 0};
        const std::uint8_t lb = in.u8();
        y[axis] = e.axes[axis] * levels[lb % 16] * (in.u8() & 1 ? -1.0 : 1.0);
        p = at_local(y, lb & 0x10);
        break;
      }
    }
    if (finite3(p)) pts.push_back(p);
  }
  const vsdm::SeparatingPlane s = vsdm::separate_from_ellipsoid(pts, *target);
  if (std::getenv("VSDM_FUZZ_VERBOSE") != nullptr)
  {
    std::fprintf(stderr, "%zu points: found %d gap %g margin %g normal %s\n", pts.size(), s.found, s.gap, s.margin,
                 pt(s.normal).c_str());
    for (const Point3& p : pts) std::fprintf(stderr, "  %s level %.17Lg\n", pt(p).c_str(), level_ld(e, p));
  }
  check_plane(s, pts, e, "separate_from_ellipsoid");
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  switch (in.u8() % 4) {
    case 0:
    case 1: return run_certificate(in, false);
    case 2: return run_certificate(in, true);
    default: return run_separation(in);
  }
}
