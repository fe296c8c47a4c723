// v9's region lift (see the header).
#include "mapping/volume/region_lift.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>

#include "kernel/exact/orientation.h"
#include "mapping/metrics/tet_quality.h"

namespace vsdm {

int leximin_compare(const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double tol = 1e-9 * std::max(std::fabs(a[i]), std::fabs(b[i]));
    if (a[i] > b[i] + tol) return 1;
    if (a[i] < b[i] - tol) return -1;
  }
  return 0;
}

namespace {

class Lift {
 public:
  Lift(TetMesh& m, const MeshTopology& topo, const std::vector<double>& share0, const std::vector<double>& eta0,
       double inv_total, const std::vector<std::uint8_t>& movable, const RegionLiftOptions& opt,
       const RegionLiftSurfaces* surfaces, RegionLiftReport& rep)
      : m_(m), topo_(topo), share0_(share0), eta0_(eta0), inv_total_(inv_total), movable_(movable), opt_(opt),
        surfaces_(surfaces), rep_(rep), slot_(m.points.size(), -1), in_e_(m.tets.size(), 0) {}

  double score(std::int32_t t) {
    ++rep_.evaluations;
    const Tet& k = m_.tets[t];
    const Point3 &a = m_.points[k[0]], &b = m_.points[k[1]], &c = m_.points[k[2]], &d = m_.points[k[3]];
    return v9_tet_score(signed_volume_approx(a, b, c, d), inv_total_, share0_[t], mean_ratio_magnitude(a, b, c, d),
                        eta0_[t], opt_.volume_share_floor, opt_.shape_floor);
  }

  double triangle_score(std::int32_t id) {
    ++rep_.evaluations;
    return surfaces_->score(id);
  }

  // One seed's region (around the seed's vertices); true when a step was
  // kept. The vertices moved are appended to `moved`.
  bool run(const std::vector<std::int32_t>& seed, std::vector<std::int32_t>& moved) {
    gather(seed);
    bool kept = false;
    if (!r_.empty()) {
      const std::vector<Point3> start = positions();
      for (std::size_t step = 0; step < opt_.max_steps && ascend(edge_of(seed)); ++step) {
        ++rep_.steps;
        kept = true;
      }
      for (std::size_t i = 0; i < r_.size(); ++i)
        if (std::memcmp(&m_.points[r_[i]], &start[i], sizeof(Point3)) != 0) moved.push_back(r_[i]);  // bits: -0.0 + 0.0 is 0.0
    }
    for (const std::int32_t v : r_) slot_[v] = -1;
    for (const std::int32_t t : e_) in_e_[t] = 0;
    return kept;
  }

 private:
  void gather(const std::vector<std::int32_t>& seed) {
    r_.clear();
    e_.clear();
    f_.clear();
    around_.clear();
    for (const std::int32_t v : seed)
      for (const std::int32_t t : topo_.one_ball(v))
        for (const std::int32_t w : m_.tets[t])
          if (movable_[w] && slot_[w] < 0) {
            slot_[w] = static_cast<std::int32_t>(r_.size());
            r_.push_back(w);
          }
    for (const std::int32_t v : r_)
      for (const std::int32_t t : topo_.one_ball(v))
        if (!in_e_[t]) {
          in_e_[t] = 1;
          e_.push_back(t);
        }
    std::sort(e_.begin(), e_.end());
    // The surface triangles around the sliding vertices: f_ (ascending ids),
    // per sliding vertex (in R's order) the indices into f_ of its own, and
    // per triangle of f_ the sliding vertices of R on it (asked once each).
    std::vector<std::vector<std::int32_t>> ids(r_.size());
    for (std::size_t i = 0; i < r_.size(); ++i)
      if (movable_[r_[i]] == 2) {
        surfaces_->triangles(r_[i], ids[i]);
        f_.insert(f_.end(), ids[i].begin(), ids[i].end());
      }
    std::sort(f_.begin(), f_.end());
    f_.erase(std::unique(f_.begin(), f_.end()), f_.end());
    around_.assign(r_.size(), {});
    members_.assign(f_.size(), {});
    for (std::size_t i = 0; i < r_.size(); ++i)
      for (const std::int32_t id : ids[i]) {
        const auto k = static_cast<std::size_t>(std::lower_bound(f_.begin(), f_.end(), id) - f_.begin());
        around_[i].push_back(k);
        members_[k].push_back(r_[i]);
      }
    measure(cur_);
    sorted_capped(cur_, front_);
  }

