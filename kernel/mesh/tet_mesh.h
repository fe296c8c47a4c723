#pragma once
// The tetrahedral mesh model: flat arrays, no hidden state.
//
// Coordinates are IEEE binary64 triples, in memory and in files. A tet is four
// 0-based vertex indices and carries one integer label (MEDIT ref, Gmsh
// physical tag, VTK cell label, TetGen region attribute).
//
// Local numbering and the sign convention (see orientation.h):
//
//         3
//        /|\          tet (0,1,2,3) is positive iff
//       / | \         det(p1-p0, p2-p0, p3-p0) > 0,
//      0--|--2        i.e. 3 lies on the side of triangle (0,1,2)
//       \ | /         towards which (p1-p0)x(p2-p0) points.
//        \|/
//         1
//
// Derived topology lives in topology.h; this struct only holds what a file holds.

#include <array>
#include <cstdint>
#include <vector>

namespace vsdm {

using Point3 = std::array<double, 3>;
using Tet = std::array<std::int32_t, 4>;

struct TetMesh {
  std::vector<Point3> points;         ///< vertex positions, binary64
  std::vector<Tet> tets;              ///< 0-based vertex indices
  std::vector<std::int32_t> labels;   ///< one label per tet (same size as tets)

  std::size_t num_vertices() const { return points.size(); }
  std::size_t num_tets() const { return tets.size(); }
};

/// The face of tet t opposite local vertex i, oriented so that it looks
/// *outwards* when the tet is positive:
///   opp 0: (1,2,3)   opp 1: (0,3,2)   opp 2: (0,1,3)   opp 3: (0,2,1)
/// (local indices). For a positive tet, orientation(face..., opposite vertex)
/// is negative: the opposite vertex lies behind the outward face.
inline constexpr int kFaceOpposite[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

/// The face of tet t opposite local vertex i, oriented as a *link* face of that
/// vertex: orientation(f0, f1, f2, p) equals the orientation of the tet with
/// vertex i replaced by p. So p lies in the open half-space of this face
/// exactly when the modified tet is positive.
///   for 0: (1,3,2)   for 1: (0,2,3)   for 2: (0,3,1)   for 3: (0,1,2)
inline constexpr int kLinkFace[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};

}  // namespace vsdm
