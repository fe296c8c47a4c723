// v9's region lift (see the header).
#include "mapping/volume/region_lift.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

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
       RegionLiftReport& rep)
      : m_(m), topo_(topo), share0_(share0), eta0_(eta0), inv_total_(inv_total), movable_(movable), opt_(opt),
        rep_(rep), slot_(m.points.size(), -1), in_e_(m.tets.size(), 0) {}

  double score(std::int32_t t) {
    ++rep_.evaluations;
    const Tet& k = m_.tets[t];
    const Point3 &a = m_.points[k[0]], &b = m_.points[k[1]], &c = m_.points[k[2]], &d = m_.points[k[3]];
    return v9_tet_score(signed_volume_approx(a, b, c, d), inv_total_, share0_[t], mean_ratio_magnitude(a, b, c, d),
                        eta0_[t], opt_.volume_share_floor, opt_.shape_floor);
  }

  // One seed's region; true when a step was kept. The vertices moved are
  // appended to `moved`.
  bool run(std::int32_t seed, std::vector<std::int32_t>& moved) {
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
  void gather(std::int32_t seed) {
    r_.clear();
    e_.clear();
    for (const std::int32_t v : m_.tets[seed])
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
    cur_.clear();
    for (const std::int32_t t : e_) cur_.push_back(score(t));
    sorted_capped(cur_, front_);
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

  double edge_of(std::int32_t seed) const {
    const Tet& k = m_.tets[seed];
    double s = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const Point3 &a = m_.points[k[i]], &b = m_.points[k[j]];
        s += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      }
    return s / 6;
  }

  // The soft minimum's gradient over R, by forward differences of step h.
  void gradient(double h, std::vector<double>& g) {
    g.assign(3 * r_.size(), 0.0);
    const double m = front_.front(), scale = std::max(m, 1e-3);
    for (std::size_t i = 0; i < e_.size(); ++i) {
      if (!(cur_[i] < opt_.goal)) continue;
      const double w = std::exp(-opt_.softness * (std::min(cur_[i], opt_.goal) - m) / scale);
      if (!(w > 1e-12)) continue;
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
  }

  // No tet of E at or above the floors (1) before the step is below them
  // after it: the lift raises the worst without trading others down.
  bool none_falls_below_floors() const {
    for (std::size_t i = 0; i < e_.size(); ++i)
      if (cur_[i] >= 1 && !(trial_[i] >= 1)) return false;
    return true;
  }

  bool all_positive() const {
    for (const std::int32_t t : e_)
      if (tet_orientation(m_, static_cast<std::size_t>(t)) != Sign::Positive) return false;
    return true;
  }

  // One step up the soft minimum, kept when it raises E's capped scores
  // (leximin) with every tet of E positive; else R is put back bit for bit.
  bool ascend(double edge) {
    if (!(edge > 0) || !std::isfinite(edge)) return false;
    gradient(1e-7 * edge, g_);
    double gmax = 0;
    for (const double x : g_) gmax = std::max(gmax, std::fabs(x));
    if (!(gmax > 0) || !std::isfinite(gmax)) return false;
    const std::vector<Point3> base = positions();
    double alpha = 0.05 * edge / gmax;
    for (int half = 0; half <= 12; ++half, alpha *= 0.5) {
      for (std::size_t i = 0; i < r_.size(); ++i)
        for (int d = 0; d < 3; ++d) m_.points[r_[i]][d] = base[i][d] + alpha * g_[3 * i + d];
      trial_.clear();
      for (const std::int32_t t : e_) trial_.push_back(score(t));
      sorted_capped(trial_, trial_front_);
      if (leximin_compare(trial_front_, front_) > 0 && none_falls_below_floors() && all_positive()) {
        cur_.swap(trial_);
        front_.swap(trial_front_);
        return true;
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
  RegionLiftReport& rep_;
  std::vector<std::int32_t> slot_;  // per vertex: its index in r_, or -1
  std::vector<std::uint8_t> in_e_;  // per tet: in e_
  std::vector<std::int32_t> r_, e_;
  std::vector<double> cur_, front_, trial_, trial_front_, g_;
};

}  // namespace

RegionLiftReport lift_regions(TetMesh& mesh, const MeshTopology& topo, const std::vector<double>& share0,
                              const std::vector<double>& eta0, double inv_total,
                              const std::vector<std::uint8_t>& movable, const std::vector<double>& scores,
                              const RegionLiftOptions& options, std::vector<std::uint8_t>* moved) {
  const std::size_t nt = mesh.tets.size(), nv = mesh.points.size();
  if (share0.size() != nt || eta0.size() != nt || scores.size() != nt || movable.size() != nv)
    throw std::invalid_argument("lift_regions: share0, eta0 and scores need one entry per tet, movable one per vertex");
  std::vector<std::int32_t> seeds;
  for (std::size_t t = 0; t < nt; ++t)
    if (scores[t] < 1) seeds.push_back(static_cast<std::int32_t>(t));
  std::stable_sort(seeds.begin(), seeds.end(), [&](std::int32_t a, std::int32_t b) { return scores[a] < scores[b]; });
  RegionLiftReport rep;
  Lift lift(mesh, topo, share0, eta0, inv_total, movable, options, rep);
  std::vector<std::uint8_t> was_moved(nv, 0);
  std::vector<std::int32_t> now;
  for (const std::int32_t s : seeds) {
    if (rep.seeds == options.max_seeds) break;
    if (!(lift.score(s) < 1)) continue;  // lifted by an earlier region
    ++rep.seeds;
    now.clear();
    if (lift.run(s, now)) ++rep.kept;
    for (const std::int32_t v : now) rep.moved += !was_moved[v], was_moved[v] = 1;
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
         std::to_string(r.moved) + " vertices moved in " + std::to_string(r.steps) + " steps)";
}

}  // namespace vsdm
