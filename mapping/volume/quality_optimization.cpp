// Step v9: max-min quality optimisation of a certified map (see the header).
//
//   state: the mesh, per pass the mapped totals (volume, each surface's area),
//          per tet its volume and mean ratio (kept by the accepted moves)
//   per pass:
//     bad = elements with score < goal; V = their movable vertices, free
//     ones first, each group ascending by the smallest score of its ball
//     colour V's groups first-fit in that order (no two of a colour share a tet)
//     for each colour, its vertices v concurrently:
//       trials(v) -> best by leximin of the capped ball scores, accepted
//       only if exact positivity (and, constrained, no fold, on target)
//   ends when nothing is below the goal, a pass moves nothing, or the budget
//   runs out; then the region lift (region_lift.h), and the polish.
#include "mapping/volume/quality_optimization.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

#include "kernel/exact/census.h"
#include "kernel/exact/orientation.h"
#include "kernel/link/kernel_polytope.h"
#include "kernel/link/link_kernel.h"
#include "kernel/mesh/vertex_colouring.h"
#include "kernel/parallel/thread_pool.h"
#include "mapping/metrics/surface_distortion.h"
#include "mapping/metrics/tet_quality.h"
#include "mapping/metrics/volume_distortion.h"
#include "mapping/short_number.h"
#include "mapping/target/tangent_basis.h"
#include "mapping/volume/ball_distortion.h"
#include "mapping/volume/region_lift.h"

namespace vsdm {
namespace {

Point3 lerp(const Point3& a, const Point3& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

double dist(const Point3& a, const Point3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

bool finite(const Point3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

class Optimizer {
 public:
  Optimizer(TetMesh& mesh, const TetMesh& model, const MeshTopology& topo, const std::vector<ConstrainedSurface>& s,
            const QualityOptimizationOptions& opt, ThreadPool& pool)
      : m_(mesh), model_(model), topo_(topo), surfaces_(s), opt_(opt), pool_(pool), movable_(mesh.points.size(), 0),
        moved_(mesh.points.size(), 0) {
    const std::size_t nt = model.tets.size();
    share0_.resize(nt);
    eta0_.resize(nt);
    double w = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      const Tet& k = model.tets[t];
      share0_[t] = signed_volume_approx(model.points[k[0]], model.points[k[1]], model.points[k[2]], model.points[k[3]]);
      w += share0_[t];
      eta0_[t] = mean_ratio_magnitude(model.points[k[0]], model.points[k[1]], model.points[k[2]], model.points[k[3]]);
    }
    for (double& x : share0_) x /= w;
    // Surface triangles around each vertex, and their model shapes.
    std::vector<std::size_t> count(mesh.points.size() + 1, 0);
    for (std::size_t si = 0; si < s.size(); ++si) {
      centres_.push_back(*s[si].target->star_centre());
      // Model shapes with areas as shares of the model surface's.
      shape0_.push_back(face_shapes(model.points, s[si].triangles));
      const double total = total_area(shape0_.back());
      for (FaceShape& x : shape0_.back()) x.area /= total;
      for (const Triangle& t : s[si].triangles)
        for (const std::int32_t v : t) ++count[v + 1];
    }
    for (std::size_t v = 0; v < mesh.points.size(); ++v) count[v + 1] += count[v];
    tri_offsets_ = count;
    tri_refs_.resize(count.back());
    std::vector<std::size_t> fill(count.begin(), count.end() - 1);
    for (std::size_t si = 0; si < s.size(); ++si)
      for (std::size_t f = 0; f < s[si].triangles.size(); ++f)
        for (const std::int32_t v : s[si].triangles[f])
          tri_refs_[fill[v]++] = {static_cast<std::int32_t>(si), static_cast<std::int32_t>(f)};
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
      if (!opt.fixed.empty() && opt.fixed[v]) continue;
      if (topo.one_ball(static_cast<std::int32_t>(v)).empty()) continue;
      bool other = false;
      for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r)
        other = other || tri_refs_[r].first != opt.surface_of[v];
      movable_[v] = !other;
    }
    vol_.resize(nt);
    eta_.resize(nt);
    pool_.for_chunks(nt, 4096, [&](std::size_t begin, std::size_t end) {
      for (std::size_t t = begin; t < end; ++t) measure(t);
    });
    refresh_totals();
  }

  struct Candidate {
    Point3 p;
    double front;       // its ball's smallest capped score
    double distortion;  // ball_distortion there
    bool raises;        // leximin above the current ball's
  };
  // A visit's working memory: one per chunk of a colour class, so that
  // concurrent visits share nothing but the mesh (each its own star).
  struct Scratch;
  // A visit's counts, added up per chunk (integers: any order, the same sums).
  struct VisitCounts {
    std::size_t free_moves = 0, surface_moves = 0, refused_sign = 0, refused_fold = 0, refused_off_target = 0;
  };

  // The mapped totals that the shares divide by, held fixed within a pass
  // (a move changes them by one ball's worth).
  // The sums in blocks, added in block order: the same bits for any number
  // of threads.
  void refresh_totals() {
    const double w = ordered_sum(pool_, m_.tets.size(), [&](std::size_t t) { return vol_[t]; });
    inv_w1_ = 1.0 / w;
    inv_s1_.clear();
    for (const ConstrainedSurface& s : surfaces_) inv_s1_.push_back(1.0 / total_area(face_shapes(m_.points, s.triangles)));
  }

  // Tet t's score from its volume and mean ratio.
  double score_of(std::size_t t, double vol, double eta) const {
    return v9_tet_score(vol, inv_w1_, share0_[t], eta, eta0_[t], opt_.volume_share_floor, opt_.shape_floor);
  }

  // At the positions now (a trial's included).
  double tet_score(std::int32_t t) const {
    const Tet& k = m_.tets[t];
    const Point3 &a = m_.points[k[0]], &b = m_.points[k[1]], &c = m_.points[k[2]], &d = m_.points[k[3]];
    return score_of(static_cast<std::size_t>(t), signed_volume_approx(a, b, c, d), mean_ratio_magnitude(a, b, c, d));
  }

  // vol_ and eta_ of tet t at the positions now: at the start, and for the
  // ball of every accepted move (the balls of one colour are disjoint, so
  // concurrent moves write different tets). The scans over all tets
  // (totals, scores) read them instead of measuring every tet again.
  void measure(std::size_t t) {
    const Tet& k = m_.tets[t];
    const Point3 &a = m_.points[k[0]], &b = m_.points[k[1]], &c = m_.points[k[2]], &d = m_.points[k[3]];
    vol_[t] = signed_volume_approx(a, b, c, d);
    eta_[t] = mean_ratio_magnitude(a, b, c, d);
  }

  double triangle_score(std::int32_t s, std::int32_t f) const {
    const Triangle& t = surfaces_[s].triangles[f];
    return triangle_floor_ratio(shape0_[s][f], 1.0, face_shape(m_.points[t[0]], m_.points[t[1]], m_.points[t[2]]),
                                1.0 / inv_s1_[s], opt_.area_share_floor, opt_.angle_floor);
  }

  // The scores of v's ball (its tets, then its surface triangles when v is
  // constrained), in that order.
  void ball_scores_in_order(std::int32_t v, std::vector<double>& out) const {
    out.clear();
    for (const std::int32_t t : topo_.one_ball(v)) out.push_back(tet_score(t));
    for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r)
      out.push_back(triangle_score(tri_refs_[r].first, tri_refs_[r].second));
  }

