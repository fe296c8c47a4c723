#pragma once
// Shared by the correction harnesses (fuzz_surface_correction,
// fuzz_correction_budget, fuzz_jam_breaker): the input bytes
// (fuzz_bytes.h), the rational count of non-positive tets (GMP,
// tests/support/exact_oracle.h), independent of CGAL's filtered
// predicates, and the tangled cube or ball two of them start from.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz/fuzz_bytes.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "tests/support/exact_oracle.h"

namespace vsdm::fuzz {

/// Whether tet k of m is strictly positive by its rational orientation.
inline bool rational_positive(const TetMesh& m, const Tet& k) {
  return test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) == Sign::Positive;
}

/// Tets whose rational orientation is not strictly positive.
inline std::size_t rational_non_positive(const TetMesh& m) {
  std::size_t n = 0;
  for (const Tet& q : m.tets) n += !rational_positive(m, q);
  return n;
}

/// p scaled onto the unit sphere (p not the origin).
inline Point3 on_unit_sphere(const Point3& p) {
  const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  return {p[0] / n, p[1] / n, p[2] / n};
}

/// A Kuhn cube of 3 to 5 cells a side over [-1, 1]^3, either plain or
/// mapped radially onto the unit ball (each point at its sup-norm radius),
/// with every vertex off the boundary jittered by up to 1.5 cells, deep
/// enough to tangle it. The bytes read, in this order (the seed corpora of
/// fuzz_correction_budget and fuzz_jam_breaker are written for it): the
/// size, plain or ball, the jitter's depth (0 to 1.5 cells in quarters),
/// the jitter's seed (two bytes).
struct TangledCube {
  TetMesh mesh;
  MeshTopology topo;
  int n = 0;
  bool ball = false;
  double cell = 0;
  std::vector<std::uint8_t> on_boundary;  ///< per vertex
};

inline TangledCube tangled_cube(Bytes& b) {
  TangledCube c;
  CubeMeshOptions co;
  co.n = 3 + b.u8() % 3;
  co.size = 2.0;
  co.origin = {-1, -1, -1};
  c.n = co.n;
  c.mesh = make_cube_mesh(co);
  c.ball = b.u8() % 2;
  if (c.ball)
    for (Point3& p : c.mesh.points) {
      const double inf = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
      if (inf > 0) p = on_unit_sphere(p), p = {p[0] * inf, p[1] * inf, p[2] * inf};
    }
  c.topo = MeshTopology::build(c.mesh);
  c.on_boundary.assign(c.mesh.points.size(), 0);
  for (const Triangle& t : c.topo.boundary_triangles())
    for (const std::int32_t v : t) c.on_boundary[v] = 1;
  c.cell = 2.0 / co.n;
  const double jitter = c.cell * 1.5 * (b.u8() % 5) / 4.0;
  std::uint32_t seed = b.u8() | (b.u8() << 8);
  for (std::size_t v = 0; v < c.mesh.points.size(); ++v) {
    if (c.on_boundary[v]) continue;
    for (double& x : c.mesh.points[v]) {
      seed = seed * 1664525u + 1013904223u;
      x += jitter * ((seed >> 8) / 8388608.0 - 1.0);
    }
  }
  return c;
}

}  // namespace vsdm::fuzz
