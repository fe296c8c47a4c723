#pragma once
// The cell types of VTK (vtkCellType.h), shared by the legacy and the XML
// readers: tetra cells are kept, lower-dimensional cells read past and
// counted, every other volume cell is an error (dropping it would lose part
// of the volume).

#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace vsdm {

struct VtkCellType {
  int dimension;
  const char* name;
  int points;  ///< the fixed point count, -1 when it varies
};

inline constexpr std::int64_t kVtkTetra = 10;

/// vtkCellType.h; std::nullopt for a type unknown to us (rejected).
std::optional<VtkCellType> vtk_cell_type(std::int64_t type);

/// What a reader does with cell `cell` of VTK type `type` and `points`
/// points: keep it (a tetra with 4 points), skip it (a lower-dimensional
/// cell with the right point count), or refuse it (`error` says why:
/// unknown type, another 3D type, a wrong point count).
struct VtkCellUse {
  bool tet = false;
  bool skip = false;
  std::string error;
};
VtkCellUse vtk_cell_use(std::int64_t type, std::int64_t points, std::int64_t cell);

/// "skipped 4 cells of dimension 0-2 (4 triangle)", from type -> count.
std::string vtk_skipped_cells_note(const std::map<std::int64_t, std::int64_t>& skipped);

}  // namespace vsdm
