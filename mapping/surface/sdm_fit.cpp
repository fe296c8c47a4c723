// Step m1 of mSDM: the original SDM fit (section 2, ref. [10]), competitive
// learning of the model's vertices on random control points of the target.
//
//   state: x (vertex positions), t (control points so far), T (their number)
//   for t = 0 .. T-1:
//     sigma(t) = (s0^-2 + (t / T) (s1^-2 - s0^-2))^-1/2  neighbourhood, in edges,
//                s0 = neighbourhood_start sqrt(vertices), s1 = neighbourhood_end
//     eps(t)   = eps0 (eps1 / eps0)^(log(s0 / sigma) / log(s0 / s1))  learning rate
//     p        = a random target point, uniform by area (or a landmark point)
//     w        = the vertex nearest p (or that landmark's feature vertex)
//     for every vertex i at most 2.5 sigma edges from w (breadth first):
//       x_i += eps exp(-d(i, w)^2 / (2 sigma^2)) (p - x_w)
//   finally every vertex goes onto the target: x_i = phi(x_i).
// The paper repeats "until all vertices are not moved"; here the number of
// control points is fixed and the learning rate decays to eps1, and the
// report gives the mean step over the last 1% of them (typically 1e-5 to
// 1e-4 of the target size).
//
// The neighbours move along the winner's pull p - x_w (the SDM rule), not
// each towards p (Kohonen's rule): Kohonen's rule contracts a wide
// neighbourhood onto p, so the early, wide steps crush the model and it
// re-emerges with either orientation (mirrored maps were common in our
// tests); the translation keeps the model's local shape and orientation.
// With the wide start (sigma ~ half the edge diameter) the model first moves
// and inflates as a whole, and non-star-shaped models (a C-shaped, bent,
// bumpy test surface) unfold instead of being pressed onto the target
// through themselves, which left maps of degree 0 with a narrow start.
//
// The nearest vertex comes from a MovingPointGrid updated after each move,
// so a query stays a few cells' work however far the vertices travel.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mapping/surface/moving_point_grid.h"
#include "mapping/target/principal_axes.h"
#include "mapping/surface/msdm_stages.h"

