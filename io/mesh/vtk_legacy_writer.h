#pragma once
// VTK legacy 4.2 ASCII unstructured-grid writer: POINTS double (shortest
// round-trip), tetra cells, CELL_DATA int 'label', plus the given fields
// (SCALARS double per cell field, SCALARS int per point field; blanks in
// names become '_'). std::invalid_argument when a field, the labels or a
// tet index do not match the mesh.
//
// Non-finite field values are written as nan / inf: read_vtk_legacy reads
// them back, but VTK's own legacy reader (9.1) rejects them; .vtu carries
// them (binary exactly, ascii too).

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

std::string write_vtk_legacy_string(const TetMesh& mesh, const MeshFields& fields = {});

}  // namespace vsdm
