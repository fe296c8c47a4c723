#include "mapping/surface/moving_point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vsdm {

MovingPointGrid::MovingPointGrid(const Point3& lo, const Point3& hi, const std::vector<Point3>& points,
                                 double cells_per_point)
    : lo_(lo), pos_(points), cell_(points.size()), slot_(points.size()) {
  for (const Point3& p : points)
    for (const double x : p)
      if (!std::isfinite(x)) throw std::invalid_argument("MovingPointGrid: non-finite coordinate");
  std::array<double, 3> ext{};
  double volume = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(lo[i]) || !std::isfinite(hi[i]) || !(hi[i] >= lo[i]))
      throw std::invalid_argument("MovingPointGrid: bad box");
    ext[i] = hi[i] - lo[i];
  }
  const double longest = std::max({ext[0], ext[1], ext[2]});
  const double floor_ext = longest > 0.0 ? 1e-3 * longest : 1.0;
  for (int i = 0; i < 3; ++i) {
    ext[i] = std::max(ext[i], floor_ext);
    volume *= ext[i];
  }
  const double cells = std::clamp(cells_per_point * static_cast<double>(std::max<std::size_t>(points.size(), 1)),
                                  1.0, static_cast<double>(1 << 24));
  const double h = std::cbrt(volume / cells);
  for (int i = 0; i < 3; ++i) {
    n_[i] = std::clamp(static_cast<int>(std::ceil(ext[i] / h)), 1, 1 << 12);
    h_[i] = ext[i] / n_[i];
  }
  buckets_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  for (std::size_t id = 0; id < pos_.size(); ++id) {
    const auto c = cell_of(pos_[id]);
    const std::size_t b = index(c[0], c[1], c[2]);
    cell_[id] = static_cast<std::uint32_t>(b);
    slot_[id] = static_cast<std::uint32_t>(buckets_[b].size());
    buckets_[b].push_back(static_cast<std::int32_t>(id));
  }
}

std::array<int, 3> MovingPointGrid::cell_of(const Point3& p) const {
  std::array<int, 3> c{};
  for (int i = 0; i < 3; ++i) {
    const double t = std::floor((p[i] - lo_[i]) / h_[i]);
    c[i] = t < 0.0 ? 0 : t >= n_[i] - 1 ? n_[i] - 1 : static_cast<int>(t);
  }
  return c;
}

void MovingPointGrid::move(std::int32_t id, const Point3& p) {
  pos_[id] = p;
  const auto c = cell_of(p);
  const auto b = static_cast<std::uint32_t>(index(c[0], c[1], c[2]));
  if (b == cell_[id]) return;
  // Swap-remove from the old bucket.
  std::vector<std::int32_t>& old = buckets_[cell_[id]];
  const std::int32_t last = old.back();
  old[slot_[id]] = last;
  slot_[last] = slot_[id];
  old.pop_back();
  cell_[id] = b;
  slot_[id] = static_cast<std::uint32_t>(buckets_[b].size());
  buckets_[b].push_back(id);
}

double MovingPointGrid::cell_distance2(const Point3& q, int i, int j, int k) const {
  const int c[3] = {i, j, k};
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double lo = c[a] == 0 ? -std::numeric_limits<double>::infinity() : lo_[a] + c[a] * h_[a];
    const double hi = c[a] == n_[a] - 1 ? std::numeric_limits<double>::infinity() : lo_[a] + (c[a] + 1) * h_[a];
    const double d = q[a] < lo ? lo - q[a] : q[a] > hi ? q[a] - hi : 0.0;
    d2 += d * d;
  }
  return d2;
}

std::int32_t MovingPointGrid::nearest(const Point3& q) const {
  if (pos_.empty()) return -1;
  const auto c = cell_of(q);
  std::int32_t best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  const int max_r = std::max({n_[0], n_[1], n_[2]});
  for (int r = 0; r <= max_r; ++r) {
    // Every cell at Chebyshev distance r from c. A cell of the shell is
    // skipped when its box is farther than the best point so far.
    bool any_in_grid = false;
    for (int k = c[2] - r; k <= c[2] + r; ++k) {
      if (k < 0 || k >= n_[2]) continue;
      for (int j = c[1] - r; j <= c[1] + r; ++j) {
        if (j < 0 || j >= n_[1]) continue;
        const bool jk_face = std::abs(k - c[2]) == r || std::abs(j - c[1]) == r;
        for (int i = c[0] - r; i <= c[0] + r; i += (jk_face || r == 0) ? 1 : 2 * r) {
          if (i < 0 || i >= n_[0]) continue;
          any_in_grid = true;
          if (cell_distance2(q, i, j, k) >= best_d2) continue;
          ++cells_visited_;
          for (const std::int32_t id : buckets_[index(i, j, k)]) {
            const Point3& p = pos_[id];
            const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
            const double e = dx * dx + dy * dy + dz * dz;
            if (e < best_d2) {
              best_d2 = e;
              best = id;
            }
          }
        }
      }
    }
    if (!any_in_grid) break;
    // A cell at Chebyshev distance > r from c differs from c by more than r
    // cells along some axis, so it lies at least r cell sizes from q (from
    // a q outside the box even farther, since c is its clamped cell).
    if (best >= 0) {
      const double bound = r * std::min({h_[0], h_[1], h_[2]});
      if (best_d2 <= bound * bound) break;
    }
  }
  return best;
}

}  // namespace vsdm