namespace vsdm {
namespace {

// The model's initial placement: its principal frame (area-weighted PCA)
// onto the target's, each principal direction scaled so that the model spans
// 80% of the target's half extent along it, centred on the target's centre
// (its star centre when known). The frame map is a rotation (an axis is
// flipped when the two frames differ in handedness) and the scales are
// positive, so the orientation is kept.
//
// Which model axis goes onto which target axis: of the six assignments, the
// one of least cost = rotation angle (radians) + 4 x the scaling's
// anisotropy (the sum over the axes of |log ratio - mean log ratio|, ratio =
// target extent / model extent). vSDM maps a surface from where it lies
// among the tets around it (steps v1 and v5), and in v5 the target is fitted
// to that very surface, so the right assignment is the identity. Matching
// "largest spread onto largest extent" alone swapped two axes whenever two
// extents were close (a brain's width and length differ by ~4%, and the
// area-weighted PCA here and the vertex PCA of the fitted target order them
// differently): the surface was placed a quarter turn away from its tets,
// and the shell around it tangled (a TetGen head with the brain inside:
// 112k of 371k tets inverted after v6). With the weight 4, a quarter turn
// (pi/2) is taken over no turn only when it makes the scaling more
// anisotropic by less than pi/8 in log ratio, about 20% in extent, so a
// surface placed anywhere still goes long axis onto long axis.
std::array<Point3, 3> place_axes(const TargetSurface::Frame& m, const TargetSurface::Frame& t,
                                 std::array<double, 3>& extents) {
  auto dot = [](const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto det = [](const std::array<Point3, 3>& a) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  // A target with no preferred directions (equal extents: a sphere) takes
  // the model's own axes, so the model is not rotated at all.
  const double emax = std::max({t.half_extent[0], t.half_extent[1], t.half_extent[2]});
  const double emin = std::min({t.half_extent[0], t.half_extent[1], t.half_extent[2]});
  if (emax - emin <= 1e-9 * emax) {
    extents = t.half_extent;
    return m.axis;
  }
  std::array<int, 3> perm{0, 1, 2};
  std::stable_sort(perm.begin(), perm.end(), [&](int a, int b) { return t.half_extent[a] > t.half_extent[b]; });
  std::array<Point3, 3> best_axis{};
  double best_cost = std::numeric_limits<double>::infinity();
  // The extent-sorted assignment first, so that it wins ties.
  std::array<int, 3> p = perm;
  std::sort(p.begin(), p.end());
  std::vector<std::array<int, 3>> candidates{perm};
  do {
    if (p != perm) candidates.push_back(p);
  } while (std::next_permutation(p.begin(), p.end()));
  for (const std::array<int, 3>& c : candidates) {
    std::array<Point3, 3> axis{t.axis[c[0]], t.axis[c[1]], t.axis[c[2]]};
    // Each target axis signed to agree with the model's (a PCA axis has no
    // sign), and when the handedness differs, the axis that agrees least
    // flipped back: the rotation nearest the identity for this assignment.
    for (int k = 0; k < 3; ++k)
      if (dot(axis[k], m.axis[k]) < 0.0)
        for (double& v : axis[k]) v = -v;
    if (det(m.axis) * det(axis) < 0.0) {
      int worst = 0;
      for (int k = 1; k < 3; ++k)
        if (std::fabs(dot(axis[k], m.axis[k])) < std::fabs(dot(axis[worst], m.axis[worst]))) worst = k;
      for (double& v : axis[worst]) v = -v;
    }
    // R = sum_k axis_k m_k^T; trace R = sum_k axis_k . m_k.
    const double trace = dot(axis[0], m.axis[0]) + dot(axis[1], m.axis[1]) + dot(axis[2], m.axis[2]);
    const double angle = std::acos(std::clamp((trace - 1.0) / 2.0, -1.0, 1.0));
    double logs[3], mean = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double e = t.half_extent[c[k]];
      logs[k] = m.half_extent[k] > 0.0 && e > 0.0 ? std::log(e / m.half_extent[k]) : 0.0;
      mean += logs[k] / 3.0;
    }
    const double anisotropy = std::fabs(logs[0] - mean) + std::fabs(logs[1] - mean) + std::fabs(logs[2] - mean);
    const double cost = angle + 4.0 * anisotropy;
    if (cost < best_cost) {
      best_cost = cost;
      best_axis = axis;
      extents = {t.half_extent[c[0]], t.half_extent[c[1]], t.half_extent[c[2]]};
    }
  }
  return best_axis;
}

void place_model(const SurfaceMapProblem& problem, std::vector<Point3>& x) {
  const TargetSurface::Frame m = principal_axes(x, problem.triangles);
  TargetSurface::Frame t = problem.target.principal_frame();
  t.axis = place_axes(m, t, t.half_extent);
  double scale[3];
  for (int k = 0; k < 3; ++k) scale[k] = m.half_extent[k] > 0.0 ? 0.8 * t.half_extent[k] / m.half_extent[k] : 1.0;
  for (Point3& p : x) {
    const Point3 d{p[0] - m.centre[0], p[1] - m.centre[1], p[2] - m.centre[2]};
    Point3 q = t.centre;
    for (int k = 0; k < 3; ++k) {
      const double c = scale[k] * (d[0] * m.axis[k][0] + d[1] * m.axis[k][1] + d[2] * m.axis[k][2]);
      for (int i = 0; i < 3; ++i) q[i] += c * t.axis[k][i];
    }
    p = q;
  }
}

}  // namespace

void sdm_fit(const SurfaceMapProblem& problem, std::vector<Point3>& x, const SdmOptions& opt, Rng& rng,
             StageReport& report) {
  const std::size_t nv = problem.num_vertices();
  const bool any_locked = std::any_of(problem.locked.begin(), problem.locked.end(), [](std::uint8_t f) { return f; });
  if (any_locked) report.notes.push_back("locked vertices: the model is fitted from where it is (no placement)");
  else place_model(problem, x);

  // The learning runs on a breadth-first renumbering of the vertices: each
  // update touches a graph neighbourhood, and in that order it is a compact
  // range of memory (vertex orders from tet meshes are spatially random; this
  // halves the time of m1 on them). x is written back in the model's order.
  std::vector<std::int32_t> perm, inv(nv, -1);  // new -> old, old -> new
  perm.reserve(nv);
  for (std::size_t start = 0; start < nv; ++start) {
    if (inv[start] >= 0) continue;
    inv[start] = static_cast<std::int32_t>(perm.size());
    perm.push_back(static_cast<std::int32_t>(start));
    for (std::size_t head = perm.size() - 1; head < perm.size(); ++head)
      for (const std::int32_t w : problem.rings.neighbours(perm[head]))
        if (inv[w] < 0) {
          inv[w] = static_cast<std::int32_t>(perm.size());
          perm.push_back(w);
        }
  }
  std::vector<std::int64_t> nb_offset(nv + 1, 0);
  std::vector<std::int32_t> nb;
  std::vector<std::uint8_t> locked(nv);
  std::vector<Point3> xl(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    for (const std::int32_t w : problem.rings.neighbours(perm[i])) nb.push_back(inv[w]);
    nb_offset[i + 1] = static_cast<std::int64_t>(nb.size());
    locked[i] = problem.locked[perm[i]];
    xl[i] = x[perm[i]];
  }

  // The grid covers the target and the placed model.
  auto box = problem.target.bounds();
  for (const Point3& p : x)
    for (int i = 0; i < 3; ++i) {
      box[0][i] = std::min(box[0][i], p[i]);
      box[1][i] = std::max(box[1][i], p[i]);
    }
  for (int i = 0; i < 3; ++i) {
    const double pad = 0.02 * (box[1][i] - box[0][i]);
    box[0][i] -= pad;
    box[1][i] += pad;
  }
  MovingPointGrid grid(box[0], box[1], xl, 1.0);

  const double sigma0 =
      std::max(opt.neighbourhood_end, opt.neighbourhood_start * std::sqrt(static_cast<double>(nv)));
  const double inv_s0 = 1.0 / (sigma0 * sigma0);
  const double inv_s1 = 1.0 / (opt.neighbourhood_end * opt.neighbourhood_end);
  const auto total = static_cast<std::size_t>(std::max(1.0, opt.iterations_per_vertex * static_cast<double>(nv)));
  std::vector<std::int32_t> depth(nv, -1), queue;
  std::vector<double> weight;  // eps exp(-d^2 / (2 sigma^2)) by depth d
  queue.reserve(nv);
  double late_motion = 0.0;  // mean displacement over the last 1% of control points
  std::size_t late_count = 0;
  const std::size_t late_start = total - std::max<std::size_t>(1, total / 100);
  for (std::size_t t = 0; t < total; ++t) {
    // sigma^-2 grows linearly in t: each octave of sigma gets about
    // vertices / sigma^2 control points, enough to sweep the whole surface a
    // few times at that width, and the total work stays linear.
    const double frac = static_cast<double>(t) / static_cast<double>(total);
    const double sigma = 1.0 / std::sqrt(inv_s0 + frac * (inv_s1 - inv_s0));
    // How far sigma has come on the log scale; with no room to shrink (a
    // start no wider than the end: tiny surfaces, or narrow options) the
    // learning rate follows the control points instead (0/0 otherwise).
    const double progress = sigma0 > opt.neighbourhood_end
                                ? std::log(sigma0 / sigma) / std::log(sigma0 / opt.neighbourhood_end)
                                : frac;
    const double eps = opt.learning_rate_start * std::pow(opt.learning_rate_end / opt.learning_rate_start, progress);
    Point3 p;
    std::int32_t winner;
    if (!problem.landmarks.empty() && rng.uniform() < opt.landmark_share) {
      // A landmark's point as the control point: its feature vertex wins.
      const Landmark& l = problem.landmarks[rng.below(problem.landmarks.size())];
      p = l.point;
      winner = inv[l.vertex];
    } else {
      p = problem.target.sample(rng);
      winner = grid.nearest(p);
    }
    const int radius = static_cast<int>(std::floor(2.5 * sigma));
    const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
    weight.resize(static_cast<std::size_t>(radius) + 1);
    for (int d = 0; d <= radius; ++d) weight[d] = eps * std::exp(-static_cast<double>(d * d) * inv2s2);
    const Point3 pull{p[0] - xl[winner][0], p[1] - xl[winner][1], p[2] - xl[winner][2]};
    queue.clear();
    queue.push_back(winner);
    depth[winner] = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::int32_t v = queue[head];
      const int d = depth[v];
      if (d < radius)
        for (std::int64_t k = nb_offset[v]; k < nb_offset[v + 1]; ++k) {
          const std::int32_t w = nb[k];
          if (depth[w] < 0) {
            depth[w] = d + 1;
            queue.push_back(w);
          }
        }
      if (locked[v]) continue;
      const double a = weight[d];
      Point3& xv = xl[v];
      const Point3 step{a * pull[0], a * pull[1], a * pull[2]};
      xv = {xv[0] + step[0], xv[1] + step[1], xv[2] + step[2]};
      grid.move(v, xv);
      if (t >= late_start) {
        late_motion += std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
        ++late_count;
      }
      ++report.moves;
    }
    for (const std::int32_t v : queue) depth[v] = -1;
  }
  report.iterations = total;
  for (std::size_t i = 0; i < nv; ++i)
    if (!locked[i]) x[perm[i]] = problem.target.project(xl[i]);
  const double size = problem.target.size();
  report.notes.push_back("mean vertex step over the last 1% of control points: " +
                         shortest_decimal(late_count ? late_motion / static_cast<double>(late_count) / size : 0.0) +
                         " of the target size");
  report.notes.push_back("nearest-vertex queries visited " + std::to_string(grid.cells_visited()) + " grid cells");
}

}  // namespace vsdm
