#include "mapping/volume/surface_correction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "kernel/link/kernel_polytope.h"
#include "mapping/volume/jam_breaker.h"
#include "kernel/link/link_kernel.h"
#include "kernel/exact/orientation.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/target/sphere_target.h"
#include "mapping/target/tangent_basis.h"

namespace vsdm {
namespace {

bool finite(const Point3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

Point3 midpoint(const Point3& a, const Point3& b) {
  return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
}

// The level function of a sphere or ellipsoid, resolved once.
class Level {
 public:
  explicit Level(const TargetSurface& t)
      : sphere_(dynamic_cast<const SphereTarget*>(&t)), ellipsoid_(dynamic_cast<const EllipsoidTarget*>(&t)) {
    if (!sphere_ && !ellipsoid_)
      throw std::invalid_argument(std::string("surface correction: the target must be a sphere or an ellipsoid, not a ") +
                                  t.kind());
  }

  double operator()(const Point3& p) const {
    if (sphere_) {
      const Point3& c = sphere_->centre();
      const double d[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
      return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / sphere_->radius();
    }
    const Point3 y = ellipsoid_->to_local(p);
    const auto& a = ellipsoid_->axes();
    const double u[3] = {y[0] / a[0], y[1] / a[1], y[2] / a[2]};
    return std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  }

 private:
  const SphereTarget* sphere_;
  const EllipsoidTarget* ellipsoid_;
};

// The point where the segment [in, out] crosses level 1, by bisection to the
// last bit (level(in) < 1 < level(out)): the endpoint of the final bracket
// closer to the surface. Convexity of the level function makes the crossing
// unique.
Point3 crossing(const Level& level, Point3 in, Point3 out) {
  for (int it = 0; it < 200; ++it) {
    const Point3 m = midpoint(in, out);
    if (m == in || m == out) break;
    const double l = level(m);
    if (l == 1.0) return m;
    (l < 1.0 ? in : out) = m;
  }
  return std::fabs(level(in) - 1.0) <= std::fabs(level(out) - 1.0) ? in : out;
}

// What a move of a constrained vertex must achieve.
enum class Goal {
  Repair,  // fewer non-positive tets in its ball (step v7)
  Descend, // no repair anywhere: no new non-positive tet, the ball's
           // non-positive tets less negative (binary64 sum of their
           // volumes), a step along the surface towards a later repair
  Widen,   // a link vertex of a vertex that cannot be repaired: its ball
           // no worse by exact count and a larger smallest volume, to make
           // room (like method 1's moves of the link vertices)
};

// One trial position of a constrained vertex and what it would leave.
struct Trial {
  Point3 p;
  std::size_t bad = 0;     // non-positive tets of the ball
  std::size_t folded = 0;  // non-positive surface triangles around v
  double min_volume = 0;   // binary64 tie-breaker
  bool least_violating = false;
  double negative_volume = 0;  // sum of -volume over the ball's non-positive tets (binary64)
};

// The state of one run: the mesh, the per-vertex surface triangles, and the
// exact non-positive flag of every tet, current during a method-2 pass.
class SurfaceCorrector {
 public:
  SurfaceCorrector(TetMesh& mesh, const MeshTopology& topo, const std::vector<ConstrainedSurface>& surfaces,
                   const SurfaceCorrectionOptions& opt, std::vector<Level>&& levels)
      : mesh_(mesh), topo_(topo), surfaces_(surfaces), opt_(opt), levels_(std::move(levels)),
        bad_(mesh.tets.size(), 0), movable_(mesh.points.size(), 0) {
    // Surface triangles around each vertex, compressed rows of (surface, triangle).
    const std::size_t nv = mesh.points.size();
    tri_offsets_.assign(nv + 1, 0);
    for (const ConstrainedSurface& s : surfaces)
      for (const Triangle& t : s.triangles)
        for (std::int32_t v : t) ++tri_offsets_[v + 1];
    for (std::size_t v = 0; v < nv; ++v) tri_offsets_[v + 1] += tri_offsets_[v];
    tri_refs_.resize(tri_offsets_[nv]);
    std::vector<std::size_t> fill(tri_offsets_.begin(), tri_offsets_.end() - 1);
    for (std::size_t s = 0; s < surfaces.size(); ++s)
      for (std::size_t i = 0; i < surfaces[s].triangles.size(); ++i)
        for (std::int32_t v : surfaces[s].triangles[i])
          tri_refs_[fill[v]++] = {static_cast<std::int32_t>(s), static_cast<std::int32_t>(i)};
    centres_.reserve(surfaces.size());
    for (const ConstrainedSurface& s : surfaces) centres_.push_back(*s.target->star_centre());
    for (std::size_t v = 0; v < nv; ++v) {
      if (!constrained(static_cast<std::int32_t>(v))) continue;
      bool shared = false;
      for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r)
        shared |= surfaces[tri_refs_[r].first].target != surfaces[opt.surface_of[v]].target;
      if (shared) ++shared_;
      else movable_[v] = 1;
    }
  }

  std::size_t shared() const { return shared_; }
  std::size_t descents() const { return descents_; }
  std::size_t work() const { return work_; }
  // The non-positive tets now (exact signs of the pass, current; counted as
  // they change: the budget asks at every step).
  std::size_t bad_now() const { return bad_count_; }

  bool fixed(std::int32_t v) const { return !opt_.fixed.empty() && opt_.fixed[v] != 0; }
  bool constrained(std::int32_t v) const { return opt_.surface_of[v] >= 0 && !fixed(v); }
  bool free_vertex(std::int32_t v) const { return opt_.surface_of[v] < 0 && !fixed(v); }

  // Takes the signs of the last exact census.
  void load(const Census& c) {
    std::fill(bad_.begin(), bad_.end(), 0);
    for (std::int32_t t : c.negative_ids) bad_[t] = 1;
    for (std::int32_t t : c.zero_ids) bad_[t] = 1;
    bad_count_ = c.negative_ids.size() + c.zero_ids.size();
  }

  // Whether some non-positive tet has a free vertex (method 1 has work).
  bool method1_has_work(const Census& c) const {
    for (const auto* ids : {&c.negative_ids, &c.zero_ids})
      for (std::int32_t t : *ids)
        for (std::int32_t v : mesh_.tets[t])
          if (free_vertex(v)) return true;
    return false;
  }

  // One method-2 pass over the movable vertices of the non-positive tets.
  std::size_t pass(SurfaceCorrectionReport& rep, const std::function<bool(std::size_t)>& out_of_budget) {
    std::vector<std::int32_t> candidates;
    for (std::size_t t = 0; t < bad_.size(); ++t)
      if (bad_[t])
        for (std::int32_t v : mesh_.tets[t])
          if (movable_[v]) candidates.push_back(v);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::size_t moves = 0;
    for (std::int32_t v : candidates) {
      if (out_of_budget(moves)) break;
      if (ball_bad(v) == 0) continue;  // fixed by an earlier move of this pass
      ++rep.surface_attempts;
      if (relocate(v, Goal::Repair, rep)) {
        ++moves;
        continue;
      }
      // No repair in place: move the constrained link vertices of v along
      // their targets to widen K(v), then retry v; undo them if v still
      // cannot move (they bought nothing).
      std::vector<std::pair<std::int32_t, Point3>> undo;
      for (std::int32_t w : link_vertices(v)) {
        if (!movable_[w]) continue;
        const Point3 old = mesh_.points[w];
        if (relocate(w, Goal::Widen, rep)) undo.emplace_back(w, old);
      }
      if (!undo.empty()) {
        if (relocate(v, Goal::Repair, rep)) {
          moves += 1 + undo.size();
          rep.surface_moves += undo.size();
          rep.neighbour_moves += undo.size();
          continue;
        }
        for (auto it = undo.rbegin(); it != undo.rend(); ++it) place(it->first, it->second);
      }
      // Nothing repairs v now: a step along the surface that makes its bad
      // tets less negative, for a later round.
      if (opt_.descend && descend(v, rep)) ++descents_;
    }
    return moves;
  }

  // The jam breaker on what the rounds left: free vertices move in space,
  // movable constrained ones slide along their target under this method's
  // exact rules (b) to (d) of the header, checked for the whole region.
  JamBreakerReport break_jams(SurfaceCorrectionReport& rep, const std::function<void(const JamBreakerProgress&)>& progress) {
    std::vector<JamRole> role(mesh_.points.size(), JamRole::Fixed);
    for (std::size_t v = 0; v < role.size(); ++v) {
      const auto w = static_cast<std::int32_t>(v);
      if (free_vertex(w)) role[v] = JamRole::Free;
      else if (movable_[v]) role[v] = JamRole::Slide;
    }
    JamSlideRules rules;
    const auto target = [this](std::int32_t v) -> const TargetSurface& { return *surfaces_[opt_.surface_of[v]].target; };
    rules.project = [&](std::int32_t v, const Point3& p) { return target(v).project(p); };
    rules.normal = [&](std::int32_t v, const Point3& p) { return target(v).normal(p); };
    rules.faces = [&](std::int32_t v, std::vector<JamFace>& out) {
      for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r)
        if (triangle_positive(r)) out.push_back({centres_[tri_refs_[r].first], surfaces_[tri_refs_[r].first].triangles[tri_refs_[r].second]});
    };
    rules.accept = [&](const std::vector<std::int32_t>& moved, const std::vector<Point3>& old) {
      std::vector<std::int32_t> refused;
      std::vector<Point3> now(moved.size());
      for (std::size_t i = 0; i < moved.size(); ++i) {
        now[i] = mesh_.points[moved[i]];
        // (c): on the target.
        if (!finite(now[i]) || !(target(moved[i]).distance(now[i]) <= opt_.on_target_tolerance * target(moved[i]).size())) {
          ++rep.refused_off_target;
          refused.push_back(moved[i]);
        }
      }
      // (b): no surface triangle around a moved vertex that was positive
      // (every moved vertex at its old place) stops being so.
      std::vector<std::size_t> refs;
      for (const std::int32_t v : moved)
        for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r) refs.push_back(r);
      std::sort(refs.begin(), refs.end(), [&](std::size_t a, std::size_t b) { return tri_refs_[a] < tri_refs_[b]; });
      refs.erase(std::unique(refs.begin(), refs.end(), [&](std::size_t a, std::size_t b) { return tri_refs_[a] == tri_refs_[b]; }),
                 refs.end());
      const auto put = [&](const std::vector<Point3>& at) {
        for (std::size_t i = 0; i < moved.size(); ++i) mesh_.points[moved[i]] = at[i];
      };
      put(old);
      std::vector<std::uint8_t> was(refs.size());
      for (std::size_t i = 0; i < refs.size(); ++i) was[i] = triangle_positive(refs[i]);
      put(now);
      for (std::size_t i = 0; i < refs.size(); ++i)
        if (was[i] && !triangle_positive(refs[i])) {
          ++rep.refused_fold;
          const Triangle& f = surfaces_[tri_refs_[refs[i]].first].triangles[tri_refs_[refs[i]].second];
          for (const std::int32_t w : f)
            if (std::find(moved.begin(), moved.end(), w) != moved.end()) refused.push_back(w);
        }
      // (d): the validator, for each moved vertex: the others at their new
      // places, itself at its old one (the state its ring is judged from).
      if (opt_.validator)
        for (std::size_t i = 0; i < moved.size(); ++i) {
          mesh_.points[moved[i]] = old[i];
          const bool ok = opt_.validator(moved[i], now[i], mesh_.points);
          mesh_.points[moved[i]] = now[i];
          if (!ok) {
            ++rep.refused_validator;
            refused.push_back(moved[i]);
          }
        }
      std::sort(refused.begin(), refused.end());
      refused.erase(std::unique(refused.begin(), refused.end()), refused.end());
      return refused;
    };
    return vsdm::break_jams(mesh_, topo_, role, rules, opt_.jam, progress);
  }

