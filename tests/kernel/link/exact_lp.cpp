// kernel/link/exact_lp.h: the sign of the exact optimum on hand-made regions,
// including ones thinner than binary64 spacing.
#include "kernel/link/exact_lp.h"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

using vsdm::Box3;
using vsdm::HalfSpace3;
using vsdm::Sign;

namespace {

// The open half-space x > v (normal +x) and x < v.
HalfSpace3 x_above(double v) { return {{v, 0, 0}, {v, 1, 0}, {v, 0, 1}}; }
HalfSpace3 x_below(double v) { return {{v, 0, 0}, {v, 0, 1}, {v, 1, 0}}; }

const Box3 kBox{{-2, -2, -2}, {2, 2, 2}};

}  // namespace

TEST_CASE("slabs: interior, flat, empty", "[exact_lp]") {
  CHECK(vsdm::exact_kernel_lp({x_above(0), x_below(1)}, kBox).t_sign == Sign::Positive);
  CHECK(vsdm::exact_kernel_lp({x_above(0.5), x_below(0.5)}, kBox).t_sign == Sign::Zero);
  CHECK(vsdm::exact_kernel_lp({x_above(0.6), x_below(0.4)}, kBox).t_sign == Sign::Negative);
  // Outside the box is outside the question.
  CHECK(vsdm::exact_kernel_lp({x_above(3)}, kBox).t_sign == Sign::Negative);
  CHECK(vsdm::exact_kernel_lp({x_above(2)}, kBox).t_sign == Sign::Zero);
}

TEST_CASE("a slab one ulp thick still has interior", "[exact_lp]") {
  const double x1 = std::nextafter(1.0, 2.0);
  const vsdm::ExactLpResult r = vsdm::exact_kernel_lp({x_above(1.0), x_below(x1)}, kBox);
  CHECK(r.t_sign == Sign::Positive);
  CHECK(r.t_approx > 0);
  CHECK(r.t_approx < 1e-15);
}

TEST_CASE("a degenerate face makes the open region empty", "[exact_lp]") {
  const HalfSpace3 flat{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  CHECK(vsdm::exact_kernel_lp({flat}, kBox).t_sign == Sign::Zero);
}

TEST_CASE("the optimum is a point of the region", "[exact_lp]") {
  const vsdm::ExactLpResult r = vsdm::exact_kernel_lp({x_above(0.25), x_below(0.75)}, kBox);
  CHECK(r.t_sign == Sign::Positive);
  CHECK(r.point[0] == Approx(0.5));
  CHECK(r.t_approx == Approx(0.25));
}

TEST_CASE("bad arguments are contract violations", "[exact_lp]") {
  CHECK_THROWS_AS(vsdm::exact_kernel_lp({}, Box3{{1, 0, 0}, {0, 1, 1}}), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(vsdm::exact_kernel_lp({x_above(nan)}, kBox), std::invalid_argument);
}
