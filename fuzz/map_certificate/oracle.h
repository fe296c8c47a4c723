#pragma once
// The independent evidence of fuzz/fuzz_map_certificate.cpp: the input
// bytes, vectors and rotations, the exact oracle (long double filter, GMP
// mpq when it cannot decide), the targets' level, distance and exact
// separation claims, and the combinatorics of a surface recounted here.
// Nothing in it calls the certificate under test.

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
#include "fuzz/fuzz_bytes.h"
#include "tests/support/exact_oracle.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/exact/sign.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/target/icosphere.h"
#include "mapping/certificate/map_certificate.h"
#include "mapping/target/sphere_target.h"

namespace mcfuzz {

using vsdm::fuzz::Bytes;

using vsdm::Matrix3;
using vsdm::Point3;
using vsdm::Sign;
using vsdm::Tet;
using vsdm::Triangle;

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm map certificate check failed: %s\n", what.c_str());
  __builtin_trap();
}

inline double finite_from_bits(std::uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  if (std::isfinite(d)) return d;
  bits &= ~(std::uint64_t{1} << 62);
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

inline std::string num(long double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.17Lg", x);
  return buf;
}

inline std::string pt(const Point3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%a, %a, %a)", p[0], p[1], p[2]);
  return buf;
}

// ---------------------------------------------------------------- vectors