  // The clusters of what is left (after the final census).
  std::vector<StuckCluster> stuck(const Census& c) const {
    std::vector<std::int32_t> bad_tets = c.negative_ids;
    bad_tets.insert(bad_tets.end(), c.zero_ids.begin(), c.zero_ids.end());
    std::sort(bad_tets.begin(), bad_tets.end());
    return stuck_clusters(mesh_, topo_, bad_tets, [this](std::int32_t v) { return free_vertex(v); },
                          [this](std::int32_t v) { return !fixed(v); });
  }

 private:
  std::size_t ball_bad(std::int32_t v) const {
    std::size_t n = 0;
    for (std::int32_t t : topo_.one_ball(v)) n += bad_[t];
    return n;
  }

  std::vector<std::int32_t> link_vertices(std::int32_t v) const { return vsdm::link_vertices(mesh_, topo_, v); }

  // Moves v to p and updates the signs of its ball (exact).
  void place(std::int32_t v, const Point3& p) {
    mesh_.points[v] = p;
    for (std::int32_t k : topo_.one_ball(v)) {
      const std::uint8_t b = tet_orientation(mesh_, static_cast<std::size_t>(k)) != Sign::Positive;
      bad_count_ = bad_count_ - bad_[k] + b;
      bad_[k] = b;
    }
    work_ += topo_.one_ball(v).size();
  }

