#pragma once
// Generated genus-0 surfaces for tests, benchmarks and demos: the unit
// icosphere (an icosahedron whose triangles are split in four k times, the
// vertices pushed onto the unit sphere), triangles oriented outwards.
// 10 * 4^k + 2 vertices and 20 * 4^k triangles.

#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

struct Icosphere {
  std::vector<Point3> points;
  std::vector<Triangle> triangles;
};

/// std::invalid_argument for subdivisions outside [0, 9].
Icosphere make_icosphere(int subdivisions);

}  // namespace vsdm
