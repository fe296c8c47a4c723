// Differential libFuzzer harness for mapping/map_certificate.h:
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
//   * a Kuhn cube (kernel/cube_mesh.h, cells kept by the bytes) whose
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

#include "exact_oracle.h"
#include "kernel/cube_mesh.h"
#include "kernel/sign.h"
#include "kernel/tet_mesh.h"
#include "kernel/topology.h"
#include "mapping/ellipsoid_target.h"
#include "mapping/icosphere.h"
#include "mapping/map_certificate.h"
#include "mapping/sphere_target.h"

namespace {

using vsdm::Matrix3;
using vsdm::Point3;
using vsdm::Sign;
using vsdm::Tet;
using vsdm::Triangle;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm map certificate check failed: %s\n", what.c_str());
  __builtin_trap();
}

class Bytes {
 public:
  Bytes(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  std::uint8_t u8() { return pos_ < n_ ? p_[pos_++] : 0; }
  std::int8_t s8() { return static_cast<std::int8_t>(u8()); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    return v;
  }
  /// A signed fraction in [-1, 1): 0 for a zero byte.
  double frac() { return s8() / 128.0; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

double finite_from_bits(std::uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  if (std::isfinite(d)) return d;
  bits &= ~(std::uint64_t{1} << 62);
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

std::string num(long double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.17Lg", x);
  return buf;
}

std::string pt(const Point3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%a, %a, %a)", p[0], p[1], p[2]);
  return buf;
}

// ---------------------------------------------------------------- vectors

Point3 add(const Point3& a, const Point3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point3 scale(const Point3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Point3 unit(const Point3& a) {
  const double l = std::sqrt(dot(a, a));
  return l > 0.0 && std::isfinite(l) ? scale(a, 1.0 / l) : Point3{1.0, 0.0, 0.0};
}
bool finite3(const Point3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

Matrix3 identity() { return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }

// The rotation by `angle` about `axis` (Rodrigues), row-major.
Matrix3 rodrigues(const Point3& axis, double angle) {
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

Matrix3 rotation_from(Bytes& in) {
  const Point3 axis{1.0 + in.frac(), in.frac(), in.frac()};
  const double angle = in.u8() / 256.0 * 2.0 * M_PI;
  return rodrigues(axis, angle);
}

// The rotation whose third column is u.
Matrix3 frame_with_z(const Point3& u) {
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
Sign orient(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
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

Cross crossing(const Point3& o, const Point3& r, const Point3& a, const Point3& b, const Point3& c) {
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
long double level_ld(const Spec& e, const Point3& p) {
  long double d[3], s = 0.0L;
  for (int i = 0; i < 3; ++i) d[i] = static_cast<long double>(p[i]) - e.c[i];
  for (int j = 0; j < 3; ++j) {
    const long double y = e.r[0][j] * d[0] + e.r[1][j] * d[1] + e.r[2][j] * d[2];
    const long double q = y / e.axes[j];
    s += q * q;
  }
  return std::sqrt(s);
}

double level_d(const Spec& e, const Point3& p) {
  const Point3 d = sub(p, e.c);
  double s = 0.0;
  for (int j = 0; j < 3; ++j) {
    const double y = (e.r[0][j] * d[0] + e.r[1][j] * d[1] + e.r[2][j] * d[2]) / e.axes[j];
    s += y * y;
  }
  return std::sqrt(s);
}

long double dist_ld(const Point3& a, const Point3& b) {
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
long exact_separation_failure(const std::vector<Point3>& pts, const Point3& n, const Spec& e, mpf_class& support) {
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
void check_plane(const vsdm::SeparatingPlane& s, const std::vector<Point3>& pts, const Spec& e, const std::string& what) {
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

std::uint64_t face_key(Triangle t) {
  std::sort(t.begin(), t.end());
  return (static_cast<std::uint64_t>(t[0]) << 42) | (static_cast<std::uint64_t>(t[1]) << 21) |
         static_cast<std::uint64_t>(t[2]);
}

Triangle canonical(const Triangle& t) {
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

bool same_triangles(std::vector<Triangle> a, std::vector<Triangle> b) {
  if (a.size() != b.size()) return false;
  for (Triangle& t : a) t = canonical(t);
  for (Triangle& t : b) t = canonical(t);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

std::vector<std::int32_t> vertices_of(const std::vector<Triangle>& tris) {
  std::vector<std::int32_t> v;
  for (const Triangle& t : tris) v.insert(v.end(), t.begin(), t.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// One closed, oriented, manifold, connected surface with V - E + F = 2.
// *degenerate is set when a triangle repeats a vertex (then: not a sphere).
bool is_sphere(const std::vector<Triangle>& tris, bool* degenerate) {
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

// --------------------------------------------------------------- the case

constexpr std::int32_t kBulk = 1, kLabelA = 12, kLabelB = 51, kStray = 99;

struct Case {
  vsdm::TetMesh mesh;
  bool outer_sphere = true;
  Spec outer;                  // the sphere: centre and axes[0] = radius
  std::vector<Spec> targets;   // per structure
  std::vector<std::vector<std::int32_t>> labels;
  std::vector<std::vector<Triangle>> triangles;
  std::vector<std::int32_t> oms;
  std::vector<std::vector<std::int32_t>> ims;
  double rt = 1e-9;
  double scale = 1.0;          // the outer target's size, for moves
};

// Ray from c along d onto the ellipsoid e (c inside it): c + t d.
Point3 ray_hit(const Spec& e, const Point3& c, const Point3& d) {
  long double y0[3], de[3];
  for (int j = 0; j < 3; ++j) {
    y0[j] = 0.0L;
    de[j] = 0.0L;
    for (int i = 0; i < 3; ++i) {
      y0[j] += e.r[i][j] * (static_cast<long double>(c[i]) - e.c[i]);
      de[j] += e.r[i][j] * static_cast<long double>(d[i]);
    }
    y0[j] /= e.axes[j];
    de[j] /= e.axes[j];
  }
  long double qa = 0, qb = 0, qc = -1;
  for (int j = 0; j < 3; ++j) {
    qa += de[j] * de[j];
    qb += de[j] * y0[j];
    qc += y0[j] * y0[j];
  }
  const long double t = (-qb + std::sqrt(std::max(0.0L, qb * qb - qa * qc))) / qa;
  return {static_cast<double>(c[0] + t * d[0]), static_cast<double>(c[1] + t * d[1]),
          static_cast<double>(c[2] + t * d[2])};
}

void push_tet(vsdm::TetMesh& m, Tet t, std::int32_t label) {
  if (orient(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) == Sign::Negative) std::swap(t[2], t[3]);
  m.tets.push_back(t);
  m.labels.push_back(label);
}

// The layered ball in the unit frame (centre 0, outer size 1). Structures
// 0 = A (the core), 1 = B (one prism).
void build_ball(Bytes& in, Case& k) {
  const int subdivisions = (in.u8() & 1) ? 0 : 1;
  const vsdm::Icosphere ico = vsdm::make_icosphere(subdivisions);
  const int n = static_cast<int>(ico.points.size());
  const Point3 origin{0, 0, 0};

  Spec a;
  a.c = {0.05 * in.frac(), 0.05 * in.frac(), 0.05 * in.frac()};
  a.axes = {0.2 + 0.08 * in.frac(), 0.2 + 0.08 * in.frac(), 0.2 + 0.08 * in.frac()};
  a.r = rotation_from(in);

  const std::uint8_t outer_kind = in.u8();
  k.outer_sphere = outer_kind % 4 != 3;
  k.outer = Spec{};
  if (!k.outer_sphere) {
    k.outer.axes = {1.0 + 0.15 * in.frac(), 1.0 + 0.15 * in.frac(), 1.0 + 0.15 * in.frac()};
    k.outer.r = rotation_from(in);
  }

  const std::uint8_t b_kind = in.u8();
  int b_layer = b_kind % 8 == 6 ? 1 : b_kind % 8 == 7 && k.outer_sphere ? 3 : 2;
  const std::int32_t prism = static_cast<std::int32_t>(in.u8() % ico.triangles.size());
  const double top_weight = 0.6 + 0.3 * in.frac();

  vsdm::TetMesh& m = k.mesh;
  auto id = [n](int layer, int v) { return 1 + (layer - 1) * n + v; };
  m.points.push_back(origin);
  for (const Point3& d : ico.points) m.points.push_back(ray_hit(a, origin, d));
  const double radius[4] = {0.0, 0.0, 0.5, 0.8};
  for (int l = 2; l <= 3; ++l)
    for (const Point3& d : ico.points) m.points.push_back(scale(d, radius[l]));
  for (const Point3& d : ico.points) m.points.push_back(k.outer_sphere ? d : ray_hit(k.outer, origin, d));

  for (const Triangle& f : ico.triangles) push_tet(m, {0, id(1, f[0]), id(1, f[1]), id(1, f[2])}, kLabelA);
  for (int l = 1; l <= 3; ++l)
    for (std::size_t t = 0; t < ico.triangles.size(); ++t) {
      Triangle s = ico.triangles[t];
      std::sort(s.begin(), s.end());
      const std::int32_t b0 = id(l, s[0]), b1 = id(l, s[1]), b2 = id(l, s[2]);
      const std::int32_t t0 = id(l + 1, s[0]), t1 = id(l + 1, s[1]), t2 = id(l + 1, s[2]);
      const std::int32_t label = l == b_layer && static_cast<std::int32_t>(t) == prism ? kLabelB : kBulk;
      push_tet(m, {b0, b1, b2, t0}, label);
      push_tet(m, {b1, b2, t0, t1}, label);
      push_tet(m, {b2, t0, t1, t2}, label);
    }

  // Spheroid B about the prism's axis u through its bottom circle (radius
  // rb along the rays) and top circle (rt): alpha^-2 rho^2 r^2 +
  // beta^-2 (h r - h0)^2 = 1 for r = rb, rt.
  const Triangle& f = ico.triangles[prism];
  const Point3 &d0 = ico.points[f[0]], &d1 = ico.points[f[1]], &d2 = ico.points[f[2]];
  Point3 u = unit(cross(sub(d1, d0), sub(d2, d0)));
  if (dot(u, d0) < 0) u = scale(u, -1.0);
  const double h = dot(d0, u), rho = std::sqrt(std::max(0.0, 1.0 - h * h));
  auto layer_radius = [&](int l) { return std::sqrt(dot(m.points[id(l, f[0])], m.points[id(l, f[0])])); };
  const double rb = layer_radius(b_layer), rtop = layer_radius(b_layer + 1);
  const double h0 = h * ((1.0 - top_weight) * rb + top_weight * rtop);
  const double p1 = rho * rho * rb * rb, q1 = (h * rb - h0) * (h * rb - h0);
  const double p2 = rho * rho * rtop * rtop, q2 = (h * rtop - h0) * (h * rtop - h0);
  const double det = p1 * q2 - p2 * q1;
  const double ia = (q2 - q1) / det, ib = (p1 - p2) / det;
  Spec b;
  b.c = scale(u, h0);
  b.r = frame_with_z(u);
  if (ia > 0.0 && ib > 0.0 && std::isfinite(ia) && std::isfinite(ib)) {
    const double alpha = 1.0 / std::sqrt(ia), beta = 1.0 / std::sqrt(ib);
    b.axes = {alpha, alpha, beta};
  } else {
    b.axes = {0.1, 0.1, 0.1};
  }
  k.targets = {a, b};
  k.labels = {{kLabelA}, {kLabelB}};
}

// A Kuhn cube over [-1, 1]^3: structures are boxes of cells, their surface
// vertices projected onto their ellipsoids, the boundary onto a sphere.
void build_cube(Bytes& in, Case& k) {
  const int n = 3 + in.u8() % 4;
  const double h = 2.0 / n;
  const std::uint8_t keep = in.u8();
  const double keep_radius = 1.0 + 0.1 * (in.u8() % 8);
  vsdm::CubeMeshOptions o;
  o.n = n;
  o.size = 2.0;
  o.origin = {-1, -1, -1};
  o.label = kBulk;
  if (keep % 3 == 1)
    o.keep_cell = [=](int i, int j, int kk) {
      const double x = -1 + (i + 0.5) * h, y = -1 + (j + 0.5) * h, z = -1 + (kk + 0.5) * h;
      return x * x + y * y + z * z <= keep_radius * keep_radius;
    };
  k.mesh = vsdm::make_cube_mesh(o);
  vsdm::TetMesh& m = k.mesh;
  if (m.tets.empty()) {
    o.keep_cell = nullptr;
    m = vsdm::make_cube_mesh(o);
  }

  struct Box {
    int lo[3], hi[3];
  };
  auto box_from = [&](Bytes& b) {
    Box x{};
    for (int a = 0; a < 3; ++a) {
      x.lo[a] = 1 + b.u8() % (n - 2);
      x.hi[a] = x.lo[a] + b.u8() % (n - 1 - x.lo[a]);
    }
    return x;
  };
  const Box boxes[2] = {box_from(in), box_from(in)};
  static const double axis_factor[4] = {1.7320508075688772, 1.0, 1.25, 1.5};
  for (int s = 0; s < 2; ++s) {
    Spec e;
    for (int a = 0; a < 3; ++a) {
      e.c[a] = -1 + 0.5 * (boxes[s].lo[a] + boxes[s].hi[a] + 1) * h;
      e.axes[a] = 0.5 * (boxes[s].hi[a] - boxes[s].lo[a] + 1) * h * axis_factor[in.u8() % 4];
    }
    if (in.u8() & 1) e.r = rotation_from(in);
    k.targets.push_back(e);
  }
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    Point3 g{0, 0, 0};
    for (const std::int32_t v : m.tets[t]) g = add(g, scale(m.points[v], 0.25));
    int cell[3];
    for (int a = 0; a < 3; ++a) cell[a] = std::clamp(static_cast<int>(std::floor((g[a] + 1) / h)), 0, n - 1);
    for (int s = 0; s < 2; ++s) {
      bool inside = true;
      for (int a = 0; a < 3; ++a) inside = inside && cell[a] >= boxes[s].lo[a] && cell[a] <= boxes[s].hi[a];
      if (inside) m.labels[t] = s == 0 ? kLabelA : kLabelB;
    }
  }
  k.labels = {{kLabelA}, {kLabelB}};

  // Project: structures first, then the boundary (which wins).
  const Faces faces = Faces::of(m);
  for (int s = 0; s < 2; ++s)
    for (const std::int32_t v : vertices_of(faces.label_surface(m, k.labels[s]))) {
      const double l = level_d(k.targets[s], m.points[v]);
      if (l > 0.0) m.points[v] = add(k.targets[s].c, scale(sub(m.points[v], k.targets[s].c), 1.0 / l));
    }
  static const double outer_radius[4] = {1.7320508075688772, 1.0, 1.25, 2.0};
  const double radius = outer_radius[in.u8() % 4];
  k.outer_sphere = true;
  k.outer = Spec{};
  for (const std::int32_t v : vertices_of(faces.boundary())) {
    const double l = std::sqrt(dot(m.points[v], m.points[v]));
    if (l > 0.0) m.points[v] = scale(m.points[v], radius / l);
  }
  // The outer size is the radius: rescale so that it is 1, like the ball.
  for (Point3& p : m.points) p = scale(p, 1.0 / radius);
  for (Spec& e : k.targets) {
    e.c = scale(e.c, 1.0 / radius);
    for (double& x : e.axes) x /= radius;
  }
}

// The unit frame to the world: p -> centre + s p.
void place(Case& k, const Point3& centre, double s) {
  for (Point3& p : k.mesh.points) p = add(centre, scale(p, s));
  auto move = [&](Spec& e) {
    e.c = add(centre, scale(e.c, s));
    for (double& x : e.axes) x *= s;
  };
  move(k.outer);
  for (Spec& e : k.targets) move(e);
  k.scale = s * std::max({k.outer.axes[0], k.outer.axes[1], k.outer.axes[2]});
}

Point3 centre_from(Bytes& in) {
  const std::uint8_t kind = in.u8();
  switch (kind % 6) {
    case 0: return {0.3, -0.1, 0.2};
    case 1: return {0, 0, 0};
    case 2: return {1e3 + in.frac(), -2e3 + in.frac(), 5e2 + in.frac()};
    case 3: return {1e6 + in.frac(), -2e6, 3e6 + in.frac()};
    case 4: return {static_cast<double>(in.s8()), static_cast<double>(in.s8()), static_cast<double>(in.s8())};
    default: return {finite_from_bits(in.u64()), finite_from_bits(in.u64()), finite_from_bits(in.u64())};
  }
}

double scale_from(Bytes& in) {
  const std::uint8_t s = in.u8();
  if (s == 0) return 1.0;
  return std::ldexp(1.0 + (s & 7) / 8.0, static_cast<int>(s >> 3) * 4 - 60);  // 2^-60 .. 2^64
}

double tolerance_from(Bytes& in) {
  switch (in.u8() % 8) {
    case 4: return 1e-6;
    case 5: return 1e-12;
    case 6: return 0.0;
    case 7: return 1e-3;
    default: return 1e-9;
  }
}

// A relative move: a few tolerances, around the threshold, or raw.
double delta_from(Bytes& in, double rt) {
  static const double factor[16] = {1.0,  -1.0, 0.999, -0.999, 1.001, -1.001, 0.5,   -0.5,
                                    2.0,  -2.0, 1e-3,  -1e-3,  1e3,   -1e3,   1e-6, 0.0};
  const std::uint8_t b = in.u8();
  const double base = rt > 0.0 ? rt : 1e-9;
  if (b & 0x80) return std::ldexp(static_cast<double>(in.s8()), -static_cast<int>(b & 0x3f));  // raw, tiny to large
  return factor[b % 16] * base;
}

// The vertex an op acts on: an OMS vertex, one of a structure, or any.
std::int32_t pick_vertex(Bytes& in, const Case& k) {
  const std::uint8_t kind = in.u8();
  const std::uint16_t which = in.u16();
  const std::vector<std::int32_t>* list = nullptr;
  if (kind % 4 == 0) list = &k.oms;
  else if (kind % 4 == 1 && !k.ims.empty()) list = &k.ims[0];
  else if (kind % 4 == 2 && k.ims.size() > 1) list = &k.ims[1];
  if (list != nullptr && !list->empty()) return (*list)[which % list->size()];
  return static_cast<std::int32_t>(which % k.mesh.points.size());
}

double nudge_ulps(double x, int k) {
  const double towards = k > 0 ? HUGE_VAL : -HUGE_VAL;
  for (int i = 0; i < std::abs(k); ++i) {
    const double y = std::nextafter(x, towards);
    if (!std::isfinite(y)) break;
    x = y;
  }
  return x;
}

enum class Contract { None, BadTriangle, NullTarget, OtherTopology };

// The perturbations. Returns the contract breach asked for, if any.
Contract perturb(Bytes& in, Case& k, std::vector<int>& null_target) {
  Contract contract = Contract::None;
  vsdm::TetMesh& m = k.mesh;
  const int ops = in.u8() % 9;
  for (int op = 0; op < ops; ++op) {
    const std::uint8_t kind = in.u8();
    switch (kind % 16) {
      case 0: {  // radial about the outer centre
        const std::int32_t v = pick_vertex(in, k);
        const double d = delta_from(in, k.rt);
        m.points[v] = add(k.outer.c, scale(sub(m.points[v], k.outer.c), 1.0 + d));
        break;
      }
      case 1: {  // radial about a structure's centre
        const std::int32_t v = pick_vertex(in, k);
        const Spec& e = k.targets[in.u8() % k.targets.size()];
        const double d = delta_from(in, k.rt);
        m.points[v] = add(e.c, scale(sub(m.points[v], e.c), 1.0 + d));
        break;
      }
      case 2: {  // ulps
        const std::int32_t v = pick_vertex(in, k);
        for (double& x : m.points[v]) x = nudge_ulps(x, in.s8() / 8);
        break;
      }
      case 3: {  // flip a tet
        const std::size_t t = in.u16() % m.tets.size();
        std::swap(m.tets[t][2], m.tets[t][3]);
        break;
      }
      case 4: {  // non-finite
        const std::int32_t v = pick_vertex(in, k);
        const std::uint8_t b = in.u8();
        m.points[v][b % 3] = (b >> 2) % 3 == 0   ? std::numeric_limits<double>::quiet_NaN()
                             : (b >> 2) % 3 == 1 ? HUGE_VAL
                                                 : -HUGE_VAL;
        break;
      }
      case 5: {  // to level 1 + d of a target (often another structure's)
        const std::int32_t v = pick_vertex(in, k);
        const Spec& e = k.targets[in.u8() % k.targets.size()];
        const double d = delta_from(in, k.rt);
        const double l = level_d(e, m.points[v]);
        if (l > 0.0 && std::isfinite(l)) m.points[v] = add(e.c, scale(sub(m.points[v], e.c), (1.0 + d) / l));
        break;
      }
      case 6: {  // relabel a tet
        const std::size_t t = in.u16() % m.tets.size();
        static const std::int32_t labels[4] = {kBulk, kLabelA, kLabelB, kStray};
        m.labels[t] = labels[in.u8() % 4];
        break;
      }
      case 7: {  // corrupt a structure's triangles
        auto& tris = k.triangles[in.u8() % k.triangles.size()];
        const std::uint8_t how = in.u8();
        const std::uint16_t which = in.u16();
        if (tris.empty()) break;
        Triangle& t = tris[which % tris.size()];
        switch (how % 5) {
          case 0: std::swap(t[1], t[2]); break;
          case 1: tris.erase(tris.begin() + which % tris.size()); break;
          case 2: tris.push_back(t); break;
          case 3:
            t[how / 5 % 3] = (how & 0x80) ? -1 - in.u8() : static_cast<std::int32_t>(m.points.size() + in.u8());
            contract = Contract::BadTriangle;
            break;
          default: t[how / 5 % 3] = static_cast<std::int32_t>(in.u16() % m.points.size()); break;
        }
        break;
      }
      case 8: {  // onto another vertex
        const std::int32_t v = pick_vertex(in, k), w = pick_vertex(in, k);
        m.points[v] = m.points[w];
        break;
      }
      case 9: {  // jitter
        const std::int32_t v = pick_vertex(in, k);
        const double s = k.scale * std::pow(10.0, -(3.0 + in.u8() % 14));
        for (double& x : m.points[v]) x += s * in.frac();
        break;
      }
      case 10: {  // inflate or deflate a target
        Spec& e = k.targets[in.u8() % k.targets.size()];
        const std::uint8_t which = in.u8();
        const double d = delta_from(in, k.rt);
        for (int a = 0; a < 3; ++a)
          if (which % 4 == 3 || which % 4 == a) e.axes[a] *= 1.0 + d;
        break;
      }
      case 11: {  // shift a target
        Spec& e = k.targets[in.u8() % k.targets.size()];
        const std::uint8_t axis = in.u8();
        e.c[axis % 3] += delta_from(in, k.rt) * k.scale;
        break;
      }
      case 12: {  // a structure's labels
        auto& labels = k.labels[in.u8() % k.labels.size()];
        switch (in.u8() % 5) {
          case 0: labels.push_back(kBulk); break;
          case 1: labels = {kStray}; break;
          case 2: labels.clear(); break;
          case 3: labels.push_back(labels.empty() ? kLabelA : labels[0]); break;
          default: labels.push_back(labels.empty() || labels[0] != kLabelA ? kLabelA : kLabelB); break;
        }
        break;
      }
      case 13: {  // a rotation off orthonormal by a hair (may be refused)
        Spec& e = k.targets[in.u8() % k.targets.size()];
        const int e10 = 10 + in.u8() % 6;
        for (auto& row : e.r)
          for (double& x : row) x += in.frac() * std::pow(10.0, -e10);
        break;
      }
      case 14: {  // contracts
        const std::uint8_t b = in.u8();
        if (b & 1) {
          null_target.push_back(b >> 1);
          contract = Contract::NullTarget;
        } else {
          contract = Contract::OtherTopology;
        }
        break;
      }
      default: {  // a stray vertex in no tet
        Point3 p = m.points[pick_vertex(in, k)];
        const std::uint8_t b = in.u8();
        if (b & 1) p[b / 2 % 3] = std::numeric_limits<double>::quiet_NaN();
        else p = add(p, {k.scale, 0, 0});
        m.points.push_back(p);
        break;
      }
    }
  }
  return contract;
}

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