  double min_volume(std::int32_t v) const { return min_ball_volume_approx(mesh_, topo_, v); }

  double negative_volume(std::int32_t v) const {
    double n = 0;
    for (std::int32_t t : topo_.one_ball(v))
      if (bad_[t]) {
        const Tet& k = mesh_.tets[t];
        n += std::max(0.0, -signed_volume_approx(mesh_.points[k[0]], mesh_.points[k[1]], mesh_.points[k[2]],
                                                 mesh_.points[k[3]]));
      }
    return n;
  }

  // Goal::Descend: steps along the surface around v (tangent directions at
  // a few lengths, projected back onto the target), the least negative
  // ball that passes the exact rules.
  bool descend(std::int32_t v, SurfaceCorrectionReport& rep) {
    const TargetSurface& target = *surfaces_[opt_.surface_of[v]].target;
    Before before;
    before.bad = ball_bad(v);
    before.min_volume = min_volume(v);
    before.negative_volume = negative_volume(v);
    if (before.bad == 0 || !(before.negative_volume > 0)) return false;
    for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r) before.positive.push_back(triangle_positive(r));
    const Point3 p0 = mesh_.points[v];
    double edge = 0;
    std::size_t n = 0;
    for (const std::int32_t w : link_vertices(v)) {
      const Point3& q = mesh_.points[w];
      edge += std::sqrt((q[0] - p0[0]) * (q[0] - p0[0]) + (q[1] - p0[1]) * (q[1] - p0[1]) + (q[2] - p0[2]) * (q[2] - p0[2]));
      ++n;
    }
    if (n == 0) return false;
    edge /= static_cast<double>(n);
    const Point3 nrm = target.normal(p0);
    const auto [t1, t2] = tangent_basis(nrm);  // a tangent basis at p0
    Trial best, trial;
    bool found = false;
    for (const double h : {0.3, 0.1, 0.03, 0.01}) {
      for (int k = 0; k < 8; ++k) {
        const double ang = k * 0.7853981633974483;
        const double c = std::cos(ang) * h * edge, s = std::sin(ang) * h * edge;
        const Point3 p = target.project({p0[0] + c * t1[0] + s * t2[0], p0[1] + c * t1[1] + s * t2[1],
                                         p0[2] + c * t1[2] + s * t2[2]});
        if (!evaluate(v, p, Goal::Descend, false, before, rep, trial)) continue;
        if (found && !(trial.negative_volume < best.negative_volume)) continue;
        if (opt_.validator && !opt_.validator(v, trial.p, mesh_.points)) {
          ++rep.refused_validator;
          continue;
        }
        best = trial;
        found = true;
      }
      if (found) break;  // the longest step that helps
    }
    if (!found) return false;
    place(v, best.p);
    ++rep.descent_moves;
    return true;
  }

