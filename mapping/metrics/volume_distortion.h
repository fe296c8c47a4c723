#pragma once
// The paper's third evaluation (section 4, Table 1): how well a volume map
// preserves the angles of the tets' faces and the tets' volumes.
//
//   e_angle(t) = mean over the 12 face angles of t of |phi(theta) - theta|   (Eq. 5 per tet)
//   e_vol(t)   = | phi(V_t) / phi(V_w) - V_t / V_w |                         (Eq. 10)
//
// r_angle and r_vol are the percentages of tets whose error is below a
// threshold of 0.3 times the mean in the mapped model: 0.3 * theta_bar for
// angles, where theta_bar, the mean face angle, is pi/3 (the angles of a
// triangle sum to pi); and 0.3 * V_bar / phi(V_w) = 0.3 / N for the
// normalised volumes of Eq. (10), N the number of tets (the paper states
// the threshold as 0.3 V_bar; e_vol is normalised by the total volume, so
// the threshold is too). The paper leaves open how the 12 angle errors of a
// tet combine; this uses their mean. Binary64 figures, for reports only.

#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

struct VolumeDistortion {
  std::vector<double> e_angle;   ///< per tet, radians
  std::vector<double> e_vol;     ///< per tet, dimensionless (Eq. 10)
  double angle_threshold = 0.0;  ///< 0.3 * pi / 3
  double vol_threshold = 0.0;    ///< 0.3 / N
  double r_angle = 0.0;          ///< percent of tets with e_angle < angle_threshold
  double r_vol = 0.0;            ///< percent of tets with e_vol < vol_threshold
  double mean_e_angle = 0.0, mean_e_vol = 0.0;
};

/// original and mapped must have the same tets (std::invalid_argument).
/// threads: 0 every core; the figures do not depend on it.
VolumeDistortion volume_distortion(const TetMesh& original, const TetMesh& mapped, unsigned threads = 1);

/// The three angles of triangle (a, b, c), at a, b and c (radians).
void triangle_angles(const Point3& a, const Point3& b, const Point3& c, double out[3]);

}  // namespace vsdm
