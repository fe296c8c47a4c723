// Step m4 of mSDM: the angle- and area-preserving mapping (section 2,
// Eqs. (2)-(6)), by the greedy algorithm the paper uses for E_v in section
// 3.2, on the surface: vertices in random order, each moved to the best of
// a few trial positions inside its 1-ring on the target, when that lowers
// E_s and folds nothing.
//
//   state: x, tau (the trial step, shrinking by step_decay per sweep)
//   per sweep:  A_w' = the mapped total area (Eq. (6) holds it fixed within
//               the sweep: a move changes it only to second order)
//     for v in a random permutation (landmarks and locked vertices skipped):
//       E(y) = sum_{p in R_v} (1 - mu_s) psi_s sum_d |theta_p^d(y) - theta_p^d|
//                             + mu_s |A_p(y) / A_w' - A_p / A_w|
//       trials y = phi(x_v + tau (x_n - x_v)) for each neighbour n and
//                  phi(x_v + tau (g_p - x_v)) for each 1-ring centroid g_p
//       take the lowest E(y) < E(x_v) whose 1-ring has no folded face (the
//       exact test for star-shaped targets) and that the validator accepts.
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
#include <algorithm>
#include <cmath>
#include <numeric>

#include "mapping/metrics/tet_quality.h"
#include "mapping/surface/msdm_stages.h"

namespace vsdm {

void optimize_angle_area(const SurfaceMapProblem& problem, std::vector<Point3>& x, const AngleAreaOptions& opt,
                         double psi_s, Rng& rng, StageReport& report) {
  const std::size_t nv = problem.num_vertices();
  const double mu = opt.mu_s;
  const double aw0 = total_area(problem.original);
  std::vector<std::int32_t> order(nv);
  std::iota(order.begin(), order.end(), 0);
  std::vector<Point3> trials;
  std::vector<std::pair<double, std::size_t>> ranked;

  // E restricted to R_v, with v at y.
  auto local_energy = [&](std::int32_t v, const Point3& y, double aw1) {
    double e = 0.0;
    for (const std::int32_t f : problem.rings.faces(v)) {
      const Triangle& t = problem.triangles[f];
      const FaceShape s =
          face_shape(t[0] == v ? y : x[t[0]], t[1] == v ? y : x[t[1]], t[2] == v ? y : x[t[2]]);
      const FaceShape& o = problem.original[f];
      const double angle = std::fabs(s.angle[0] - o.angle[0]) + std::fabs(s.angle[1] - o.angle[1]) +
                           std::fabs(s.angle[2] - o.angle[2]);
      e += (1.0 - mu) * psi_s * angle + mu * std::fabs(s.area / aw1 - o.area / aw0);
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

  double tau = opt.step_start;
  report.converged = false;
  std::size_t sweep = 0;
  for (; sweep < opt.max_sweeps; ++sweep) {
    const double aw1 = total_area(face_shapes(x, problem.triangles));
    // Fisher-Yates with the seeded generator.
    for (std::size_t i = nv; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    std::size_t moved = 0;
    for (const std::int32_t v : order) {
      if (problem.locked[v] || problem.is_landmark[v]) continue;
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
        for (int i = 0; i < 3; ++i) g[i] = (x[t[0]][i] + x[t[1]][i] + x[t[2]][i]) / 3.0;
        trials.push_back(problem.target.project(
            {xv[0] + tau * (g[0] - xv[0]), xv[1] + tau * (g[1] - xv[1]), xv[2] + tau * (g[2] - xv[2])}));
      }
      // Below the floor: rank by the ring's worst floor ratio (largest
      // first); else by E_s, the floor as a constraint.
      const double m0 = ring_floor(v, xv, aw1);
      const bool repair = m0 < 1.0;
      ranked.clear();
      for (std::size_t i = 0; i < trials.size(); ++i) {
        if (trials[i] == xv) continue;
        if (repair) {
          const double m = ring_floor(v, trials[i], aw1);
          if (m > m0 * (1 + 1e-9)) ranked.push_back({-m, i});
          continue;
        }
        const double e = local_energy(v, trials[i], aw1);
        if (e < e0 - 1e-12 * e0) ranked.push_back({e, i});
      }
      std::sort(ranked.begin(), ranked.end());
      for (const auto& r : ranked) {
        const Point3& y = trials[r.second];
        if (!repair && ring_floor(v, y, aw1) < m0) {
          ++report.refused_floor;
          continue;
        }
        if (problem.ring_folds(v, y, x)) {
          ++report.refused_fold;
          continue;
        }
        if (!problem.validator_accepts(v, y, x)) {
          ++report.refused_validator;
          continue;
        }
        x[v] = y;
        ++moved;
        report.floor_moves += repair;
        break;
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
