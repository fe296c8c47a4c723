// The fallback of step m2 (not in the paper): when Eq. (1)'s sweeps stall
// with folded faces, the surface is mapped afresh by a map that is fold-free
// by construction (up to rounding), whatever the model's shape:
//
//   1. a face f0 is the outer face: its vertices go onto the unit circle
//      (an equilateral triangle about the origin), and every other vertex to
//      the mean of its neighbours, a sparse linear solve (Tutte's barycentric
//      embedding). A closed genus-0 manifold triangle surface without
//      repeated edges is a 3-connected planar graph, so with convex weights
//      and a convex outer face the solution is a planar straight-line
//      embedding: no triangle is folded (Tutte 1963; Floater 2003 for any
//      convex weights).
//   2. the plane onto the unit sphere by the inverse stereographic
//      projection of the scaled plane, u = (2 s p, s^2 |p|^2 - 1) /
//      (s^2 |p|^2 + 1). A face of the chord polyhedron is positive about the
//      centre iff its circumscribed cap is smaller than a hemisphere; for a
//      planar triangle with circumcentre m and radius r that is
//      s^2 (r^2 - |m|^2) < 1, and for f0 (whose cap is the outside of its
//      circle) s^2 > 1. So s is taken inside (1, 1 / sqrt(max_f (r^2 -
//      |m|^2))), near 1 / (the median vertex radius), which puts about half
//      the vertices on each side of the equator. With a bound of 1 or more
//      no s is sure to work and the census decides.
//   3. the sphere onto the target by its principal frame (affine, so a face's
//      orientation about the centre is kept: exact for spheres and
//      ellipsoids), then phi.
//
// Rounding can still fold the smallest triangles: Tutte's embedding
// shrinks a long thin tube (the one-tet-thick arm left where prepare cut a
// handle) geometrically along its length. So several outer faces are tried,
// spread over the surface by farthest-point sampling on the face graph (its
// extremities first: an arm's tip as f0 spreads the arm instead of
// shrinking it), and the exact census (mapping/surface/fold_test.h) decides:
// a candidate is kept only when no face is folded, and of those the one
// whose smallest area share (mapped over model) is largest.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "mapping/surface/msdm_stages.h"

