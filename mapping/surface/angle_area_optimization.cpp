// Step m4 of mSDM: the angle- and area-preserving mapping (section 2,
// Eqs. (2)-(6)), by the greedy algorithm the paper uses for E_v in section
// 3.2, on the surface: each vertex moved to the best of a few trial
// positions inside its 1-ring on the target, when that lowers E_s and folds
// nothing.
//
//   state: x, tau (the trial step, shrinking by step_decay per sweep),
//          a colouring of the vertices (no two neighbours share a colour)
//   per sweep:  A_w' = the mapped total area (Eq. (6) holds it fixed within
//               the sweep: a move changes it only to second order)
//     for each colour, in a random order:
//       for each vertex v of the colour (landmarks and locked skipped),
//       concurrently:
//         E(y) = sum_{p in R_v} (1 - mu_s) psi_s sum_d |theta_p^d(y) - theta_p^d|
//                               + mu_s |A_p(y) / A_w' - A_p / A_w|
//         trials y = phi(x_v + tau (x_n - x_v)) for each neighbour n and
//                    phi(x_v + tau (g_p - x_v)) for each 1-ring centroid g_p
//         rank the trials with E(y) < E(x_v)
//       then for each vertex of the colour, in id order: the first ranked
//       trial that folds no face of R_v (the exact test for star-shaped
//       targets) and that the validator accepts.
//   ends when a sweep at the smallest step moves nothing, or max_sweeps.
//
// The floor (issue 13): f(p) = min(area share ratio / area_floor, smallest
// corner-angle ratio / angle_floor) of a triangle, >= 1 above the floor.
// With m = min over R_v of min(f, 1): a trial is refused when its m is below
// the current one (no triangle pushed under the floor, none under it made
// worse); when the current m < 1, v is repaired instead: the trial with the
// largest m above the current one wins (E_s is not asked).
//
// Only the faces of R_v change when v moves, and every face is in the 1-ring
// of its three corners, so E(y) - E(x_v) is a third of the change of E_s.
// E(y) and the fold test of R_v read only v and its neighbours, none of
// which moves while v's colour is processed: the concurrent ranking (and
// the fold test of the best trials) gives what one vertex at a time would.
// The caller's validator may read any vertex (the pipeline's reads the tets
// around v), so it is asked in the sequential pass; the result does not
// depend on the number of threads.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "kernel/mesh/vertex_colouring.h"
#include "mapping/metrics/tet_quality.h"
#include "kernel/parallel/thread_pool.h"
#include "mapping/metrics/face_angles.h"
#include "mapping/surface/msdm_stages.h"