  // The same capped at the goal, ascending.
  void ball_scores(std::int32_t v, std::vector<double>& out) const {
    ball_scores_in_order(v, out);
    for (double& x : out) x = std::min(opt_.goal, x);
    std::sort(out.begin(), out.end());
  }

  // The polish rule, element by element: an element at or above `keep`
  // (half way from the floors to the goal) stays there, one below it gets
  // no worse. So the smallest score never falls and no element crosses the
  // floors downwards.
  bool keeps_scores(const std::vector<double>& before, const std::vector<double>& after) const {
    const double keep = 0.5 * (1.0 + opt_.goal);
    for (std::size_t i = 0; i < before.size(); ++i)
      if (after[i] < std::min(before[i], keep)) return false;
    return true;
  }

  // The distortion of v's ball as Table 1 counts it (ball_distortion.h):
  // a tie-breaker between trials of equal scores, and what the polish lowers.
  using DistortionCache = BallDistortionCache;
  struct Scratch {
    std::vector<double> cur, trial, cur_in_order;
    std::vector<Point3> pts;
    std::vector<Candidate> cands;
    DistortionCache distortion;
  };
  void cache_distortion(std::int32_t v, DistortionCache& c) const { cache_ball_distortion(m_, model_, topo_, v, c); }
  double ball_distortion(std::int32_t v, const DistortionCache& c, double bound = INFINITY,
                         double* parts = nullptr) const {
    return vsdm::ball_distortion(m_, topo_, share0_, inv_w1_, v, c, bound, parts);
  }

  bool ball_positive(std::int32_t v) const {
    for (const std::int32_t t : topo_.one_ball(v))
      if (tet_orientation(m_, static_cast<std::size_t>(t)) != Sign::Positive) return false;
    return true;
  }

  bool surface_positive(std::int32_t v) const {
    for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r) {
      const Triangle& f = surfaces_[tri_refs_[r].first].triangles[tri_refs_[r].second];
      if (orientation(centres_[tri_refs_[r].first], m_.points[f[0]], m_.points[f[1]], m_.points[f[2]]) != Sign::Positive)
        return false;
    }
    return true;
  }

  // polish: also short steps along the axes (v8's pattern), for moves
  // that only lower the distortion.
  void trials(std::int32_t v, bool polish, std::vector<Point3>& out) const {
    out.clear();
    const Point3 x = m_.points[v];
    const std::vector<std::int32_t> link = link_vertices(m_, topo_, v);
    Point3 centroid{0, 0, 0};
    double edge = 0;
    for (const std::int32_t w : link) {
      for (int k = 0; k < 3; ++k) centroid[k] += m_.points[w][k] / static_cast<double>(link.size());
      edge += dist(x, m_.points[w]) / static_cast<double>(link.size());
    }
    for (const double f : {1.0, 0.5, 0.25}) out.push_back(lerp(x, centroid, f));
    if (polish)
      for (const double h : {0.1, 0.03})
        for (int k = 0; k < 3; ++k)
          for (const double sg : {-1.0, 1.0}) {
            Point3 p = x;
            p[k] += sg * h * edge;
            out.push_back(p);
          }
    if (!polish) add_quality_trials(v, x, out);
    const std::int32_t s = opt_.surface_of[v];
    if (s < 0) return;
    // Constrained: everything projected onto the target, plus moves along it.
    const TargetSurface& target = *surfaces_[s].target;
    for (Point3& p : out) p = target.project(p);
    add_surface_trials(v, x, edge, target, out);
  }

