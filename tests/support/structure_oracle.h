#pragma once
// The independent judge of the structure repairs: validate_mesh's report
// (kernel/mesh/validation.h, another code path than the repairs' own
// facts) of whether each structure is one genus-0 ball strictly inside,
// touching no other structure.

#include <cstdint>
#include <vector>

#include "kernel/mesh/validation.h"

namespace vsdm::test {

inline bool structures_valid(const TetMesh& m, const std::vector<std::vector<std::int32_t>>& structures) {
  ValidationOptions vo;
  vo.structures = structures;
  const MeshValidation v = validate_mesh(m, vo);
  if (!v.valid() || v.structures.size() != structures.size()) return false;
  for (const StructureReport& s : v.structures)
    if (s.tets == 0 || s.tet_components != 1 || !s.surface.is_sphere() || s.touches_outer || !s.touches.empty())
      return false;
  return true;
}

/// Whether the tets flagged in `region` are face-connected and bounded by
/// one closed genus-0 surface (the boundary faces of its tets included),
/// whether or not they touch the boundary.
inline bool region_is_ball(TetMesh m, const std::vector<std::uint8_t>& region) {
  for (std::size_t t = 0; t < m.tets.size(); ++t) m.labels[t] = region[t] ? 2 : 1;
  ValidationOptions vo;
  vo.structures = {{2}};
  const MeshValidation v = validate_mesh(m, vo);
  return v.valid() && v.structures[0].tets > 0 && v.structures[0].tet_components == 1 &&
         v.structures[0].surface.is_sphere();
}

}  // namespace vsdm::test
