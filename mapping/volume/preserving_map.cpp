#include "mapping/volume/preserving_map.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "kernel/exact/orientation_filter.h"
#include "kernel/mesh/vertex_colouring.h"
#include "kernel/parallel/thread_pool.h"
#include "mapping/metrics/face_angles.h"
#include "mapping/rng.h"

namespace vsdm {
namespace {

inline std::int8_t sign_of(double x) { return static_cast<std::int8_t>((x > 0) - (x < 0)); }

// The unit vector along -g; zero when g is zero or not finite.
inline Point3 descent(const Point3& g) {
  const double l = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(l > 0) || !std::isfinite(l)) return {0, 0, 0};
  return {-g[0] / l, -g[1] / l, -g[2] / l};
}

// d(angle at corner b of triangle (a, b, c)) / d(a): minus the unit vector
// perpendicular to b->a, in the plane, towards c, over |a - b|. Zero for a
// triangle too thin to tell (its contribution is then left out).
inline void corner_gradient(const Point3& a, const Point3& b, const Point3& c, double g[3]) {
  const double u[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  const double w[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
  const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const double k = (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) / uu;
  const double p[3] = {w[0] - k * u[0], w[1] - k * u[1], w[2] - k * u[2]};
  const double pl = std::sqrt((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) * uu);
  if (!(pl > 0) || !std::isfinite(pl)) {
    g[0] = g[1] = g[2] = 0;
    return;
  }
  for (int i = 0; i < 3; ++i) g[i] = -p[i] / pl;
}

// The key of a point on a Morton (Z-order) curve through the box [lo, hi]:
// 21 bits per axis interleaved. Sorting by it puts vertices that are close
// in space close in memory.
std::uint64_t morton_key(const Point3& p, const Point3& lo, const Point3& inv) {
  std::uint64_t key = 0;
  std::uint32_t c[3];
  for (int i = 0; i < 3; ++i) {
    const double x = std::min(std::max((p[i] - lo[i]) * inv[i], 0.0), 1.0);
    c[i] = static_cast<std::uint32_t>(x * 2097151.0);  // 2^21 - 1
  }
  for (int b = 20; b >= 0; --b)
    for (int i = 0; i < 3; ++i) key = (key << 1) | ((c[i] >> b) & 1u);
  return key;
}

// A tet of the renumbered problem: its vertices (new ids) and the faces it
// evaluates. Every face of the mesh is evaluated by one tet holding it, its
// owner; the faces a tet owns are stored one after the other from `face`,
// in the order of its local faces (kFaceOpposite), their corners in the
// order kFaceOpposite gives.
struct TetRecord {
  Tet v;
  std::uint32_t face = 0;  // first owned face
  std::uint8_t owned = 0;  // bit i: the tet owns its local face i
};

// A face: the original angles at its corners, the angle error at the
// current positions, the signs of the corner errors and the number of tets
// holding it (2 inside the mesh, 1 on its boundary; Eq. (8) counts a face
// once per tet).
struct FaceRecord {
  double orig[3];
  double err;
  std::int8_t sgn[3];
  std::uint8_t mult;
};

// The position of local face i among the faces tet t owns: the number of
// owned faces before it (a 4-bit popcount, by table: without -mpopcnt the
// builtin is a library call).
inline std::uint32_t owned_face(const TetRecord& t, int i) {
  static constexpr std::uint8_t kBits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  return t.face + kBits[t.owned & ((1u << i) - 1u)];
}

// Per-call scratch of one trial: the volume deviation of each tet of the
// ball and the angle error (and signs) of each face the ball's tets own
// through the vertex, in iteration order.
struct Trial {
  std::vector<double> dev, err;
  std::vector<std::int8_t> sgn;  // 3 per face
  void clear() {
    dev.clear();
    err.clear();
    sgn.clear();
  }
};

struct Counters {
  std::atomic<std::size_t> moves{0}, trials{0}, refused{0}, exact{0};
};

// The problem renumbered for memory locality: vertices along a Morton
// curve, tets by their first vertex in that order, each tet's owned faces
// next to each other. A visit then reads a few nearby stretches of memory
// instead of scattered ones (on the paper-scale phantom the data is ten
// times the size of the caches, and the mesh generator's order is not
// spatial). The arithmetic is that of the mesh's own numbering.
class Preserver {
 public:
  Preserver(const TetMesh& mapped, const TetMesh& original, const MeshTopology& topo, const PreservingOptions& opt,
            ThreadPool& pool)
      : opt_(opt), pool_(pool) {
    const std::size_t nv = mapped.points.size(), nt = mapped.tets.size();
    // Vertices along the Morton curve of their mapped positions.
    Point3 lo = mapped.points.empty() ? Point3{0, 0, 0} : mapped.points[0], hi = lo;
    for (const Point3& p : mapped.points)
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], p[i]);
        hi[i] = std::max(hi[i], p[i]);
      }
    Point3 inv{};
    for (int i = 0; i < 3; ++i) inv[i] = hi[i] > lo[i] ? 1.0 / (hi[i] - lo[i]) : 0.0;
    std::vector<std::pair<std::uint64_t, std::int32_t>> keyed(nv);
    for (std::size_t v = 0; v < nv; ++v) keyed[v] = {morton_key(mapped.points[v], lo, inv), static_cast<std::int32_t>(v)};
    std::sort(keyed.begin(), keyed.end());
    old_of_.resize(nv);
    new_of_.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      old_of_[i] = keyed[i].second;
      new_of_[keyed[i].second] = static_cast<std::int32_t>(i);
    }
    keyed = {};
    points_.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) points_[i] = mapped.points[old_of_[i]];
    // Tets by their smallest new vertex id (a counting sort, stable).
    std::vector<std::int64_t> start(nv + 1, 0);
    auto first_vertex = [&](std::size_t t) {
      const Tet& k = mapped.tets[t];
      return std::min(std::min(new_of_[k[0]], new_of_[k[1]]), std::min(new_of_[k[2]], new_of_[k[3]]));
    };
    for (std::size_t t = 0; t < nt; ++t) ++start[first_vertex(t) + 1];
    for (std::size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
    std::vector<std::int32_t> old_tet(nt);
    for (std::size_t t = 0; t < nt; ++t) old_tet[start[first_vertex(t)]++] = static_cast<std::int32_t>(t);
    start = {};
    // The owner of a face is the first tet in the new order holding it.
    std::vector<std::uint8_t> mult(topo.faces().size(), 0);
    for (std::size_t t = 0; t < nt; ++t)
      for (int i = 0; i < 4; ++i) ++mult[topo.tet_face(t, i)];
    std::vector<std::uint8_t> taken(topo.faces().size(), 0);
    tets_.resize(nt);
    std::size_t nf = 0;
    for (std::size_t j = 0; j < nt; ++j) {
      const std::size_t t = static_cast<std::size_t>(old_tet[j]);
      TetRecord& r = tets_[j];
      for (int i = 0; i < 4; ++i) r.v[i] = new_of_[mapped.tets[t][i]];
      r.face = static_cast<std::uint32_t>(nf);
      for (int i = 0; i < 4; ++i) {
        const std::int32_t f = topo.tet_face(t, i);
        if (!taken[f]) {
          taken[f] = 1;
          r.owned |= static_cast<std::uint8_t>(1u << i);
          ++nf;
        }
      }
    }
    taken = {};
    faces_.resize(nf);
    share_.resize(nt);
    dev_.resize(nt);
    const double vw = ordered_sum(pool_, nt, [&](std::size_t t) { return volume(original.points, original.tets[t]); });
    const double pvw = ordered_sum(pool_, nt, [&](std::size_t t) { return volume(mapped.points, mapped.tets[t]); });
    inv_pvw_ = 1.0 / pvw;
    pool_.for_chunks(nt, 4096, [&](std::size_t b, std::size_t e) {
      for (std::size_t j = b; j < e; ++j) {
        const std::size_t t = static_cast<std::size_t>(old_tet[j]);
        const Tet& k = original.tets[t];
        share_[j] = volume(original.points, k) / vw;
        dev_[j] = volume(points_, tets_[j].v) * inv_pvw_ - share_[j];
        for (int i = 0; i < 4; ++i)
          if (tets_[j].owned >> i & 1u) {
            FaceRecord& f = faces_[owned_face(tets_[j], i)];
            const int* q = kFaceOpposite[i];
            face_angles(original.points[k[q[0]]], original.points[k[q[1]]], original.points[k[q[2]]], f.orig);
            f.mult = mult[topo.tet_face(t, i)];
            double a[3];
            face_angles(points_[tets_[j].v[q[0]]], points_[tets_[j].v[q[1]]], points_[tets_[j].v[q[2]]], a);
            f.err = face_error(f, a, f.sgn);
          }
      }
    });
    // The 1-ball of every vertex: (tet << 2) | local index, ascending tets.
    ball_start_.assign(nv + 1, 0);
    for (const TetRecord& r : tets_)
      for (const std::int32_t v : r.v) ++ball_start_[static_cast<std::size_t>(v) + 1];
    for (std::size_t i = 0; i < nv; ++i) ball_start_[i + 1] += ball_start_[i];
    ball_.resize(static_cast<std::size_t>(ball_start_[nv]));
    std::vector<std::int64_t> fill(ball_start_.begin(), ball_start_.end() - 1);
    for (std::size_t j = 0; j < nt; ++j)
      for (int i = 0; i < 4; ++i)
        ball_[static_cast<std::size_t>(fill[tets_[j].v[i]]++)] = static_cast<std::uint32_t>(j << 2 | static_cast<unsigned>(i));
    // psi_v: equal means of the two terms at the start.
    const double sa = angle_sum(), sv = volume_sum();
    psi_ = opt.psi_v > 0 ? opt.psi_v : (sa > 0 && sv > 0 ? sv / sa : 1.0);
    wa_ = (1 - opt.mu_v) * psi_;
    wv_ = opt.mu_v;
    step_.assign(nv, -1.0);
    floor_.assign(nv, 0.0);
  }

  double psi() const { return psi_; }
  std::int32_t new_id(std::int32_t old) const { return new_of_[old]; }

  // Eq. (7) sums the 1-ball terms over all vertices: each tet counts once
  // per vertex, four times in all, and a face once per tet holding it.
  double energy() const { return 4 * (wa_ * angle_sum() + wv_ * volume_sum()); }

  // One sweep: the colours in a random order, the vertices of a colour
  // (new ids, ascending) concurrently. Returns the moves.
  std::size_t sweep(const std::vector<std::vector<std::int32_t>>& colours, Rng& rng, Counters& count) {
    std::vector<std::size_t> order(colours.size());
    for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    const std::size_t before = count.moves.load();
    for (const std::size_t c : order) {
      const std::vector<std::int32_t>& vs = colours[c];
      pool_.for_chunks(vs.size(), 64, [&](std::size_t b, std::size_t e) {
        Trial cur, best;
        std::size_t moves = 0, trials = 0, refused = 0, exact = 0;
        for (std::size_t i = b; i < e; ++i) moves += visit(vs[i], cur, best, trials, refused, exact);
        count.moves += moves;
        count.trials += trials;
        count.refused += refused;
        count.exact += exact;
      });
    }
    return count.moves.load() - before;
  }

  // The positions, back in the mesh's numbering.
  void write_back(TetMesh& mapped) const {
    for (std::size_t i = 0; i < points_.size(); ++i) mapped.points[old_of_[i]] = points_[i];
  }

 private:
  static double volume(const std::vector<Point3>& p, const Tet& k) {
    return orientation_estimate(p[k[0]], p[k[1]], p[k[2]], p[k[3]]).det / 6.0;
  }
  static double face_error(const FaceRecord& f, const double a[3], std::int8_t* sgn) {
    for (int j = 0; j < 3; ++j) sgn[j] = sign_of(a[j] - f.orig[j]);
    return std::fabs(a[0] - f.orig[0]) + std::fabs(a[1] - f.orig[1]) + std::fabs(a[2] - f.orig[2]);
  }
  double angle_sum() const {
    return ordered_sum(pool_, faces_.size(), [&](std::size_t f) { return faces_[f].mult * faces_[f].err; });
  }
  double volume_sum() const {
    return ordered_sum(pool_, dev_.size(), [&](std::size_t t) { return std::fabs(dev_[t]); });
  }
  const std::uint32_t* ball_begin(std::int32_t v) const { return ball_.data() + ball_start_[v]; }
  const std::uint32_t* ball_end(std::int32_t v) const { return ball_.data() + ball_start_[v + 1]; }

  // The local energy of v at its current position, from the caches, summed
  // in the order evaluate() sums (so that the two compare bit for bit).
  double cached_energy(std::int32_t v) const {
    double e = 0;
    for (const std::uint32_t* b = ball_begin(v); b != ball_end(v); ++b) {
      const std::size_t t = *b >> 2;
      const int k = static_cast<int>(*b & 3u);
      const TetRecord& r = tets_[t];
      e += wv_ * std::fabs(dev_[t]);
      for (int i = 0; i < 4; ++i)
        if (i != k && (r.owned >> i & 1u)) {
          const FaceRecord& f = faces_[owned_face(r, i)];
          e += wa_ * f.mult * f.err;
        }
    }
    return e;
  }

  // The local energy of v moved to y, into `out`; stops (returning a value
  // above `bound`) as soon as the partial sum passes `bound`, and returns
  // infinity when a tet of the ball is not strictly positive at y (exact).
  double evaluate(std::int32_t v, const Point3& y, double bound, Trial& out, std::size_t& refused,
                  std::size_t& exact) const {
    out.clear();
    double e = 0;
    for (const std::uint32_t* b = ball_begin(v); b != ball_end(v); ++b) {
      const std::size_t t = *b >> 2;
      const int k = static_cast<int>(*b & 3u);
      const TetRecord& r = tets_[t];
      const Point3* p[4] = {&points_[r.v[0]], &points_[r.v[1]], &points_[r.v[2]], &points_[r.v[3]]};
      p[k] = &y;
      const OrientationEstimate o = orientation_estimate(*p[0], *p[1], *p[2], *p[3]);
      Sign s = o.sign;
      if (!o.certain) {
        ++exact;
        s = orientation(*p[0], *p[1], *p[2], *p[3]);
      }
      if (s != Sign::Positive) {
        ++refused;
        return INFINITY;
      }
      const double dev = o.det / 6.0 * inv_pvw_ - share_[t];
      out.dev.push_back(dev);
      e += wv_ * std::fabs(dev);
      for (int i = 0; i < 4; ++i)
        if (i != k && (r.owned >> i & 1u)) {
          const FaceRecord& f = faces_[owned_face(r, i)];
          const int* q = kFaceOpposite[i];
          double a[3];
          face_angles(*p[q[0]], *p[q[1]], *p[q[2]], a);
          std::int8_t sg[3];
          const double err = face_error(f, a, sg);
          out.err.push_back(err);
          out.sgn.insert(out.sgn.end(), sg, sg + 3);
          e += wa_ * f.mult * err;
        }
      if (e > bound) return e;
    }
    return e;
  }

  // Writes a trial's values into the caches (v has moved).
  void commit(std::int32_t v, const Trial& tr) {
    std::size_t j = 0, fj = 0;
    for (const std::uint32_t* b = ball_begin(v); b != ball_end(v); ++b) {
      const std::size_t t = *b >> 2;
      const int k = static_cast<int>(*b & 3u);
      const TetRecord& r = tets_[t];
      dev_[t] = tr.dev[j++];
      for (int i = 0; i < 4; ++i)
        if (i != k && (r.owned >> i & 1u)) {
          FaceRecord& f = faces_[owned_face(r, i)];
          f.err = tr.err[fj];
          std::copy(&tr.sgn[3 * fj], &tr.sgn[3 * fj] + 3, f.sgn);
          ++fj;
        }
    }
  }

  // The (sub)gradient of v's local energy at its current position: the
  // volume terms through the link face's normal (d(6 V_t)/d(v)), the angle
  // terms through the corner gradients, each with the sign of its error.
  // Returns the whole; `angle_part` gets the angle terms' share.
  Point3 gradient(std::int32_t v, Point3& angle_part) const {
    double g[3] = {0, 0, 0}, ga[3] = {0, 0, 0};
    for (const std::uint32_t* b = ball_begin(v); b != ball_end(v); ++b) {
      const std::size_t t = *b >> 2;
      const int k = static_cast<int>(*b & 3u);
      const TetRecord& r = tets_[t];
      const Point3& q0 = points_[r.v[kLinkFace[k][0]]];
      const Point3& q1 = points_[r.v[kLinkFace[k][1]]];
      const Point3& q2 = points_[r.v[kLinkFace[k][2]]];
      const double a[3] = {q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]};
      const double c[3] = {q2[0] - q0[0], q2[1] - q0[1], q2[2] - q0[2]};
      const double wv = wv_ * sign_of(dev_[t]) * inv_pvw_ / 6.0;
      g[0] += wv * (a[1] * c[2] - a[2] * c[1]);
      g[1] += wv * (a[2] * c[0] - a[0] * c[2]);
      g[2] += wv * (a[0] * c[1] - a[1] * c[0]);
      for (int i = 0; i < 4; ++i)
        if (i != k && (r.owned >> i & 1u)) {
          const FaceRecord& f = faces_[owned_face(r, i)];
          const int* q = kFaceOpposite[i];
          int at = 0;
          while (q[at] != k) ++at;
          const int c1 = (at + 1) % 3, c2 = (at + 2) % 3;
          // d|e_angle|/dv = sum of sign * d(theta)/dv over the corners, and
          // the three angles sum to pi: d(theta at v) = -(d theta_1 + d theta_2).
          const double w1 = wa_ * f.mult * (f.sgn[c1] - f.sgn[at]), w2 = wa_ * f.mult * (f.sgn[c2] - f.sgn[at]);
          const Point3& pv = points_[v];
          const Point3& p1 = points_[r.v[q[c1]]];
          const Point3& p2 = points_[r.v[q[c2]]];
          double d[3];
          if (w1 != 0) {
            corner_gradient(pv, p1, p2, d);
            for (int j = 0; j < 3; ++j) ga[j] += w1 * d[j];
          }
          if (w2 != 0) {
            corner_gradient(pv, p2, p1, d);
            for (int j = 0; j < 3; ++j) ga[j] += w2 * d[j];
          }
        }
    }
    angle_part = {ga[0], ga[1], ga[2]};
    return {g[0] + ga[0], g[1] + ga[1], g[2] + ga[2]};
  }

  // The mean edge length around v (an edge counted once per tet holding it).
  double mean_edge(std::int32_t v) const {
    double edge = 0;
    std::size_t n = 0;
    const Point3& x = points_[v];
    for (const std::uint32_t* b = ball_begin(v); b != ball_end(v); ++b)
      for (const std::int32_t w : tets_[*b >> 2].v)
        if (w != v) {
          const Point3& q = points_[w];
          edge += std::sqrt((q[0] - x[0]) * (q[0] - x[0]) + (q[1] - x[1]) * (q[1] - x[1]) + (q[2] - x[2]) * (q[2] - x[2]));
          ++n;
        }
    return edge / static_cast<double>(n);
  }

  // The unit direction from v to the centroid of its polyhedron (the mean
  // of its link's vertices, each counted once per tet, as steps v2/v6
  // average them); zero when v is there.
  Point3 centroid_direction(std::int32_t v) const {
    Point3 c{0, 0, 0};
    std::size_t n = 0;
    for (const std::uint32_t* b = ball_begin(v); b != ball_end(v); ++b)
      for (const std::int32_t w : tets_[*b >> 2].v)
        if (w != v) {
          for (int j = 0; j < 3; ++j) c[j] += points_[w][j];
          ++n;
        }
    const Point3& x = points_[v];
    Point3 d{};
    for (int j = 0; j < 3; ++j) d[j] = c[j] / static_cast<double>(n) - x[j];
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(l > 0)) return {0, 0, 0};
    return {d[0] / l, d[1] / l, d[2] / l};
  }

  // One visit of v; true when v moved.
  bool visit(std::int32_t v, Trial& cur, Trial& best, std::size_t& trials, std::size_t& refused,
             std::size_t& exact) {
    double& h = step_[v];
    if (h < 0) {  // the first visit
      const double edge = mean_edge(v);
      h = 0.25 * edge;
      floor_[v] = opt_.min_step * edge;
    }
    if (h < floor_[v]) return false;  // this vertex has settled
    const Point3 x = points_[v];
    // A move must lower the local energy by more than rounding can.
    double e_best = cached_energy(v) * (1 - 1e-12);
    bool found = false;
    Point3 y_best = x;
    auto attempt = [&](const Point3& d, double step) {
      if (d[0] == 0 && d[1] == 0 && d[2] == 0) return;
      const Point3 y{x[0] + step * d[0], x[1] + step * d[1], x[2] + step * d[2]};
      ++trials;
      const double e = evaluate(v, y, e_best, cur, refused, exact);
      if (e < e_best) {
        e_best = e;
        y_best = y;
        found = true;
        std::swap(cur, best);
      }
    };
    if (opt_.search == PreservingSearch::Gradient) {
      // The steepest-descent directions of the local energy, of its angle
      // terms and of its volume terms, at h, the best taken (the last two
      // let a vertex improve one term where the sum's direction trades
      // them); when none lowers the energy (a kink of the L1 terms, or a
      // link face in the way), the sum's direction at h/2, then the
      // direction to the centroid of the polyhedron at h.
      Point3 ga;
      const Point3 g = gradient(v, ga);
      const Point3 d = descent(g);
      attempt(d, h);
      attempt(descent(ga), h);
      attempt(descent(Point3{g[0] - ga[0], g[1] - ga[1], g[2] - ga[2]}), h);
      if (!found) attempt(d, 0.5 * h);
      if (!found) attempt(centroid_direction(v), h);
    } else {
      // The best of the six axis directions and the centroid direction, at h.
      for (const Point3& d : {Point3{1, 0, 0}, Point3{-1, 0, 0}, Point3{0, 1, 0}, Point3{0, -1, 0}, Point3{0, 0, 1},
                              Point3{0, 0, -1}, centroid_direction(v)})
        attempt(d, h);
    }
    if (found) {
      points_[v] = y_best;
      commit(v, best);
      h *= 1.5;  // success: try a longer step next time
      return true;
    }
    h *= 0.5;
    return false;
  }

  const PreservingOptions& opt_;
  ThreadPool& pool_;
  std::vector<std::int32_t> old_of_, new_of_;  // vertex ids: new -> mesh, mesh -> new
  std::vector<Point3> points_;                 // the mapped positions, new ids
  std::vector<TetRecord> tets_;
  std::vector<FaceRecord> faces_;
  std::vector<std::int64_t> ball_start_;       // per vertex, into ball_
  std::vector<std::uint32_t> ball_;            // (tet << 2) | local index of the vertex
  std::vector<double> share_;                  // per tet: V_t / V_w
  std::vector<double> dev_;                    // per tet: phi(V_t) / phi(V_w) - V_t / V_w at the current positions
  std::vector<double> step_, floor_;           // per vertex: trial step, and the step at which it settles
  double inv_pvw_ = 1.0;
  double psi_ = 1.0, wa_ = 0.5, wv_ = 0.5;
};

}  // namespace