  // The kernel centroid and the apex of a regular tet on the face opposite
  // v in its worst tet, and points on the way to each.
  void add_quality_trials(std::int32_t v, const Point3& x, std::vector<Point3>& out) const {
    // v's worst tet, and whether its volume share (not its shape) sets its score.
    std::int32_t worst = -1;
    double ws = INFINITY;
    bool volume_binds = false;
    for (const std::int32_t t : topo_.one_ball(v)) {
      const Tet& k = m_.tets[t];
      const Point3 &a = m_.points[k[0]], &b = m_.points[k[1]], &c = m_.points[k[2]], &d = m_.points[k[3]];
      const double vol = signed_volume_approx(a, b, c, d);
      const double s = score_of(static_cast<std::size_t>(t), vol, mean_ratio_magnitude(a, b, c, d));
      if (s < ws) ws = s, worst = t, volume_binds = vol * inv_w1_ / share0_[t] / opt_.volume_share_floor <= s;
    }
    // The kernel centroid: deep inside the region where the ball is positive.
    const std::vector<HalfSpace3> hs = link_halfspaces(m_, topo_, v);
    const Box3 box = link_box(m_, topo_, v);
    const ApproxPolytope poly = approx_kernel_polytope(hs, box);
    Point3 kc;
    if (!poly.empty() && approx_volume_centroid(poly, kc) > 0)
      for (const double f : {1.0, 0.5, 0.2}) out.push_back(lerp(x, kc, f));
    if (volume_binds && ws < opt_.goal) add_volume_share_trials(v, x, hs, box, out);
    // The apex of a regular tet on the face opposite v in its worst tet.
    if (worst >= 0) {
      const Tet& k = m_.tets[worst];
      int at = 0;
      while (k[at] != v) ++at;
      const int* lf = kLinkFace[at];
      const Point3 &a = m_.points[k[lf[0]]], &b = m_.points[k[lf[1]]], &c = m_.points[k[lf[2]]];
      // The link face's normal points to the side where the tet is positive.
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      Point3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (nl > 0) {
        const double h = std::sqrt(2.0 / 3.0) * (dist(a, b) + dist(b, c) + dist(c, a)) / 3.0;
        const Point3 apex{(a[0] + b[0] + c[0]) / 3 + h * n[0] / nl, (a[1] + b[1] + c[1]) / 3 + h * n[1] / nl,
                          (a[2] + b[2] + c[2]) / 3 + h * n[2] / nl};
        for (const double f : {1.0, 0.5, 0.25, 0.1, 0.03}) out.push_back(lerp(x, apex, f));
      }
    }
  }

  // Called when the volume share is what holds the worst tet of v's ball
  // below the goal: the position that maximises the smallest volume share of the ball, and
  // points on the way to it. A tet's volume is its link face's area times
  // v's distance to that face over 3, so the share ratio rho(t) is that
  // distance times area(t) / (3 share0(t) W): with the mapped total W held
  // fixed (a free vertex does not change it), the max-min of rho over the
  // ball is an LP in v (kernel_polytope.h's, weighted by area / share0). The
  // kernel centroid and the apex above miss it where several tets of the
  // ball are thin at once, each pulling v another way.
  void add_volume_share_trials(std::int32_t v, const Point3& x, const std::vector<HalfSpace3>& hs, const Box3& box,
                               std::vector<Point3>& out) const {
    std::vector<double> weight;
    weight.reserve(hs.size());
    std::size_t i = 0;
    for (const std::int32_t t : topo_.one_ball(v)) {
      const HalfSpace3& h = hs[i++];
      const double u[3] = {h.b[0] - h.a[0], h.b[1] - h.a[1], h.b[2] - h.a[2]};
      const double w[3] = {h.c[0] - h.a[0], h.c[1] - h.a[1], h.c[2] - h.a[2]};
      const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double area2 = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      // A degenerate face (area 0) is left out by the LP; any weight will do.
      weight.push_back(area2 > 0 && std::isfinite(area2) && share0_[t] > 0 ? area2 / share0_[t] : 1.0);
    }
    const ApproxMaximin mm = approx_maximin_point(hs, box, weight);
    if (!(mm.margin > 0)) return;
    for (const double f : {1.0, 0.75, 0.5, 0.25}) out.push_back(lerp(x, mm.point, f));
  }

