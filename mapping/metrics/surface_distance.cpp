#include "mapping/metrics/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vsdm {
namespace {

Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double point_segment_distance(const Point3& p, const Point3& a, const Point3& b) {
  const Point3 ab = sub(b, a);
  const double l2 = dot(ab, ab);
  const double t = l2 > 0.0 ? std::clamp(dot(sub(p, a), ab) / l2, 0.0, 1.0) : 0.0;
  const Point3 q{a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]};
  return std::sqrt(dot(sub(p, q), sub(p, q)));
}

// The distance from a point to a triangle soup: a bounding-box tree over the
// triangles (median split of the centroids along the box's longest axis,
// leaves of at most 4), searched depth first, nearer child first, skipping
// every box farther than the best triangle so far. It returns the minimum
// of point_triangle_distance over every triangle (the same double a
// brute-force loop gives); only the number of triangles looked at is
// smaller, O(log n) for a query near the surface or far from it.
class TriangleTree {
 public:
  TriangleTree(const std::vector<Point3>& points, const std::vector<Triangle>& triangles)
      : points_(points), triangles_(triangles), order_(triangles.size()) {
    std::vector<Point3> centroid(triangles.size());
    double scale = 0.0;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      order_[t] = static_cast<std::int32_t>(t);
      for (int i = 0; i < 3; ++i) {
        centroid[t][i] = (points[triangles[t][0]][i] + points[triangles[t][1]][i] + points[triangles[t][2]][i]) / 3.0;
        for (const std::int32_t v : triangles[t]) scale = std::max(scale, std::abs(points[v][i]));
      }
    }
    // The box distances and the triangle distances both round, by a few
    // ulps of the coordinates: prune only with that much room (far above).
    slack_ = 1e-12 * scale;
    nodes_.reserve(triangles.size() + 2);  // leaves hold 2 to 4 triangles
    nodes_.push_back({});
    build(0, 0, static_cast<std::int32_t>(triangles.size()), centroid);
  }

  double distance(const Point3& q) const {
    if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
      return std::numeric_limits<double>::quiet_NaN();
    double best = std::numeric_limits<double>::infinity();
    std::int32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (box_distance(n, q) > best + slack_) continue;
      if (n.count > 0) {
        for (std::int32_t k = n.first; k < n.first + n.count; ++k) {
          const Triangle& f = triangles_[order_[k]];
          best = std::min(best, point_triangle_distance(q, points_[f[0]], points_[f[1]], points_[f[2]]));
        }
        continue;
      }
      const double dl = box_distance(nodes_[n.first], q), dr = box_distance(nodes_[n.first + 1], q);
      const std::int32_t near = dl <= dr ? n.first : n.first + 1, far = dl <= dr ? n.first + 1 : n.first;
      if (std::max(dl, dr) <= best + slack_) stack[top++] = far;
      if (std::min(dl, dr) <= best + slack_) stack[top++] = near;  // popped first
    }
    return best;
  }

 private:
  static constexpr std::int32_t kLeaf = 4;
  struct Node {
    Point3 lo{}, hi{};
    std::int32_t first = 0;  // leaf: first index into order_; inner: index of the left child (right: + 1)
    std::int32_t count = 0;  // leaf: number of triangles; inner: 0
  };

  void build(std::size_t node, std::int32_t first, std::int32_t last, const std::vector<Point3>& centroid) {
    Node n;
    n.lo = n.hi = points_[triangles_[order_[first]][0]];
    Point3 clo = centroid[order_[first]], chi = clo;
    for (std::int32_t k = first; k < last; ++k) {
      for (const std::int32_t v : triangles_[order_[k]])
        for (int i = 0; i < 3; ++i) {
          n.lo[i] = std::min(n.lo[i], points_[v][i]);
          n.hi[i] = std::max(n.hi[i], points_[v][i]);
        }
      for (int i = 0; i < 3; ++i) {
        clo[i] = std::min(clo[i], centroid[order_[k]][i]);
        chi[i] = std::max(chi[i], centroid[order_[k]][i]);
      }
    }
    if (last - first <= kLeaf) {
      n.first = first;
      n.count = last - first;
      nodes_[node] = n;
      return;
    }
    // Median split: depth at most log2(n) + 1, whatever the geometry.
    const int axis = chi[0] - clo[0] >= chi[1] - clo[1] && chi[0] - clo[0] >= chi[2] - clo[2] ? 0
                     : chi[1] - clo[1] >= chi[2] - clo[2]                                      ? 1
                                                                                               : 2;
    const std::int32_t mid = first + (last - first) / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + last,
                     [&](std::int32_t a, std::int32_t b) { return centroid[a][axis] < centroid[b][axis]; });
    n.first = static_cast<std::int32_t>(nodes_.size());
    nodes_[node] = n;
    nodes_.push_back({});
    nodes_.push_back({});
    build(n.first, first, mid, centroid);
    build(nodes_[node].first + 1, mid, last, centroid);
  }

  static double box_distance(const Node& n, const Point3& q) {
    double d2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double g = q[i] < n.lo[i] ? n.lo[i] - q[i] : q[i] > n.hi[i] ? q[i] - n.hi[i] : 0.0;
      d2 += g * g;
    }
    return std::sqrt(d2);
  }

  const std::vector<Point3>& points_;
  const std::vector<Triangle>& triangles_;
  std::vector<std::int32_t> order_;  // triangle ids, grouped by leaf
  std::vector<Node> nodes_;          // node 0 is the root
  double slack_ = 0.0;               // room for rounding in the pruning (absolute)
};

}  // namespace

