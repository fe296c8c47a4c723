// The inversion margin (see the header for the bound and why it holds):
// binary64 enclosures widened by one ulp per operation, and GMP rationals
// when those cannot decide.
#include "kernel/exact/inversion_margin.h"

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace vsdm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The next double towards +infinity (-infinity), as std::nextafter, inline
// (the library call dominated the cost): the successor of a finite x is its
// bit pattern plus one for x > 0, minus one for x < 0; zeros go to the
// smallest subnormal; infinities stay.
double up(double x) {
  if (x == 0) return std::numeric_limits<double>::denorm_min();
  if (x == kInf || x != x) return x;
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  b = x > 0 ? b + 1 : b - 1;
  std::memcpy(&x, &b, sizeof b);
  return x;
}
double down(double x) { return -up(-x); }

// A closed interval [lo, hi] holding an exact real; every operation rounds
// to nearest and widens by one ulp on each side, which encloses the exact
// result for normal, subnormal and overflowing values alike.
struct Interval {
  double lo, hi;
};

Interval point(double x) { return {x, x}; }
Interval operator-(const Interval& a, const Interval& b) { return {down(a.lo - b.hi), up(a.hi - b.lo)}; }
Interval operator+(const Interval& a, const Interval& b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }
Interval operator*(const Interval& a, const Interval& b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {down(*std::min_element(p, p + 4)), up(*std::max_element(p, p + 4))};
}
// An upper bound of |x| over the interval.
double abs_up(const Interval& a) { return std::max(std::fabs(a.lo), std::fabs(a.hi)); }
// Upper bounds of sums and products of non-negative reals.
double add_up(double a, double b) { return up(a + b); }
double mul_up(double a, double b) { return up(a * b); }

// The twelve coordinates, c[i][k]: vertex i, axis k.
using Coords = double[4][3];

// The other three vertices of vertex i, in increasing order.
void others(int i, int out[3]) {
  int n = 0;
  for (int j = 0; j < 4; ++j)
    if (j != i) out[n++] = j;
}

// The arithmetic of the perturbation terms (header), two ways: upper bounds
// in binary64 (every operation on non-negative values rounded up, minors
// from their enclosures), and exact rationals.
struct UpperBound {
  using Num = double;
  static double abs(double x) { return std::fabs(x); }
  static double abs_diff(double a, double b) { return up(std::fabs(a - b)); }
  // |(b_p - a_p)(c_q - a_q) - (c_p - a_p)(b_q - a_q)|.
  static double abs_minor(double ap, double aq, double bp, double bq, double cp, double cq) {
    return abs_up((point(bp) - point(ap)) * (point(cq) - point(aq)) - (point(cp) - point(ap)) * (point(bq) - point(aq)));
  }
  static double add(double a, double b) { return add_up(a, b); }
  static double mul(double a, double b) { return mul_up(a, b); }
};

struct Rational {
  using Num = mpq_class;
  static mpq_class abs(const mpq_class& x) { return ::abs(x); }
  static mpq_class abs_diff(const mpq_class& a, const mpq_class& b) { return ::abs(a - b); }
  static mpq_class abs_minor(const mpq_class& ap, const mpq_class& aq, const mpq_class& bp, const mpq_class& bq,
                             const mpq_class& cp, const mpq_class& cq) {
    return ::abs((bp - ap) * (cq - aq) - (cp - ap) * (bq - aq));
  }
  static mpq_class add(const mpq_class& a, const mpq_class& b) { return a + b; }
  static mpq_class mul(const mpq_class& a, const mpq_class& b) { return a * b; }
};

// G1, G2, G3 of the header for the coordinates c[i][k] (vertex i, axis k).
template <class Ops>
std::array<typename Ops::Num, 3> perturbation_terms(const typename Ops::Num (&c)[4][3]) {
  typename Ops::Num g1 = 0, g2 = 0, g3 = 0;
  // G1: |c_ik| |minor of the other three rows over the other two axes and
  // the column of ones|.
  for (int i = 0; i < 4; ++i) {
    int r[3];
    others(i, r);
    for (int k = 0; k < 3; ++k) {
      const int p = (k + 1) % 3, q = (k + 2) % 3;
      g1 = Ops::add(g1, Ops::mul(Ops::abs(c[i][k]), Ops::abs_minor(c[r[0]][p], c[r[0]][q], c[r[1]][p], c[r[1]][q],
                                                                      c[r[2]][p], c[r[2]][q])));
    }
  }
  // G2: |c_ip| |c_jq| |c_kr - c_lr| for the axis pairs (p, q), r the third
  // axis, over ordered vertex pairs i != j, {k, l} the other two.
  for (int p = 0; p < 3; ++p)
    for (int q = p + 1; q < 3; ++q) {
      const int r = 3 - p - q;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          if (i == j) continue;
          int kl[2], n = 0;
          for (int m = 0; m < 4; ++m)
            if (m != i && m != j) kl[n++] = m;
          g2 = Ops::add(g2, Ops::mul(Ops::mul(Ops::abs(c[i][p]), Ops::abs(c[j][q])), Ops::abs_diff(c[kl[0]][r], c[kl[1]][r])));
        }
    }
  // G3: |x_i| |y_j| |z_k| over distinct i, j, k.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        if (i != j && j != k && i != k)
          g3 = Ops::add(g3, Ops::mul(Ops::mul(Ops::abs(c[i][0]), Ops::abs(c[j][1])), Ops::abs(c[k][2])));
  return {g1, g2, g3};
}