  bool triangle_positive(std::size_t r) const {
    const auto [s, i] = tri_refs_[r];
    const Triangle& f = surfaces_[s].triangles[i];
    return orientation(centres_[s], mesh_.points[f[0]], mesh_.points[f[1]], mesh_.points[f[2]]) == Sign::Positive;
  }

  // What v's ball and surface triangles were before a move.
  struct Before {
    std::size_t bad = 0;
    double min_volume = 0;
    double negative_volume = 0;
    std::vector<std::uint8_t> positive;  // per surface triangle around v
  };

  // Evaluates v at p by exact predicates: rules (a) to (c) of the header
  // (Goal::Widen: no new non-positive tet, a larger smallest volume).
  bool evaluate(std::int32_t v, const Point3& p, Goal goal, bool least_violating, const Before& before,
                SurfaceCorrectionReport& rep, Trial& out) {
    if (!finite(p) || p == mesh_.points[v]) return false;
    const TargetSurface& target = *surfaces_[opt_.surface_of[v]].target;
    if (!(target.distance(p) <= opt_.on_target_tolerance * target.size())) {
      ++rep.refused_off_target;
      return false;
    }
    const Point3 old = mesh_.points[v];
    mesh_.points[v] = p;
    work_ += topo_.one_ball(v).size() + tri_offsets_[v + 1] - tri_offsets_[v];
    out = Trial{p, 0, 0, INFINITY, least_violating, 0.0};
    bool new_bad = false;
    for (std::int32_t t : topo_.one_ball(v)) {
      const bool nb = tet_orientation(mesh_, static_cast<std::size_t>(t)) != Sign::Positive;
      out.bad += nb;
      new_bad |= nb && !bad_[t];
      const Tet& k = mesh_.tets[t];
      const double vol = signed_volume_approx(mesh_.points[k[0]], mesh_.points[k[1]], mesh_.points[k[2]], mesh_.points[k[3]]);
      out.min_volume = std::min(out.min_volume, vol);
      if (nb) out.negative_volume += std::max(0.0, -vol);
    }
    const bool ok = goal == Goal::Repair    ? out.bad < before.bad && (least_violating || !new_bad)
                    : goal == Goal::Descend ? out.bad <= before.bad && !new_bad &&
                                                  out.negative_volume < 0.999 * before.negative_volume
                                            : !new_bad && out.min_volume > before.min_volume;
    bool folds = false;
    if (ok)
      for (std::size_t r = tri_offsets_[v], i = 0; r < tri_offsets_[v + 1]; ++r, ++i) {
        const bool pos = triangle_positive(r);
        out.folded += !pos;
        folds |= !pos && before.positive[i];
      }
    mesh_.points[v] = old;
    if (!ok) return false;
    if (folds) {
      ++rep.refused_fold;
      return false;
    }
    return true;
  }

