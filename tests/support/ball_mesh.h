#pragma once
// A ball mesh for the tests of the stages that move constrained vertices:
// the Kuhn cube of [-1, 1]^3 with n cells per axis, each vertex pushed
// radially from its cube shell (max-norm m) to the sphere of radius m, then
// placed by x -> place(x); the boundary vertices are constrained (surface 0).
// The edge and corner cells hold tets whose four vertices are all on the
// boundary. With the exact oracles of what such stages must keep: no folded
// boundary triangle, every boundary vertex on the sphere.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/sphere_target.h"
#include "tests/support/exact_oracle.h"

namespace vsdm::test {

struct BallMesh {
  TetMesh mesh;
  std::vector<Triangle> boundary;        // outward
  std::vector<std::int32_t> surface_of;  // 0 on the boundary, -1 inside
};

template <class Place>
BallMesh ball_mesh(int n, double half_size, Place place) {
  CubeMeshOptions o;
  o.n = n;
  o.size = 2 * half_size;
  o.origin = {-half_size, -half_size, -half_size};
  BallMesh b;
  b.mesh = make_cube_mesh(o);
  const MeshTopology topo = MeshTopology::build(b.mesh);
  b.boundary = topo.boundary_triangles();
  b.surface_of.assign(b.mesh.points.size(), -1);
  for (std::size_t v = 0; v < b.mesh.points.size(); ++v) {
    Point3& p = b.mesh.points[v];
    const double m = std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])});
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (l > 0)
      for (double& x : p) x *= m / l;
    p = place(p);
    if (topo.on_boundary(static_cast<std::int32_t>(v))) b.surface_of[v] = 0;
  }
  return b;
}

/// The ball of sphere s, boundary vertices projected onto it.
inline BallMesh sphere_ball(int n, const SphereTarget& s) {
  BallMesh b = ball_mesh(n, 1.0, [&](const Point3& p) {
    return Point3{s.centre()[0] + s.radius() * p[0], s.centre()[1] + s.radius() * p[1],
                  s.centre()[2] + s.radius() * p[2]};
  });
  for (std::size_t v = 0; v < b.mesh.points.size(); ++v)
    if (b.surface_of[v] == 0) b.mesh.points[v] = s.project(b.mesh.points[v]);
  return b;
}

/// Per triangle, whether it is not strictly positive about the centre
/// (folded), by GMP rationals.
inline std::vector<std::uint8_t> oracle_folded(const std::vector<Point3>& pts, const std::vector<Triangle>& tris,
                                               const Point3& centre) {
  std::vector<std::uint8_t> f(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i)
    f[i] = rational_orientation(centre, pts[tris[i][0]], pts[tris[i][1]], pts[tris[i][2]]) != Sign::Positive;
  return f;
}

/// | |p - c| - r | in long double.
inline long double sphere_distance(const SphereTarget& s, const Point3& p) {
  long double q = 0;
  for (int k = 0; k < 3; ++k) {
    const long double d = static_cast<long double>(p[k]) - s.centre()[k];
    q += d * d;
  }
  return std::fabs(std::sqrt(q) - static_cast<long double>(s.radius()));
}

}  // namespace vsdm::test
