#pragma once
// VTK XML .vtu writer (UnstructuredGrid 1.0): Float64 points, tetra cells,
// CellData Int32 'label' and Float64 fields, PointData Int32 fields. ASCII
// (shortest round-trip decimals) or inline base64 binary (UInt64 headers).
// Names are XML-escaped. std::invalid_argument when a field, the labels or a
// tet index do not match the mesh. Checked to read back bit-exactly with
// vtkXMLUnstructuredGridReader (VTK 9.1).

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

std::string write_vtu_string(const TetMesh& mesh, const MeshFields& fields = {}, bool binary = true);

}  // namespace vsdm
