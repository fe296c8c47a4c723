#include "mapping/volume/jam_breaker.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <stdexcept>

#include "kernel/exact/orientation.h"
#include "kernel/parallel/thread_pool.h"

namespace vsdm {
namespace {

using Mat3 = std::array<double, 9>;  // row-major

double det3(const Mat3& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

// The cofactor matrix: d det / d m.
Mat3 cofactor(const Mat3& m) {
  return {m[4] * m[8] - m[5] * m[7], m[5] * m[6] - m[3] * m[8], m[3] * m[7] - m[4] * m[6],
          m[2] * m[7] - m[1] * m[8], m[0] * m[8] - m[2] * m[6], m[1] * m[6] - m[0] * m[7],
          m[1] * m[5] - m[2] * m[4], m[2] * m[3] - m[0] * m[5], m[0] * m[4] - m[1] * m[3]};
}

// The inverse, or false for a (numerically) singular matrix.
bool inverse(const Mat3& m, Mat3& out) {
  const double d = det3(m);
  if (!(std::fabs(d) > 0) || !std::isfinite(d)) return false;
  const Mat3 c = cofactor(m);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) out[3 * r + k] = c[3 * k + r] / d;  // adjugate / det
  for (double x : out)
    if (!std::isfinite(x)) return false;
  return true;
}

// Edge matrix D: columns x1 - x0, x2 - x0, x3 - x0.
Mat3 edges(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  Mat3 m;
  for (int r = 0; r < 3; ++r) {
    m[3 * r + 0] = b[r] - a[r];
    m[3 * r + 1] = c[r] - a[r];
    m[3 * r + 2] = d[r] - a[r];
  }
  return m;
}

double chi(double d, double eps) { return 0.5 * (d + std::sqrt(eps * eps + d * d)); }

// One term of the energy: four corners (a region variable, or a constant
// position) and the inverse of its reference edge matrix.
struct Element {
  std::array<std::int32_t, 4> var{-1, -1, -1, -1};
  std::array<Point3, 4> pos{};
  Mat3 rinv{};
};

class Region {
 public:
  Region(std::vector<Element>&& el, double lambda) : el_(std::move(el)), lambda_(lambda) {}
  std::size_t size() const { return el_.size(); }

  // From here on, energy() runs its elements in chunks on `pool` (the
  // global untangler): one result per element, combined in element order
  // per variable and in chunk order for the sum, so the bits depend on
  // neither the thread count nor the pool. `variables`: the size of x.
  void use_pool(ThreadPool* pool, std::size_t variables) {
    pool_ = pool;
    start_.assign(variables + 1, 0);
    for (const Element& t : el_)
      for (int c = 0; c < 4; ++c)
        if (t.var[c] >= 0) ++start_[t.var[c] + 1];
    for (std::size_t v = 0; v < variables; ++v) start_[v + 1] += start_[v];
    corners_.assign(start_.back(), 0);
    std::vector<std::uint32_t> at(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < el_.size(); ++i)
      for (int c = 0; c < 4; ++c)
        if (el_[i].var[c] >= 0) corners_[at[el_[i].var[c]]++] = static_cast<std::uint32_t>(4 * i + c);
    gd_.assign(el_.size(), Mat3{});
    term_.assign(el_.size(), 0.0);
    det_.assign(el_.size(), 0.0);
  }

  // The energy at x (and its gradient, when g is not null), and the
  // smallest det J.
  double energy(const std::vector<Point3>& x, double eps, std::vector<Point3>* g, double& detmin) const {
    if (pool_) return energy_chunked(x, eps, g, detmin);
    if (g) std::fill(g->begin(), g->end(), Point3{0, 0, 0});
    detmin = INFINITY;
    double e = 0;
    Mat3 gd;
    for (const Element& t : el_) {
      double det = 0;
      e += term(t, x, eps, g ? &gd : nullptr, det);
      detmin = std::min(detmin, det);
      if (!g) continue;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
          if (t.var[k + 1] >= 0) (*g)[t.var[k + 1]][r] += gd[3 * r + k];
          if (t.var[0] >= 0) (*g)[t.var[0]][r] -= gd[3 * r + k];
        }
    }
    return std::isfinite(e) ? e : INFINITY;
  }

