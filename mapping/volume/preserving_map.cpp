#include "mapping/volume/preserving_map.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "kernel/exact/orientation.h"
#include "mapping/metrics/volume_distortion.h"

namespace vsdm {
namespace {

class Preserver {
 public:
  Preserver(TetMesh& mapped, const TetMesh& original, const MeshTopology& topo, const PreservingOptions& opt)
      : m_(mapped), o_(original), topo_(topo), opt_(opt) {
    const std::size_t nt = o_.tets.size();
    orig_angles_.resize(12 * nt);
    orig_share_.resize(nt);
    double vw = 0, pvw = 0;
    for (const Tet& t : o_.tets) vw += volume(o_, t);
    for (const Tet& t : m_.tets) pvw += volume(m_, t);
    for (std::size_t i = 0; i < nt; ++i) {
      angles(o_, o_.tets[i], &orig_angles_[12 * i]);
      orig_share_[i] = volume(o_, o_.tets[i]) / vw;
    }
    inv_pvw_ = 1.0 / pvw;
    // psi_v: equal means of the two terms at the start.
    double sa = 0, sv = 0;
    for (std::size_t i = 0; i < nt; ++i) {
      sa += angle_term(i, m_);
      sv += vol_term(i, m_);
    }
    psi_ = opt.psi_v > 0 ? opt.psi_v : (sa > 0 && sv > 0 ? sv / sa : 1.0);
  }

  double psi() const { return psi_; }

  double energy() const {
    // Eq. (7) sums the 1-ball terms over all vertices: each tet counts once
    // per vertex, four times in all.
    double e = 0;
    for (std::size_t i = 0; i < o_.tets.size(); ++i) e += 4 * tet_energy(i);
    return e;
  }

  // One sweep over the free vertices in a random order; returns the moves.
  std::size_t sweep(std::mt19937_64& rng, PreservingReport& rep) {
    std::vector<std::int32_t> order;
    for (std::size_t v = 0; v < m_.points.size(); ++v)
      if (!opt_.fixed[v] && !topo_.one_ball(static_cast<std::int32_t>(v)).empty()) order.push_back(static_cast<std::int32_t>(v));
    std::shuffle(order.begin(), order.end(), rng);
    if (step_.empty()) step_.assign(m_.points.size(), -1.0);
    std::size_t moves = 0;
    for (std::int32_t v : order) moves += visit(v, rep);
    return moves;
  }