  // The scores of E now: its tets, then its surface triangles.
  void measure(std::vector<double>& out) {
    out.clear();
    for (const std::int32_t t : e_) out.push_back(score(t));
    for (const std::int32_t f : f_) out.push_back(triangle_score(f));
  }

  void sorted_capped(const std::vector<double>& s, std::vector<double>& out) const {
    out.assign(s.begin(), s.end());
    for (double& x : out) x = std::min(opt_.goal, x);
    std::sort(out.begin(), out.end());
  }

  std::vector<Point3> positions() const {
    std::vector<Point3> p;
    for (const std::int32_t v : r_) p.push_back(m_.points[v]);
    return p;
  }

  // The mean length of the edges between the seed's vertices.
  double edge_of(const std::vector<std::int32_t>& seed) const {
    double s = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < seed.size(); ++i)
      for (std::size_t j = i + 1; j < seed.size(); ++j, ++n) {
        const Point3 &a = m_.points[seed[i]], &b = m_.points[seed[j]];
        s += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      }
    return n ? s / static_cast<double>(n) : 0.0;
  }

  // The soft minimum's weight of an element of score s.
  double weight(double s, double m, double scale) const {
    if (!(s < opt_.goal)) return 0;
    const double w = std::exp(-opt_.softness * (std::min(s, opt_.goal) - m) / scale);
    return w > 1e-12 ? w : 0;
  }

  // The soft minimum's gradient over R, by forward differences of step h;
  // a sliding vertex's loses its component along its target's normal.
  void gradient(double h, std::vector<double>& g) {
    g.assign(3 * r_.size(), 0.0);
    const double m = front_.front(), scale = std::max(m, 1e-3);
    for (std::size_t i = 0; i < e_.size(); ++i) {
      const double w = weight(cur_[i], m, scale);
      if (w == 0) continue;
      for (const std::int32_t v : m_.tets[e_[i]]) {
        const std::int32_t r = slot_[v];
        if (r < 0) continue;
        for (int d = 0; d < 3; ++d) {
          const double x = m_.points[v][d];
          m_.points[v][d] = x + h;
          const double s = score(e_[i]);
          m_.points[v][d] = x;
          if (std::isfinite(s)) g[3 * r + d] += w * (s - cur_[i]) / h;
        }
      }
    }
    const std::size_t nt = e_.size();
    for (std::size_t r = 0; r < r_.size(); ++r) {
      if (movable_[r_[r]] != 2) continue;
      const std::int32_t v = r_[r];
      for (const std::size_t k : around_[r]) {
        const double w = weight(cur_[nt + k], m, scale);
        if (w == 0) continue;
        for (int d = 0; d < 3; ++d) {
          const double x = m_.points[v][d];
          m_.points[v][d] = x + h;
          const double s = triangle_score(f_[k]);
          m_.points[v][d] = x;
          if (std::isfinite(s)) g[3 * r + d] += w * (s - cur_[nt + k]) / h;
        }
      }
      const Point3 n = surfaces_->normal(v, m_.points[v]);
      const double dot = g[3 * r] * n[0] + g[3 * r + 1] * n[1] + g[3 * r + 2] * n[2];
      if (std::isfinite(dot))
        for (int d = 0; d < 3; ++d) g[3 * r + d] -= dot * n[d];
    }
  }

  // No element of E at or above the floors (1) before the step is below
  // them after it: the lift raises the worst without trading others down.
  bool none_falls_below_floors() const {
    for (std::size_t i = 0; i < cur_.size(); ++i)
      if (cur_[i] >= 1 && !(trial_[i] >= 1)) return false;
    return true;
  }

  bool all_positive() const {
    for (const std::int32_t t : e_)
      if (tet_orientation(m_, static_cast<std::size_t>(t)) != Sign::Positive) return false;
    return true;
  }