namespace vsdm {
namespace {

// The ranked candidates of one vertex: improving trials, best first, each
// with the result of its fold test.
struct Candidates {
  std::vector<Point3> y;
  std::vector<std::uint8_t> folds;
  bool repair = false;           // v is on a triangle below the floor
  std::size_t refused_floor = 0;  // trials that would break the floor
};

}  // namespace

void optimize_angle_area(const SurfaceMapProblem& problem, std::vector<Point3>& x, const AngleAreaOptions& opt,
                         double psi_s, Rng& rng, StageReport& report) {
  const std::size_t nv = problem.num_vertices();
  const double mu = opt.mu_s;
  const double aw0 = total_area(problem.original);

  // E restricted to R_v, with v at y.
  auto local_energy = [&](std::int32_t v, const Point3& y, double aw1) {
    double e = 0.0;
    for (const std::int32_t f : problem.rings.faces(v)) {
      const Triangle& t = problem.triangles[f];
      double a[3];
      const double area =
          0.5 * face_angles(t[0] == v ? y : x[t[0]], t[1] == v ? y : x[t[1]], t[2] == v ? y : x[t[2]], a);
      const FaceShape& o = problem.original[f];
      const double angle = std::fabs(a[0] - o.angle[0]) + std::fabs(a[1] - o.angle[1]) + std::fabs(a[2] - o.angle[2]);
      e += (1.0 - mu) * psi_s * angle + mu * std::fabs(area / aw1 - o.area / aw0);
    }
    return e;
  };

  // The ring's worst floor ratio, capped at 1 (see above).
  auto ring_floor = [&](std::int32_t v, const Point3& y, double aw1) {
    if (!(opt.area_floor > 0) && !(opt.angle_floor > 0)) return 1.0;
    double m = 1.0;
    for (const std::int32_t f : problem.rings.faces(v)) {
      const Triangle& t = problem.triangles[f];
      const FaceShape s =
          face_shape(t[0] == v ? y : x[t[0]], t[1] == v ? y : x[t[1]], t[2] == v ? y : x[t[2]]);
      m = std::min(m, triangle_floor_ratio(problem.original[f], aw0, s, aw1, opt.area_floor, opt.angle_floor));
    }
    return m;
  };

  // The colouring, first fit in a seeded random order of the movable vertices.
  std::vector<std::int32_t> movable;
  for (std::size_t v = 0; v < nv; ++v)
    if (!problem.locked[v] && !problem.is_landmark[v]) movable.push_back(static_cast<std::int32_t>(v));
  for (std::size_t i = movable.size(); i > 1; --i) std::swap(movable[i - 1], movable[rng.below(i)]);
  const VertexColouring colouring =
      colour_graph(nv, movable, [&](std::int32_t v) { return problem.rings.neighbours(v); });
  ThreadPool pool(opt.threads);
  std::vector<Candidates> cand;

  double tau = opt.step_start;
  report.converged = false;
  std::size_t sweep = 0;
  for (; sweep < opt.max_sweeps; ++sweep) {
    const double aw1 = total_area(face_shapes(x, problem.triangles));
    std::vector<std::size_t> order(colouring.colours());
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    std::size_t moved = 0;
    for (const std::size_t c : order) {
      const IdRange vs = colouring.colour(c);
      cand.resize(vs.size());
      pool.for_chunks(vs.size(), 16, [&](std::size_t b, std::size_t e) {
        std::vector<Point3> trials;
        std::vector<std::pair<double, std::size_t>> ranked;
        for (std::size_t i = b; i < e; ++i) {
          const std::int32_t v = vs.first[i];
          Candidates& out = cand[i];
          out.y.clear();
          out.folds.clear();
          const Point3 xv = x[v];
          const double e0 = local_energy(v, xv, aw1);
          trials.clear();
          for (const std::int32_t n : problem.rings.neighbours(v)) {
            const Point3& q = x[n];
            trials.push_back(problem.target.project(
                {xv[0] + tau * (q[0] - xv[0]), xv[1] + tau * (q[1] - xv[1]), xv[2] + tau * (q[2] - xv[2])}));
          }
          for (const std::int32_t f : problem.rings.faces(v)) {
            const Triangle& t = problem.triangles[f];
            Point3 g{};
            for (int k = 0; k < 3; ++k) g[k] = (x[t[0]][k] + x[t[1]][k] + x[t[2]][k]) / 3.0;
            trials.push_back(problem.target.project(
                {xv[0] + tau * (g[0] - xv[0]), xv[1] + tau * (g[1] - xv[1]), xv[2] + tau * (g[2] - xv[2])}));
          }
          // Below the floor: rank by the ring's worst floor ratio (largest
          // first); else by E_s, the floor as a constraint. The ring's floor
          // reads only v and its neighbours, which stay put for the colour.
          const double m0 = ring_floor(v, xv, aw1);
          out.repair = m0 < 1.0;
          out.refused_floor = 0;
          ranked.clear();
          for (std::size_t k = 0; k < trials.size(); ++k) {
            if (trials[k] == xv) continue;
            if (out.repair) {
              const double m = ring_floor(v, trials[k], aw1);
              if (m > m0 * (1 + 1e-9)) ranked.push_back({-m, k});
              continue;
            }
            const double en = local_energy(v, trials[k], aw1);
            if (!(en < e0 - 1e-12 * e0)) continue;
            if (ring_floor(v, trials[k], aw1) < m0) {
              ++out.refused_floor;
              continue;
            }
            ranked.push_back({en, k});
          }
          std::sort(ranked.begin(), ranked.end());
          // The fold tests up to the first trial that passes (usually the
          // one taken); the sequential pass tests the rest if it needs them.
          bool passed = false;
          for (const auto& r : ranked) {
            out.y.push_back(trials[r.second]);
            if (!passed) {
              out.folds.push_back(problem.ring_folds(v, out.y.back(), x));
              passed = !out.folds.back();
            }
          }
        }
      });
      // The validator, one vertex at a time in id order.
      for (std::size_t i = 0; i < vs.size(); ++i) {
        const std::int32_t v = vs.first[i];
        const Candidates& cv = cand[i];
        report.refused_floor += cv.refused_floor;
        for (std::size_t k = 0; k < cv.y.size(); ++k) {
          // R_v has not moved since the concurrent pass: its fold test stands.
          if (k < cv.folds.size() ? cv.folds[k] : problem.ring_folds(v, cv.y[k], x)) {
            ++report.refused_fold;
            continue;
          }
          if (!problem.validator_accepts(v, cv.y[k], x)) {
            ++report.refused_validator;
            continue;
          }
          x[v] = cv.y[k];
          ++moved;
          report.floor_moves += cv.repair;
          break;
        }
      }
    }
    report.moves += moved;
    if (moved == 0 && tau <= opt.step_min) {
      report.converged = true;
      ++sweep;
      break;
    }
    tau = std::max(opt.step_min, tau * opt.step_decay);
  }
  report.iterations = sweep;
  if (!report.converged)
    report.notes.push_back("stopped after max_sweeps = " + std::to_string(opt.max_sweeps) +
                           " sweeps with vertices still moving");
}

}  // namespace vsdm
