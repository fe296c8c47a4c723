#pragma once
// numpy arrays <-> TetMesh (docs/python.md, "Arrays"):
//
//   points  (n, 3) float64    any real dtype is taken as binary64 (float32
//                             widens exactly); lists work too
//   tets    (m, 4) int32      any integer dtype whose values fit int32;
//                             0-based vertex ids; floats are refused, never
//                             rounded
//   labels  (m,)   int32      likewise
//
// The digest the reports give for arrays is the SHA-256 of the points as
// little-endian float64, then the tets and the labels as little-endian
// int32, each C-ordered: in Python,
//   hashlib.sha256(p.astype('<f8').tobytes() + t.astype('<i4').tobytes()
//                  + l.astype('<i4').tobytes()).hexdigest()

#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm::python {

/// The mesh the arrays hold, copied (InputFailure naming the argument
/// otherwise). labels may be None: every tet labelled 0.
TetMesh mesh_from_arrays(pybind11::handle points, pybind11::handle tets, pybind11::handle labels);

/// InputFailure naming the first tet with a vertex id outside [0, n), or
/// the first vertex with a non-finite coordinate: what the census and the
/// writers cannot take.
void require_indices_in_range_and_finite(const TetMesh& mesh);

/// Copies of the mesh's arrays, as above.
pybind11::array_t<double> points_array(const std::vector<Point3>& points);
pybind11::array_t<std::int32_t> tets_array(const std::vector<Tet>& tets);
pybind11::array_t<std::int32_t> int_array(const std::vector<std::int32_t>& values);
pybind11::array_t<double> double_array(const std::vector<double>& values);

/// The SHA-256 of the mesh's arrays, as above (lower-case hex).
std::string arrays_digest(const TetMesh& mesh);

}  // namespace vsdm::python