  // Step v7, Correction method 2, for one constrained vertex (see header).
  bool relocate(std::int32_t v, Goal goal, SurfaceCorrectionReport& rep) {
    const TargetSurface& target = *surfaces_[opt_.surface_of[v]].target;
    const Level& level = levels_[opt_.surface_of[v]];
    Before before;
    before.bad = ball_bad(v);
    before.min_volume = min_volume(v);
    before.negative_volume = negative_volume(v);
    for (std::size_t r = tri_offsets_[v]; r < tri_offsets_[v + 1]; ++r) before.positive.push_back(triangle_positive(r));
    const bool repair = goal == Goal::Repair;

    const std::vector<HalfSpace3> hs = link_halfspaces(mesh_, topo_, v);
    const Box3 box = link_box(mesh_, topo_, v);
    std::vector<Trial> accepted;
    Trial trial;
    const auto consider = [&](const Point3& p, bool least_violating) {
      if (evaluate(v, p, goal, least_violating, before, rep, trial)) accepted.push_back(trial);
    };

    // Trials from the kernel region: crossings of S inside K, the projection
    // of their mean, and projections of the polytope's points.
    const ApproxPolytope poly = approx_kernel_polytope(hs, box);
    work_ += kClipWorkPerPlane * hs.size();
    if (poly.empty()) {
      rep.kernel_empty += repair;
    } else {
      std::vector<Point3> corners = poly.pts;
      std::sort(corners.begin(), corners.end());
      corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
      Point3 c;
      if (!(approx_volume_centroid(poly, c) > 0)) {
        c = {0, 0, 0};
        for (const Point3& q : corners)
          for (int k = 0; k < 3; ++k) c[k] += q[k] / static_cast<double>(corners.size());
      }
      const double lc = level(c);
      std::vector<Point3> crossings;
      for (const Point3& q : corners) {
        const double lq = level(q);
        if (lc < 1.0 && lq > 1.0) crossings.push_back(crossing(level, c, q));
        else if (lc > 1.0 && lq < 1.0) crossings.push_back(crossing(level, q, c));
      }
      if (crossings.empty()) rep.no_crossing += repair;
      for (const Point3& x : crossings) consider(x, false);
      if (!crossings.empty()) {
        Point3 mean{0, 0, 0};
        for (const Point3& x : crossings)
          for (int k = 0; k < 3; ++k) mean[k] += x[k] / static_cast<double>(crossings.size());
        consider(target.project(mean), false);
      }
      consider(target.project(c), false);
      for (const Point3& q : corners) consider(target.project(q), false);
    }

    // Least-violating trials, when K(v) gave nothing: they only need to
    // lower the count of the ball (an extension, like method 1's).
    if (repair && accepted.empty()) {
      const ApproxMaximin mm = approx_maximin_point(hs, box);
      work_ += mm.work;
      consider(target.project(mm.point), true);
      Point3 g{0, 0, 0};
      std::size_t n = 0;
      for (std::int32_t t : topo_.one_ball(v))
        for (std::int32_t w : mesh_.tets[t])
          if (w != v) {
            for (int k = 0; k < 3; ++k) g[k] += mesh_.points[w][k];
            ++n;
          }
      if (n > 0) {
        for (double& x : g) x /= static_cast<double>(n);
        consider(target.project(g), true);
      }
    }
    if (accepted.empty()) return false;

    std::stable_sort(accepted.begin(), accepted.end(), [](const Trial& a, const Trial& b) {
      return std::make_tuple(a.bad, a.folded, -a.min_volume) < std::make_tuple(b.bad, b.folded, -b.min_volume);
    });
    for (const Trial& t : accepted) {
      if (opt_.validator && !opt_.validator(v, t.p, mesh_.points)) {
        ++rep.refused_validator;
        continue;
      }
      place(v, t.p);
      if (repair) {
        ++rep.surface_moves;
        rep.least_violating_moves += t.least_violating;
      }
      return true;
    }
    return false;
  }

