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
// Only the faces of R_v change when v moves, and every face is in the 1-ring
// of its three corners, so E(y) - E(x_v) is a third of the change of E_s.
#include <algorithm>
#include <cmath>
#include <numeric>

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
      ranked.clear();
      for (std::size_t i = 0; i < trials.size(); ++i) {
        if (trials[i] == xv) continue;
        const double e = local_energy(v, trials[i], aw1);
        if (e < e0 - 1e-12 * e0) ranked.push_back({e, i});
      }
      std::sort(ranked.begin(), ranked.end());
      for (const auto& r : ranked) {
        const Point3& y = trials[r.second];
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
