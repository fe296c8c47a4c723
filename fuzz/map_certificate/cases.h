#pragma once
// The maps that fuzz/fuzz_map_certificate.cpp certifies: a layered ball,
// a Kuhn cube with box structures, placed in the world by the bytes, and
// the perturbations (moves, nudges, flips, relabels, NaN, corrupt
// triangles, hair-off rotations) and contract breaches the bytes choose.

#include "fuzz/map_certificate/oracle.h"

namespace mcfuzz {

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
inline Point3 ray_hit(const Spec& e, const Point3& c, const Point3& d) {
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

inline void push_tet(vsdm::TetMesh& m, Tet t, std::int32_t label) {
  if (orient(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) == Sign::Negative) std::swap(t[2], t[3]);
  m.tets.push_back(t);
  m.labels.push_back(label);
}

// The layered ball in the unit frame (centre 0, outer size 1). Structures
// 0 = A (the core), 1 = B (one prism).
inline void build_ball(Bytes& in, Case& k) {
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
inline void build_cube(Bytes& in, Case& k) {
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
inline void place(Case& k, const Point3& centre, double s) {
  for (Point3& p : k.mesh.points) p = add(centre, scale(p, s));
  auto move = [&](Spec& e) {
    e.c = add(centre, scale(e.c, s));
    for (double& x : e.axes) x *= s;
  };
  move(k.outer);
  for (Spec& e : k.targets) move(e);
  k.scale = s * std::max({k.outer.axes[0], k.outer.axes[1], k.outer.axes[2]});
}

inline Point3 centre_from(Bytes& in) {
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

inline double scale_from(Bytes& in) {
  const std::uint8_t s = in.u8();
  if (s == 0) return 1.0;
  return std::ldexp(1.0 + (s & 7) / 8.0, static_cast<int>(s >> 3) * 4 - 60);  // 2^-60 .. 2^64
}

inline double tolerance_from(Bytes& in) {
  switch (in.u8() % 8) {
    case 4: return 1e-6;
    case 5: return 1e-12;
    case 6: return 0.0;
    case 7: return 1e-3;
    default: return 1e-9;
  }
}

// A relative move: a few tolerances, around the threshold, or raw.
inline double delta_from(Bytes& in, double rt) {
  static const double factor[16] = {1.0,  -1.0, 0.999, -0.999, 1.001, -1.001, 0.5,   -0.5,
                                    2.0,  -2.0, 1e-3,  -1e-3,  1e3,   -1e3,   1e-6, 0.0};
  const std::uint8_t b = in.u8();
  const double base = rt > 0.0 ? rt : 1e-9;
  if (b & 0x80) return std::ldexp(static_cast<double>(in.s8()), -static_cast<int>(b & 0x3f));  // raw, tiny to large
  return factor[b % 16] * base;
}

// The vertex an op acts on: an OMS vertex, one of a structure, or any.
inline std::int32_t pick_vertex(Bytes& in, const Case& k) {
  const std::uint8_t kind = in.u8();
  const std::uint16_t which = in.u16();
  const std::vector<std::int32_t>* list = nullptr;
  if (kind % 4 == 0) list = &k.oms;
  else if (kind % 4 == 1 && !k.ims.empty()) list = &k.ims[0];
  else if (kind % 4 == 2 && k.ims.size() > 1) list = &k.ims[1];
  if (list != nullptr && !list->empty()) return (*list)[which % list->size()];
  return static_cast<std::int32_t>(which % k.mesh.points.size());
}

inline double nudge_ulps(double x, int k) {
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
inline Contract perturb(Bytes& in, Case& k, std::vector<int>& null_target) {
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

}  // namespace mcfuzz