  TetMesh& mesh_;
  const MeshTopology& topo_;
  const std::vector<ConstrainedSurface>& surfaces_;
  const SurfaceCorrectionOptions& opt_;
  std::vector<Level> levels_;                              // one per surface
  std::vector<Point3> centres_;                            // star centre per surface
  std::vector<std::size_t> tri_offsets_;                   // per vertex, into tri_refs_
  std::vector<std::pair<std::int32_t, std::int32_t>> tri_refs_;  // (surface, triangle)
  std::vector<std::uint8_t> bad_;                          // per tet: non-positive (exact)
  std::size_t bad_count_ = 0;                              // of which non-positive
  std::vector<std::uint8_t> movable_;                      // constrained, unfixed, on no other target's surface
  std::size_t shared_ = 0;
  std::size_t descents_ = 0;
  std::size_t work_ = 0;                                   // tet orientations, triangle tests, clips
};

void check_input(const TetMesh& mesh, const MeshTopology& topo, const std::vector<ConstrainedSurface>& surfaces,
                 const SurfaceCorrectionOptions& opt) {
  const std::size_t nv = mesh.points.size();
  if (topo.num_vertices() != nv || topo.num_tets() != mesh.tets.size())
    throw std::invalid_argument("correct_with_surfaces: the topology is not the mesh's (sizes differ)");
  if (opt.surface_of.size() != nv)
    throw std::invalid_argument("correct_with_surfaces: surface_of must have one entry per vertex");
  if (!opt.fixed.empty() && opt.fixed.size() != nv)
    throw std::invalid_argument("correct_with_surfaces: fixed must be empty or have one entry per vertex");
  for (std::int32_t s : opt.surface_of)
    if (s < -1 || s >= static_cast<std::int32_t>(surfaces.size()))
      throw std::invalid_argument("correct_with_surfaces: surface_of holds " + std::to_string(s) + ", expected -1 to " +
                                  std::to_string(static_cast<long long>(surfaces.size()) - 1));
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    if (!surfaces[s].target) throw std::invalid_argument("correct_with_surfaces: surface " + std::to_string(s) + " has no target");
    for (const Triangle& t : surfaces[s].triangles)
      for (std::int32_t v : t) {
        if (v < 0 || static_cast<std::size_t>(v) >= nv)
          throw std::invalid_argument("correct_with_surfaces: surface " + std::to_string(s) + " has vertex " +
                                      std::to_string(v) + " out of range");
        if (opt.surface_of[v] < 0 && (opt.fixed.empty() || !opt.fixed[v]))
          throw std::invalid_argument("correct_with_surfaces: vertex " + std::to_string(v) + " of surface " +
                                      std::to_string(s) + " is neither constrained nor fixed");
      }
  }
}

}  // namespace