// D = det(b-a, c-a, d-a) over intervals or rationals.
template <class N>
N det_of(const N (&c)[4][3]) {
  N m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m[i][k] = c[i + 1][k] - c[0][k];
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// A candidate eps slightly below the root of g1 e + g2 e^2 + g3 e^3 = d,
// with a2 = g2 d / g1^2 and a3 = g3 d^2 / g1^3 (the equation in t = e g1 / d:
// t + a2 t^2 + a3 t^3 = 1, whose root is in (0, 1]); ratio = d / g1.
// Binary64, unverified: the caller checks it.
double candidate(double ratio, double a2, double a3) {
  if (!(ratio > 0) || !std::isfinite(ratio)) return 0.0;
  if (!std::isfinite(a2) || !std::isfinite(a3)) return 0.0;
  // Newton from t = 1, where the convex increasing left side is >= 1: the
  // iterates decrease monotonically to the root.
  double t = 1.0;
  for (int it = 0; it < 60; ++it) {
    const double f = t + a2 * t * t + a3 * t * t * t - 1.0;
    const double df = 1.0 + 2.0 * a2 * t + 3.0 * a3 * t * t;
    const double next = t - f / df;
    if (!(next < t) || !(next > 0)) break;
    t = next;
  }
  return std::min(1.0, t * (1.0 - 0x1p-30) * ratio);
}

// The exact path: D and the G_k in rationals, eps checked exactly.
double exact_margin(const Coords& c) {
  mpq_class q[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) q[i][k] = c[i][k];
  const mpq_class d = det_of(q);
  if (sgn(d) <= 0) return 0.0;
  const auto [g1, g2, g3] = perturbation_terms<Rational>(q);
  // g1 >= 3 d > 0 (Euler: sum_s c_s dD/dc_s = 3 D).
  const mpq_class ratio = d / g1;
  const mpq_class a2 = g2 * ratio / g1, a3 = g3 * ratio * ratio / g1;
  double e = candidate(ratio.get_d(), a2.get_d(), a3.get_d());
  for (int halvings = 0; halvings < 64 && e > 0; ++halvings, e *= 0.5) {
    const mpq_class x(e);
    if (g1 * x + g2 * x * x + g3 * x * x * x < d) return e;
  }
  return 0.0;
}

}  // namespace

double inversion_margin(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3* p[4] = {&a, &b, &c, &d};
  double big = 0;
  for (const Point3* x : p)
    for (const double v : *x) {
      if (!std::isfinite(v)) throw std::invalid_argument("inversion_margin: non-finite coordinate");
      big = std::max(big, std::fabs(v));
    }
  if (big == 0) return 0.0;
  // Scale by 2^s so that the largest magnitude is in [1, 2), when that is
  // exact (always when scaling up; scaling down must not round a tiny
  // coordinate): the bound is scale invariant.
  const int s = -std::ilogb(big);
  Coords x;
  bool exact_scale = true;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      x[i][k] = std::ldexp((*p[i])[k], s);
      exact_scale = exact_scale && std::ldexp(x[i][k], -s) == (*p[i])[k];
    }
  if (!exact_scale) {
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) x[i][k] = (*p[i])[k];
    return exact_margin(x);
  }
  Interval xi[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) xi[i][k] = point(x[i][k]);
  const Interval det = det_of(xi);
  if (!(det.lo > 0)) {
    if (det.hi < 0) return 0.0;  // certainly negative
    return exact_margin(x);
  }
  const auto [g1, g2, g3] = perturbation_terms<UpperBound>(x);
  if (!std::isfinite(g1) || !std::isfinite(g2) || !std::isfinite(g3) || !(g1 > 0)) return exact_margin(x);
  // Candidate from the enclosures, then the check: the upper bound of
  // e g1 + e^2 g2 + e^3 g3 (all non-negative, rounded up) below det.lo.
  const double ratio = det.lo / g1;
  double e = candidate(ratio, g2 * ratio / g1, g3 * ratio * ratio / g1);
  for (int halvings = 0; halvings < 64 && e > 0; ++halvings, e *= 0.5) {
    const double e2 = mul_up(e, e), e3 = mul_up(e2, e);
    const double lhs = add_up(add_up(mul_up(g1, e), mul_up(g2, e2)), mul_up(g3, e3));
    if (lhs < det.lo) return e;
  }
  return exact_margin(x);
}

std::vector<double> inversion_margins(const TetMesh& mesh) {
  std::vector<double> out(mesh.tets.size());
  const std::size_t n = mesh.points.size();
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& k = mesh.tets[t];
    for (const std::int32_t v : k)
      if (v < 0 || static_cast<std::size_t>(v) >= n)
        throw std::invalid_argument("inversion_margins: tet " + std::to_string(t) + " has an out-of-range vertex index");
    out[t] = inversion_margin(mesh.points[k[0]], mesh.points[k[1]], mesh.points[k[2]], mesh.points[k[3]]);
  }
  return out;
}

}  // namespace vsdm