double point_triangle_distance(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  const Point3 ab = sub(b, a), bc = sub(c, b), ca = sub(a, c);
  const Point3 n = cross(ab, sub(c, a));
  const double nn = dot(n, n);
  const double longest2 = std::max({dot(ab, ab), dot(bc, bc), dot(ca, ca)});
  // The face region, for a triangle that is not flat to rounding: |n| is
  // twice the area, so |n| <= 64 eps L^2 means a height below 64 eps L, and
  // the triangle is then within that of its longest edge, which the edge
  // distances below see.
  const double flat = 64.0 * std::numeric_limits<double>::epsilon() * longest2;
  if (nn > flat * flat) {
    const Point3 ap = sub(p, a), bp = sub(p, b), cp = sub(p, c);
    if (dot(cross(ab, ap), n) >= 0.0 && dot(cross(bc, bp), n) >= 0.0 && dot(cross(ca, cp), n) >= 0.0)
      return std::abs(dot(ap, n)) / std::sqrt(nn);
  }
  // The projection falls outside: the closest point is on the boundary.
  return std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c), point_segment_distance(p, c, a)});
}

SurfaceDistance surface_distance(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                 const TargetSurface& target, std::size_t samples, std::uint64_t seed) {
  if (triangles.empty()) throw std::invalid_argument("surface_distance: the surface has no triangle");
  std::vector<std::uint8_t> used(points.size(), 0);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (const std::int32_t v : triangles[t]) {
      if (v < 0 || static_cast<std::size_t>(v) >= points.size())
        throw std::invalid_argument("surface_distance: triangle " + std::to_string(t) + " has vertex " +
                                    std::to_string(v) + ", out of range [0, " + std::to_string(points.size()) + ")");
      used[v] = 1;
    }
  SurfaceDistance r;
  double sum = 0.0;
  for (std::size_t v = 0; v < points.size(); ++v) {
    if (!used[v]) continue;
    for (const double x : points[v])
      if (!std::isfinite(x))
        throw std::invalid_argument("surface_distance: vertex " + std::to_string(v) + " has a non-finite coordinate");
    const double d = target.distance(points[v]);
    sum += d;
    r.max_model_to_target = std::max(r.max_model_to_target, d);
    ++r.vertices;
  }
  r.model_to_target = sum / static_cast<double>(r.vertices);

  // H(p, Phi(L)) for area-uniform points p of the target (Eq. 11, second sum).
  r.samples = samples == 0 ? r.vertices : samples;
  const TriangleTree tree(points, triangles);
  Rng rng(seed);
  sum = 0.0;
  for (std::size_t s = 0; s < r.samples; ++s) {
    const double d = tree.distance(target.sample(rng));
    sum += d;
    r.max_target_to_model = std::max(r.max_target_to_model, d);
  }
  r.target_to_model = sum / static_cast<double>(r.samples);
  r.e_d = 0.5 * (r.model_to_target + r.target_to_model);
  return r;
}

}  // namespace vsdm