  // A constrained vertex's moves along its target: towards the mean of its
  // surface neighbours, and steps in eight tangent directions.
  void add_surface_trials(std::int32_t v, const Point3& x, double edge, const TargetSurface& target,
                          std::vector<Point3>& out) const {
    Point3 sc{0, 0, 0};
    std::size_t n = 0;
    for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r)
      for (const std::int32_t w : surfaces_[tri_refs_[r].first].triangles[tri_refs_[r].second])
        if (w != v) {
          for (int k = 0; k < 3; ++k) sc[k] += m_.points[w][k];
          ++n;
        }
    if (n > 0) {
      for (double& c : sc) c /= static_cast<double>(n);
      for (const double f : {1.0, 0.5}) out.push_back(target.project(lerp(x, sc, f)));
    }
    const auto [t1, t2] = tangent_basis(target.normal(x));
    for (const double h : {0.2, 0.05, 0.01})
      for (int k = 0; k < 8; ++k) {
        const double c = std::cos(k * 0.7853981633974483) * h * edge, sn = std::sin(k * 0.7853981633974483) * h * edge;
        out.push_back(target.project({x[0] + c * t1[0] + sn * t2[0], x[1] + c * t1[1] + sn * t2[1], x[2] + c * t1[2] + sn * t2[2]}));
      }
  }

  // One visit of v. Among the trials that pass the exact rules, the ones
  // that raise the ball's capped scores (leximin) come first: of those that
  // gain at least half of the best gain of the smallest score, the one that
  // disturbs Table 1 least. Otherwise (and in the polish sweeps, which visit
  // v even when its ball is at the goal) the trial that only lowers that
  // distortion, if any. Returns 2 for a raise, 1 for a distortion move, 0
  // for none.
  int visit(std::int32_t v, bool polish, Scratch& w, VisitCounts& count) {
    ball_scores(v, w.cur);
    if (w.cur.empty() || (!polish && w.cur.front() >= opt_.goal)) return 0;
    if (polish) ball_scores_in_order(v, w.cur_in_order);
    trials(v, polish, w.pts);
    const Point3 x = m_.points[v];
    const std::int32_t s = opt_.surface_of[v];
    const TargetSurface* target = s >= 0 ? surfaces_[s].target : nullptr;
    cache_distortion(v, w.distortion);
    double parts0[2], parts[2];
    const double e0 = ball_distortion(v, w.distortion, INFINITY, parts0), less = e0 * (1 - 1e-9);
    const bool guarded = polish && (guard_angle_ || guard_volume_);
    w.cands.clear();
    for (const Point3& p : w.pts) {
      if (!finite(p) || p == x) continue;
      m_.points[v] = p;
      bool ok = false, raises = false;
      double e = 0;
      if (polish) {
        ball_scores_in_order(v, w.trial);
        ok = keeps_scores(w.cur_in_order, w.trial) &&
             (e = ball_distortion(v, w.distortion, less, guarded ? parts : nullptr)) < less &&
             (!guarded || ((!guard_angle_ || parts[0] <= parts0[0]) && (!guard_volume_ || parts[1] <= parts0[1])));
      } else {
        ball_scores(v, w.trial);
        const int c = leximin_compare(w.trial, w.cur);
        raises = c > 0;
        // A raise needs its whole distortion (to rank the raises); a trial
        // of equal scores only whether it is below `less`.
        e = c > 0 ? ball_distortion(v, w.distortion) : c == 0 ? ball_distortion(v, w.distortion, less) : 0.0;
        ok = c > 0 || (c == 0 && e < less);
      }
      if (ok && target && !(target->distance(p) <= opt_.on_target_tolerance * target->size())) {
        ++count.refused_off_target;
        ok = false;
      }
      if (ok && !ball_positive(v)) {
        ++count.refused_sign;
        ok = false;
      }
      if (ok && target && !surface_positive(v)) {
        ++count.refused_fold;
        ok = false;
      }
      if (ok) {
        if (polish) ball_scores(v, w.trial);
        w.cands.push_back({p, w.trial.front(), e, raises});
      }
      m_.points[v] = x;
    }
    double best_front = -INFINITY;
    bool raise = false;
    for (const Candidate& c : w.cands)
      if (c.raises) {
        raise = true;
        best_front = std::max(best_front, c.front);
      }
    const double need = raise ? w.cur.front() + 0.5 * (best_front - w.cur.front()) : -INFINITY;
    const Candidate* pick = nullptr;
    for (const Candidate& c : w.cands)
      if (c.raises == raise && c.front >= need - 1e-9 * std::fabs(need) && (!pick || c.distortion < pick->distortion))
        pick = &c;
    if (!pick) return 0;
    m_.points[v] = pick->p;
    for (const std::int32_t t : topo_.one_ball(v)) measure(static_cast<std::size_t>(t));
    moved_[v] = 1;
    ++(s >= 0 ? count.surface_moves : count.free_moves);
    return raise ? 2 : 1;
  }

  // The scores of every element, kept for work() (which runs with no move
  // since): the tets in blocks on the pool, each block's minimum and counts
  // combined in block order (the same figures for any number of threads).
  QualityScores scores(std::vector<std::uint8_t>* below_floor = nullptr) {
    const std::size_t nt = m_.tets.size(), block = 4096;
    tet_scores_.resize(nt);
    struct Part {
      double min = INFINITY;
      std::int32_t worst = -1;
      std::size_t below_floor = 0, below_goal = 0;
    };
    std::vector<Part> parts(ThreadPool::chunk_count(nt, block));
    pool_.for_chunks(nt, block, [&](std::size_t begin, std::size_t end) {
      Part& p = parts[begin / block];
      for (std::size_t t = begin; t < end; ++t) {
        const double s = score_of(t, vol_[t], eta_[t]);
        tet_scores_[t] = s;
        if (s < p.min) p.min = s, p.worst = static_cast<std::int32_t>(t);
        p.below_floor += s < 1;
        p.below_goal += s < opt_.goal;
      }
    });
    QualityScores q;
    q.min_tet_score = q.min_triangle_score = INFINITY;
    for (const Part& p : parts) {
      if (p.min < q.min_tet_score) q.min_tet_score = p.min, q.worst_tet = p.worst;
      q.tets_below_floor += p.below_floor;
      q.tets_below_goal += p.below_goal;
    }
    if (below_floor) {
      below_floor->assign(nt, 0);
      for (std::size_t t = 0; t < nt; ++t) (*below_floor)[t] = tet_scores_[t] < 1;
    }
    triangle_scores_.resize(surfaces_.size());
    for (std::size_t si = 0; si < surfaces_.size(); ++si) {
      triangle_scores_[si].resize(surfaces_[si].triangles.size());
      for (std::size_t f = 0; f < surfaces_[si].triangles.size(); ++f) {
        const double s = triangle_score(static_cast<std::int32_t>(si), static_cast<std::int32_t>(f));
        triangle_scores_[si][f] = s;
        q.min_triangle_score = std::min(q.min_triangle_score, s);
        q.triangles_below_floor += s < 1;
        q.triangles_below_goal += s < opt_.goal;
      }
    }
    return q;
  }

  // Which of Table 1's figures the polish guards: while r_angle (r_vol) is
  // below its target, a polish move must not raise the angle (volume) terms
  // of the ball's distortion, only lower the other. Set between sweeps.
  void guard(bool angle, bool volume) { guard_angle_ = angle, guard_volume_ = volume; }

  // Back to the positions `p` (same size), every tet measured again.
  void restore(const std::vector<Point3>& p) {
    m_.points = p;
    pool_.for_chunks(m_.tets.size(), 4096, [&](std::size_t begin, std::size_t end) {
      for (std::size_t t = begin; t < end; ++t) measure(t);
    });
    refresh_totals();
  }

  // The region lift (region_lift.h) of the elements below the floors, worst
  // first, over the movable vertices: free ones in space, constrained ones
  // along their target under the passes' exact rules (on target, no fold);
  // the balls it moved measured again. A surface triangle's id for the lift
  // is its place in the surfaces' triangles one after the other.
  RegionLiftReport lift(std::vector<std::uint8_t>& lifted) {
    std::vector<std::uint8_t> role(m_.points.size(), 0), moved(m_.points.size(), 0);
    for (std::size_t v = 0; v < role.size(); ++v) role[v] = movable_[v] ? (opt_.surface_of[v] < 0 ? 1 : 2) : 0;
    std::vector<std::size_t> base{0};
    for (const ConstrainedSurface& s : surfaces_) base.push_back(base.back() + s.triangles.size());
    const auto split = [&](std::int32_t id) {
      const auto s = std::upper_bound(base.begin(), base.end(), static_cast<std::size_t>(id)) - base.begin() - 1;
      return std::make_pair(static_cast<std::int32_t>(s), static_cast<std::int32_t>(static_cast<std::size_t>(id) - base[s]));
    };
    RegionLiftSurfaces slides;
    slides.project = [&](std::int32_t v, const Point3& p) { return surfaces_[opt_.surface_of[v]].target->project(p); };
    slides.normal = [&](std::int32_t v, const Point3& p) { return surfaces_[opt_.surface_of[v]].target->normal(p); };
    slides.triangles = [&](std::int32_t v, std::vector<std::int32_t>& out) {
      for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r)
        out.push_back(static_cast<std::int32_t>(base[tri_refs_[r].first] + static_cast<std::size_t>(tri_refs_[r].second)));
    };
    slides.score = [&](std::int32_t id) {
      const auto [si, f] = split(id);
      return triangle_score(si, f);
    };
    slides.accept = [&](std::int32_t v) {
      const TargetSurface& target = *surfaces_[opt_.surface_of[v]].target;
      return target.distance(m_.points[v]) <= opt_.on_target_tolerance * target.size() && surface_positive(v);
    };
    for (std::size_t si = 0; si < surfaces_.size(); ++si)
      for (std::size_t f = 0; f < surfaces_[si].triangles.size(); ++f)
        if (triangle_scores_[si][f] < 1)
          slides.seeds.push_back({triangle_scores_[si][f], static_cast<std::int32_t>(base[si] + f), surfaces_[si].triangles[f]});
    const RegionLiftReport r =
        lift_regions(m_, topo_, share0_, eta0_, inv_w1_, role, tet_scores_,
                     {opt_.volume_share_floor, opt_.shape_floor, opt_.goal, opt_.lift_seeds}, &moved, &slides);
    for (std::size_t v = 0; v < moved.size(); ++v)
      if (moved[v]) {
        moved_[v] = 1;
        lifted[v] = 1;
        for (const std::int32_t t : topo_.one_ball(static_cast<std::int32_t>(v))) measure(static_cast<std::size_t>(t));
      }
    return r;
  }

  // The movable vertices that moved and their movable link vertices: where
  // the polish sweeps look.
  std::vector<std::int32_t> moved_region() const {
    std::vector<std::uint8_t> in(m_.points.size(), 0);
    for (std::size_t v = 0; v < m_.points.size(); ++v)
      if (moved_[v]) {
        in[v] = 1;
        for (const std::int32_t w : link_vertices(m_, topo_, static_cast<std::int32_t>(v))) in[w] = movable_[w];
      }
    std::vector<std::int32_t> out;
    for (std::size_t v = 0; v < in.size(); ++v)
      if (in[v]) out.push_back(static_cast<std::int32_t>(v));
    return out;
  }

  // The movable vertices of the elements below the goal, worst ball first,
  // by the scores of the last scores() (no move since).
  std::vector<std::int32_t> work() const {
    std::vector<std::uint8_t> in(m_.points.size(), 0);
    for (std::size_t t = 0; t < m_.tets.size(); ++t)
      if (tet_scores_[t] < opt_.goal)
        for (const std::int32_t v : m_.tets[t]) in[v] = movable_[v];
    for (std::size_t si = 0; si < surfaces_.size(); ++si)
      for (std::size_t f = 0; f < surfaces_[si].triangles.size(); ++f)
        if (triangle_scores_[si][f] < opt_.goal)
          for (const std::int32_t v : surfaces_[si].triangles[f]) in[v] = movable_[v];
    // Free vertices first (their moves disturb no surface map), then the
    // constrained ones; each group worst ball first (the smallest capped
    // score of its ball).
    std::vector<std::tuple<bool, double, std::int32_t>> order;
    for (std::size_t v = 0; v < in.size(); ++v)
      if (in[v]) {
        double front = opt_.goal;
        for (const std::int32_t t : topo_.one_ball(static_cast<std::int32_t>(v))) front = std::min(front, tet_scores_[t]);
        for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r)
          front = std::min(front, triangle_scores_[tri_refs_[r].first][tri_refs_[r].second]);
        order.emplace_back(opt_.surface_of[v] >= 0, front, static_cast<std::int32_t>(v));
      }
    std::sort(order.begin(), order.end());
    std::vector<std::int32_t> out;
    for (const auto& o : order) out.push_back(std::get<2>(o));
    return out;
  }

 private:
  TetMesh& m_;
  const TetMesh& model_;
  const MeshTopology& topo_;
  const std::vector<ConstrainedSurface>& surfaces_;
  const QualityOptimizationOptions& opt_;
  ThreadPool& pool_;
  std::vector<double> share0_, eta0_;                     // per tet: model volume share, mean ratio
  std::vector<std::vector<FaceShape>> shape0_;            // per surface, per triangle: model angles, area share
  std::vector<Point3> centres_;
  std::vector<std::size_t> tri_offsets_;
  std::vector<std::pair<std::int32_t, std::int32_t>> tri_refs_;  // (surface, triangle)
  std::vector<std::uint8_t> movable_;
  std::vector<std::uint8_t> moved_;                       // moved by this stage
  bool guard_angle_ = false, guard_volume_ = false;       // guard()
  double inv_w1_ = 1;
  std::vector<double> inv_s1_;
  std::vector<double> vol_, eta_;                         // per tet: volume, mean ratio now (measure)
  std::vector<double> tet_scores_;                        // of the last scores()
  std::vector<std::vector<double>> triangle_scores_;      // per surface, per triangle: likewise
};