 private:
  // One element's energy and det J; with gd, dE/dD: entry (r, k) is
  // coordinate r of corner k+1's gradient (corner 0's is minus their sum).
  double term(const Element& t, const std::vector<Point3>& x, double eps, Mat3* gd, double& det) const {
    Point3 p[4];
    for (int i = 0; i < 4; ++i) p[i] = t.var[i] >= 0 ? x[t.var[i]] : t.pos[i];
    const Mat3 d = edges(p[0], p[1], p[2], p[3]);
    Mat3 j{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        j[3 * r + c] = d[3 * r] * t.rinv[c] + d[3 * r + 1] * t.rinv[3 + c] + d[3 * r + 2] * t.rinv[6 + c];
    det = det3(j);
    double frob = 0;
    for (double v : j) frob += v * v;
    const double ch = chi(det, eps), ch23 = std::cbrt(ch * ch);
    const double e = frob / ch23 + lambda_ * (det * det + 1) / ch;
    if (!gd) return e;
    const double dchi = 0.5 * (1 + det / std::sqrt(eps * eps + det * det));
    const double ddet = -(2.0 / 3.0) * frob / (ch23 * ch) * dchi + lambda_ * (2 * det / ch - (det * det + 1) * dchi / (ch * ch));
    const Mat3 cof = cofactor(j);
    Mat3 gj;
    for (int k = 0; k < 9; ++k) gj[k] = 2 * j[k] / ch23 + ddet * cof[k];
    // dE/dD = dE/dJ Rinv^T; column k of it is the gradient of corner k+1.
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k)
        (*gd)[3 * r + k] = gj[3 * r] * t.rinv[3 * k] + gj[3 * r + 1] * t.rinv[3 * k + 1] + gj[3 * r + 2] * t.rinv[3 * k + 2];
    return e;
  }

  double energy_chunked(const std::vector<Point3>& x, double eps, std::vector<Point3>* g, double& detmin) const {
    constexpr std::size_t kGrain = 4096;
    pool_->for_chunks(el_.size(), kGrain, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) term_[i] = term(el_[i], x, eps, g ? &gd_[i] : nullptr, det_[i]);
    });
    double sum = 0;
    detmin = INFINITY;
    for (std::size_t i = 0; i < el_.size(); ++i) {
      sum += term_[i];
      detmin = std::min(detmin, det_[i]);
    }
    if (g)
      pool_->for_chunks(g->size(), kGrain, [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) {
          Point3 acc{0, 0, 0};
          for (std::uint32_t q = start_[v]; q < start_[v + 1]; ++q) {
            const Mat3& m = gd_[corners_[q] / 4];
            const unsigned c = corners_[q] % 4;
            for (int r = 0; r < 3; ++r)
              if (c > 0) acc[r] += m[3 * r + c - 1];
              else acc[r] -= m[3 * r] + m[3 * r + 1] + m[3 * r + 2];
          }
          (*g)[v] = acc;
        }
      });
    return std::isfinite(sum) ? sum : INFINITY;
  }

  std::vector<Element> el_;
  double lambda_;
  // The chunked evaluation (use_pool): corners of each variable in
  // element order (CSR), and one result per element.
  ThreadPool* pool_ = nullptr;
  std::vector<std::uint32_t> start_, corners_;
  mutable std::vector<Mat3> gd_;
  mutable std::vector<double> term_, det_;
};

double dot(const std::vector<Point3>& a, const std::vector<Point3>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i][0] * b[i][0] + a[i][1] * b[i][1] + a[i][2] * b[i][2];
  return s;
}

// Verdicts per region: the slide rules may send vertices back this many
// times (and a region judged as it is after that may be minimised again).
constexpr int kRuleAttempts = 8;

