#pragma once
// Binary Gmsh .msh files, formats 2.2 and 4.1 (gmsh.info, "MSH file format",
// file-type 1): read_gmsh (io/mesh/gmsh_reader.h) parses the $MeshFormat line
// and hands over here. Section names, counts of 2.2 and $PhysicalNames are
// text; nodes, elements and 4.1 entities are binary words in the byte order
// of the machine that wrote the file, which the binary integer 1 after the
// format line tells (either order is read on any host). 4.1 counts and tags
// are size_t of the format line's data size (4 or 8 bytes).

#include <cstddef>
#include <string>
#include <string_view>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

/// What the $MeshFormat line said, and where the binary part starts.
struct GmshBinaryStart {
  int major = 0;            ///< 2 or 4
  std::string version;      ///< "2.2", "4.1", ...
  int data_size = 8;        ///< 2.x: sizeof(double); 4.1: sizeof(size_t)
  std::size_t offset = 0;   ///< just after the format line's last token
  std::size_t line = 0;     ///< the format line
};

/// The mesh of a binary file; ParseError "file: at byte N: ..." on bad input.
TetMesh read_gmsh_binary(std::string_view bytes, const std::string& source, const GmshBinaryStart& start,
                         ReadInfo* info);

}  // namespace vsdm