void check_input(const TetMesh& mesh, const TetMesh& model, const MeshTopology& topo,
                 const std::vector<ConstrainedSurface>& surfaces, const QualityOptimizationOptions& opt,
                 ThreadPool& pool) {
  const std::size_t nv = mesh.points.size();
  if (model.tets != mesh.tets || model.points.size() != nv)
    throw std::invalid_argument("optimize_quality: the mesh and the model differ in tets or vertex count");
  if (topo.num_vertices() != nv || topo.num_tets() != mesh.tets.size())
    throw std::invalid_argument("optimize_quality: the topology is not the mesh's (sizes differ)");
  if (opt.surface_of.size() != nv) throw std::invalid_argument("optimize_quality: surface_of must have one entry per vertex");
  if (!opt.fixed.empty() && opt.fixed.size() != nv)
    throw std::invalid_argument("optimize_quality: fixed must be empty or have one entry per vertex");
  if (!(opt.volume_share_floor > 0 && opt.shape_floor > 0 && opt.area_share_floor > 0 && opt.angle_floor > 0 &&
        opt.goal >= 1 && opt.min_gain >= 0))
    throw std::invalid_argument("optimize_quality: the floors must be positive, the goal at least 1 and min_gain not negative");
  for (const std::int32_t s : opt.surface_of)
    if (s < -1 || s >= static_cast<std::int32_t>(surfaces.size()))
      throw std::invalid_argument("optimize_quality: surface_of holds " + std::to_string(s) + ", expected -1 to " +
                                  std::to_string(static_cast<long long>(surfaces.size()) - 1));
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    if (!surfaces[s].target || !surfaces[s].target->star_centre())
      throw std::invalid_argument("optimize_quality: surface " + std::to_string(s) +
                                  " has no target with a star centre (the exact foldover test needs one)");
    for (const Triangle& t : surfaces[s].triangles)
      for (const std::int32_t v : t) {
        if (v < 0 || static_cast<std::size_t>(v) >= nv)
          throw std::invalid_argument("optimize_quality: surface " + std::to_string(s) + " has vertex " +
                                      std::to_string(v) + " out of range");
        if (opt.surface_of[v] < 0 && (opt.fixed.empty() || !opt.fixed[v]))
          throw std::invalid_argument("optimize_quality: vertex " + std::to_string(v) + " of surface " +
                                      std::to_string(s) + " is neither constrained nor fixed");
      }
  }
  double w = 0;
  for (const Tet& k : model.tets)
    w += signed_volume_approx(model.points[k[0]], model.points[k[1]], model.points[k[2]], model.points[k[3]]);
  if (!(w > 0)) throw std::invalid_argument("optimize_quality: the model's volume is not positive");
  if (!exact_census(mesh, pool).all_positive())
    throw std::invalid_argument("optimize_quality: the mesh has non-positive tets (v9 starts from a certified map)");
}

}  // namespace

