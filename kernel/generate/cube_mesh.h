#pragma once
// Generated meshes for the demo, tests and benchmarks: a cube of n x n x n
// cells, each split into the 6 tets of the Kuhn (Freudenthal) subdivision
// around its main diagonal. The subdivision is conforming across cells and
// every tet is positive, so any deliberate change (an inverted tet, a removed
// cell) is the only defect in the mesh.

#include <cstdint>
#include <functional>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

struct CubeMeshOptions {
  int n = 4;                   ///< cells per axis (>= 1)
  double size = 1.0;           ///< edge length of the whole cube
  Point3 origin{0.0, 0.0, 0.0};
  std::int32_t label = 1;      ///< label of every tet
  /// Interior vertices move by up to jitter * cell size along each axis
  /// (uniform, seeded). 0 keeps the regular grid. Above about 0.25 some
  /// tets may invert: that is what the benchmarks and fuzzers want.
  double jitter = 0.0;
  std::uint64_t seed = 1;
  /// Keep cell (i, j, k) only when this returns true (empty: keep all).
  /// Vertices no kept cell uses are dropped and the rest renumbered.
  std::function<bool(int, int, int)> keep_cell;
};

/// 6 * n^3 tets (fewer when cells are dropped), (n+1)^3 vertices at most.
/// std::invalid_argument for n < 1 or n > 1000.
TetMesh make_cube_mesh(const CubeMeshOptions& options);

/// Glues a tet onto the outward boundary triangle f = (a, b, c): the new tet
/// is (a, b, c, apex) with apex = centroid + height * unit normal of f. With
/// height > 0 it is positive; with height < 0 the apex lies behind the face,
/// inside the mesh, and the new tet is inverted while its vertex order stays
/// consistent with its neighbour: a geometric inversion by construction
/// (|height| must be far above rounding, e.g. a fraction of the edge
/// length). Returns the new tet's id.
std::size_t glue_tet(TetMesh& mesh, const std::array<std::int32_t, 3>& f, double height, std::int32_t label);

/// Swaps local vertices 2 and 3 of tet t: the same four points and faces,
/// opposite orientation. std::out_of_range for a bad t.
void flip_tet(TetMesh& mesh, std::size_t t);

}  // namespace vsdm
