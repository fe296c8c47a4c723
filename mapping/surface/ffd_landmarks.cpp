// Step m3 of mSDM: each feature vertex onto its landmark point by
// free-form deformation (section 2, Sederberg and Parry [11]).
//
// Around the landmark vertex v (at x_v, to go to q) a lattice of 4 x 4 x 4
// control points P_ijk spans the cube of half-size h centred at x_v; a point
// with lattice coordinates s in [0,1]^3 moves to
//
//   X(s) = sum_ijk B_i(s_0) B_j(s_1) B_k(s_2) P_ijk,  B_i the cubic Bernstein
//
// basis. Only the 8 interior control points move, so the boundary of the
// cube and everything outside it stay put. Their displacements are the
// least-norm ones that carry x_v by the step d (direct manipulation):
// dP_ijk = w_ijk d / sum w^2 with w_ijk = B_i B_j B_k at x_v. With the cube
// centred at x_v this is the smooth bump u(s) = d prod_a 4 s_a (1 - s_a),
// whose gradient is at most 2 |d| / h, so each step with |d| <= h/4 is a
// diffeomorphism of space (no foldover by the deformation itself). The
// moved vertices are projected back onto the target, and the last step
// sets x_v = q exactly. Far landmarks take several steps.
#include <algorithm>
#include <cmath>

#include "mapping/surface/msdm_stages.h"

namespace vsdm {
namespace {

double bernstein3(int i, double s) {
  const double t = 1.0 - s;
  switch (i) {
    case 0: return t * t * t;
    case 1: return 3.0 * s * t * t;
    case 2: return 3.0 * s * s * t;
    default: return s * s * s;
  }
}

double norm(const Point3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

void move_landmarks_ffd(const SurfaceMapProblem& problem, std::vector<Point3>& x, const FfdOptions& opt,
                        StageReport& report) {
  const std::size_t nv = problem.num_vertices();
  std::vector<std::pair<std::int32_t, Point3>> moves;
  for (const Landmark& l : problem.landmarks) {
    const std::int32_t v = l.vertex;
    const Point3 q = l.point;
    const double initial = norm({q[0] - x[v][0], q[1] - x[v][1], q[2] - x[v][2]});
    const double edge = problem.mean_edge(x);
    const double h_wanted = std::max(std::min(opt.lattice_scale * initial, opt.lattice_max_thickness * problem.target.thickness()),
                                     opt.lattice_min_edges * edge);
    for (int step = 0; step < 4096 && x[v] != q; ++step) {
      // The lattice must not hold a vertex that cannot move (another
      // landmark, a locked vertex): the deformation would tear there.
      double h = h_wanted;
      for (std::size_t u = 0; u < nv; ++u)
        if (static_cast<std::int32_t>(u) != v && (problem.locked[u] || problem.is_landmark[u])) {
          const double cheb = std::max({std::fabs(x[u][0] - x[v][0]), std::fabs(x[u][1] - x[v][1]),
                                        std::fabs(x[u][2] - x[v][2])});
          h = std::min(h, 0.95 * cheb);
        }
      h = std::max(h, 1.5 * edge);
      const Point3 full{q[0] - x[v][0], q[1] - x[v][1], q[2] - x[v][2]};
      const double len = norm(full);
      const double max_len = opt.max_step_share * h;
      const bool last = len <= max_len;
      const double k = last ? 1.0 : max_len / len;
      const Point3 d{k * full[0], k * full[1], k * full[2]};
      const Point3 lo{x[v][0] - h, x[v][1] - h, x[v][2] - h};
      // The interior control points' displacements (least norm, Hsu et al.).
      double w[4][4][4] = {};
      double ww = 0.0;
      for (int i = 1; i <= 2; ++i)
        for (int j = 1; j <= 2; ++j)
          for (int m = 1; m <= 2; ++m) {
            w[i][j][m] = bernstein3(i, 0.5) * bernstein3(j, 0.5) * bernstein3(m, 0.5);
            ww += w[i][j][m] * w[i][j][m];
          }
      moves.clear();
      for (std::size_t u = 0; u < nv; ++u) {
        const auto iu = static_cast<std::int32_t>(u);
        if (iu == v || problem.locked[u] || problem.is_landmark[u]) continue;
        const Point3& p = x[u];
        double s[3];
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          s[a] = (p[a] - lo[a]) / (2.0 * h);
          inside = inside && s[a] > 0.0 && s[a] < 1.0;
        }
        if (!inside) continue;
        double f = 0.0;
        for (int i = 1; i <= 2; ++i)
          for (int j = 1; j <= 2; ++j)
            for (int m = 1; m <= 2; ++m)
              f += bernstein3(i, s[0]) * bernstein3(j, s[1]) * bernstein3(m, s[2]) * w[i][j][m] / ww;
        moves.push_back({iu, problem.target.project({p[0] + f * d[0], p[1] + f * d[1], p[2] + f * d[2]})});
      }
      // The landmark vertex itself: f = 1 at the lattice centre.
      const Point3 target_v = last ? q : problem.target.project({x[v][0] + d[0], x[v][1] + d[1], x[v][2] + d[2]});
      moves.push_back({v, target_v});
      for (const auto& m : moves) {
        if (!problem.validator_accepts(m.first, m.second, x)) {
          ++report.refused_validator;
          continue;
        }
        x[m.first] = m.second;
        ++report.moves;
      }
      ++report.iterations;
      if (x[v] != target_v) break;  // the validator refused the landmark's own move
    }
    if (x[v] != q) {
      report.converged = false;
      report.notes.push_back("landmark of vertex " + std::to_string(v) + " did not reach its point");
    }
  }
}

}  // namespace vsdm
