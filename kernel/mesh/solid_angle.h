#pragma once
// The solid angle a tet subtends at one of its vertices: how much of the
// sphere of directions around the vertex the tet fills. Summed over a
// structure's tets at one of its surface vertices it says how sharp the
// structure is there (kernel/mesh/validation.h): 1/2 of the sphere on a flat
// part of its surface, 1/8 at the corner of a cube, a few hundredths at the
// tip of a spike. An approximate figure (binary64), not a predicate.

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// The solid angle (steradians) of the tet (v, a, b, c) at v, signed as the
/// tet's orientation (negative for an inverted tet), by the formula of Van
/// Oosterom and Strackee (IEEE Trans. Biomed. Eng. 30, 1983):
///   tan(omega / 2) = det[a b c] / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|),
/// with a, b, c taken from v. 0 for a flat tet.
double tet_solid_angle_approx(const Point3& v, const Point3& a, const Point3& b, const Point3& c);

/// The same for tet t of the mesh at its local vertex `at` (0-3), positive
/// for a positive tet.
double tet_solid_angle_approx(const TetMesh& mesh, std::size_t t, int at);

/// Per vertex, the share of the sphere of directions around it that the
/// tets t with in[t] fill (their solid angles there, summed, over 4 pi): 1
/// inside such a set, 1/2 on a flat part of its surface, 0 away from it.
std::vector<double> solid_angle_shares_approx(const TetMesh& mesh, const std::vector<std::uint8_t>& in);

}  // namespace vsdm
