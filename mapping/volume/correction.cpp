#include "mapping/volume/correction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "kernel/exact/orientation.h"
#include "kernel/mesh/topology.h"
#include "kernel/mesh/union_find.h"

namespace vsdm {
namespace {

// The state of one run: the mesh, its (fixed) topology, and the exact sign
// of every tet, kept current as vertices move.
class Corrector {
 public:
  Corrector(TetMesh& mesh, const CorrectionOptions& opt, CorrectionReport& rep)
      : mesh_(mesh), opt_(opt), rep_(rep), topo_(MeshTopology::build(mesh)), sign_(mesh.tets.size()),
        moved_at_(mesh.points.size(), 0), failed_at_(mesh.points.size(), 0), region_cursor_(opt.region_start),
        meter_(opt.budget) {
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      sign_[t] = tet_orientation(mesh, t);
      if (sign_[t] != Sign::Positive) ++bad_;
    }
    orientations_ = 2 * mesh.tets.size();  // these signs and the census before
  }

  std::size_t bad() const { return bad_; }
  std::int32_t region_resume() const { return region_cursor_; }

  // The work spent: kernel searches and tet orientations (see
  // CorrectionBudget).
  std::size_t work() const { return rep_.kernel.work + orientations_; }

  // Whether the budget is spent (or the wall-clock guard fired); also the
  // heartbeat of long rounds.
  bool out_of_budget() {
    return meter_.spent(work(), bad_, [this] {
      if (opt_.progress) opt_.progress({rep_.rounds + 1, bad_, round_moves_, work(), true});
    });
  }
  const std::optional<CorrectionStop>& stopped() const { return meter_.stop(); }
  const WorkMeter& meter() const { return meter_; }

  // One round over the free vertices of the non-positive tets (step v3).
  std::size_t round(CorrectionReport& rep) {
    const std::size_t bad_at_start = bad_;
    round_moves_ = 0;
    std::size_t moves = vertex_round(rep);
    if (bad_ > 0 && bad_ >= bad_at_start && !out_of_budget()) moves += region_round(rep);
    return moves;
  }

  // For clusters where single-vertex moves are stuck (every vertex at a
  // local optimum): relax the free vertices of a growing neighbourhood of
  // the cluster together, a few Jacobi sweeps of step v2's "centroid of the
  // polyhedron", and keep the result only when the neighbourhood has fewer
  // non-positive tets, or as many with a larger smallest volume. Bounded:
  // at most region_rings rings and max_region_vertices free vertices, and
  // the work budget. (Skipping the seeds inside a region that bought
  // nothing was tried: on the demo phantom v7 then left 20 tets its first
  // attempt, none without; another seed's region is another region.)
  std::size_t region_round(CorrectionReport& rep) {
    std::size_t moves = 0;
    // Seeds in ascending id order, from where the last region step stopped.
    std::vector<std::int32_t> seeds;
    for (std::size_t t = 0; t < sign_.size(); ++t)
      if (sign_[t] != Sign::Positive) seeds.push_back(static_cast<std::int32_t>(t));
    std::rotate(seeds.begin(), std::lower_bound(seeds.begin(), seeds.end(), std::max(0, region_cursor_)), seeds.end());
    region_cursor_ = -1;
    // This round's share of the work left in the budget's current stretch
    // (CorrectionOptions::region_share; the stretch grows while the run
    // makes progress, CorrectionBudget).
    const std::size_t total = meter_.limit();
    const std::size_t limit =
        total == 0 ? SIZE_MAX
                   : work() + static_cast<std::size_t>(std::clamp(opt_.region_share, 0.0, 1.0) *
                                                       static_cast<double>(total - std::min(total, work())));
    const auto share_spent = [&] { return work() >= limit; };
    std::vector<std::uint8_t> in_set(mesh_.points.size(), 0);
    for (std::int32_t t0 : seeds) {
      if (sign_[t0] == Sign::Positive) continue;  // fixed by an earlier region
      if (out_of_budget()) break;
      if (share_spent()) {
        region_cursor_ = t0;
        break;
      }
      std::vector<std::int32_t> set;
      for (std::int32_t v : mesh_.tets[t0])
        if (!opt_.fixed[v] && !in_set[v]) {
          in_set[v] = 1;
          set.push_back(v);
        }
      bool fixed_it = false;
      for (std::size_t ring = 1; ring <= opt_.region_rings && !fixed_it && !set.empty(); ++ring) {
        const std::size_t n = set.size();
        for (std::size_t i = 0; i < n && set.size() < opt_.max_region_vertices; ++i)
          for (std::int32_t w : link_vertices(set[i]))
            if (!opt_.fixed[w] && !in_set[w] && set.size() < opt_.max_region_vertices) {
              in_set[w] = 1;
              set.push_back(w);
            }
        if (ring > 1 && set.size() == n) break;  // the region cannot grow: nothing new to try
        if (out_of_budget() || share_spent()) break;
        ++rep.region_attempts;
        if (relax_set(set, false, rep) || (!out_of_budget() && relax_set(set, true, rep))) {
          ++moves;
          ++round_moves_;
          ++rep.region_moves;
          fixed_it = sign_[t0] == Sign::Positive;
        }
      }
      for (std::int32_t v : set) in_set[v] = 0;
    }
    return moves;
  }