class Breaker {
 public:
  Breaker(TetMesh& mesh, const MeshTopology& topo, const std::vector<JamRole>& role, const JamSlideRules& slides,
          const JamBreakerOptions& opt, JamBreakerReport& rep)
      : mesh_(mesh), topo_(topo), role_(role), slides_(slides), opt_(opt), rep_(rep), bad_(mesh.tets.size(), 0),
        local_(mesh.points.size(), -1), meter_(opt.budget) {
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      bad_[t] = tet_orientation(mesh, t) != Sign::Positive;
      bad_count_ += bad_[t];
    }
    work_ += mesh.tets.size();
  }

  std::size_t bad() const { return bad_count_; }
  std::size_t work() const { return work_; }
  const WorkMeter& meter() const { return meter_; }
  bool out_of_budget(const std::function<void(const JamBreakerProgress&)>& progress) {
    return meter_.spent(work_, bad_count_, [&] {
      if (progress) progress({rep_.passes + 1, rep_.regions_tried, bad_count_, work_});
    });
  }

  bool movable(std::int32_t v) const { return role_[v] != JamRole::Fixed; }

  // untangle_free_vertices: every movable vertex at once, each tet aiming
  // at its reference's shape; kept when the mesh's exact count falls.
  void untangle(const TetMesh& reference, unsigned threads, UntangleReport& out,
                const std::function<void(const UntangleProgress&)>& progress) {
    out.before = out.after = bad_count_;
    std::vector<std::int32_t> region;
    for (std::size_t v = 0; v < mesh_.points.size(); ++v)
      if (movable(static_cast<std::int32_t>(v))) {
        local_[v] = static_cast<std::int32_t>(region.size());
        region.push_back(static_cast<std::int32_t>(v));
      }
    out.free_vertices = region.size();
    std::vector<Element> el;
    double edge = 0;
    std::size_t nedge = 0;
    for (std::size_t t = 0; t < mesh_.tets.size(); ++t) {
      const Tet& k = mesh_.tets[t];
      Element e;
      bool any = false;
      for (int c = 0; c < 4; ++c) {
        e.var[c] = local_[k[c]];
        e.pos[c] = mesh_.points[k[c]];
        any |= e.var[c] >= 0;
      }
      if (!any) continue;
      const Tet& r = reference.tets[t];
      if (!inverse(edges(reference.points[r[0]], reference.points[r[1]], reference.points[r[2]], reference.points[r[3]]),
                   e.rinv))
        throw std::invalid_argument("untangle_free_vertices: reference tet " + std::to_string(t) + " is flat");
      el.push_back(e);
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) {
          const Point3 &p = mesh_.points[k[a]], &q = mesh_.points[k[b]];
          edge += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
          ++nedge;
        }
    }
    out.elements = el.size();
    if (region.empty() || bad_count_ == 0) {
      for (const std::int32_t v : region) local_[v] = -1;
      return;
    }
    Region energy(std::move(el), opt_.lambda);
    ThreadPool pool(threads);
    energy.use_pool(&pool, region.size());
    work_ += 2 * out.elements;  // the set-up
    std::vector<Point3> x(region.size());
    for (std::size_t i = 0; i < region.size(); ++i) x[i] = mesh_.points[region[i]];
    const std::vector<Point3> x0 = x;
    const std::vector<std::uint8_t> frozen(region.size(), 0);
    beat_ = [&] {
      if (progress) progress({outer_done_, detmin_, work_, meter_.cap()});
    };
    minimise(region, energy, frozen, x, 0.5 * edge / static_cast<double>(std::max<std::size_t>(1, nedge)));
    beat_ = {};
    out.outer_iterations = outer_done_;
    out.detmin = detmin_;
    out.stop = meter_.stop();
    bool finite = true;
    for (const Point3& p : x)
      for (double c : p) finite &= std::isfinite(c);
    if (finite) {
      std::vector<std::uint8_t> now(bad_.size());
      std::size_t after = 0;
      for (std::size_t i = 0; i < region.size(); ++i) mesh_.points[region[i]] = x[i];
      for (std::size_t t = 0; t < mesh_.tets.size(); ++t) {
        now[t] = tet_orientation(mesh_, t) != Sign::Positive;
        after += now[t];
      }
      work_ += mesh_.tets.size();
      if (after < bad_count_) {
        bad_.swap(now);
        bad_count_ = after;
        out.kept = true;
      } else {
        for (std::size_t i = 0; i < region.size(); ++i) mesh_.points[region[i]] = x0[i];
      }
    }
    out.after = bad_count_;
    for (const std::int32_t v : region) local_[v] = -1;
  }

  std::size_t unreachable() const {
    std::size_t n = 0;
    for (std::size_t t = 0; t < bad_.size(); ++t)
      if (bad_[t]) {
        bool any = false;
        for (std::int32_t v : mesh_.tets[t]) any |= movable(v);
        n += !any;
      }
    return n;
  }

  // One pass over the non-positive tets; the count it removed.
  std::size_t pass(const std::function<void(const JamBreakerProgress&)>& progress) {
    const std::size_t start = bad_count_;
    std::vector<std::int32_t> seeds;
    for (std::size_t t = 0; t < bad_.size(); ++t)
      if (bad_[t]) seeds.push_back(static_cast<std::int32_t>(t));
    std::vector<std::uint8_t> seen(mesh_.points.size(), 0);
    for (const std::int32_t t0 : seeds) {
      if (!bad_[t0]) continue;  // an earlier region fixed it
      bool reachable = false;
      for (std::int32_t v : mesh_.tets[t0]) reachable |= movable(v);
      if (!reachable) continue;  // no move of a region can change its sign
      if (out_of_budget(progress)) break;
      // Rings grow through every vertex; the region holds the movable ones.
      std::vector<std::int32_t> frontier, all, region;
      for (std::int32_t v : mesh_.tets[t0])
        if (!seen[v]) {
          seen[v] = 1;
          frontier.push_back(v);
          all.push_back(v);
          if (movable(v)) region.push_back(v);
        }
      std::size_t last_size = 0;
      for (std::size_t ring = 1; ring <= opt_.max_rings && bad_[t0]; ++ring) {
        std::vector<std::int32_t> next;
        for (std::int32_t u : frontier)
          for (std::int32_t w : link_vertices(mesh_, topo_, u))
            if (!seen[w] && region.size() < opt_.max_region_vertices) {
              seen[w] = 1;
              next.push_back(w);
              all.push_back(w);
              if (movable(w)) region.push_back(w);
            }
        frontier.swap(next);
        if (region.empty()) break;
        if (region.size() == last_size) {
          if (frontier.empty()) break;
          continue;  // nothing new to move yet: grow further
        }
        last_size = region.size();
        if (out_of_budget(progress)) break;
        ++rep_.regions_tried;
        optimise(region);
      }
      for (std::int32_t v : all) seen[v] = 0;
    }
    if (progress) progress({rep_.passes + 1, rep_.regions_tried, bad_count_, work_});
    return start - bad_count_;
  }

 private:
  // Optimises the region and keeps it when the exact rules agree.
  bool optimise(const std::vector<std::int32_t>& region) {
    for (std::size_t i = 0; i < region.size(); ++i) local_[region[i]] = static_cast<std::int32_t>(i);
    const bool kept = optimise_indexed(region);
    for (const std::int32_t v : region) local_[v] = -1;
    return kept;
  }

  // optimise(), with local_ holding each region vertex's index.
  bool optimise_indexed(const std::vector<std::int32_t>& region) {
    std::vector<std::int32_t> touched;
    for (std::int32_t v : region)
      for (std::int32_t t : topo_.one_ball(v)) touched.push_back(t);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());

    // The scales of the region: the mean volume of its positive tets and
    // its mean edge (the step bound).
    double mean = 0, edge = 0;
    std::size_t npos = 0, nedge = 0;
    std::vector<double> vol(touched.size());
    for (std::size_t i = 0; i < touched.size(); ++i) {
      const Tet& k = mesh_.tets[touched[i]];
      vol[i] = signed_volume_approx(mesh_.points[k[0]], mesh_.points[k[1]], mesh_.points[k[2]], mesh_.points[k[3]]);
      if (!bad_[touched[i]] && vol[i] > 0) {
        mean += vol[i];
        ++npos;
      }
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) {
          const Point3 &p = mesh_.points[k[a]], &q = mesh_.points[k[b]];
          edge += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
          ++nedge;
        }
    }
    if (npos == 0 || nedge == 0) return false;
    mean /= static_cast<double>(npos);
    edge /= static_cast<double>(nedge);
    // The regular tet of volume w (volume of the unit one: 1 / (6 sqrt 2)).
    const auto regular_inverse = [](double w, Mat3& out) {
      const double s = std::cbrt(w / 0.11785113019775792);
      const Mat3 regular{s, 0.5 * s, 0.5 * s, 0, 0.8660254037844386 * s, 0.28867513459481287 * s,
                         0, 0, 0.816496580927726 * s};
      return inverse(regular, out);
    };
    // The local scale of a tet: the mean volume of the positive tets around
    // its vertices (a graded mesh's small tets must not aim at its big ones').
    const auto local_volume = [&](std::int32_t t) {
      double sum = 0;
      std::size_t cnt = 0;
      for (std::int32_t v : mesh_.tets[t])
        for (std::int32_t u : topo_.one_ball(v)) {
          if (bad_[u]) continue;
          const Tet& k = mesh_.tets[u];
          const double w = signed_volume_approx(mesh_.points[k[0]], mesh_.points[k[1]], mesh_.points[k[2]], mesh_.points[k[3]]);
          if (w > 0) {
            sum += w;
            ++cnt;
          }
        }
      return cnt > 0 ? sum / static_cast<double>(cnt) : mean;
    };
    std::vector<Element> el;
    el.reserve(touched.size());
    for (std::size_t i = 0; i < touched.size(); ++i) {
      const Tet& k = mesh_.tets[touched[i]];
      Element e;
      for (int c = 0; c < 4; ++c) {
        e.var[c] = local_[k[c]];
        e.pos[c] = mesh_.points[k[c]];
      }
      // Reference shapes: a positive tet keeps its own (det J = 1 now).
      const bool own = !bad_[touched[i]] && vol[i] > 0;
      if (!(own && inverse(edges(e.pos[0], e.pos[1], e.pos[2], e.pos[3]), e.rinv))) {
        // A non-positive tet aims at its own mirror image (its edge lengths,
        // positive), or when flat at a regular tet of the local volume.
        Mat3 mirror = edges(e.pos[0], e.pos[1], e.pos[2], e.pos[3]);
        for (int r = 0; r < 3; ++r) std::swap(mirror[3 * r + 1], mirror[3 * r + 2]);
        const bool use_mirror = vol[i] < 0 && -vol[i] > 1e-3 * local_volume(touched[i]);
        if (!(use_mirror && inverse(mirror, e.rinv)) && !regular_inverse(local_volume(touched[i]), e.rinv)) return false;
      }
      el.push_back(e);
    }
    std::vector<JamFace> faces;
    for (std::int32_t v : region)
      if (role_[v] == JamRole::Slide) slides_.faces(v, faces);
    std::sort(faces.begin(), faces.end(), [](const JamFace& a, const JamFace& b) { return a.tri < b.tri; });
    faces.erase(std::unique(faces.begin(), faces.end(), [](const JamFace& a, const JamFace& b) { return a.tri == b.tri; }),
                faces.end());
    for (const JamFace& f : faces) {
      Element e;
      e.pos[0] = f.centre;
      for (int c = 0; c < 3; ++c) {
        e.var[c + 1] = local_[f.tri[c]];
        e.pos[c + 1] = mesh_.points[f.tri[c]];
      }
      if (inverse(edges(e.pos[0], e.pos[1], e.pos[2], e.pos[3]), e.rinv)) el.push_back(e);
    }
    const Region energy(std::move(el), opt_.lambda);
    work_ += 2 * touched.size() + faces.size();  // the set-up: volumes, references

    std::vector<Point3> x(region.size());
    for (std::size_t i = 0; i < region.size(); ++i) x[i] = mesh_.points[region[i]];
    const std::vector<Point3> x0 = x;
    std::vector<std::uint8_t> frozen(region.size(), 0);  // sent back by the slide rules
    minimise(region, energy, frozen, x, 0.5 * edge);

    // The exact verdict: fewer non-positive tets around the region, and
    // the slide rules. Sliding vertices the rules refuse go back to their
    // old places (bit for bit) and the verdict is taken again, a few times.
    for (const Point3& p : x)
      for (double c : p)
        if (!std::isfinite(c)) return false;
    std::size_t before = 0;
    for (std::int32_t t : touched) before += bad_[t];
    const auto restore = [&] {
      for (std::size_t i = 0; i < region.size(); ++i) mesh_.points[region[i]] = x0[i];
    };
    std::vector<std::uint8_t> now(touched.size());
    // After the rules sent vertices back: the region is first judged as it
    // is (the others as they were placed), and only when its count then
    // does not fall is it minimised again around them (can_resolve). Each
    // alone lost maps the other certified: judged as it is, every region
    // of brain_gmsh_2's last 4 tets was refused by the count; minimised
    // again, brain_boundary's last 12 tets (cleared as it is) stayed.
    bool can_resolve = false;
    std::size_t resolves = 0;
    for (int attempt = 0; attempt < kRuleAttempts; ++attempt) {
      std::vector<std::int32_t> moved;
      std::vector<Point3> old;
      for (std::size_t i = 0; i < region.size(); ++i) {
        mesh_.points[region[i]] = x[i];
        if (role_[region[i]] == JamRole::Slide && x[i] != x0[i]) {
          moved.push_back(region[i]);
          old.push_back(x0[i]);
        }
      }
      std::size_t after = 0;
      for (std::size_t i = 0; i < touched.size(); ++i) {
        now[i] = tet_orientation(mesh_, static_cast<std::size_t>(touched[i])) != Sign::Positive;
        after += now[i];
      }
      work_ += touched.size();
      if (after >= before && can_resolve && !meter_.spent(work_, bad_count_)) {
        can_resolve = false;
        ++resolves;
        minimise(region, energy, frozen, x, 0.5 * edge);
        for (std::size_t i = 0; i < region.size(); ++i)
          if (frozen[i]) x[i] = x0[i];  // (a zero step may flip the sign of a zero)
        continue;
      }
      if (after >= before) {
        ++(attempt == 0 ? rep_.regions_refused_count : rep_.regions_refused_rules);
        restore();
        return false;
      }
      const std::vector<std::int32_t> refused = moved.empty() ? std::vector<std::int32_t>{} : slides_.accept(moved, old);
      work_ += 3 * faces.size();
      if (refused.empty()) {
        for (std::size_t i = 0; i < region.size(); ++i) mesh_.points[region[i]] = x[i];
        for (std::size_t i = 0; i < touched.size(); ++i) bad_[touched[i]] = now[i];
        bad_count_ = bad_count_ - before + after;
        ++rep_.regions_kept;
        rep_.rule_resolves += resolves;
        for (std::size_t i = 0; i < region.size(); ++i)
          if (x[i] != x0[i]) ++rep_.vertices_moved;
        rep_.slides += moved.size();
        return true;
      }
      // The rules know things the energy does not (a caller's surface
      // floor, say): the refused vertices go back to their old places (bit
      // for bit) and stay there (frozen, should the region be minimised
      // again around them).
      for (const std::int32_t v : refused)
        if (local_[v] >= 0) {
          x[local_[v]] = x0[local_[v]];
          frozen[local_[v]] = 1;
        }
      can_resolve = true;
    }
    ++rep_.regions_refused_rules;
    restore();
    return false;
  }

  void project(const std::vector<std::int32_t>& region, const std::vector<std::uint8_t>& frozen, std::vector<Point3>& x) const {
    for (std::size_t i = 0; i < region.size(); ++i)
      if (role_[region[i]] == JamRole::Slide && !frozen[i]) x[i] = slides_.project(region[i], x[i]);
  }

  // The gradient along the targets of the sliding vertices, zero at frozen ones.
  void tangent(const std::vector<std::int32_t>& region, const std::vector<std::uint8_t>& frozen, const std::vector<Point3>& x,
               std::vector<Point3>& g) const {
    for (std::size_t i = 0; i < region.size(); ++i)
      if (frozen[i]) {
        g[i] = {0, 0, 0};
      } else if (role_[region[i]] == JamRole::Slide) {
        const Point3 n = slides_.normal(region[i], x[i]);
        const double d = g[i][0] * n[0] + g[i][1] * n[1] + g[i][2] * n[2];
        for (int k = 0; k < 3; ++k) g[i][k] -= d * n[k];
      }
  }

  // Garanzha et al.'s loop: L-BFGS at fixed eps (from 1), then eps from
  // the smallest det and the energy's decrease at that eps.
  void minimise(const std::vector<std::int32_t>& region, const Region& energy, const std::vector<std::uint8_t>& frozen,
                std::vector<Point3>& x, double max_step) {
    const std::size_t n = x.size();
    const std::size_t cost = kEnergyWorkPerElement * energy.size();
    const std::size_t stop_at = work_ + opt_.region_work;
    double detmin = 0;
    energy.energy(x, 1.0, nullptr, detmin);
    work_ += cost;
    // The positive tets start at det 1 (their own shape), the non-positive
    // ones at -1 (their mirror image): eps at a tenth of the worst depth
    // keeps the positive ones' barrier sharp from the start, so the
    // region's valid tets stay valid while the bad ones unfold (Garanzha
    // et al. start at 1 from a map that is tangled everywhere; from 1, on a
    // TetGen head's single jammed tet, the first stage inverted nine).
    double eps = std::clamp(0.1 * -detmin, 1e-4, 1.0);
    std::vector<Point3> g(n), gn(n), xn(n), d(n);
    for (std::size_t outer = 0; outer < opt_.outer_iterations; ++outer) {
      if (meter_.spent(work_, bad_count_, beat_) || work_ >= stop_at) return;
      ++outer_done_;
      const double e_before = energy.energy(x, eps, &g, detmin);
      double e = e_before;
      work_ += cost;
      tangent(region, frozen, x, g);
      std::deque<std::pair<std::vector<Point3>, std::vector<Point3>>> mem;  // (s, y)
      for (std::size_t it = 0; it < opt_.inner_iterations; ++it) {
        // Two-loop recursion.
        d = g;
        std::vector<double> alpha(mem.size());
        for (std::size_t m = mem.size(); m-- > 0;) {
          alpha[m] = dot(mem[m].first, d) / dot(mem[m].second, mem[m].first);
          for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) d[i][k] -= alpha[m] * mem[m].second[i][k];
        }
        if (!mem.empty()) {
          const double gamma = dot(mem.back().first, mem.back().second) / dot(mem.back().second, mem.back().second);
          for (Point3& p : d)
            for (double& c : p) c *= gamma;
        }
        for (std::size_t m = 0; m < mem.size(); ++m) {
          const double beta = dot(mem[m].second, d) / dot(mem[m].second, mem[m].first);
          for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) d[i][k] += (alpha[m] - beta) * mem[m].first[i][k];
        }
        for (Point3& p : d)
          for (double& c : p) c = -c;
        double slope = dot(g, d);
        if (!(slope < 0)) {
          mem.clear();
          for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) d[i][k] = -g[i][k];
          slope = dot(g, d);
          if (!(slope < 0)) break;
        }
        // Steps at most max_step per vertex (the first of a memory, a tenth).
        double longest = 0;
        for (const Point3& p : d) longest = std::max(longest, std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
        if (!(longest > 0)) break;
        double step = std::min(1.0, (mem.empty() ? 0.1 : 1.0) * max_step / longest);
        bool moved = false;
        double en = 0;
        for (int tries = 0; tries < 30; ++tries, step *= 0.5) {
          for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) xn[i][k] = x[i][k] + step * d[i][k];
          project(region, frozen, xn);
          double dm = 0;
          en = energy.energy(xn, eps, &gn, dm);
          work_ += cost;
          if (en <= e + 1e-4 * step * slope) {
            moved = true;
            break;
          }
        }
        if (!moved) {
          if (mem.empty()) break;
          mem.clear();
          continue;
        }
        tangent(region, frozen, xn, gn);
        std::vector<Point3> s(n), y(n);
        for (std::size_t i = 0; i < n; ++i)
          for (int k = 0; k < 3; ++k) {
            s[i][k] = xn[i][k] - x[i][k];
            y[i][k] = gn[i][k] - g[i][k];
          }
        if (dot(s, y) > 1e-300) {
          mem.emplace_back(std::move(s), std::move(y));
          if (mem.size() > 8) mem.pop_front();
        }
        const double drop = e - en;
        x.swap(xn);
        g.swap(gn);
        e = en;
        if (drop <= 1e-7 * std::fabs(e)) break;
        if (meter_.spent(work_, bad_count_, beat_) || work_ >= stop_at) return;
      }
      energy.energy(x, eps, nullptr, detmin);
      detmin_ = detmin;
      work_ += cost;
      if (detmin > 0 && std::fabs(e_before - e) <= 1e-5 * std::fabs(e)) break;
      const double sigma = std::max(1.0 - e / e_before, 0.1);
      const double mu = (1 - sigma) * chi(detmin, eps);
      eps = detmin < mu ? 2 * std::sqrt(mu * (mu - detmin)) : 1e-10;
    }
  }

  TetMesh& mesh_;
  const MeshTopology& topo_;
  const std::vector<JamRole>& role_;
  const JamSlideRules& slides_;
  const JamBreakerOptions& opt_;
  JamBreakerReport& rep_;
  std::vector<std::uint8_t> bad_;
  std::size_t bad_count_ = 0;
  std::size_t work_ = 0;
  std::vector<std::int32_t> local_;
  WorkMeter meter_;
  // The untangler's view of minimise (the breaker's regions leave them be).
  std::function<void()> beat_;
  std::size_t outer_done_ = 0;
  double detmin_ = 0.0;
};

}  // namespace