inline Point3 add(const Point3& a, const Point3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Point3 scale(const Point3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Point3 unit(const Point3& a) {
  const double l = std::sqrt(dot(a, a));
  return l > 0.0 && std::isfinite(l) ? scale(a, 1.0 / l) : Point3{1.0, 0.0, 0.0};
}
inline bool finite3(const Point3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

inline Matrix3 identity() { return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }

// The rotation by `angle` about `axis` (Rodrigues), row-major.
inline Matrix3 rodrigues(const Point3& axis, double angle) {
  const Point3 k = unit(axis);
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = (i == j ? c : 0.0) + (1.0 - c) * k[i] * k[j];
  const double w[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] += s * w[i][j];
  return r;
}

inline Matrix3 rotation_from(Bytes& in) {
  const Point3 axis{1.0 + in.frac(), in.frac(), in.frac()};
  const double angle = in.u8() / 256.0 * 2.0 * M_PI;
  return rodrigues(axis, angle);
}

// The rotation whose third column is u.
inline Matrix3 frame_with_z(const Point3& u) {
  const Point3 e1 = unit(cross(u, std::abs(u[0]) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0}));
  const Point3 e2 = cross(u, e1);
  Matrix3 r{};
  for (int i = 0; i < 3; ++i) {
    r[i][0] = e1[i];
    r[i][1] = e2[i];
    r[i][2] = u[i];
  }
  return r;
}

// ----------------------------------------------------------- exact oracle

// det(b-a, c-a, d-a): long double with a rigorous relative error bound
// (every product of three differences of doubles is a normal long double, so
// the bound holds down to the denormals), mpq when it cannot decide.
inline Sign orient(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  long double m[3][3];
  for (int i = 0; i < 3; ++i) {
    m[0][i] = static_cast<long double>(b[i]) - a[i];
    m[1][i] = static_cast<long double>(c[i]) - a[i];
    m[2][i] = static_cast<long double>(d[i]) - a[i];
  }
  const long double p0 = m[1][1] * m[2][2], p1 = m[1][2] * m[2][1];
  const long double p2 = m[1][0] * m[2][2], p3 = m[1][2] * m[2][0];
  const long double p4 = m[1][0] * m[2][1], p5 = m[1][1] * m[2][0];
  const long double det = m[0][0] * (p0 - p1) - m[0][1] * (p2 - p3) + m[0][2] * (p4 - p5);
  const long double perm = std::fabs(m[0][0]) * (std::fabs(p0) + std::fabs(p1)) +
                           std::fabs(m[0][1]) * (std::fabs(p2) + std::fabs(p3)) +
                           std::fabs(m[0][2]) * (std::fabs(p4) + std::fabs(p5));
  const long double bound = 64.0L * LDBL_EPSILON * perm;
  if (std::isfinite(det) && std::isfinite(perm)) {
    if (det > bound) return Sign::Positive;
    if (det < -bound) return Sign::Negative;
  }
  return vsdm::test::rational_orientation(a, b, c, d);
}

enum class Cross { Miss, Front, Back, Degenerate, EdgeOn };

inline Cross crossing(const Point3& o, const Point3& r, const Point3& a, const Point3& b, const Point3& c) {
  const Sign face = orient(o, a, b, c);
  if (face == Sign::Zero) return Cross::EdgeOn;
  const Sign s[3] = {orient(o, a, b, r), orient(o, b, c, r), orient(o, c, a, r)};
  bool zero = false;
  for (const Sign x : s) {
    if (x == Sign::Zero) zero = true;
    else if (x != face) return Cross::Miss;
  }
  if (zero) return Cross::Degenerate;
  return face == Sign::Positive ? Cross::Front : Cross::Back;
}

// ----------------------------------------------------------------- targets

struct Spec {
  Point3 c{};
  std::array<double, 3> axes{1, 1, 1};
  Matrix3 r = identity();
};

// |diag(1/axes) R^T (p - c)| in long double.
inline long double level_ld(const Spec& e, const Point3& p) {
  long double d[3], s = 0.0L;
  for (int i = 0; i < 3; ++i) d[i] = static_cast<long double>(p[i]) - e.c[i];
  for (int j = 0; j < 3; ++j) {
    const long double y = e.r[0][j] * d[0] + e.r[1][j] * d[1] + e.r[2][j] * d[2];
    const long double q = y / e.axes[j];
    s += q * q;
  }
  return std::sqrt(s);
}

inline double level_d(const Spec& e, const Point3& p) {
  const Point3 d = sub(p, e.c);
  double s = 0.0;
  for (int j = 0; j < 3; ++j) {
    const double y = (e.r[0][j] * d[0] + e.r[1][j] * d[1] + e.r[2][j] * d[2]) / e.axes[j];
    s += y * y;
  }
  return std::sqrt(s);
}

inline long double dist_ld(const Point3& a, const Point3& b) {
  long double s = 0.0L;
  for (int i = 0; i < 3; ++i) {
    const long double d = static_cast<long double>(a[i]) - b[i];
    s += d * d;
  }
  return std::sqrt(s);
}

// The exact separation claim: for every point p, n.(p - c) > 0 and
// (n.(p - c))^2 > |diag(axes) R^{-1} n|^2, i.e. min over the points of n.p
// exceeds the support value of the set to_local describes,
// {c + R^{-T} diag(axes) u : |u| <= 1}. R^{-1} = adj(R) / det(R), exact.
// Returns the index of the first point that fails, -1 when all pass; also
// h(n) through `support`.
inline long exact_separation_failure(const std::vector<Point3>& pts, const Point3& n, const Spec& e, mpf_class& support) {
  mpq_class r[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = mpq_class(e.r[i][j]);
  // Cofactors C[i][j]; adj = C^T.
  mpq_class cof[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      cof[i][j] = r[i1][j1] * r[i2][j2] - r[i1][j2] * r[i2][j1];
    }
  const mpq_class det = r[0][0] * cof[0][0] + r[0][1] * cof[0][1] + r[0][2] * cof[0][2];
  if (sgn(det) == 0) fail("harness: a singular rotation was accepted by EllipsoidTarget");
  mpq_class nq[3] = {mpq_class(n[0]), mpq_class(n[1]), mpq_class(n[2])};
  mpq_class h2 = 0;  // |diag(axes) adj(R) n|^2
  for (int j = 0; j < 3; ++j) {
    mpq_class z = cof[0][j] * nq[0] + cof[1][j] * nq[1] + cof[2][j] * nq[2];  // (adj R n)_j
    z *= mpq_class(e.axes[j]);
    h2 += z * z;
  }
  const mpq_class det2 = det * det;
  mpq_class nc = nq[0] * mpq_class(e.c[0]) + nq[1] * mpq_class(e.c[1]) + nq[2] * mpq_class(e.c[2]);
  // h(n) = n.c + sqrt(h2) / |det| in 256-bit floating point (no overflow).
  support = mpf_class(nc, 256) + sqrt(mpf_class(h2 / det2, 256));
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (!finite3(pts[k])) return static_cast<long>(k);
    mpq_class s = 0;
    for (int i = 0; i < 3; ++i) s += nq[i] * (mpq_class(pts[k][i]) - mpq_class(e.c[i]));
    if (sgn(s) <= 0 || s * s * det2 <= h2) return static_cast<long>(k);
  }
  return -1;
}

// Everything a SeparatingPlane claims about points and e.
inline void check_plane(const vsdm::SeparatingPlane& s, const std::vector<Point3>& pts, const Spec& e, const std::string& what) {
  if (pts.empty() && s.found) fail(what + ": found a plane for no points");
  if (s.found != (s.gap > s.margin))
    fail(what + ": found is " + std::to_string(s.found) + " but gap " + num(s.gap) + " vs margin " + num(s.margin));
  if (!(s.margin >= 0.0)) fail(what + ": negative or NaN margin " + num(s.margin));
  if (!s.found) return;
  if (!finite3(s.normal) || !std::isfinite(s.offset)) fail(what + ": non-finite plane");
  const long double nn = static_cast<long double>(s.normal[0]) * s.normal[0] +
                         static_cast<long double>(s.normal[1]) * s.normal[1] +
                         static_cast<long double>(s.normal[2]) * s.normal[2];
  if (std::fabs(nn - 1.0L) > 1e-12L) fail(what + ": normal not unit, |n|^2 = " + num(nn));
  mpf_class support(0, 256);
  const long bad = exact_separation_failure(pts, s.normal, e, support);
  if (bad >= 0)
    fail(what + ": plane reported found but point " + std::to_string(bad) + " " + pt(pts[bad]) +
         " is not strictly beyond the ellipsoid's support along n = " + pt(s.normal) + " (gap " + num(s.gap) +
         ", margin " + num(s.margin) + ")");
  // Every point on the positive side of the plane n.x = offset, exactly.
  for (std::size_t k = 0; k < pts.size(); ++k) {
    mpq_class v = 0;
    for (int i = 0; i < 3; ++i) v += mpq_class(s.normal[i]) * mpq_class(pts[k][i]);
    if (!(v > mpq_class(s.offset)))
      fail(what + ": point " + std::to_string(k) + " not on the positive side of n.x = offset");
  }
  const long double room = static_cast<long double>(s.margin) + 0x1p-1000L;
  const mpf_class off_by = abs(support - mpf_class(s.offset, 256));
  if (off_by > mpf_class(s.margin, 256) + mpf_class(0x1p-1000, 256))
    fail(what + ": offset " + num(s.offset) + " is not h(n) = " + num(support.get_d()) + " within the margin " +
         num(s.margin));
  // The gap is a lower bound on the distance from the hull to the
  // ellipsoid: at most |p - q| for q = c + (p - c) / level(p), on it.
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const long double l = level_ld(e, pts[k]);
    if (!(l > 1.0L) || !std::isfinite(l)) continue;
    const long double up = dist_ld(pts[k], e.c) * (1.0L - 1.0L / l);
    if (static_cast<long double>(s.gap) > up * (1.0L + 1e-12L) + room)
      fail(what + ": gap " + num(s.gap) + " exceeds the distance " + num(up) + " of point " + std::to_string(k) +
           " to the ellipsoid");
  }
}

// --------------------------------------------------------- combinatorics

inline std::uint64_t face_key(Triangle t) {
  std::sort(t.begin(), t.end());
  return (static_cast<std::uint64_t>(t[0]) << 42) | (static_cast<std::uint64_t>(t[1]) << 21) |
         static_cast<std::uint64_t>(t[2]);
}

inline Triangle canonical(const Triangle& t) {
  const int k = t[0] <= t[1] && t[0] <= t[2] ? 0 : t[1] <= t[2] ? 1 : 2;
  return {t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
}

struct Faces {
  struct Entry {
    int count = 0;
    std::int32_t tet[2] = {-1, -1};
    Triangle v[2]{};  // oriented outwards from each tet (kFaceOpposite)
  };
  std::vector<Entry> entries;  // one per distinct face
  bool consistent = true;      // every shared face traversed oppositely by its two tets
  bool manifold = true;        // no face in three tets

  static Faces of(const vsdm::TetMesh& m) {
    struct Item {
      std::uint64_t key;
      std::int32_t tet;
      Triangle v;
    };
    std::vector<Item> items;
    items.reserve(4 * m.tets.size());
    for (std::size_t t = 0; t < m.tets.size(); ++t)
      for (int i = 0; i < 4; ++i) {
        const Triangle tri{m.tets[t][vsdm::kFaceOpposite[i][0]], m.tets[t][vsdm::kFaceOpposite[i][1]],
                           m.tets[t][vsdm::kFaceOpposite[i][2]]};
        items.push_back({face_key(tri), static_cast<std::int32_t>(t), tri});
      }
    std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
      return a.key < b.key || (a.key == b.key && a.tet < b.tet);
    });
    Faces f;
    for (std::size_t k = 0; k < items.size();) {
      std::size_t e = k;
      while (e < items.size() && items[e].key == items[k].key) ++e;
      Entry en;
      en.count = static_cast<int>(e - k);
      for (std::size_t q = k; q < e && q < k + 2; ++q) {
        en.tet[q - k] = items[q].tet;
        en.v[q - k] = items[q].v;
      }
      if (en.count > 2) f.manifold = false;
      if (en.count == 2 && canonical(en.v[0]) != canonical({en.v[1][0], en.v[1][2], en.v[1][1]})) f.consistent = false;
      f.entries.push_back(en);
      k = e;
    }
    return f;
  }

  std::vector<Triangle> boundary() const {
    std::vector<Triangle> out;
    for (const Entry& e : entries)
      if (e.count == 1) out.push_back(e.v[0]);
    return out;
  }

  std::vector<Triangle> label_surface(const vsdm::TetMesh& m, const std::vector<std::int32_t>& labels) const {
    auto in = [&](std::int32_t t) { return std::find(labels.begin(), labels.end(), m.labels[t]) != labels.end(); };
    std::vector<Triangle> out;
    for (const Entry& e : entries) {
      const bool in0 = in(e.tet[0]);
      const bool in1 = e.count == 2 && in(e.tet[1]);
      if (in0 && !in1) out.push_back(e.v[0]);
      if (in1 && !in0) out.push_back(e.v[1]);
    }
    return out;
  }
};