 private:
  static double volume(const TetMesh& m, const Tet& t) {
    return signed_volume_approx(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
  }
  static void angles(const TetMesh& m, const Tet& t, double* out) {
    for (int f = 0; f < 4; ++f) {
      const int* q = kFaceOpposite[f];
      triangle_angles(m.points[t[q[0]]], m.points[t[q[1]]], m.points[t[q[2]]], out + 3 * f);
    }
  }
  double angle_term(std::size_t i, const TetMesh& m) const {
    double a[12];
    angles(m, m.tets[i], a);
    double e = 0;
    for (int k = 0; k < 12; ++k) e += std::fabs(a[k] - orig_angles_[12 * i + k]);
    return e;
  }
  double vol_term(std::size_t i, const TetMesh& m) const {
    return std::fabs(volume(m, m.tets[i]) * inv_pvw_ - orig_share_[i]);
  }
  double tet_energy(std::size_t i) const {
    return (1 - opt_.mu_v) * psi_ * angle_term(i, m_) + opt_.mu_v * vol_term(i, m_);
  }
  // The part of the 1-ball energy of v that depends on v's position: the
  // volume terms and the angles of the three faces through v of each tet
  // (the face opposite v does not change when v moves). Stops summing once
  // past `bound` (a trial that cannot win). Each tet's corner angles come
  // from one |cross| and two atan2, the third being pi minus the others.
  double ball_energy(std::int32_t v, double bound = INFINITY) const {
    const double wa = (1 - opt_.mu_v) * psi_, wv = opt_.mu_v;
    double e = 0;
    for (const std::int32_t ti : topo_.one_ball(v)) {
      const Tet& t = m_.tets[ti];
      const Point3* p[4] = {&m_.points[t[0]], &m_.points[t[1]], &m_.points[t[2]], &m_.points[t[3]]};
      int k = 0;
      while (t[k] != v) ++k;
      const double* orig = &orig_angles_[12 * static_cast<std::size_t>(ti)];
      double ea = 0;
      for (int f = 0; f < 4; ++f) {
        if (f == k) continue;
        const int* q = kFaceOpposite[f];
        double a[3];
        fast_triangle_angles(*p[q[0]], *p[q[1]], *p[q[2]], a);
        ea += std::fabs(a[0] - orig[3 * f]) + std::fabs(a[1] - orig[3 * f + 1]) + std::fabs(a[2] - orig[3 * f + 2]);
      }
      const double vol = signed_volume_approx(*p[0], *p[1], *p[2], *p[3]);
      e += wa * ea + wv * std::fabs(vol * inv_pvw_ - orig_share_[static_cast<std::size_t>(ti)]);
      if (e > bound) return e;
    }
    return e;
  }
  static void fast_triangle_angles(const Point3& a, const Point3& b, const Point3& c, double out[3]) {
    const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double bc[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
    const double cr[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
    const double s = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);  // the same at every corner
    out[0] = std::atan2(s, ab[0] * ac[0] + ab[1] * ac[1] + ab[2] * ac[2]);
    out[1] = std::atan2(s, -(ab[0] * bc[0] + ab[1] * bc[1] + ab[2] * bc[2]));
    out[2] = std::max(0.0, kPi - out[0] - out[1]);
  }
  static constexpr double kPi = 3.14159265358979323846;
  bool ball_positive(std::int32_t v) const {
    for (std::int32_t t : topo_.one_ball(v))
      if (tet_orientation(m_, static_cast<std::size_t>(t)) != Sign::Positive) return false;
    return true;
  }

  // Pattern search at v within its 1-ball; true when v moved.
  bool visit(std::int32_t v, PreservingReport& rep) {
    Point3 c{0, 0, 0};
    double edge = 0;
    std::size_t n = 0;
    for (std::int32_t t : topo_.one_ball(v))
      for (std::int32_t w : m_.tets[t])
        if (w != v) {
          for (int k = 0; k < 3; ++k) c[k] += m_.points[w][k];
          const double d[3] = {m_.points[w][0] - m_.points[v][0], m_.points[w][1] - m_.points[v][1],
                               m_.points[w][2] - m_.points[v][2]};
          edge += std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          ++n;
        }
    for (double& x : c) x /= static_cast<double>(n);
    edge /= static_cast<double>(n);
    double& h = step_[v];
    if (h < 0) h = 0.25 * edge;
    if (h < opt_.min_step * edge) return false;  // this vertex has settled
    const Point3 p0 = m_.points[v];
    const double e0 = ball_energy(v);
    double best = e0;
    Point3 best_p = p0;
    const double dc[3] = {c[0] - p0[0], c[1] - p0[1], c[2] - p0[2]};
    const double dcl = std::sqrt(dc[0] * dc[0] + dc[1] * dc[1] + dc[2] * dc[2]);
    const double dirs[7][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
                               {dcl > 0 ? dc[0] / dcl : 0, dcl > 0 ? dc[1] / dcl : 0, dcl > 0 ? dc[2] / dcl : 0}};
    for (const auto& d : dirs) {
      const Point3 p{p0[0] + h * d[0], p0[1] + h * d[1], p0[2] + h * d[2]};
      m_.points[v] = p;
      const double e = ball_energy(v, best);
      if (e < best) {
        if (ball_positive(v)) {
          best = e;
          best_p = p;
        } else {
          ++rep.refused;
        }
      }
    }
    m_.points[v] = best_p;
    if (best < e0 * (1 - 1e-12)) {
      h *= 1.5;  // success: try a longer step next time
      return true;
    }
    m_.points[v] = p0;
    h *= 0.5;
    return false;
  }

  TetMesh& m_;
  const TetMesh& o_;
  const MeshTopology& topo_;
  const PreservingOptions& opt_;
  std::vector<double> orig_angles_, orig_share_;
  std::vector<double> step_;
  double inv_pvw_ = 1.0;
  double psi_ = 1.0;
};

}  // namespace

PreservingReport preserve_angles_volumes(TetMesh& mapped, const TetMesh& original, const MeshTopology& topo,
                                         const PreservingOptions& opt) {
  if (mapped.tets != original.tets || mapped.points.size() != original.points.size())
    throw std::invalid_argument("preserve_angles_volumes: the meshes differ in tets or vertex count");
  if (opt.fixed.size() != mapped.points.size())
    throw std::invalid_argument("preserve_angles_volumes: fixed must have one entry per vertex");
  if (!(opt.mu_v >= 0 && opt.mu_v <= 1)) throw std::invalid_argument("preserve_angles_volumes: mu_v must be in [0, 1]");
  Preserver p(mapped, original, topo, opt);
  PreservingReport rep;
  rep.psi_v = p.psi();
  rep.energy_before = p.energy();
  std::mt19937_64 rng(opt.seed);
  while (rep.sweeps < opt.max_sweeps) {
    const std::size_t moves = p.sweep(rng, rep);
    ++rep.sweeps;
    rep.moves += moves;
    if (opt.progress) opt.progress(rep.sweeps, moves, p.energy());
    if (moves == 0) {
      rep.converged = true;
      break;
    }
  }
  rep.energy_after = p.energy();
  return rep;
}

}  // namespace vsdm