  // The caller's exact rules for every sliding vertex that moved: the ones
  // they refuse, put back bit for bit; true when none was.
  bool put_back_refused(const std::vector<Point3>& base) {
    bool none = true;
    for (std::size_t i = 0; i < r_.size(); ++i)
      if (movable_[r_[i]] == 2 && std::memcmp(&m_.points[r_[i]], &base[i], sizeof(Point3)) != 0 &&
          !surfaces_->accept(r_[i])) {
        m_.points[r_[i]] = base[i];
        none = false;
      }
    return none;
  }

  // The steepest ascent of the smallest score at first order: the point of
  // least norm in the convex hull of the gradients of the active elements
  // (those within a twentieth of the smallest capped score, and those at
  // most a twentieth above the floors, which must not fall below them), by
  // Frank-Wolfe steps. Along it every active element rises at first order
  // (d . g_i >= |d|^2), where the soft minimum's weighted sum can lower the
  // smallest: around a structure's sharp vertex the passes leave tens of
  // elements at the floors, and their pull outweighs the one below.
  // Zero when no direction raises them all (a max-min stationary point).
  void maxmin_direction(double h, std::vector<double>& d) {
    const double m = front_.front(), near = m + 0.05 * std::max(m, 1e-3);
    const std::size_t nt = e_.size();
    // Per active element: its gradient as (index into d, value) entries.
    grads_.clear();
    const auto active = [&](double s) { return s < opt_.goal && (s <= near || (s >= 1 && s <= 1.05)); };
    const auto tangent = [&](std::size_t first) {  // a sliding vertex's entries lose their normal part
      for (std::size_t k = first; k + 2 < grad_.size(); k += 3) {
        const std::size_t r = grad_[k].first / 3;
        if (movable_[r_[r]] != 2) continue;
        const Point3 n = surfaces_->normal(r_[r], m_.points[r_[r]]);
        const double dot = grad_[k].second * n[0] + grad_[k + 1].second * n[1] + grad_[k + 2].second * n[2];
        if (std::isfinite(dot))
          for (int c = 0; c < 3; ++c) grad_[k + c].second -= dot * n[c];
      }
    };
    for (std::size_t i = 0; i < cur_.size(); ++i) {
      if (!active(cur_[i])) continue;
      grad_.clear();
      const bool tet = i < nt;
      const std::int32_t* vs = tet ? m_.tets[e_[i]].data() : nullptr;
      const std::vector<std::int32_t>* tri = tet ? nullptr : &members_[i - nt];
      const std::size_t count = tet ? 4 : tri->size();
      bool finite = true;
      for (std::size_t j = 0; j < count; ++j) {
        const std::int32_t v = tet ? vs[j] : (*tri)[j];
        const std::int32_t r = slot_[v];
        if (r < 0) continue;
        for (int c = 0; c < 3; ++c) {
          const double x = m_.points[v][c];
          m_.points[v][c] = x + h;
          const double sc = tet ? score(e_[i]) : triangle_score(f_[i - nt]);
          m_.points[v][c] = x;
          const double g = (sc - cur_[i]) / h;
          finite = finite && std::isfinite(g);
          grad_.push_back({3 * static_cast<std::size_t>(r) + static_cast<std::size_t>(c), g});
        }
      }
      if (!finite || grad_.empty()) continue;
      tangent(0);
      grads_.push_back(grad_);
    }
    d.assign(3 * r_.size(), 0.0);
    if (grads_.empty()) return;
    const auto dot = [&](const std::vector<std::pair<std::size_t, double>>& g) {
      double s = 0;
      for (const auto& [k, x] : g) s += x * d[k];
      return s;
    };
    const auto norm2 = [](const std::vector<std::pair<std::size_t, double>>& g) {
      double s = 0;
      for (const auto& e : g) s += e.second * e.second;
      return s;
    };
    // Start at the active gradient of least norm.
    std::size_t start = 0;
    for (std::size_t i = 1; i < grads_.size(); ++i)
      if (norm2(grads_[i]) < norm2(grads_[start])) start = i;
    for (const auto& [k, x] : grads_[start]) d[k] = x;
    for (int it = 0; it < 200; ++it) {
      double dd = 0;
      for (const double x : d) dd += x * x;
      std::size_t best = 0;
      double low = INFINITY;
      for (std::size_t i = 0; i < grads_.size(); ++i) {
        const double v = dot(grads_[i]);
        if (v < low) low = v, best = i;
      }
      if (!(dd - low > 1e-6 * dd)) break;  // every active gradient is at least |d|^2 along d
      // Line search between d and g = grads_[best]: |(1-l) d + l g|^2 least.
      const double gg = norm2(grads_[best]), denom = dd - 2 * low + gg;
      if (!(denom > 0)) break;
      const double l = std::min(1.0, std::max(0.0, (dd - low) / denom));
      for (double& x : d) x *= 1 - l;
      for (const auto& [k, x] : grads_[best]) d[k] += l * x;
    }
    // Whether the direction raises every active element, at first order.
    double dd = 0;
    for (const double x : d) dd += x * x;
    for (const auto& g : grads_)
      if (!(dot(g) > 0.5 * dd)) {
        d.assign(d.size(), 0.0);
        return;
      }
  }

