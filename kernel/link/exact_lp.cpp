// One of the few translation units that include CGAL: the exact LP of a
// kernel region, CGAL's QP solver over Gmpzf (exact for +, -, * of doubles).
#include "kernel/link/exact_lp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

namespace vsdm {
namespace {

using ET = CGAL::Gmpzf;

bool finite(const Point3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

}  // namespace

ExactLpResult exact_kernel_lp(const std::vector<HalfSpace3>& hs, const Box3& box) {
  if (!finite(box.lo) || !finite(box.hi)) throw std::invalid_argument("exact_kernel_lp: non-finite box");
  for (int k = 0; k < 3; ++k)
    if (box.lo[k] > box.hi[k]) throw std::invalid_argument("exact_kernel_lp: inverted box");
  // Variables 0..2: p, 3: t. Rows: one per half-space, n.p - t >= n.a.
  CGAL::Quadratic_program<ET> lp(CGAL::LARGER, true, ET(0), true, ET(0));
  for (int k = 0; k < 3; ++k) {
    lp.set_l(k, true, ET(box.lo[k]));
    lp.set_u(k, true, ET(box.hi[k]));
  }
  // t <= t_max: any bound works for the sign; the box size keeps t* near
  // the scale of the region.
  double span = 0;
  for (int k = 0; k < 3; ++k) span = std::max(span, box.hi[k] - box.lo[k]);
  lp.set_l(3, false);
  lp.set_u(3, true, ET(span > 0 ? span : 1.0));
  for (std::size_t i = 0; i < hs.size(); ++i) {
    const HalfSpace3& h = hs[i];
    if (!finite(h.a) || !finite(h.b) || !finite(h.c)) throw std::invalid_argument("exact_kernel_lp: non-finite point");
    // Exact normal n = (b - a) x (c - a) and offset n . a in Gmpzf.
    const ET ux = ET(h.b[0]) - ET(h.a[0]), uy = ET(h.b[1]) - ET(h.a[1]), uz = ET(h.b[2]) - ET(h.a[2]);
    const ET vx = ET(h.c[0]) - ET(h.a[0]), vy = ET(h.c[1]) - ET(h.a[1]), vz = ET(h.c[2]) - ET(h.a[2]);
    ET n[3] = {uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
    // Scale by an exact power of two to about unit length, so that t
    // measures a comparable distance in every row.
    const double nx = CGAL::to_double(n[0]), ny = CGAL::to_double(n[1]), nz = CGAL::to_double(n[2]);
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (len > 0 && std::isfinite(len)) {
      const int e = std::max(-1000, std::min(1000, -static_cast<int>(std::ilogb(len))));
      const ET s(std::ldexp(1.0, e));
      for (ET& x : n) x = x * s;
    }
    const ET d = n[0] * ET(h.a[0]) + n[1] * ET(h.a[1]) + n[2] * ET(h.a[2]);
    const int row = static_cast<int>(i);
    for (int k = 0; k < 3; ++k) lp.set_a(k, row, n[k]);
    lp.set_a(3, row, ET(-1));
    lp.set_b(row, d);
  }
  lp.set_c(3, ET(-1));  // minimise -t
  const CGAL::Quadratic_program_solution<ET> sol = CGAL::solve_linear_program(lp, ET());
  ExactLpResult r;
  if (!sol.is_optimal()) {
    // With t free below and bounded above, and a non-empty box, the program
    // is always feasible and bounded: anything else is a solver failure.
    throw std::logic_error("exact_kernel_lp: the exact LP did not reach an optimum");
  }
  const CGAL::Quotient<ET> obj = sol.objective_value();  // = -t*
  const CGAL::Sign s = CGAL::sign(obj.numerator()) * CGAL::sign(obj.denominator());
  r.t_sign = s == CGAL::NEGATIVE ? Sign::Positive : s == CGAL::POSITIVE ? Sign::Negative : Sign::Zero;
  r.t_approx = -CGAL::to_double(obj);
  auto it = sol.variable_values_begin();
  for (int k = 0; k < 3; ++k, ++it) r.point[k] = CGAL::to_double(*it);
  return r;
}

}  // namespace vsdm