  // The tets around a vertex set, each once.
  std::vector<std::int32_t> balls(const std::vector<std::int32_t>& set) const {
    std::vector<std::int32_t> out;
    for (std::int32_t v : set)
      for (std::int32_t t : topo_.one_ball(v)) out.push_back(t);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // maximin false: Jacobi sweeps to the centroid of each polyhedron.
  // maximin true: Gauss-Seidel sweeps to each vertex's kernel point, or its
  // least-violating position when the kernel is empty (the exact LP's
  // optimum), as in Freitag and Plassmann's untangling.
  bool relax_set(const std::vector<std::int32_t>& set, bool maximin, CorrectionReport& rep) {
    const std::vector<std::int32_t> touched = balls(set);
    const auto measure = [&](std::size_t& bad, double& vmin) {
      bad = 0;
      vmin = INFINITY;
      orientations_ += touched.size();
      for (std::int32_t t : touched) {
        const Tet& k = mesh_.tets[t];
        bad += tet_orientation(mesh_, static_cast<std::size_t>(t)) != Sign::Positive;
        vmin = std::min(vmin, signed_volume_approx(mesh_.points[k[0]], mesh_.points[k[1]], mesh_.points[k[2]],
                                                   mesh_.points[k[3]]));
      }
    };
    std::size_t bad_before = 0, bad_after = 0;
    double vol_before = 0, vol_after = 0;
    measure(bad_before, vol_before);
    std::vector<Point3> old(set.size()), next(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) old[i] = mesh_.points[set[i]];
    for (int sweep = 0; sweep < 5 && !out_of_budget(); ++sweep) {
      for (std::size_t i = 0; i < set.size(); ++i) {
        if (maximin) {
          if (out_of_budget()) break;
          const KernelPoint k = find_kernel_point(link_halfspaces(mesh_, topo_, set[i]), link_box(mesh_, topo_, set[i]),
                                                  {}, &rep.kernel);
          mesh_.points[set[i]] = k.certified ? k.point : k.least_violating;
          continue;
        }
        const std::vector<std::int32_t> link = link_vertices(set[i]);
        Point3 c{0, 0, 0};
        for (std::int32_t w : link)
          for (int k = 0; k < 3; ++k) c[k] += mesh_.points[w][k] / static_cast<double>(link.size());
        next[i] = c;
        orientations_ += link.size();
      }
      if (!maximin)
        for (std::size_t i = 0; i < set.size(); ++i) mesh_.points[set[i]] = next[i];
    }
    measure(bad_after, vol_after);
    if (bad_after < bad_before || (bad_after == bad_before && vol_after > vol_before)) {
      for (std::size_t i = 0; i < set.size(); ++i) {
        const Point3 p = mesh_.points[set[i]];
        mesh_.points[set[i]] = old[i];
        set_position(set[i], p);
      }
      for (std::int32_t t : touched) sign_[t] = tet_orientation(mesh_, static_cast<std::size_t>(t));
      orientations_ += touched.size();
      bad_ = bad_ - bad_before + bad_after;
      return true;
    }
    for (std::size_t i = 0; i < set.size(); ++i) mesh_.points[set[i]] = old[i];
    return false;
  }

  std::size_t vertex_round(CorrectionReport& rep) {
    std::vector<std::int32_t> candidates;
    for (std::size_t t = 0; t < sign_.size(); ++t)
      if (sign_[t] != Sign::Positive)
        for (std::int32_t v : mesh_.tets[t])
          if (!opt_.fixed[v]) candidates.push_back(v);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::size_t moves = 0;
    const std::size_t moves_before = round_moves_;
    for (std::int32_t v : candidates) {
      round_moves_ = moves_before + moves;
      if (out_of_budget()) break;
      if (!ball_has_bad(v)) continue;  // fixed by an earlier move of this round
      if (try_move(v, rep)) {
        ++rep.vertex_moves;
        ++moves;
        continue;
      }
      // Not star-shaped: move the vertices of its polyhedron into their own
      // kernels, without moving v; then try v again.
      for (std::int32_t w : link_vertices(v)) {
        if (opt_.fixed[w] || out_of_budget()) continue;
        if (try_move(w, rep)) {
          ++rep.neighbour_moves;
          ++moves;
        } else if (try_improve(w)) {
          ++rep.improving_moves;
          ++moves;
        }
      }
      if (!ball_has_bad(v)) continue;
      if (try_move(v, rep)) {
        ++rep.vertex_moves;
        ++moves;
        continue;
      }
      // Still no kernel: the least-violating position of v (the exact LP's
      // optimum), taken only when it leaves strictly fewer non-positive tets
      // around v. An extension of the paper's method for clusters of
      // vertices whose kernels are all empty; it keeps the count monotone.
      if (try_improve(v)) {
        ++rep.improving_moves;
        ++moves;
        continue;
      }
      // Last resort: the centroid of the link vertices (the relaxation of
      // step v2) for v and its link, under the same acceptance rule.
      for (std::int32_t w : link_vertices(v))
        if (!opt_.fixed[w] && !out_of_budget() && try_relax(w)) {
          ++rep.improving_moves;
          ++moves;
        }
      if (try_relax(v)) {
        ++rep.improving_moves;
        ++moves;
      }
    }
    round_moves_ = moves_before + moves;
    return moves;
  }

  // The clusters of what is left, with the kernel outcome of each free vertex.
  std::vector<StuckCluster> stuck(KernelStats& stats) {
    std::vector<std::int32_t> bad_tets;
    for (std::size_t t = 0; t < sign_.size(); ++t)
      if (sign_[t] != Sign::Positive) bad_tets.push_back(static_cast<std::int32_t>(t));
    const auto free = [this](std::int32_t v) { return opt_.fixed[v] == 0; };
    return stuck_clusters(mesh_, topo_, bad_tets, free, free, &stats);
  }

 private:
  bool ball_has_bad(std::int32_t v) const {
    for (std::int32_t t : topo_.one_ball(v))
      if (sign_[t] != Sign::Positive) return true;
    return false;
  }

  std::vector<std::int32_t> link_vertices(std::int32_t v) const { return vsdm::link_vertices(mesh_, topo_, v); }

  // Whether K(v) was found without interior and no vertex of v's link has
  // moved since: then it still has none (K(v) depends on the link only).
  bool known_failed(std::int32_t v) const {
    if (failed_at_[v] == 0) return false;
    for (std::int32_t t : topo_.one_ball(v))
      for (std::int32_t w : mesh_.tets[t])
        if (w != v && moved_at_[w] >= failed_at_[v]) return false;
    return true;
  }

  void set_position(std::int32_t v, const Point3& p) {
    mesh_.points[v] = p;
    moved_at_[v] = ++clock_;
  }

  // Applies new signs of v's ball after a move; returns false (and undoes
  // the move) if more than `allowed_bad` touched tets are non-positive.
  bool commit(std::int32_t v, const Point3& p, std::size_t allowed_bad, std::size_t& bad_before) {
    const Point3 old = mesh_.points[v];
    bad_before = 0;
    for (std::int32_t t : topo_.one_ball(v)) bad_before += sign_[t] != Sign::Positive;
    mesh_.points[v] = p;
    std::vector<Sign>& ns = scratch_sign_;
    ns.clear();
    std::size_t bad_after = 0;
    for (std::int32_t t : topo_.one_ball(v)) {
      ns.push_back(tet_orientation(mesh_, static_cast<std::size_t>(t)));
      bad_after += ns.back() != Sign::Positive;
    }
    orientations_ += ns.size();
    if (bad_after > allowed_bad) {
      mesh_.points[v] = old;
      return false;
    }
    mesh_.points[v] = old;
    set_position(v, p);
    std::size_t i = 0;
    for (std::int32_t t : topo_.one_ball(v)) sign_[t] = ns[i++];
    bad_ = bad_ - bad_before + bad_after;
    return true;
  }

  double min_volume(std::int32_t v) const { return min_ball_volume_approx(mesh_, topo_, v); }

  // The least-violating position (see round()), as in Freitag and
  // Plassmann's LP untangling: accepted when it leaves fewer non-positive
  // tets around v (exact), or as many with a larger smallest volume
  // (binary64, a tie-breaker that lets a cluster unfold step by step; the
  // exact count never rises).
  bool try_improve(std::int32_t v) {
    if (last_.certified || last_vertex_ != v) return false;
    return try_position(v, last_.least_violating);
  }

  // Moves v to p when that leaves fewer non-positive tets around v, or as
  // many with a larger smallest volume.
  bool try_position(std::int32_t v, const Point3& p) {
    if (p == mesh_.points[v]) return false;
    std::size_t before = 0;
    for (std::int32_t t : topo_.one_ball(v)) before += sign_[t] != Sign::Positive;
    const double vol_before = min_volume(v);
    const Point3 old = mesh_.points[v];
    std::size_t b = 0;
    if (!commit(v, p, before, b)) return false;
    std::size_t after = 0;
    for (std::int32_t t : topo_.one_ball(v)) after += sign_[t] != Sign::Positive;
    if (after < before || (after == before && min_volume(v) > vol_before)) return true;
    commit(v, old, before, b);
    return false;
  }

  bool try_relax(std::int32_t v) {
    const std::vector<std::int32_t> link = link_vertices(v);
    if (link.empty()) return false;
    Point3 c{0, 0, 0};
    for (std::int32_t w : link)
      for (int k = 0; k < 3; ++k) c[k] += mesh_.points[w][k] / static_cast<double>(link.size());
    return try_position(v, c);
  }

  // Moves v into its kernel when the kernel has interior. The touched tets'
  // exact census must not get worse (it cannot, the point being certified
  // inside the kernel; a failure would be a bug and the move is undone).
  bool try_move(std::int32_t v, CorrectionReport& rep) {
    last_vertex_ = -1;
    if (known_failed(v)) {
      ++rep.cached_kernels;
      return false;
    }
    const std::vector<HalfSpace3> hs = link_halfspaces(mesh_, topo_, v);
    KernelOptions ko;
    ko.hints = {mesh_.points[v]};
    last_ = find_kernel_point(hs, link_box(mesh_, topo_, v), ko, &rep.kernel);
    last_vertex_ = v;
    if (!last_.certified) {
      failed_at_[v] = ++clock_;
      return false;
    }
    failed_at_[v] = 0;
    if (last_.point == mesh_.points[v] && !ball_has_bad(v)) return false;  // already there
    std::size_t b = 0;
    if (!commit(v, last_.point, 0, b)) {
      // Certified kernel points make every touched tet positive: anything
      // else means the kernel layer is wrong. The move is undone and counted.
      ++rep.undone_moves;
      return false;
    }
    return true;
  }

  TetMesh& mesh_;
  const CorrectionOptions& opt_;
  CorrectionReport& rep_;
  MeshTopology topo_;
  std::vector<Sign> sign_;
  std::size_t bad_ = 0;
  // Move clock: moved_at_[v] is the clock of v's last move, failed_at_[v]
  // the clock at which K(v) was last found without interior (0: never).
  std::vector<std::uint64_t> moved_at_, failed_at_;
  std::uint64_t clock_ = 0;
  KernelPoint last_;              // the last kernel searched, of last_vertex_
  std::int32_t last_vertex_ = -1;
  std::vector<Sign> scratch_sign_;
  // Budget state: tet orientations evaluated (work besides the kernels'),
  // the moves of the current round so far, the meter.
  std::size_t orientations_ = 0, round_moves_ = 0;
  std::int32_t region_cursor_;  // the seed where the last region step stopped (its share spent), or -1
  WorkMeter meter_;
};

}  // namespace

double min_ball_volume_approx(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v) {
  double m = INFINITY;
  for (const std::int32_t t : topo.one_ball(v)) {
    const Tet& k = mesh.tets[t];
    m = std::min(m, signed_volume_approx(mesh.points[k[0]], mesh.points[k[1]], mesh.points[k[2]], mesh.points[k[3]]));
  }
  return m;
}

std::vector<StuckCluster> stuck_clusters(const TetMesh& mesh, const MeshTopology& topo,
                                         const std::vector<std::int32_t>& bad_tets,
                                         const std::function<bool(std::int32_t)>& is_free,
                                         const std::function<bool(std::int32_t)>& movable, KernelStats* stats,
                                         std::size_t max_analysed) {
  // Bad tets sharing a vertex are one cluster.
  UnionFind uf(bad_tets.size());
  std::vector<std::int32_t> owner(mesh.points.size(), -1);
  for (std::size_t i = 0; i < bad_tets.size(); ++i)
    for (std::int32_t v : mesh.tets[bad_tets[i]]) {
      if (owner[v] < 0) owner[v] = static_cast<std::int32_t>(i);
      else uf.unite(owner[v], static_cast<std::int32_t>(i));
    }
  std::vector<StuckCluster> out;
  std::vector<std::int32_t> index(bad_tets.size(), -1);
  for (std::size_t i = 0; i < bad_tets.size(); ++i) {
    const std::int32_t r = uf.find(static_cast<std::int32_t>(i));
    if (index[r] < 0) {
      index[r] = static_cast<std::int32_t>(out.size());
      out.emplace_back();
    }
    StuckCluster& c = out[index[r]];
    c.tets.push_back(bad_tets[i]);
    bool all_fixed = true;
    for (std::int32_t v : mesh.tets[bad_tets[i]]) all_fixed = all_fixed && !is_free(v);
    if (all_fixed) ++c.tets_all_fixed;
  }
  std::vector<std::uint8_t> seen(mesh.points.size(), 0);
  std::size_t analysed = 0;
  for (StuckCluster& c : out)
    for (std::int32_t t : c.tets)
      for (std::int32_t v : mesh.tets[t]) {
        if (!movable(v) || seen[v]) continue;
        seen[v] = 1;
        if (is_free(v)) ++c.free_vertices;
        if (analysed >= max_analysed) {
          ++c.kernel_unanalysed;
          continue;
        }
        ++analysed;
        const KernelResult k = analyze_kernel(link_halfspaces(mesh, topo, v), link_box(mesh, topo, v), {}, stats);
        if (k.kind == KernelKind::Empty) ++c.kernel_empty;
        if (k.kind == KernelKind::Flat) ++c.kernel_flat;
        if (k.kind == KernelKind::Thin) ++c.kernel_thin;
      }
  return out;
}

WorkMeter::WorkMeter(const CorrectionBudget& budget)
    : budget_(budget), t0_(std::chrono::steady_clock::now()), limit_(budget.work),
      cap_(budget.work == 0 ? 0 : std::max(budget.work, budget.max_work)) {}

double WorkMeter::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

bool WorkMeter::spent(std::size_t work, std::size_t bad, const std::function<void()>& beat) {
  // The wall clock is read once per this many work units.
  constexpr std::size_t kTimeCheckWork = 1'000'000;
  if (stop_) return true;
  if (mark_ == SIZE_MAX) mark_ = bad;
  if (limit_ > 0 && work >= limit_) {
    // The growth rule (CorrectionBudget): another stretch while the last one
    // brought the count down, up to the cap.
    if (bad < mark_ && limit_ < cap_) {
      const std::size_t stretch = budget_.stretch > 0 ? budget_.stretch : budget_.work;
      limit_ = std::min(cap_, std::max(work, limit_) + std::max<std::size_t>(1, stretch));
      mark_ = bad;
      ++extensions_;
    }
    if (work >= limit_) {
      stop_ = CorrectionStop::WorkBudget;
      return true;
    }
  }
  if (budget_.seconds > 0 && work - checked_at_ >= kTimeCheckWork) {
    checked_at_ = work;
    if (seconds() > budget_.seconds) {
      stop_ = CorrectionStop::TimeGuard;
      return true;
    }
  }
  if (budget_.heartbeat > 0 && beat && work - beat_at_ >= budget_.heartbeat) {
    beat_at_ = work;
    beat();
  }
  return false;
}

const char* to_string(CorrectionStop s) {
  switch (s) {
    case CorrectionStop::Done: return "done";
    case CorrectionStop::NoMoves: return "no moves";
    case CorrectionStop::Patience: return "no progress";
    case CorrectionStop::MaxRounds: return "round limit";
    case CorrectionStop::WorkBudget: return "work budget spent";
    case CorrectionStop::TimeGuard: return "wall-clock guard";
  }
  return "?";
}

std::optional<CorrectionStop> round_limit(std::size_t rounds, std::size_t max_rounds, std::size_t stagnant,
                                          std::size_t patience) {
  if (rounds >= max_rounds) return CorrectionStop::MaxRounds;
  if (stagnant >= patience) return CorrectionStop::Patience;
  return std::nullopt;
}

CorrectionReport correct_inversions(TetMesh& mesh, const CorrectionOptions& opt) {
  if (opt.fixed.size() != mesh.points.size())
    throw std::invalid_argument("correct_inversions: fixed must have one entry per vertex");
  const auto t0 = std::chrono::steady_clock::now();
  CorrectionReport rep;
  rep.before = exact_census(mesh);
  Corrector c(mesh, opt, rep);
  std::size_t best = c.bad(), stagnant = 0;
  rep.stop = CorrectionStop::Done;
  while (c.bad() > 0) {
    if (const auto limit = round_limit(rep.rounds, opt.max_rounds, stagnant, opt.patience)) {
      rep.stop = *limit;
      break;
    }
    if (c.out_of_budget()) break;
    const std::size_t moves = c.round(rep);
    ++rep.rounds;
    if (opt.progress) opt.progress({rep.rounds, c.bad(), moves, c.work(), false});
    if (c.bad() < best) {
      best = c.bad();
      stagnant = 0;
    } else {
      ++stagnant;
    }
    if (c.stopped()) break;
    if (moves == 0) {
      rep.stop = CorrectionStop::NoMoves;
      break;
    }
  }
  if (c.stopped()) rep.stop = *c.stopped();
  rep.work = c.work();
  rep.budget_extensions = c.meter().extensions();
  rep.budget_cap = c.meter().cap();
  rep.region_resume = c.region_resume();
  rep.after = exact_census(mesh);
  if (!rep.after.all_positive()) rep.stuck = c.stuck(rep.kernel);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace vsdm
