#pragma once
// Exact orientation of four points given as binary64 triples.
//
// orientation(a,b,c,d) is the exact sign of det(b-a, c-a, d-a): Positive iff d
// lies on the side of the oriented triangle (a,b,c) towards which
// (b-a)x(c-a) points. This is CGAL's orientation(a,b,c,d) (and VTK, Gmsh,
// MEDIT practice). Shewchuk's orient3d and TetGen use the opposite sign.
//
// Evaluated with CGAL's filtered predicates (Epick): a floating-point filter,
// with an exact fallback, so the answer is exact for every finite input,
// including denormals and magnitudes near the limits of binary64.

#include "kernel/exact/sign.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// Exact sign of det(b-a, c-a, d-a). Inputs must be finite (a contract:
/// std::invalid_argument otherwise).
Sign orientation(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// Exact orientation of tet t of the mesh (indices must be valid).
Sign tet_orientation(const TetMesh& mesh, std::size_t t);

/// det(b-a, c-a, d-a) / 6 in binary64: an approximation, for information only
/// (reports, quality figures). Never use its sign to decide anything.
double signed_volume_approx(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

}  // namespace vsdm