double target_level(const TargetSurface& target, const Point3& p) { return Level(target)(p); }

SurfaceCorrectionReport correct_with_surfaces(TetMesh& mesh, const MeshTopology& topo,
                                              const std::vector<ConstrainedSurface>& surfaces,
                                              const SurfaceCorrectionOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  check_input(mesh, topo, surfaces, opt);
  std::vector<Level> levels;
  for (const ConstrainedSurface& s : surfaces) levels.emplace_back(*s.target);

  SurfaceCorrectionReport rep;
  rep.before = exact_census(mesh);
  SurfaceCorrector sc(mesh, topo, surfaces, opt, std::move(levels));
  rep.shared_vertices = sc.shared();

  CorrectionOptions m1;
  m1.fixed.resize(mesh.points.size());
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    m1.fixed[v] = opt.surface_of[v] >= 0 || (!opt.fixed.empty() && opt.fixed[v]);
  m1.max_rounds = opt.method1_max_rounds;
  m1.patience = opt.method1_patience;
  m1.region_share = opt.method1_region_share;
  m1.region_rings = opt.method1_region_rings;
  m1.max_region_vertices = opt.method1_max_region_vertices;

  // The budget of the whole run: method 2's own work plus every method-1
  // run's, each of which gets what is left.
  WorkMeter meter(opt.budget);
  std::size_t census_work = 0;  // one orientation per tet and census
  const auto work = [&] { return sc.work() + rep.method1_work + census_work; };
  std::size_t round_moves = 0;
  const auto out_of_budget = [&](std::size_t moves_so_far) {
    return meter.spent(work(), sc.bad_now(), [&] {
      if (opt.progress) opt.progress({rep.rounds, sc.bad_now(), round_moves + moves_so_far, work(), true, false});
    });
  };

  Census cur = rep.before;
  sc.load(cur);  // the budget's first stretch begins at this count
  bool method1_ran = false;
  std::size_t method1_extensions = 0;  // stretches the method-1 runs granted themselves
  std::int32_t method1_resume = -1;  // untried region seeds of the last method-1 run (its region share spent)
  const auto method1 = [&] {
    m1.region_start = std::max(0, method1_resume);
    // Method 1 gets what is left of this run's current stretch, and may grow
    // by the same rule up to what is left of the cap: its progress is this
    // run's progress (CorrectionBudget).
    m1.budget = opt.budget;
    if (opt.budget.work > 0) {
      m1.budget.work = std::max<std::size_t>(1, meter.limit() - std::min(meter.limit(), work()));
      m1.budget.max_work = meter.cap() - std::min(meter.cap(), work());
      m1.budget.stretch = opt.budget.stretch > 0 ? opt.budget.stretch : opt.budget.work;
    }
    if (opt.budget.seconds > 0) m1.budget.seconds = std::max(1e-3, opt.budget.seconds - meter.seconds());
    m1.progress = [&](const CorrectionProgress& p) {
      if (opt.progress) opt.progress({rep.rounds, p.non_positive, round_moves, work() + p.work, true, true});
    };
    const CorrectionReport r1 = correct_inversions(mesh, m1);
    rep.method1_seconds += r1.seconds;
    rep.method1_work += r1.work;
    method1_extensions += r1.budget_extensions;
    ++rep.method1_runs;
    method1_ran = true;
    method1_resume = r1.region_resume;
    const std::size_t m = r1.vertex_moves + r1.neighbour_moves + r1.improving_moves + r1.region_moves;
    rep.method1_moves += m;
    cur = r1.after;
    sc.load(cur);  // the heartbeats count from these signs
    if (r1.stop == CorrectionStop::WorkBudget || r1.stop == CorrectionStop::TimeGuard) rep.stop = r1.stop;
    return m;
  };
  const auto stopped = [&] {
    return rep.stop == CorrectionStop::WorkBudget || rep.stop == CorrectionStop::TimeGuard || out_of_budget(0);
  };
  rep.stop = CorrectionStop::Done;
  // The paper's v7 order, on request: method 1 on the inner vertices first.
  if (opt.method1_first && !cur.all_positive() && sc.method1_has_work(cur)) method1();

  std::size_t best = cur.total() - cur.positive, stagnant = 0;
  while (!cur.all_positive()) {
    if (stopped()) break;
    if (const auto limit = round_limit(rep.rounds, opt.max_rounds, stagnant, opt.patience)) {
      rep.stop = *limit;
      break;
    }
    ++rep.rounds;
    round_moves = 0;
    // Correction method 2 on the constrained vertices of the non-positive tets.
    sc.load(cur);
    const std::size_t descents_before = sc.descents();
    const std::size_t moves = sc.pass(rep, out_of_budget);
    round_moves = moves;
    const std::size_t descents = sc.descents() - descents_before;
    std::size_t changes = moves + descents;
    if (moves > 0 || descents > 0) {
      cur = exact_census(mesh);
      census_work += mesh.tets.size();
      sc.load(cur);
    }
    // Correction method 1 on what is left, when the surface moves changed
    // its problem, it has not run yet, or its region step has seeds left
    // untried (a stuck method 1 stays stuck on unchanged positions).
    bool regions_pending = false;
    if (!cur.all_positive() && !stopped() && (moves > 0 || !method1_ran || method1_resume >= 0) &&
        sc.method1_has_work(cur)) {
      changes += method1();
      regions_pending = method1_resume >= 0;
    }
    const std::size_t non_positive = cur.total() - cur.positive;
    if (opt.progress) opt.progress({rep.rounds, non_positive, moves, work(), false, false});
    // A round whose method-1 region step stopped at its share of the budget
    // with seeds untried is not stagnant: the next round tries them (issue
    // 12: a 40k-tet phantom stopped for patience with 18 tets left and
    // regions untried; before the share, one round's regions reached them).
    if (non_positive < best) {
      best = non_positive;
      stagnant = 0;
    } else if (descents == 0 && !regions_pending) {
      ++stagnant;
    }
    if (changes == 0 && !regions_pending && !stopped()) {
      rep.stop = CorrectionStop::NoMoves;
      break;
    }
  }
  if (meter.stop()) rep.stop = *meter.stop();
  rep.work = work();
  if (!cur.all_positive() && rep.stop != CorrectionStop::TimeGuard && opt.jam.max_left > 0) {
    rep.jam = sc.break_jams(rep, [&](const JamBreakerProgress& p) {
      if (opt.progress) opt.progress({rep.rounds, p.non_positive, 0, rep.work + p.work, true, false, true});
    });
    if (rep.jam.after < rep.jam.before) cur = exact_census(mesh);
  }
  rep.budget_extensions = meter.extensions() + method1_extensions;
  rep.budget_cap = meter.cap();
  rep.after = cur;
  if (!rep.after.all_positive()) rep.stuck = sc.stuck(rep.after);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace vsdm
