// The mSDM pipeline (section 2): input checks, the four stages in order, and
// the census and figures after each stage, in one place.
#include "mapping/surface/msdm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "kernel/mesh/surface_topology.h"
#include "mapping/surface/msdm_stages.h"

namespace vsdm {
namespace {

double dist(const Point3& a, const Point3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

bool check_genus0_surface(const std::vector<Point3>& points, const std::vector<Triangle>& triangles) {
  if (triangles.empty()) throw SurfaceInputError("the surface has no triangle");
  for (std::size_t v = 0; v < points.size(); ++v)
    for (const double x : points[v])
      if (!std::isfinite(x)) throw SurfaceInputError("vertex " + std::to_string(v) + " has a non-finite coordinate");
  std::vector<std::uint8_t> used(points.size(), 0);
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (const std::int32_t v : triangles[f]) {
      if (v < 0 || static_cast<std::size_t>(v) >= points.size())
        throw SurfaceInputError("triangle " + std::to_string(f) + " names vertex " + std::to_string(v) + " of " +
                                std::to_string(points.size()));
      used[v] = 1;
    }
  for (std::size_t v = 0; v < points.size(); ++v)
    if (!used[v])
      throw SurfaceInputError("vertex " + std::to_string(v) +
                              " is in no triangle (mSDM maps surfaces; remove unused vertices first)");
  const SurfaceTopology topo = analyze_surface(triangles);
  if (!topo.is_sphere()) {
    std::string why;
    if (topo.components.size() != 1) why += std::to_string(topo.components.size()) + " components; ";
    if (topo.boundary_edges) why += std::to_string(topo.boundary_edges) + " boundary edges (not closed); ";
    if (topo.nonmanifold_edges) why += std::to_string(topo.nonmanifold_edges) + " non-manifold edges; ";
    if (topo.nonmanifold_vertices) why += std::to_string(topo.nonmanifold_vertices) + " non-manifold vertices; ";
    if (topo.misoriented_edges)
      why += std::to_string(topo.misoriented_edges) + " edges traversed the same way by both faces (inconsistent "
                                                      "orientation); ";
    why += "Euler characteristic " + std::to_string(topo.euler());
    if (topo.components.size() == 1 && topo.components[0].genus > 0)
      why += " (genus " + std::to_string(topo.components[0].genus) + ")";
    throw SurfaceInputError("the surface is not one closed genus-0 surface (a sphere): " + why +
                            "; mSDM maps genus-0 surfaces only");
  }
  // Orientation by the enclosed volume (binary64; far from zero for any
  // surface worth mapping, so its sign is not in doubt).
  Point3 lo = points[triangles[0][0]], hi = lo;
  for (const Point3& p : points)
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  const Point3 o{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  double volume6 = 0.0;
  for (const Triangle& t : triangles) {
    const Point3 a{points[t[0]][0] - o[0], points[t[0]][1] - o[1], points[t[0]][2] - o[2]};
    const Point3 b{points[t[1]][0] - o[0], points[t[1]][1] - o[1], points[t[1]][2] - o[2]};
    const Point3 c{points[t[2]][0] - o[0], points[t[2]][1] - o[1], points[t[2]][2] - o[2]};
    volume6 += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
               a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  const double diag = dist(lo, hi);
  if (!(std::fabs(volume6) > 1e-9 * diag * diag * diag))
    throw SurfaceInputError("the surface encloses (almost) no volume: its orientation is undefined");
  return volume6 < 0.0;
}

SurfaceMapProblem::SurfaceMapProblem(const std::vector<Point3>& model_points, std::vector<Triangle> outward,
                                     const TargetSurface& t, const MsdmConstraints& c)
    : target(t), model(model_points), triangles(std::move(outward)), rings(model_points.size(), triangles),
      original(face_shapes(model_points, triangles)), fold(t), locked(c.locked),
      is_landmark(model_points.size(), 0), validator(c.validator) {
  const std::size_t nv = model.size();
  if (locked.empty()) locked.assign(nv, 0);
  if (locked.size() != nv)
    throw SurfaceInputError("locked flags: " + std::to_string(locked.size()) + " for " + std::to_string(nv) +
                            " vertices");
  for (const Landmark& l : c.landmarks) {
    if (l.vertex < 0 || static_cast<std::size_t>(l.vertex) >= nv)
      throw SurfaceInputError("landmark vertex " + std::to_string(l.vertex) + " does not exist (the surface has " +
                              std::to_string(nv) + " vertices)");
    for (const double x : l.point)
      if (!std::isfinite(x))
        throw SurfaceInputError("landmark of vertex " + std::to_string(l.vertex) + ": non-finite point");
    if (is_landmark[l.vertex]) throw SurfaceInputError("vertex " + std::to_string(l.vertex) + " has two landmarks");
    if (locked[l.vertex])
      throw SurfaceInputError("vertex " + std::to_string(l.vertex) + " is both locked and a landmark");
    is_landmark[l.vertex] = 1;
    landmarks.push_back({l.vertex, t.project(l.point)});
  }
  double sum = 0.0;
  std::size_t n = 0;
  for (const Triangle& f : triangles)
    for (int i = 0; i < 3; ++i) {
      sum += dist(model[f[i]], model[f[(i + 1) % 3]]);
      ++n;
    }
  model_mean_edge = n ? sum / static_cast<double>(n) : 0.0;
}

bool SurfaceMapProblem::ring_folds(std::int32_t v, const Point3& y, const std::vector<Point3>& x) const {
  for (const std::int32_t f : rings.faces(v)) {
    const Triangle& t = triangles[f];
    const Point3& a = t[0] == v ? y : x[t[0]];
    const Point3& b = t[1] == v ? y : x[t[1]];
    const Point3& c = t[2] == v ? y : x[t[2]];
    if (fold.folded(a, b, c)) return true;
  }
  return false;
}

double SurfaceMapProblem::mean_edge(const std::vector<Point3>& x) const {
  double sum = 0.0;
  for (const Triangle& f : triangles)
    for (int i = 0; i < 3; ++i) sum += dist(x[f[i]], x[f[(i + 1) % 3]]);
  return triangles.empty() ? 0.0 : sum / (3.0 * static_cast<double>(triangles.size()));
}

MsdmResult run_msdm(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                    const TargetSurface& target, const MsdmConstraints& constraints, const MsdmOptions& options) {
  MsdmResult result;
  result.reversed_orientation = check_genus0_surface(points, triangles);
  std::vector<Triangle> outward = triangles;
  if (result.reversed_orientation)
    for (Triangle& t : outward) std::swap(t[1], t[2]);
  SurfaceMapProblem problem(points, std::move(outward), target, constraints);
  for (std::size_t v = 0; v < points.size(); ++v)
    if (problem.locked[v] && !(target.distance(points[v]) <= 1e-9 * target.size()))
      throw SurfaceInputError("locked vertex " + std::to_string(v) + " is not on the target (distance " +
                              shortest_decimal(target.distance(points[v])) + ")");
  result.landmarks = problem.landmarks;
  const double psi_s = options.m4.psi_s > 0.0 ? options.m4.psi_s : default_psi_s(triangles.size());
  result.psi_s = psi_s;
  Rng rng(options.seed);
  std::vector<Point3> x = points;

  // The one place where a stage's result is measured: census, figures,
  // distances. Returns the number of folded faces.
  auto finish = [&](StageReport& r, std::chrono::steady_clock::time_point t0) {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.folds = problem.fold.census(x, problem.triangles);
    r.distortion = measure_distortion(problem.original, x, problem.triangles, options.m4.mu_s, psi_s);
    double dmax = 0.0;
    for (const Point3& p : x) dmax = std::max(dmax, target.distance(p));
    r.max_distance = dmax / target.size();
    double lmax = 0.0;
    for (const Landmark& l : problem.landmarks) lmax = std::max(lmax, dist(x[l.vertex], l.point));
    r.landmark_max_error = lmax / target.size();
    result.stages.push_back(r);
    if (options.on_stage) options.on_stage(result.stages.back());
    return r.folds.folded();
  };
  auto stop = [&](const std::string& why) {
    result.failure = why;
    result.fold_free = false;
    result.points = x;
    return result;
  };

  {
    StageReport r;
    r.name = "m1";
    r.title = "SDM fit (competitive learning)";
    const auto t0 = std::chrono::steady_clock::now();
    sdm_fit(problem, x, options.m1, rng, r);
    finish(r, t0);
  }
  {
    StageReport r;
    r.name = "m2";
    r.title = "foldover removal (Eq. 1)";
    const auto t0 = std::chrono::steady_clock::now();
    if (!constraints.validate_m2) problem.validator = nullptr;
    remove_foldovers(problem, x, options.m2, false, r);
    problem.validator = constraints.validator;
    if (!constraints.validate_m2) r.notes.push_back("the caller's validator is not asked in m2 (validate_m2 off)");
    const std::size_t left = finish(r, t0);
    if (left > 0) {
      const std::string m2_failure =
          "m2 left " + std::to_string(left) + " folded faces after " + std::to_string(r.iterations) + " sweeps";
      if (!options.m2_embedding.enabled) return stop(m2_failure);
      // Eq. (1) has stalled in a folded state (a long thin arm crumpled onto
      // itself is a fixed point of the centroid sweeps): the surface afresh
      // by a map that is fold-free by construction.
      StageReport e;
      e.name = "m2 embedding";
      e.title = "convex-combination embedding (Tutte), m2 having stalled";
      const auto t1 = std::chrono::steady_clock::now();
      if (!constraints.validate_m2) problem.validator = nullptr;
      embed_convex(problem, x, options.m2_embedding, e);
      problem.validator = constraints.validator;
      const std::size_t still = finish(e, t1);
      if (still > 0) {
        std::string why = e.notes.empty() ? std::string() : e.notes.back();
        return stop(m2_failure + "; the convex-combination embedding did not help (" + why + ")");
      }
    }
  }
  if (!problem.landmarks.empty()) {
    StageReport r;
    r.name = "m3";
    r.title = "landmarks by free-form deformation";
    const auto t0 = std::chrono::steady_clock::now();
    move_landmarks_ffd(problem, x, options.m3, r);
    if (finish(r, t0) > 0) {
      StageReport r2;
      r2.name = "m2 after m3";
      r2.title = "foldover removal with the landmarks fixed (Eq. 1)";
      const auto t1 = std::chrono::steady_clock::now();
      remove_foldovers(problem, x, options.m2, true, r2);
      if (finish(r2, t1) > 0)
        return stop("m2 after m3 left " + std::to_string(result.stages.back().folds.folded()) + " folded faces");
    }
  }
  if (options.run_m4) {
    StageReport r;
    r.name = "m4";
    r.title = "angle- and area-preserving optimisation (Eqs. 2-6)";
    const auto t0 = std::chrono::steady_clock::now();
    optimize_angle_area(problem, x, options.m4, psi_s, rng, r);
    if (finish(r, t0) > 0)
      return stop("m4 ended with " + std::to_string(result.stages.back().folds.folded()) + " folded faces (a bug: "
                  "its moves keep the 1-rings fold-free)");
  }
  result.fold_free = true;
  result.points = std::move(x);
  return result;
}

}  // namespace vsdm
