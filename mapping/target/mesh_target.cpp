// The mesh target: the one translation unit of mapping/ that includes CGAL
// (the AABB tree for closest points).
#include "mapping/target/mesh_target.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "kernel/mesh/surface_topology.h"
#include "mapping/target/principal_axes.h"

namespace vsdm {

struct MeshTarget::Tree {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Triangle3 = K::Triangle_3;
  using Iterator = std::vector<Triangle3>::const_iterator;
  using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
  using Traits = CGAL::AABB_traits<K, Primitive>;
  using AabbTree = CGAL::AABB_tree<Traits>;

  std::vector<Triangle3> triangles;
  AabbTree tree;
};

namespace {

Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point3 cross(const Point3& u, const Point3& v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}
double dot(const Point3& u, const Point3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }

}  // namespace

MeshTarget::MeshTarget(std::vector<Point3> points, std::vector<Triangle> triangles, std::optional<Point3> centre)
    : points_(std::move(points)), triangles_(std::move(triangles)) {
  if (triangles_.empty()) throw std::invalid_argument("mesh target: no triangle");
  for (const Point3& p : points_)
    for (const double x : p)
      if (!std::isfinite(x)) throw std::invalid_argument("mesh target: non-finite coordinate");
  for (const Triangle& t : triangles_)
    for (const std::int32_t v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= points_.size())
        throw std::invalid_argument("mesh target: a triangle names a vertex that does not exist");
  const SurfaceTopology topo = analyze_surface(triangles_);
  if (!topo.is_sphere()) {
    std::string why = std::to_string(topo.components.size()) + " component(s), Euler characteristic " +
                      std::to_string(topo.euler()) + ", " + std::to_string(topo.boundary_edges) + " boundary edges, " +
                      std::to_string(topo.nonmanifold_edges) + " non-manifold edges, " +
                      std::to_string(topo.misoriented_edges) + " misoriented edges";
    throw std::invalid_argument("mesh target: not one closed, oriented genus-0 surface (" + why + ")");
  }

  // Orientation (binary64 signed volume; a closed genus-0 surface encloses a
  // volume far from zero unless it is degenerate, which is refused).
  double volume6 = 0.0;
  Point3 lo = points_[triangles_[0][0]], hi = lo;
  for (const Triangle& t : triangles_) {
    const Point3 &a = points_[t[0]], &b = points_[t[1]], &c = points_[t[2]];
    volume6 += dot(a, cross(b, c));
    for (const std::int32_t v : t)
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], points_[v][i]);
        hi[i] = std::max(hi[i], points_[v][i]);
      }
  }
  bounds_ = {lo, hi};
  size_ = 0.5 * std::sqrt(dot(sub(hi, lo), sub(hi, lo)));
  if (!(size_ > 0.0)) throw std::invalid_argument("mesh target: all vertices coincide");
  if (!(std::fabs(volume6) > 1e-12 * size_ * size_ * size_))
    throw std::invalid_argument("mesh target: the surface encloses no volume");
  if (volume6 < 0.0) {
    for (Triangle& t : triangles_) std::swap(t[1], t[2]);
    flipped_ = true;
  }

  // The volume centroid: the signed tets (0, a, b, c) weighted by volume.
  if (centre) {
    centre_ = *centre;
  } else {
    double w = 0.0;
    Point3 g{0.0, 0.0, 0.0};
    const Point3 o = points_[triangles_[0][0]];  // a local origin for accuracy
    for (const Triangle& t : triangles_) {
      const Point3 a = sub(points_[t[0]], o), b = sub(points_[t[1]], o), c = sub(points_[t[2]], o);
      const double v = dot(a, cross(b, c));
      w += v;
      for (int i = 0; i < 3; ++i) g[i] += v * (a[i] + b[i] + c[i]) / 4.0;
    }
    centre_ = {o[0] + g[0] / w, o[1] + g[1] / w, o[2] + g[2] / w};
  }
  star_ = certify_radial_bijection(points_, triangles_, centre_);
  frame_ = principal_axes(points_, triangles_, centre_);

  cumulative_area_.reserve(triangles_.size());
  double total = 0.0;
  tree_ = std::make_unique<Tree>();
  tree_->triangles.reserve(triangles_.size());
  for (const Triangle& t : triangles_) {
    const Point3 &a = points_[t[0]], &b = points_[t[1]], &c = points_[t[2]];
    const Point3 n = cross(sub(b, a), sub(c, a));
    total += 0.5 * std::sqrt(dot(n, n));
    cumulative_area_.push_back(total);
    tree_->triangles.emplace_back(Tree::K::Point_3(a[0], a[1], a[2]), Tree::K::Point_3(b[0], b[1], b[2]),
                                  Tree::K::Point_3(c[0], c[1], c[2]));
  }
  tree_->tree.insert(tree_->triangles.cbegin(), tree_->triangles.cend());
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
}

MeshTarget::~MeshTarget() = default;

std::string MeshTarget::describe() const {
  return "mesh, " + std::to_string(points_.size()) + " vertices, " + std::to_string(triangles_.size()) +
         " triangles, " + (star_.bijective() ? "star-shaped about " : "not certified star-shaped about ") +
         point_text(centre_) + (flipped_ ? " (faces reversed to point outwards)" : "");
}

double MeshTarget::thickness() const {
  return 0.5 * std::min({bounds_[1][0] - bounds_[0][0], bounds_[1][1] - bounds_[0][1], bounds_[1][2] - bounds_[0][2]});
}

std::optional<Point3> MeshTarget::star_centre() const {
  if (star_.bijective()) return centre_;
  return std::nullopt;
}

Point3 MeshTarget::project(const Point3& p) const {
  const auto q = tree_->tree.closest_point(Tree::K::Point_3(p[0], p[1], p[2]));
  return {q.x(), q.y(), q.z()};
}

double MeshTarget::distance(const Point3& p) const {
  return std::sqrt(CGAL::to_double(tree_->tree.squared_distance(Tree::K::Point_3(p[0], p[1], p[2]))));
}

Point3 MeshTarget::normal(const Point3& p) const {
  const auto hit = tree_->tree.closest_point_and_primitive(Tree::K::Point_3(p[0], p[1], p[2]));
  const std::size_t f = static_cast<std::size_t>(hit.second - tree_->triangles.cbegin());
  const Triangle& t = triangles_[f];
  Point3 n = cross(sub(points_[t[1]], points_[t[0]]), sub(points_[t[2]], points_[t[0]]));
  const double l = std::sqrt(dot(n, n));
  if (l > 0.0)
    for (double& x : n) x /= l;
  return n;
}

Point3 MeshTarget::sample(Rng& rng) const {
  const double u = rng.uniform() * cumulative_area_.back();
  const auto it = std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), u);
  const std::size_t f = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_area_.begin()),
                                              triangles_.size() - 1);
  double r1 = rng.uniform(), r2 = rng.uniform();
  if (r1 + r2 > 1.0) {
    r1 = 1.0 - r1;
    r2 = 1.0 - r2;
  }
  const Triangle& t = triangles_[f];
  const Point3 &a = points_[t[0]], &b = points_[t[1]], &c = points_[t[2]];
  return {a[0] + r1 * (b[0] - a[0]) + r2 * (c[0] - a[0]), a[1] + r1 * (b[1] - a[1]) + r2 * (c[1] - a[1]),
          a[2] + r1 * (b[2] - a[2]) + r2 * (c[2] - a[2])};
}

}  // namespace vsdm
