#pragma once
// VTK legacy ASCII unstructured-grid reader (DataFile versions 2.0 to 5.1:
// classic CELLS lists and the 5.1 OFFSETS/CONNECTIVITY form, METADATA
// blocks skipped). Keywords are case-insensitive. POINTS must come before
// CELLS. Tetra cells (type 10) are read in file order; 0-2D cells are
// skipped and counted in a note; other 3D cells are an error.
//
// The label is a one-component CELL_DATA array (SCALARS or FIELD), chosen
// by name, case-insensitively, in this order: label, labels, ref, medit:ref,
// gmsh:physical, material, materialid, region, subdomain, cell_label (a
// float-typed array qualifies if all its values are integral); else the
// first integer-typed one. Its values must fit int32. None: all labels 0 and
// the note "no label field". info gets the version, the array used and the
// skipped counts. Bad input: ParseError with the line.

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

TetMesh read_vtk_legacy(std::string_view text, const std::string& source_name, ReadInfo* info = nullptr);

}  // namespace vsdm