  // One step up, kept when it raises E's capped scores (leximin) with every
  // tet of E positive and the slides accepted; else R is put back bit for
  // bit. The max-min direction first, then the soft minimum's gradient.
  bool ascend(double edge) {
    if (!(edge > 0) || !std::isfinite(edge)) return false;
    const std::vector<Point3> base = positions();
    if (opt_.maxmin_direction) {
      maxmin_direction(1e-7 * edge, g_);
      if (step_along(g_, edge, base)) return true;
    }
    gradient(1e-7 * edge, g_);
    return step_along(g_, edge, base);
  }

  bool step_along(const std::vector<double>& g, double edge, const std::vector<Point3>& base) {
    double gmax = 0;
    for (const double x : g) gmax = std::max(gmax, std::fabs(x));
    if (!(gmax > 0) || !std::isfinite(gmax)) return false;
    double alpha = 0.05 * edge / gmax;
    for (int half = 0; half <= 12; ++half, alpha *= 0.5) {
      for (std::size_t i = 0; i < r_.size(); ++i) {
        Point3 p;
        for (int d = 0; d < 3; ++d) p[d] = base[i][d] + alpha * g[3 * i + d];
        if (movable_[r_[i]] == 2 && !(p == base[i])) p = surfaces_->project(r_[i], p);
        m_.points[r_[i]] = p;
      }
      // The slides the rules refuse go back, and the step is judged with the
      // rest (as in the jam breaker): a sharp vertex whose sliver triangles
      // fold at the smallest slide would otherwise block every step of its
      // region. A slide put back changes the triangles it shares with the
      // others, so the rules are asked again until they refuse none: each
      // round puts back at least one, so at most as many rounds as slides.
      for (std::size_t round = 0; round <= r_.size(); ++round) {
        if (!put_back_refused(base)) continue;
        measure(trial_);
        sorted_capped(trial_, trial_front_);
        if (leximin_compare(trial_front_, front_) > 0 && none_falls_below_floors() && all_positive()) {
          cur_.swap(trial_);
          front_.swap(trial_front_);
          return true;
        }
        break;
      }
    }
    for (std::size_t i = 0; i < r_.size(); ++i) m_.points[r_[i]] = base[i];
    return false;
  }

  TetMesh& m_;
  const MeshTopology& topo_;
  const std::vector<double>& share0_;
  const std::vector<double>& eta0_;
  const double inv_total_;
  const std::vector<std::uint8_t>& movable_;
  const RegionLiftOptions& opt_;
  const RegionLiftSurfaces* surfaces_;
  RegionLiftReport& rep_;
  std::vector<std::int32_t> slot_;  // per vertex: its index in r_, or -1
  std::vector<std::uint8_t> in_e_;  // per tet: in e_
  std::vector<std::int32_t> r_, e_, f_;  // R, E's tets, E's surface triangles (the caller's ids)
  std::vector<std::vector<std::size_t>> around_;  // per vertex of R: indices into f_ of its triangles
  std::vector<std::vector<std::int32_t>> members_;  // per triangle of f_: the sliding vertices of R on it
  std::vector<double> cur_, front_, trial_, trial_front_, g_;
  std::vector<std::pair<std::size_t, double>> grad_;                 // maxmin_direction's scratch
  std::vector<std::vector<std::pair<std::size_t, double>>> grads_;  // its active gradients
};

}  // namespace