inline bool same_triangles(std::vector<Triangle> a, std::vector<Triangle> b) {
  if (a.size() != b.size()) return false;
  for (Triangle& t : a) t = canonical(t);
  for (Triangle& t : b) t = canonical(t);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

inline std::vector<std::int32_t> vertices_of(const std::vector<Triangle>& tris) {
  std::vector<std::int32_t> v;
  for (const Triangle& t : tris) v.insert(v.end(), t.begin(), t.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// One closed, oriented, manifold, connected surface with V - E + F = 2.
// *degenerate is set when a triangle repeats a vertex (then: not a sphere).
inline bool is_sphere(const std::vector<Triangle>& tris, bool* degenerate) {
  *degenerate = false;
  if (tris.empty()) return false;
  // Directed edges (a, b, c): a -> b in a triangle whose third vertex is c.
  std::vector<std::array<std::int32_t, 3>> directed;
  directed.reserve(3 * tris.size());
  for (const Triangle& t : tris) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      *degenerate = true;
      return false;
    }
    for (int k = 0; k < 3; ++k) directed.push_back({t[k], t[(k + 1) % 3], t[(k + 2) % 3]});
  }
  std::sort(directed.begin(), directed.end());
  auto find_edge = [&](std::int32_t a, std::int32_t b) {
    const auto it = std::lower_bound(directed.begin(), directed.end(), std::array<std::int32_t, 3>{a, b, INT32_MIN});
    return it != directed.end() && (*it)[0] == a && (*it)[1] == b ? it : directed.end();
  };
  for (std::size_t k = 0; k < directed.size(); ++k) {
    // Each directed edge once, and its reverse once.
    if (k + 1 < directed.size() && directed[k][0] == directed[k + 1][0] && directed[k][1] == directed[k + 1][1])
      return false;
    if (find_edge(directed[k][1], directed[k][0]) == directed.end()) return false;
  }
  const std::vector<std::int32_t> verts = vertices_of(tris);
  auto index = [&](std::int32_t v) {
    return static_cast<std::size_t>(std::lower_bound(verts.begin(), verts.end(), v) - verts.begin());
  };
  std::vector<std::size_t> parent(verts.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Triangle& t : tris)
    for (int k = 1; k < 3; ++k) parent[root(index(t[0]))] = root(index(t[k]));
  for (std::size_t k = 0; k < verts.size(); ++k)
    if (root(k) != root(0)) return false;
  // Each vertex's triangles form one fan: its link edges b -> c (from the
  // directed edges a -> b with third vertex c) make one cycle.
  for (std::size_t first = 0; first < directed.size();) {
    std::size_t last = first;
    while (last < directed.size() && directed[last][0] == directed[first][0]) ++last;
    const std::size_t degree = last - first;
    std::int32_t b = directed[first][1];
    std::size_t steps = 0;
    do {
      const auto it = std::lower_bound(directed.begin() + first, directed.begin() + last,
                                       std::array<std::int32_t, 3>{directed[first][0], b, INT32_MIN});
      if (it == directed.begin() + last || (*it)[1] != b) return false;
      b = (*it)[2];
      ++steps;
    } while (b != directed[first][1] && steps <= degree);
    if (steps != degree) return false;
    first = last;
  }
  const long long v = static_cast<long long>(verts.size()), e = static_cast<long long>(directed.size() / 2),
                  f = static_cast<long long>(tris.size());
  return v - e + f == 2;
}

}  // namespace mcfuzz