QualityOptimizationReport optimize_quality(TetMesh& mesh, const TetMesh& model, const MeshTopology& topo,
                                           const std::vector<ConstrainedSurface>& surfaces,
                                           const QualityOptimizationOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  ThreadPool pool(opt.threads);
  check_input(mesh, model, topo, surfaces, opt, pool);
  Optimizer o(mesh, model, topo, surfaces, opt, pool);
  QualityOptimizationReport rep;
  std::vector<std::uint8_t> below_before;
  rep.before = o.scores(&below_before);
  rep.converged = rep.before.tets_below_goal == 0 && rep.before.triangles_below_goal == 0;
  QualityScores last = rep.before;
  // At the end of a pass or sweep (done): the scores now, and progress;
  // within one: progress with the last scores.
  const auto tick = [&](std::size_t pass, std::size_t moves, bool polish, bool done, bool lift = false) {
    if (done) {
      o.refresh_totals();
      last = o.scores();
    }
    if (opt.progress)
      opt.progress({pass, rep.visits, moves, last.tets_below_floor + last.triangles_below_floor,
                  last.tets_below_goal + last.triangles_below_goal, std::min(last.min_tet_score, last.min_triangle_score),
                  polish, lift, done});
  };
  // The vertices of `order` visited colour by colour (first-fit in that
  // order, so the early vertices take the early colours), the vertices of a
  // colour concurrently: no two of them share a tet, so each visit reads
  // and writes only its own star and the result is that of visiting them
  // one after the other, whatever the number of threads. Within the budget:
  // false when it ran out (a colour is then cut after its first vertices).
  const auto visit_colours = [&](const VertexColouring& colouring, bool polish, std::size_t pass, std::size_t& moves) {
    for (std::size_t c = 0; c < colouring.colours(); ++c) {
      const IdRange vs = colouring.colour(c);
      const std::size_t n = std::min(vs.size(), opt.max_visits - rep.visits);
      std::atomic<std::size_t> free_moves{0}, surface_moves{0}, refused_sign{0}, refused_fold{0}, refused_off{0}, counted{0};
      pool.for_chunks(n, 8, [&](std::size_t begin, std::size_t end) {
        Optimizer::Scratch w;
        Optimizer::VisitCounts k;
        std::size_t m = 0;
        for (std::size_t i = begin; i < end; ++i) {
          const int r = o.visit(vs.begin()[i], polish, w, k);
          m += polish ? r > 0 : r == 2;
        }
        free_moves += k.free_moves;
        surface_moves += k.surface_moves;
        refused_sign += k.refused_sign;
        refused_fold += k.refused_fold;
        refused_off += k.refused_off_target;
        counted += m;
      });
      rep.free_moves += free_moves;
      rep.surface_moves += surface_moves;
      rep.refused_sign += refused_sign;
      rep.refused_fold += refused_fold;
      rep.refused_off_target += refused_off;
      moves += counted;
      const std::size_t ticks = rep.visits / 4096;
      rep.visits += n;
      if (n < vs.size()) {
        rep.budget_exhausted = true;
        return false;
      }
      if (rep.visits / 4096 > ticks) tick(pass, moves, polish, false);
    }
    return true;
  };
  const std::size_t pass_cap = std::max(opt.max_passes, opt.max_passes_cap > 0 ? opt.max_passes_cap : 5 * opt.max_passes);
  const auto below_floors = [&] { return last.tets_below_floor + last.triangles_below_floor; };
  std::size_t pass_limit = opt.max_passes, stretch_mark = below_floors();
  while (!rep.converged && !rep.budget_exhausted) {
    if (rep.passes == pass_limit) {
      const std::size_t now = below_floors();
      // Half of the visits stay the polish's: more passes bought with its
      // share lowered r_angle and r_vol below v8's on a 515k-tet head (the
      // polish then got no visit), for one tet.
      if (now == 0 || now >= stretch_mark || opt.pass_stretch == 0 || pass_limit >= pass_cap ||
          rep.visits > opt.max_visits / 2) {
        rep.budget_exhausted = true;
        break;
      }
      stretch_mark = now;
      pass_limit = std::min(pass_cap, pass_limit + opt.pass_stretch);
      ++rep.pass_extensions;
    }
    ++rep.passes;
    o.refresh_totals();
    const double smallest = std::min(last.min_tet_score, last.min_triangle_score);
    std::size_t moves = 0;
    // The free vertices, then the constrained ones (work's order), each
    // group coloured on its own so that the free ones still go first.
    const std::vector<std::int32_t> order = o.work();
    const auto split = std::find_if(order.begin(), order.end(), [&](std::int32_t v) { return opt.surface_of[v] >= 0; });
    for (const std::vector<std::int32_t>& group : {std::vector<std::int32_t>(order.begin(), split),
                                                   std::vector<std::int32_t>(split, order.end())})
      if (!visit_colours(colour_vertices(mesh, topo, group), false, rep.passes, moves)) break;
    tick(rep.passes, moves, false, true);
    const bool above_floors = last.tets_below_floor == 0 && last.triangles_below_floor == 0;
    // A score before the pass at or below zero (binary64, on a crushed tet)
    // is never a small gain away.
    const bool small_gain =
        smallest > 0 && std::min(last.min_tet_score, last.min_triangle_score) < smallest * (1 + opt.min_gain);
    rep.converged = moves == 0 || (last.tets_below_goal == 0 && last.triangles_below_goal == 0) ||
                    (above_floors && small_gain);
  }
  // The region lift, in rounds: each seeds the elements still below the
  // floors, and the next runs while the last lowered their count or raised
  // the smallest score by min_gain or more, as the passes (each round keeps
  // the lift's guarantees, so the rounds do too). On a 1M-tet Mesh_3 head
  // with 4905 elements below the floors, rounds 5-8 lowered the count by
  // 0.1-0.3 % each, 1.1 s a round.
  if (opt.lift_seeds > 0 && below_floors() > 0) {
    std::vector<std::uint8_t> lifted(mesh.points.size(), 0);
    while (rep.lift.rounds < std::max<std::size_t>(opt.lift_rounds, 1) && below_floors() > 0) {
      const std::size_t below = below_floors();
      const double smallest = std::min(last.min_tet_score, last.min_triangle_score);
      const RegionLiftReport round = o.lift(lifted);
      ++rep.lift.rounds;
      rep.lift.seeds += round.seeds;
      rep.lift.kept += round.kept;
      rep.lift.steps += round.steps;
      rep.lift.evaluations += round.evaluations;
      tick(rep.passes, round.steps, false, true, true);
      const double now = std::min(last.min_tet_score, last.min_triangle_score);
      const bool fewer = static_cast<double>(below_floors()) < static_cast<double>(below) * (1 - opt.min_gain);
      const bool higher = smallest > 0 ? now >= smallest * (1 + opt.min_gain) : now > smallest;
      if (round.kept == 0 || !(fewer || higher)) break;
    }
    for (std::size_t v = 0; v < lifted.size(); ++v)
      if (lifted[v]) ++rep.lift.moved, rep.lift.slid += opt.surface_of.size() > v && opt.surface_of[v] >= 0;
  }
  // Polish: where v9 moved, lower the distortion without lowering a capped
  // score, for polish_sweeps sweeps and then while Table 1's figures are
  // below the targets (up to max_polish_sweeps).
  const VertexColouring region = colour_vertices(mesh, topo, o.moved_region());
  const auto below_targets = [&] {
    if (!(opt.min_r_angle > 0) && !(opt.min_r_vol > 0)) return false;
    const VolumeDistortion d = volume_distortion(model, mesh, pool.size());
    rep.r_angle = d.r_angle;
    rep.r_vol = d.r_vol;
    return d.r_angle < opt.min_r_angle || d.r_vol < opt.min_r_vol;
  };
  // Whether the mesh now is below the targets, measured (a pass over every
  // tet) only when a decision or the report needs it: not after the first
  // polish_sweeps sweeps, which run whatever it says, unless the figures
  // are guarded (then before every sweep, to set the guards).
  bool low = false, measured = false;
  const auto low_now = [&] {
    if (!measured) low = below_targets(), measured = true;
    return low;
  };
  // One polish. With the guard, once a figure was below its target, it
  // goes on to max_polish_sweeps (while it moves), guarding each figure
  // below its target before every sweep, and both once neither is: it then
  // lowers the distortion only where neither figure's terms rise.
  const auto polish = [&](bool guard) {
    bool was_low = false;
    for (std::size_t sweep = 0; rep.visits < opt.max_visits; ++sweep) {
      if (sweep >= opt.max_polish_sweeps || (sweep >= opt.polish_sweeps && !was_low && !low_now())) break;
      if (guard && (low_now() || was_low)) {
        const bool angle = rep.r_angle < opt.min_r_angle, volume = rep.r_vol < opt.min_r_vol;
        was_low = true;
        o.guard(angle || !volume, volume || !angle);
        ++rep.guarded_sweeps;
      }
      o.refresh_totals();
      std::size_t moves = 0;
      visit_colours(region, true, rep.passes + sweep + 1, moves);
      rep.polish_moves += moves;
      ++rep.polish_sweeps;
      measured = measured && moves == 0;
      tick(rep.passes + sweep + 1, moves, true, true);
      if (moves == 0) break;
    }
    o.guard(false, false);
  };
  // The polish as it was; when it ends with a figure below its target (it
  // traded r_angle for r_vol on two heads), it is undone and run again from
  // where it began, guarded, if the visits left allow as many as it took.
  // (Guarded from the start, every polish that met its targets anyway gave
  // up 0.3-4 points of r_vol for 0.1-0.9 of r_angle.)
  const bool guarded = opt.guard_figures && (opt.min_r_angle > 0 || opt.min_r_vol > 0);
  const std::vector<Point3> start = guarded ? mesh.points : std::vector<Point3>();
  const QualityOptimizationReport counts = rep;
  polish(false);
  const std::size_t spent = rep.visits - counts.visits;
  if (guarded && low_now() && spent <= opt.max_visits - rep.visits) {
    o.restore(start);
    const std::size_t visits = rep.visits;
    rep = counts;
    rep.visits = visits;
    rep.polish_redone = true;
    measured = false;
    polish(true);
  }
  rep.below_figure_targets = low_now();
  o.refresh_totals();
  std::vector<std::uint8_t> below_after;
  rep.after = o.scores(&below_after);
  for (std::size_t t = 0; t < below_before.size(); ++t)
    if (below_before[t] && !below_after[t]) rep.raised_tets.push_back(static_cast<std::int32_t>(t));
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

std::vector<std::string> quality_notes(const QualityOptimizationReport& r) {
  const auto n = [](std::size_t x) { return std::to_string(x); };
  return {n(r.passes) + " passes, " + n(r.visits) + " visits, " + n(r.free_moves) + " free and " + n(r.surface_moves) +
              " surface moves (best trials refused: " + n(r.refused_sign) + " by the exact sign, " + n(r.refused_fold) +
              " by the fold test, " + n(r.refused_off_target) + " off target)" +
              (r.pass_extensions ? "; the pass budget grew " + n(r.pass_extensions) + " times" : "") +
              (r.budget_exhausted ? "; the work budget ran out" : "") +
              (r.lift.seeds ? "; " + lift_note(r.lift) : "") + "; " + n(r.polish_sweeps) + " polish sweeps" +
              (r.polish_redone ? " (run again, " + n(r.guarded_sweeps) + " guarded: the first ended below v8's)" : "") +
              ", " + n(r.polish_moves) + " moves" +
              (r.below_figure_targets ? ", r_angle or r_vol still below v8's" : ""),
          "smallest tet score " + short_number(r.before.min_tet_score) + " -> " + short_number(r.after.min_tet_score) +
              ", triangle score " + short_number(r.before.min_triangle_score) + " -> " +
              short_number(r.after.min_triangle_score) +
              " (1 = at the floors); below the floors: " + n(r.before.tets_below_floor) + " -> " +
              n(r.after.tets_below_floor) + " tets, " + n(r.before.triangles_below_floor) + " -> " +
              n(r.after.triangles_below_floor) + " triangles; " + n(r.raised_tets.size()) + " tets raised above them"};
}

}  // namespace vsdm
