// Step m2 of mSDM: foldover removal (section 2, Eq. (1), after Athanasiadis
// et al. [1]). Every free vertex moves to the projection of the
// area-weighted centroid of its 1-ring's triangles,
//
//   v = phi( sum_{p in R_v} A_p g_p / sum_{p in R_v} A_p ),           (1)
//
// all vertices at once from the same state (a Jacobi sweep), "applied to
// all vertices and repeated until all foldovers are removed": the paper
// warns that moving only the vertices of folded patches degenerates their
// neighbours. The foldover count before each sweep is the exact test for a
// star-shaped target (mapping/surface/fold_test.h).
#include <cmath>
#include <cstdint>

#include "mapping/surface/msdm_stages.h"

namespace vsdm {

void remove_foldovers(const SurfaceMapProblem& problem, std::vector<Point3>& x, const FoldRemovalOptions& opt,
                      bool landmarks_fixed, StageReport& report) {
  const std::size_t nv = problem.num_vertices();
  std::vector<Point3> next(nv);
  report.converged = false;
  std::size_t sweep = 0, best = SIZE_MAX, best_sweep = 0;
  for (;; ++sweep) {
    const std::size_t folded = problem.fold.count(x, problem.triangles);
    if (folded == 0) {
      report.converged = true;
      break;
    }
    if (folded < best) {
      best = folded;
      best_sweep = sweep;
    }
    if (sweep == opt.max_sweeps) {
      report.notes.push_back(std::to_string(folded) + " folded faces remain after " + std::to_string(sweep) +
                             " sweeps (max_sweeps)");
      break;
    }
    if (sweep - best_sweep >= opt.stall_sweeps) {
      report.notes.push_back(std::to_string(folded) + " folded faces remain; no new low for " +
                             std::to_string(opt.stall_sweeps) + " sweeps (the lowest was " + std::to_string(best) +
                             " after " + std::to_string(best_sweep) + " sweeps)");
      break;
    }
    for (std::size_t v = 0; v < nv; ++v) {
      const auto iv = static_cast<std::int32_t>(v);
      if (problem.locked[v] || (landmarks_fixed && problem.is_landmark[v])) continue;
      double w = 0.0;
      Point3 acc{0.0, 0.0, 0.0}, plain{0.0, 0.0, 0.0};
      for (const std::int32_t f : problem.rings.faces(iv)) {
        const Triangle& t = problem.triangles[f];
        const Point3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
        const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double s[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double n[3] = {u[1] * s[2] - u[2] * s[1], u[2] * s[0] - u[0] * s[2], u[0] * s[1] - u[1] * s[0]};
        const double area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int i = 0; i < 3; ++i) {
          const double g = (a[i] + b[i] + c[i]) / 3.0;
          acc[i] += area * g;
          plain[i] += g;
        }
        w += area;
      }
      Point3 centroid;
      if (w > 0.0) {
        centroid = {acc[0] / w, acc[1] / w, acc[2] / w};
      } else {
        // Every triangle around v is degenerate: the plain mean of centroids.
        const double k = static_cast<double>(problem.rings.faces(iv).size());
        centroid = {plain[0] / k, plain[1] / k, plain[2] / k};
      }
      next[v] = problem.target.project(centroid);
    }
    for (std::size_t v = 0; v < nv; ++v) {
      const auto iv = static_cast<std::int32_t>(v);
      if (problem.locked[v] || (landmarks_fixed && problem.is_landmark[v])) continue;
      if (next[v] == x[v]) continue;
      if (!problem.validator_accepts(iv, next[v], x)) {
        ++report.refused_validator;
        continue;
      }
      x[v] = next[v];
      ++report.moves;
    }
  }
  report.iterations = sweep;
}

}  // namespace vsdm