namespace vsdm {
namespace {

// Faces spread over the surface: farthest-point sampling by breadth-first
// distance on the face graph (faces sharing an edge), starting from the
// face farthest from face 0 (an extremity).
std::vector<std::int32_t> spread_faces(const std::vector<Triangle>& tris, const SurfaceRings& rings,
                                       std::size_t count) {
  const std::size_t nf = tris.size();
  // Face neighbours through the 1-rings: two faces of R_v that share v and
  // another vertex share an edge.
  std::vector<std::vector<std::int32_t>> adj(nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const std::int32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
      for (const std::int32_t g : rings.faces(a)) {
        if (static_cast<std::size_t>(g) == f) continue;
        const Triangle& t = tris[g];
        if (t[0] == b || t[1] == b || t[2] == b) adj[f].push_back(g);
      }
    }
  // Breadth-first distances from s.
  auto distances = [&](std::int32_t s) {
    std::vector<std::int32_t> queue{s};
    std::vector<int> d(nf, std::numeric_limits<int>::max());
    d[s] = 0;
    for (std::size_t h = 0; h < queue.size(); ++h)
      for (const std::int32_t g : adj[queue[h]])
        if (d[g] == std::numeric_limits<int>::max()) {
          d[g] = d[queue[h]] + 1;
          queue.push_back(g);
        }
    return d;
  };
  auto farthest = [&](const std::vector<int>& d) {
    std::size_t best = 0;
    for (std::size_t f = 1; f < nf; ++f)
      if (d[f] > d[best]) best = f;
    return static_cast<std::int32_t>(best);
  };
  std::vector<std::int32_t> out{farthest(distances(0))};
  std::vector<int> dist = distances(out[0]);
  while (out.size() < std::min(count, nf)) {
    const std::int32_t f = farthest(dist);
    if (dist[f] == 0) break;
    out.push_back(f);
    const std::vector<int> d = distances(f);
    for (std::size_t g = 0; g < nf; ++g) dist[g] = std::min(dist[g], d[g]);
  }
  return out;
}

struct Candidate {
  std::int32_t face = -1;
  std::size_t folded = SIZE_MAX;
  double min_area_share = 0.0;
  double scale = 0.0;
  double bound = 0.0;  // max over the inner faces of r^2 - |m|^2 (binary64)
  std::string why;  // when it was passed over
  std::vector<Point3> x;
};

Candidate embed_with_outer_face(const SurfaceMapProblem& problem, std::int32_t f0) {
  Candidate c;
  c.face = f0;
  const std::size_t nv = problem.num_vertices();
  const Triangle& outer = problem.triangles[f0];
  std::vector<double> px(nv, 0.0), py(nv, 0.0);
  std::vector<std::int32_t> index(nv, -1);
  std::vector<std::uint8_t> fixed(nv, 0);
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * M_PI * k / 3.0;
    px[outer[k]] = std::cos(a);
    py[outer[k]] = std::sin(a);
    fixed[outer[k]] = 1;
  }
  std::int32_t n = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (!fixed[v]) index[v] = n++;
  if (n > 0) {
    // Uniform weights: the matrix is the graph Laplacian with the three outer
    // vertices eliminated, symmetric positive definite.
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd bx = Eigen::VectorXd::Zero(n), by = Eigen::VectorXd::Zero(n);
    for (std::size_t v = 0; v < nv; ++v) {
      if (fixed[v]) continue;
      const auto iv = static_cast<std::int32_t>(v);
      const IdRange nb = problem.rings.neighbours(iv);
      entries.emplace_back(index[v], index[v], static_cast<double>(nb.size()));
      for (const std::int32_t w : nb) {
        if (fixed[w]) {
          bx[index[v]] += px[w];
          by[index[v]] += py[w];
        } else {
          entries.emplace_back(index[v], index[w], -1.0);
        }
      }
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success) {
      c.why = "the Laplacian could not be factorised";
      return c;
    }
    const Eigen::VectorXd sx = solver.solve(bx), sy = solver.solve(by);
    for (std::size_t v = 0; v < nv; ++v)
      if (!fixed[v]) {
        px[v] = sx[index[v]];
        py[v] = sy[index[v]];
      }
  }
  // The bound on s: r^2 - |m|^2 of each inner face, as det[p, |p|^2] over
  // twice its signed area (independent of its orientation).
  double bound = -std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < problem.triangles.size(); ++f) {
    if (static_cast<std::int32_t>(f) == f0) continue;
    const Triangle& t = problem.triangles[f];
    double X[3], Y[3], Q[3];
    for (int k = 0; k < 3; ++k) {
      X[k] = px[t[k]];
      Y[k] = py[t[k]];
      Q[k] = X[k] * X[k] + Y[k] * Y[k];
    }
    const double twice_area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    const double det = X[0] * (Y[1] * Q[2] - Q[1] * Y[2]) - Y[0] * (X[1] * Q[2] - Q[1] * X[2]) +
                       Q[0] * (X[1] * Y[2] - Y[1] * X[2]);
    if (twice_area == 0.0) {
      c.why = "a triangle of the planar embedding is degenerate in binary64";
      return c;
    }
    bound = std::max(bound, det / twice_area);
  }
  c.bound = bound;
  std::vector<double> radius;
  for (std::size_t v = 0; v < nv; ++v)
    if (!fixed[v]) radius.push_back(std::sqrt(px[v] * px[v] + py[v] * py[v]));
  double log_s = 0.0;
  if (!radius.empty()) {
    std::nth_element(radius.begin(), radius.begin() + radius.size() / 2, radius.end());
    const double median = radius[radius.size() / 2];
    log_s = median > 0.0 ? -std::log(median) : 0.0;
  }
  // Inside (0, log_hi) by a tenth of its width on each side (log 1.1 above 0
  // when there is no upper bound). A bound of 1 or more (computed in
  // binary64, it is noise on the tiniest triangles of a shrunk arm) leaves
  // the median's scale, at least 1.1, to the exact census.
  if (bound > 0.0 && bound < 1.0) {
    const double log_hi = -0.5 * std::log(bound);
    log_s = std::clamp(log_s, 0.1 * log_hi, 0.9 * log_hi);
  } else {
    log_s = std::max(log_s, std::log(1.1));
  }
  const double s = std::exp(log_s);
  c.scale = s;