JamBreakerReport break_jams(TetMesh& mesh, const MeshTopology& topo, const std::vector<JamRole>& role,
                            const JamSlideRules& slides, const JamBreakerOptions& opt,
                            const std::function<void(const JamBreakerProgress&)>& progress) {
  if (role.size() != mesh.points.size()) throw std::invalid_argument("break_jams: role must have one entry per vertex");
  if (topo.num_vertices() != mesh.points.size() || topo.num_tets() != mesh.tets.size())
    throw std::invalid_argument("break_jams: the topology is not the mesh's (sizes differ)");
  const bool slide = std::find(role.begin(), role.end(), JamRole::Slide) != role.end();
  if (slide && (!slides.project || !slides.normal || !slides.faces || !slides.accept))
    throw std::invalid_argument("break_jams: sliding vertices need every slide rule");
  const auto t0 = std::chrono::steady_clock::now();
  JamBreakerReport rep;
  Breaker b(mesh, topo, role, slides, opt, rep);
  rep.before = rep.after = b.bad();
  if (b.bad() > 0 && b.bad() <= opt.max_left) {
    rep.ran = true;
    while (b.bad() > 0 && rep.passes < opt.passes) {
      if (b.out_of_budget(progress)) break;
      const std::size_t fixed = b.pass(progress);
      ++rep.passes;
      if (fixed == 0) break;
    }
    rep.stop = b.bad() == 0 ? CorrectionStop::Done
               : b.meter().stop() ? *b.meter().stop()
               : rep.passes >= opt.passes ? CorrectionStop::MaxRounds
                                          : CorrectionStop::NoMoves;
  }
  rep.after = b.bad();
  rep.unreachable = b.unreachable();
  rep.work = b.work();
  rep.budget_extensions = b.meter().extensions();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

UntangleReport untangle_free_vertices(TetMesh& mesh, const MeshTopology& topo, const std::vector<std::uint8_t>& fixed,
                                      const TetMesh& reference, const UntangleOptions& opt,
                                      const std::function<void(const UntangleProgress&)>& progress) {
  if (fixed.size() != mesh.points.size())
    throw std::invalid_argument("untangle_free_vertices: fixed must have one entry per vertex");
  if (topo.num_vertices() != mesh.points.size() || topo.num_tets() != mesh.tets.size())
    throw std::invalid_argument("untangle_free_vertices: the topology is not the mesh's (sizes differ)");
  if (reference.tets.size() != mesh.tets.size())
    throw std::invalid_argument("untangle_free_vertices: the reference has another number of tets");
  for (const Tet& t : reference.tets)
    for (const std::int32_t v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= reference.points.size())
        throw std::invalid_argument("untangle_free_vertices: a reference tet names a vertex it does not have");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<JamRole> role(mesh.points.size(), JamRole::Free);
  for (std::size_t v = 0; v < role.size(); ++v)
    if (fixed[v]) role[v] = JamRole::Fixed;
  // The breaker's loop, with one region and the caller's bounds.
  JamBreakerOptions jo;
  jo.outer_iterations = opt.outer_iterations;
  jo.inner_iterations = opt.inner_iterations;
  jo.lambda = opt.lambda;
  jo.region_work = opt.work > 0 ? opt.work : SIZE_MAX / 4;
  jo.budget = CorrectionBudget{opt.work, opt.seconds, opt.heartbeat, opt.work, opt.work};
  JamBreakerReport jr;
  const JamSlideRules none;
  Breaker b(mesh, topo, role, none, jo, jr);
  UntangleReport rep;
  b.untangle(reference, opt.threads, rep, progress);
  rep.work = b.work();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

std::string untangle_note(const UntangleReport& r) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "global untangling (every free vertex at once, each tet aiming at the model's shape; kept by exact "
                "count): %zu -> %zu non-positive tets%s; %zu free vertices, %zu tets, %zu eps updates, smallest det J "
                "%.3g, work %.3g M units, %.3g s%s%s",
                r.before, r.after, r.kept || r.before == 0 ? "" : " (the minimum had no fewer: not kept)", r.free_vertices,
                r.elements, r.outer_iterations, r.detmin, static_cast<double>(r.work) / 1e6, r.seconds,
                r.stop ? ", stopped: " : "", r.stop ? to_string(*r.stop) : "");
  return buf;
}

std::string jam_note(const JamBreakerReport& r) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "jam breaker (regions optimised together, kept by exact count): %zu -> %zu non-positive tets; %zu regions "
                "tried, %zu kept (%zu vertices moved, %zu along their target), %zu refused by the count, %zu by the "
                "surface rules; %zu passes, work %.3g M units, %.3g s, stopped: %s%s",
                r.before, r.after, r.regions_tried, r.regions_kept, r.vertices_moved, r.slides,
                r.regions_refused_count, r.regions_refused_rules, r.passes, static_cast<double>(r.work) / 1e6,
                r.seconds, to_string(r.stop),
                r.unreachable > 0 ? (", " + std::to_string(r.unreachable) + " left with no movable vertex").c_str() : "");
  std::string note = buf;
  if (r.rule_resolves > 0)
    note += "; " + std::to_string(r.rule_resolves) +
            " optimisations again around slides the surface rules sent back led to kept regions";
  return note;
}

}  // namespace vsdm
