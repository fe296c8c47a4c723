#pragma once
// Triangle surfaces in files: OFF, Wavefront OBJ and STL (ASCII and binary),
// read and written. The surface model of mSDM (section 2 of the paper): the
// vertices and the triangles over them, 0-based, in the file's order.
//
//   .off   OFF (ASCII): "OFF", "V F E", V lines "x y z", F lines "3 i j k"
//          (0-based; trailing colour values allowed on face lines)
//   .obj   OBJ: "v x y z" and "f i j k" (1-based or negative relative
//          indices, "i/t/n" forms accepted); other statements read past
//   .stl   STL, ASCII ("solid ... endsolid") or binary (80-byte header,
//          uint32 count, 50 bytes per triangle, float32). STL repeats every
//          vertex in every facet: the reader welds vertices with exactly
//          equal coordinates, numbered in order of first appearance.
//
// Errors as in every reader of the project: ParseError "file:line: expected
// X, found Y" (binary STL names the triangle and byte offset, line 0),
// counts checked against the bytes left before anything is allocated,
// NaN and infinities refused, a triangle naming one vertex twice refused.
// Polygons with more than three corners are refused (mSDM needs triangles
// and the output must keep the input's faces).
//
// Writers print shortest round-trip decimals, so a written OFF, OBJ or ASCII
// STL file reads back bit for bit (STL ASCII then carries binary64 values;
// binary STL is float32 by definition and rounds).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

struct SurfaceMesh {
  std::vector<Point3> points;
  std::vector<Triangle> triangles;
};

enum class SurfaceFormat { Off, Obj, StlAscii, StlBinary };

const char* to_string(SurfaceFormat f);

struct SurfaceReadInfo {
  SurfaceFormat format = SurfaceFormat::Off;
  /// Non-fatal facts: "read past 12 vn statements", "welded 3000 STL vertices into 502".
  std::vector<std::string> notes;
};

/// Whether the extension names a surface format (.off, .obj, .stl).
bool is_surface_path(const std::string& path);

SurfaceMesh read_off(std::string_view text, const std::string& source_name, SurfaceReadInfo* info = nullptr);
SurfaceMesh read_obj(std::string_view text, const std::string& source_name, SurfaceReadInfo* info = nullptr);
/// ASCII or binary, decided by the content: binary when the size is exactly
/// 84 + 50 n for the count n in bytes 80..83, else ASCII when it starts with
/// "solid", else a binary file of the wrong size (an error).
SurfaceMesh read_stl(std::string_view data, const std::string& source_name, SurfaceReadInfo* info = nullptr);

/// Reads a surface, format from the extension (ParseError for another one).
SurfaceMesh read_surface(const std::string& path, SurfaceReadInfo* info = nullptr);

std::string write_off_string(const SurfaceMesh& mesh);
std::string write_obj_string(const SurfaceMesh& mesh);
/// ASCII STL with binary64 decimals (shortest round trip) and unit normals.
std::string write_stl_ascii_string(const SurfaceMesh& mesh, std::string_view solid_name = "vsdm");
/// Binary STL: float32 coordinates (rounded to nearest), so it does not read
/// back bit for bit unless every coordinate is a float32.
std::string write_stl_binary_string(const SurfaceMesh& mesh);

/// Writes atomically (io/common/file_util.h). The format follows the extension;
/// .stl is written as ASCII with binary64 decimals. std::runtime_error on
/// failure, ParseError for an extension that is not a surface format.
void write_surface(const std::string& path, const SurfaceMesh& mesh);

}  // namespace vsdm