PreservingReport preserve_angles_volumes(TetMesh& mapped, const TetMesh& original, const MeshTopology& topo,
                                         const PreservingOptions& opt) {
  if (mapped.tets != original.tets || mapped.points.size() != original.points.size())
    throw std::invalid_argument("preserve_angles_volumes: the meshes differ in tets or vertex count");
  if (opt.fixed.size() != mapped.points.size())
    throw std::invalid_argument("preserve_angles_volumes: fixed must have one entry per vertex");
  if (!(opt.mu_v >= 0 && opt.mu_v <= 1)) throw std::invalid_argument("preserve_angles_volumes: mu_v must be in [0, 1]");
  if (mapped.tets.size() >= (std::size_t{1} << 30))
    throw std::invalid_argument("preserve_angles_volumes: more than 2^30 tets");
  ThreadPool pool(opt.threads);
  PreservingReport rep;
  rep.threads = pool.size();
  Preserver p(mapped, original, topo, opt, pool);
  rep.psi_v = p.psi();
  rep.energy_before = p.energy();
  // The free vertices in a seeded random order, coloured first-fit in it;
  // each colour in the preserver's numbering, ascending (memory order).
  std::vector<std::int32_t> order;
  for (std::size_t v = 0; v < mapped.points.size(); ++v)
    if (!opt.fixed[v] && !topo.one_ball(static_cast<std::int32_t>(v)).empty())
      order.push_back(static_cast<std::int32_t>(v));
  Rng rng(opt.seed);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  const VertexColouring colouring = colour_vertices(mapped, topo, order);
  rep.colours = colouring.colours();
  std::vector<std::vector<std::int32_t>> colours(colouring.colours());
  for (std::size_t c = 0; c < colours.size(); ++c) {
    for (const std::int32_t v : colouring.colour(c)) colours[c].push_back(p.new_id(v));
    std::sort(colours[c].begin(), colours[c].end());
  }
  Counters count;
  while (rep.sweeps < opt.max_sweeps) {
    const std::size_t moves = p.sweep(colours, rng, count);
    ++rep.sweeps;
    if (opt.progress) opt.progress(rep.sweeps, moves, p.energy());
    if (moves == 0) {
      rep.converged = true;
      break;
    }
  }
  p.write_back(mapped);
  rep.moves = count.moves;
  rep.trials = count.trials;
  rep.refused = count.refused;
  rep.exact_calls = count.exact;
  rep.energy_after = p.energy();
  return rep;
}

}  // namespace vsdm