RegionLiftReport lift_regions(TetMesh& mesh, const MeshTopology& topo, const std::vector<double>& share0,
                              const std::vector<double>& eta0, double inv_total,
                              const std::vector<std::uint8_t>& movable, const std::vector<double>& scores,
                              const RegionLiftOptions& options, std::vector<std::uint8_t>* moved,
                              const RegionLiftSurfaces* surfaces) {
  const std::size_t nt = mesh.tets.size(), nv = mesh.points.size();
  if (share0.size() != nt || eta0.size() != nt || scores.size() != nt || movable.size() != nv)
    throw std::invalid_argument("lift_regions: share0, eta0 and scores need one entry per tet, movable one per vertex");
  for (std::size_t v = 0; v < nv; ++v) {
    if (movable[v] > 2)
      throw std::invalid_argument("lift_regions: movable[" + std::to_string(v) + "] is " + std::to_string(movable[v]) +
                                  ", expected 0 (fixed), 1 (free) or 2 (slides)");
    if (movable[v] == 2 && !(surfaces && surfaces->project && surfaces->normal && surfaces->triangles &&
                             surfaces->score && surfaces->accept))
      throw std::invalid_argument("lift_regions: vertex " + std::to_string(v) +
                                  " slides, but the surfaces' project, normal, triangles, score and accept are not all given");
  }
  if (surfaces)
    for (const RegionLiftSurfaces::Seed& s : surfaces->seeds)
      for (const std::int32_t v : s.vertices)
        if (v < 0 || static_cast<std::size_t>(v) >= nv)
          throw std::invalid_argument("lift_regions: a surface seed has vertex " + std::to_string(v) + " out of range");
  // The seeds: (score, 0 for a tet and 1 for a triangle, id, its place).
  struct Seed {
    double score;
    int kind;
    std::int32_t id;
    std::size_t at;
  };
  std::vector<Seed> seeds;
  for (std::size_t t = 0; t < nt; ++t)
    if (scores[t] < 1) seeds.push_back({scores[t], 0, static_cast<std::int32_t>(t), t});
  if (surfaces)
    for (std::size_t i = 0; i < surfaces->seeds.size(); ++i)
      if (surfaces->seeds[i].score < 1) seeds.push_back({surfaces->seeds[i].score, 1, surfaces->seeds[i].id, i});
  std::stable_sort(seeds.begin(), seeds.end(), [](const Seed& a, const Seed& b) {
    if (a.score != b.score) return a.score < b.score;
    return a.kind != b.kind ? a.kind < b.kind : a.id < b.id;
  });
  RegionLiftReport rep;
  Lift lift(mesh, topo, share0, eta0, inv_total, movable, options, surfaces, rep);
  std::vector<std::uint8_t> was_moved(nv, 0);
  std::vector<std::int32_t> now, vertices;
  for (const Seed& s : seeds) {
    if (rep.seeds == options.max_seeds) break;
    // Lifted by an earlier region?
    if (!((s.kind == 0 ? lift.score(s.id) : lift.triangle_score(s.id)) < 1)) continue;
    ++rep.seeds;
    if (s.kind == 0)
      vertices.assign(mesh.tets[s.at].begin(), mesh.tets[s.at].end());
    else
      vertices.assign(surfaces->seeds[s.at].vertices.begin(), surfaces->seeds[s.at].vertices.end());
    now.clear();
    if (lift.run(vertices, now)) ++rep.kept;
    for (const std::int32_t v : now) {
      if (!was_moved[v]) ++rep.moved, rep.slid += movable[v] == 2;
      was_moved[v] = 1;
    }
  }
  if (moved) {
    moved->resize(nv, 0);
    for (std::size_t v = 0; v < nv; ++v) (*moved)[v] = (*moved)[v] || was_moved[v];
  }
  return rep;
}

std::string lift_note(const RegionLiftReport& r) {
  if (r.seeds == 0) return "";
  return "region lift: " + std::to_string(r.kept) + " of " + std::to_string(r.seeds) + " regions kept (" +
         std::to_string(r.moved) + " vertices moved" +
         (r.slid ? ", " + std::to_string(r.slid) + " of them along their target," : "") + " in " +
         std::to_string(r.steps) + " steps" + (r.rounds > 1 ? ", " + std::to_string(r.rounds) + " rounds" : "") + ")";
}

}  // namespace vsdm
