#pragma once
// Crushed balls for the tests of v9 and its region lift: the ball of a
// sphere whose mapped copy has crushed tets around a few interior vertices
// and crushed boundary triangles around a few boundary vertices, each
// crushed as far as the exact (GMP) oracle allows; the figures the tests
// compare, from mapping/metrics (independent of v9's own scores); the
// region lift's inputs (v9's per-tet model shares, mean ratios and scores);
// and its surfaces for the boundary sliding along the sphere (SphereSlides).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "kernel/exact/orientation.h"
#include "kernel/mesh/topology.h"
#include "mapping/metrics/surface_distortion.h"
#include "mapping/metrics/tet_quality.h"
#include "mapping/rng.h"
#include "mapping/target/sphere_target.h"
#include "mapping/volume/region_lift.h"
#include "tests/support/ball_mesh.h"
#include "tests/support/exact_oracle.h"

namespace vsdm::test {

inline std::size_t folded(const std::vector<Point3>& pts, const std::vector<Triangle>& tris, const Point3& centre) {
  const std::vector<std::uint8_t> f = oracle_folded(pts, tris, centre);
  return static_cast<std::size_t>(std::count(f.begin(), f.end(), 1));
}

inline bool ball_positive(const TetMesh& m, const MeshTopology& topo, std::int32_t v) {
  for (const std::int32_t t : topo.one_ball(v)) {
    const Tet& k = m.tets[t];
    if (rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) !=
        Sign::Positive)
      return false;
  }
  return true;
}

// Moves v from x towards y (then through f(p), e.g. a projection) as far as
// the exact oracle allows, by bisection on the share of the way: the ball
// ends barely positive (and, with `fold_ok`, no boundary triangle folds).
template <class F, class Ok>
inline void crush(TetMesh& m, const MeshTopology& topo, std::int32_t v, const Point3& y, F f, Ok ok) {
  const Point3 x = m.points[v];
  double lo = 0, hi = 1;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    m.points[v] = f(Point3{x[0] + mid * (y[0] - x[0]), x[1] + mid * (y[1] - x[1]), x[2] + mid * (y[2] - x[2])});
    (ball_positive(m, topo, v) && ok() ? lo : hi) = mid;
  }
  m.points[v] = f(Point3{x[0] + lo * (y[0] - x[0]), x[1] + lo * (y[1] - x[1]), x[2] + lo * (y[2] - x[2])});
}

// The smallest score min(rho / vf, (eta' / eta) / sf) over the tets, from
// the metrics (v9's floors by default).
inline double min_tet_score(const TetMesh& model, const TetMesh& mapped, double vf = 0.01, double sf = 0.1) {
  const std::vector<double> rho = volume_share_ratios(model, mapped);
  const std::vector<double> q1 = mean_ratios(mapped), q0 = mean_ratios(model);
  double s = INFINITY;
  for (std::size_t t = 0; t < rho.size(); ++t) s = std::min(s, std::min(rho[t] / vf, q1[t] / q0[t] / sf));
  return s;
}

inline double min_area_share(const TetMesh& model, const TetMesh& mapped, const std::vector<Triangle>& tris) {
  const TriangleRatios r = triangle_ratios(model.points, mapped.points, tris);
  return *std::min_element(r.area_share.begin(), r.area_share.end());
}

struct Crushed {
  BallMesh model, mapped;
  MeshTopology topo;
};

// A ball whose mapped copy has crushed tets around a few interior vertices
// and crushed boundary triangles around a few boundary vertices.
inline Crushed crushed_ball(const SphereTarget& s, int n, std::uint64_t seed) {
  Crushed c;
  c.model = sphere_ball(n, s);
  c.mapped = c.model;
  c.topo = MeshTopology::build(c.model.mesh);
  TetMesh& m = c.mapped.mesh;
  Rng rng(seed);
  const Point3 centre = s.centre();
  for (int k = 0; k < 12; ++k) {
    const auto v = static_cast<std::int32_t>(rng.below(m.points.size()));
    const std::vector<std::int32_t> link = link_vertices(m, c.topo, v);
    const Point3 y = m.points[link[rng.below(link.size())]];
    if (c.model.surface_of[v] < 0) {
      crush(m, c.topo, v, y, [](const Point3& p) { return p; }, [] { return true; });
    } else {
      crush(m, c.topo, v, y, [&](const Point3& p) { return s.project(p); },
            [&] { return folded(m.points, c.model.boundary, centre) == 0; });
    }
  }
  return c;
}


/// The region lift's inputs as v9 computes them: per tet its model volume
/// share and mean ratio and its score now (floors vf and sf), and one over
/// the mapped total volume.
struct V9Inputs {
  std::vector<double> share0, eta0, scores;
  double inv_total = 0;
};

