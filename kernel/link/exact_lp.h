#pragma once
// The exact decision for a kernel region: a linear program in exact
// arithmetic (CGAL's QP solver over Gmpzf; every coefficient is computed
// exactly from the binary64 input).
//
//   maximise t  subject to  n_i . p - t >= n_i . a_i   (each half-space i)
//                           box.lo <= p <= box.hi,  t <= t_max
//
// with n_i = (b_i - a_i) x (c_i - a_i) scaled by an exact power of two to
// about unit length. The sign of the optimum t* decides: positive, the open
// region has interior; zero, the closed region is flat; negative, it is
// empty (within the box).

#include <vector>

#include "kernel/link/link_kernel.h"
#include "kernel/exact/sign.h"

namespace vsdm {

struct ExactLpResult {
  Sign t_sign = Sign::Negative;  ///< exact sign of the optimum
  double t_approx = 0.0;         ///< the optimum, rounded (information only)
  Point3 point{0, 0, 0};         ///< the optimal p, each coordinate rounded to nearest
};

/// std::invalid_argument for non-finite input or an inverted box.
ExactLpResult exact_kernel_lp(const std::vector<HalfSpace3>& hs, const Box3& box);

}  // namespace vsdm
