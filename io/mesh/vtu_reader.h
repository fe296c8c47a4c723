#pragma once
// VTK XML unstructured grid (.vtu) reader, as ParaView (VTK) and meshio write
// it: <VTKFile type="UnstructuredGrid">, one or more <Piece>s (concatenated),
// data arrays in ASCII, inline base64, or appended (raw or base64), plain or
// zlib-compressed (vtkZLibDataCompressor), with UInt32 or UInt64 headers, in
// either byte order (io/mesh/vtu_data_array.h). Points of any numeric type
// (Float32 and Float64 are exact in binary64); connectivity, offsets and
// types of any integer type.
//
// Tetra cells (type 10) are read, lower-dimensional cells skipped and
// counted; any other volume cell is an error naming it. The label is the
// cell array chosen as io/mesh/label_arrays.h says (e.g. "label", vsdm's own,
// "medit:ref", "gmsh:physical", "MeshDomain"); none: every tet 0, with a note.

#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// Reads the bytes of a .vtu file. Points keep the file's order (pieces one
/// after the other), tets index them 0-based. info (optional) gets format
/// Vtu, the VTKFile version, and notes: the encoding, the label array,
/// skipped cells.
/// @throws ParseError (source_name, line of the element, message) on bad
///         input: not XML, another dataset type, a wrong offset, a block
///         that does not inflate, a truncated appended section, sizes that
///         lie, non-tet volume cells, out-of-range indices, NaN or infinite
///         coordinates, no tetra at all.
TetMesh read_vtu(std::string_view bytes, const std::string& source_name, ReadInfo* info = nullptr);

}  // namespace vsdm