  const TargetSurface::Frame frame = problem.target.principal_frame();
  const std::array<Point3, 3>& e = frame.axis;
  const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                     e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  const double mirror = det < 0.0 ? -1.0 : 1.0;  // keep the orientation with a left-handed frame
  c.x.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const double qx = s * px[v], qy = s * py[v], q2 = qx * qx + qy * qy;
    const double u[3] = {2.0 * qx / (q2 + 1.0), 2.0 * qy / (q2 + 1.0), mirror * (q2 - 1.0) / (q2 + 1.0)};
    Point3 p = frame.centre;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) p[i] += frame.half_extent[k] * u[k] * e[k][i];
    c.x[v] = problem.target.project(p);
  }
  c.folded = problem.fold.count(c.x, problem.triangles);
  const std::vector<FaceShape> mapped = face_shapes(c.x, problem.triangles);
  const double mapped_total = total_area(mapped), model_total = total_area(problem.original);
  double share = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < mapped.size(); ++f)
    if (problem.original[f].area > 0.0)
      share = std::min(share, (mapped[f].area / mapped_total) / (problem.original[f].area / model_total));
  c.min_area_share = share;
  return c;
}

}  // namespace

void embed_convex(const SurfaceMapProblem& problem, std::vector<Point3>& x, const EmbeddingOptions& opt,
                  StageReport& report) {
  report.converged = false;
  if (std::any_of(problem.locked.begin(), problem.locked.end(), [](std::uint8_t f) { return f; })) {
    report.notes.push_back("not tried: the surface has locked vertices, which a new embedding would move");
    return;
  }
  if (problem.validator) {
    report.notes.push_back("not tried: a validator is asked in m2, and a new embedding moves every vertex at once");
    return;
  }
  if (!problem.fold.exact()) {
    report.notes.push_back("not tried: the target has no star centre, so the embedding could not be checked exactly");
    return;
  }
  Candidate best;
  for (const std::int32_t f0 : spread_faces(problem.triangles, problem.rings, opt.candidates)) {
    Candidate c = embed_with_outer_face(problem, f0);
    ++report.iterations;
    if (!c.why.empty()) {
      report.notes.push_back("outer face " + std::to_string(f0) + ": passed over, " + c.why);
      continue;
    }
    report.notes.push_back("outer face " + std::to_string(f0) + ": stereographic scale " + shortest_decimal(c.scale) +
                           (c.bound < 1.0 ? std::string() : " (no scale admitted by the binary64 bound " +
                                                                shortest_decimal(c.bound) + ")") +
                           ", " + std::to_string(c.folded) + " folded faces (exact), smallest area share " +
                           shortest_decimal(c.min_area_share));
    if (c.folded < best.folded || (c.folded == best.folded && c.min_area_share > best.min_area_share))
      best = std::move(c);
  }
  if (best.folded != 0) {
    report.notes.push_back(best.face < 0 ? "no outer face gave an embedding"
                                         : "no outer face gave a fold-free embedding (the fewest folded: " +
                                               std::to_string(best.folded) + ", outer face " +
                                               std::to_string(best.face) + "); m2's state is kept");
    return;
  }
  report.notes.push_back("kept outer face " + std::to_string(best.face));
  report.moves = x.size();
  x = std::move(best.x);
  report.converged = true;
}

}  // namespace vsdm
