#include "io/mesh/vtk_cell_types.h"

namespace vsdm {

std::optional<VtkCellType> vtk_cell_type(std::int64_t type) {
  switch (type) {
    case 0: return VtkCellType{0, "empty cell", 0};
    case 1: return VtkCellType{0, "vertex", 1};
    case 2: return VtkCellType{0, "poly_vertex", -1};
    case 3: return VtkCellType{1, "line", 2};
    case 4: return VtkCellType{1, "polyline", -1};
    case 5: return VtkCellType{2, "triangle", 3};
    case 6: return VtkCellType{2, "triangle_strip", -1};
    case 7: return VtkCellType{2, "polygon", -1};
    case 8: return VtkCellType{2, "pixel", 4};
    case 9: return VtkCellType{2, "quad", 4};
    case 10: return VtkCellType{3, "tetra", 4};
    case 11: return VtkCellType{3, "voxel", -1};
    case 12: return VtkCellType{3, "hexahedron", -1};
    case 13: return VtkCellType{3, "wedge", -1};
    case 14: return VtkCellType{3, "pyramid", -1};
    case 15: return VtkCellType{3, "pentagonal_prism", -1};
    case 16: return VtkCellType{3, "hexagonal_prism", -1};
    case 21: return VtkCellType{1, "quadratic_edge", 3};
    case 22: return VtkCellType{2, "quadratic_triangle", 6};
    case 23: return VtkCellType{2, "quadratic_quad", 8};
    case 24: return VtkCellType{3, "quadratic_tetra", -1};
    case 25: return VtkCellType{3, "quadratic_hexahedron", -1};
    case 26: return VtkCellType{3, "quadratic_wedge", -1};
    case 27: return VtkCellType{3, "quadratic_pyramid", -1};
    case 28: return VtkCellType{2, "biquadratic_quad", 9};
    case 29: return VtkCellType{3, "triquadratic_hexahedron", -1};
    case 30: return VtkCellType{2, "quadratic_linear_quad", 6};
    case 31: return VtkCellType{3, "quadratic_linear_wedge", -1};
    case 32: return VtkCellType{3, "biquadratic_quadratic_wedge", -1};
    case 33: return VtkCellType{3, "biquadratic_quadratic_hexahedron", -1};
    case 34: return VtkCellType{2, "biquadratic_triangle", 7};
    case 35: return VtkCellType{1, "cubic_line", 4};
    case 36: return VtkCellType{2, "quadratic_polygon", -1};
    case 37: return VtkCellType{3, "triquadratic_pyramid", -1};
    case 41: return VtkCellType{3, "convex_point_set", -1};
    case 42: return VtkCellType{3, "polyhedron", -1};
    case 51: return VtkCellType{1, "parametric_curve", -1};
    case 52: return VtkCellType{2, "parametric_surface", -1};
    case 53: return VtkCellType{2, "parametric_tri_surface", -1};
    case 54: return VtkCellType{2, "parametric_quad_surface", -1};
    case 55: return VtkCellType{3, "parametric_tetra_region", -1};
    case 56: return VtkCellType{3, "parametric_hex_region", -1};
    case 60: return VtkCellType{1, "higher_order_edge", -1};
    case 61: return VtkCellType{2, "higher_order_triangle", -1};
    case 62: return VtkCellType{2, "higher_order_quad", -1};
    case 63: return VtkCellType{2, "higher_order_polygon", -1};
    case 64: return VtkCellType{3, "higher_order_tetrahedron", -1};
    case 65: return VtkCellType{3, "higher_order_wedge", -1};
    case 66: return VtkCellType{3, "higher_order_pyramid", -1};
    case 67: return VtkCellType{3, "higher_order_hexahedron", -1};
    case 68: return VtkCellType{1, "lagrange_curve", -1};
    case 69: return VtkCellType{2, "lagrange_triangle", -1};
    case 70: return VtkCellType{2, "lagrange_quadrilateral", -1};
    case 71: return VtkCellType{3, "lagrange_tetrahedron", -1};
    case 72: return VtkCellType{3, "lagrange_hexahedron", -1};
    case 73: return VtkCellType{3, "lagrange_wedge", -1};
    case 74: return VtkCellType{3, "lagrange_pyramid", -1};
    case 75: return VtkCellType{1, "bezier_curve", -1};
    case 76: return VtkCellType{2, "bezier_triangle", -1};
    case 77: return VtkCellType{2, "bezier_quadrilateral", -1};
    case 78: return VtkCellType{3, "bezier_tetrahedron", -1};
    case 79: return VtkCellType{3, "bezier_hexahedron", -1};
    case 80: return VtkCellType{3, "bezier_wedge", -1};
    case 81: return VtkCellType{3, "bezier_pyramid", -1};
    default: return std::nullopt;
  }
}

VtkCellUse vtk_cell_use(std::int64_t type, std::int64_t points, std::int64_t cell) {
  VtkCellUse u;
  const std::optional<VtkCellType> ct = vtk_cell_type(type);
  const std::string at = "cell " + std::to_string(cell);
  if (!ct) {
    u.error = "expected a VTK cell type, found " + std::to_string(type);
  } else if (type == kVtkTetra) {
    if (points == 4)
      u.tet = true;
    else
      u.error = at + " is a tetra (10) with " + std::to_string(points) + " points; expected 4";
  } else if (ct->dimension == 3) {
    u.error = "unsupported 3D cell type " + std::to_string(type) + " (" + ct->name + ") at " + at +
              ": only tetra (10) cells can be read";
  } else if (ct->points >= 0 && points != ct->points) {
    u.error = at + " is a " + ct->name + " (" + std::to_string(type) + ") with " + std::to_string(points) +
              " points; expected " + std::to_string(ct->points);
  } else {
    u.skip = true;
  }
  return u;
}

std::string vtk_skipped_cells_note(const std::map<std::int64_t, std::int64_t>& skipped) {
  std::int64_t total = 0;
  for (const auto& [type, count] : skipped) total += count;
  std::string text = "skipped " + std::to_string(total) + " cells of dimension 0-2 (";
  bool first = true;
  for (const auto& [type, count] : skipped) {
    if (!first) text += ", ";
    first = false;
    text += std::to_string(count) + " " + vtk_cell_type(type)->name;
  }
  return text + ")";
}

}  // namespace vsdm
