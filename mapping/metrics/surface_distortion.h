#pragma once
// The distortion figures of a surface map (section 2, Eqs. (2)-(6), and the
// surface analogues of the paper's r_angle / r_vol of section 4): how far
// the angles and areas of the mapped triangles are from the model's.
//
//   e_angle(theta) = |phi(theta) - theta|                          Eq. (5)
//   e_area(p)      = |phi(A_p) / phi(A_w) - A_p / A_w|             Eq. (6)
//   E_s = sum_v [(1 - mu_s) psi_s E_angle(v) + mu_s E_area(v)]     Eq. (2)
//
// E_angle(v), E_area(v) sum over the triangles of the 1-ring of v (Eqs. (3),
// (4)), so every triangle counts once per corner in E_s.
// r_angle: the share (%) of triangles whose three angle errors are all below
// 0.3 times the mean angle (pi/3 for triangles); r_area: the share whose
// e_area is below 0.3 times the mean normalised area 1/F (the paper's
// "0.3 V-bar" read as 0.3 times the mean of the quantity e_vol compares).
// All binary64: figures, never decisions.

#include <array>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

struct FaceShape {
  std::array<double, 3> angle{};  ///< radians, corner i at vertex t[i]
  double area = 0.0;
};

FaceShape face_shape(const Point3& a, const Point3& b, const Point3& c);
std::vector<FaceShape> face_shapes(const std::vector<Point3>& points, const std::vector<Triangle>& triangles);
double total_area(const std::vector<FaceShape>& shapes);

/// The default psi_s (Eq. (2)): 3 / (pi F), the ratio of the two figures'
/// natural units (the mean normalised area 1/F over the mean angle pi/3), so
/// that an angle error of the mean angle weighs as much as an area error of
/// the mean area.
double default_psi_s(std::size_t num_faces);

struct SurfaceDistortion {
  double r_angle = 0.0;              ///< %, see above
  double r_area = 0.0;               ///< %
  double mean_angle_error_deg = 0.0; ///< mean e_angle over all corners, degrees
  double max_angle_error_deg = 0.0;
  double mean_area_error = 0.0;      ///< mean e_area times F (1 = the mean area itself)
  double energy = 0.0;               ///< E_s of Eq. (2)
  double mu_s = 0.0, psi_s = 0.0;    ///< the weights E_s used
};

/// Compares the current positions against the model's shapes.
SurfaceDistortion measure_distortion(const std::vector<FaceShape>& original, const std::vector<Point3>& current,
                                     const std::vector<Triangle>& triangles, double mu_s, double psi_s);

}  // namespace vsdm