inline V9Inputs v9_inputs(const TetMesh& model, const TetMesh& m, double vf = 0.01, double sf = 0.1) {
  V9Inputs s;
  double w0 = 0, w1 = 0;
  for (const Tet& k : model.tets) {
    const Point3 &a = model.points[k[0]], &b = model.points[k[1]], &c = model.points[k[2]], &d = model.points[k[3]];
    s.share0.push_back(signed_volume_approx(a, b, c, d));
    w0 += s.share0.back();
    s.eta0.push_back(mean_ratio_magnitude(a, b, c, d));
    w1 += signed_volume_approx(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]);
  }
  for (double& x : s.share0) x /= w0;
  s.inv_total = 1 / w1;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& k = m.tets[t];
    const Point3 &a = m.points[k[0]], &b = m.points[k[1]], &c = m.points[k[2]], &d = m.points[k[3]];
    s.scores.push_back(v9_tet_score(signed_volume_approx(a, b, c, d), s.inv_total, s.share0[t],
                                    mean_ratio_magnitude(a, b, c, d), s.eta0[t], vf, sf));
  }
  return s;
}

// The lift's surfaces for a crushed ball's boundary on its sphere, as v9
// builds them: triangle ids are places in c.model.boundary, a triangle's
// score is v9's (area share and corner angles against the model's, the
// mapped total held at its value now), a slide is accepted when the point
// is within 1e-12 x the radius of the sphere and every triangle around it
// is positive about the centre (filtered exact orientation). `refuse`, when
// given, refuses the vertices it holds whatever their place.
struct SphereSlides {
  const SphereTarget& sphere;
  const Crushed& c;
  const TetMesh& m;
  std::vector<std::vector<std::int32_t>> around;
  std::vector<FaceShape> shape0;
  double total0 = 0, total1 = 0;
  std::vector<std::int32_t> refuse;
  std::size_t accepts_asked = 0;

  SphereSlides(const SphereTarget& s, const Crushed& crushed, const TetMesh& mesh)
      : sphere(s), c(crushed), m(mesh), around(mesh.points.size()) {
    for (std::size_t f = 0; f < c.model.boundary.size(); ++f)
      for (const std::int32_t v : c.model.boundary[f]) around[v].push_back(static_cast<std::int32_t>(f));
    shape0 = face_shapes(c.model.mesh.points, c.model.boundary);
    total0 = total_area(shape0);
    total1 = total_area(face_shapes(m.points, c.model.boundary));
  }
  double score(std::int32_t f) const {
    const Triangle& t = c.model.boundary[f];
    return triangle_floor_ratio(shape0[f], total0, face_shape(m.points[t[0]], m.points[t[1]], m.points[t[2]]),
                                      total1, 0.01, 0.05);
  }
  double min_score() const {
    double s = INFINITY;
    for (std::size_t f = 0; f < c.model.boundary.size(); ++f) s = std::min(s, score(static_cast<std::int32_t>(f)));
    return s;
  }
  RegionLiftSurfaces surfaces() {
    RegionLiftSurfaces r;
    r.project = [this](std::int32_t, const Point3& p) { return sphere.project(p); };
    r.normal = [this](std::int32_t, const Point3& p) { return sphere.normal(p); };
    r.triangles = [this](std::int32_t v, std::vector<std::int32_t>& out) {
      out.insert(out.end(), around[v].begin(), around[v].end());
    };
    r.score = [this](std::int32_t f) { return score(f); };
    r.accept = [this](std::int32_t v) {
      ++accepts_asked;
      if (std::find(refuse.begin(), refuse.end(), v) != refuse.end()) return false;
      if (!(sphere.distance(m.points[v]) <= 1e-12 * sphere.size())) return false;
      for (const std::int32_t f : around[v]) {
        const Triangle& t = c.model.boundary[f];
        if (orientation(sphere.centre(), m.points[t[0]], m.points[t[1]], m.points[t[2]]) != Sign::Positive)
          return false;
      }
      return true;
    };
    for (std::size_t f = 0; f < c.model.boundary.size(); ++f)
      r.seeds.push_back({score(static_cast<std::int32_t>(f)), static_cast<std::int32_t>(f), c.model.boundary[f]});
    return r;
  }
};

// Per vertex: 1 inside, 2 on the boundary (it slides), or 0 for both when
// `slide` is false (the lift over the free vertices alone).
inline std::vector<std::uint8_t> roles(const Crushed& c, bool slide) {
  std::vector<std::uint8_t> r(c.model.surface_of.size());
  for (std::size_t v = 0; v < r.size(); ++v) r[v] = c.model.surface_of[v] < 0 ? 1 : slide ? 2 : 0;
  return r;
}

}  // namespace vsdm::test
