#pragma once
// Repair of a file's orientation: make the vertex order of the tets
// consistent across shared faces and choose, per connected component, the
// order under which most tets are positive by the exact predicate. A
// consistently mirrored mesh comes out positive; a mesh whose tets are
// listed in a mixed order comes out consistent. Geometry is never changed:
// a tangled mesh stays tangled (that is vsdm untangle's job).

#include <cstdint>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

struct ReorientResult {
  std::size_t reordered = 0;    ///< tets whose vertices 2 and 3 were swapped
  std::size_t components = 0;   ///< connected components (through faces)
  bool orientable = true;       ///< false: no consistent order exists (left unchanged)
};

/// Requires valid indices and no overshared faces (std::invalid_argument).
ReorientResult reorient_consistently(TetMesh& mesh);

}  // namespace vsdm
