// Differential libFuzzer harness for the exact layer: vsdm::orientation,
// vsdm::tet_orientation, the inline filter (orientation_estimate never
// claims a wrong sign, filtered_orientation is exact) and vsdm::exact_census
// (all overloads; the pooled one on 1 and 3 threads equals the plain one
// field for field) against an
// exact rational evaluation of det(b-a, c-a, d-a) with GMP's mpq (every finite
// binary64 converts to an mpq exactly, so the oracle is exact by
// construction and shares no code with CGAL's filters).
//
// The bytes describe a handful of points and tets. Points are built
// adversarially, to hit the places where a floating-point filter can be
// wrong: raw 64-bit patterns, small integers (exact degeneracies), points
// within a few ulps of the plane of three others, magnitudes near the top of
// the range and down in the denormals, and large offsets (1e15 + small) where
// differences cancel. Any disagreement in a sign, a count or an id list
// traps; so does a missing std::invalid_argument for non-finite coordinates or
// an out-of-range index.
//
// Byte layout (read front to back; missing bytes read as 0), see Bytes below:
//   [flags] [point count] { [mode] [mode payload...] }* [tet count]
//   { 4 x [vertex] }* [subset mask] [contract-test payload...]

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/exact/census.h"
#include "kernel/exact/orientation.h"
#include "kernel/exact/orientation_filter.h"
#include "kernel/exact/sign.h"
#include "kernel/mesh/tet_mesh.h"
#include "fuzz/adversarial_points.h"
#include "kernel/parallel/thread_pool.h"

namespace {

// The smallest |volume| is a figure in doubles: a coordinate near the
// overflow range makes it NaN in both censuses, and NaN equals nothing.
bool same_figure(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

using vsdm::Point3;
using vsdm::Sign;
using vsdm::fuzz::Bytes;
using vsdm::fuzz::make_point;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm census check failed: %s\n", what.c_str());
  __builtin_trap();
}

/// The oracle: the sign of det(b-a, c-a, d-a) in exact rational arithmetic.
Sign exact_sign(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  mpq_class m[3][3];
  for (int i = 0; i < 3; ++i) {
    const mpq_class ai(a[i]);  // mpq_set_d: exact for every finite double
    m[0][i] = mpq_class(b[i]) - ai;
    m[1][i] = mpq_class(c[i]) - ai;
    m[2][i] = mpq_class(d[i]) - ai;
  }
  const mpq_class det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                        m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                        m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const int s = sgn(det);
  return s > 0 ? Sign::Positive : (s < 0 ? Sign::Negative : Sign::Zero);
}

std::string describe(const Point3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%a, %a, %a)", p[0], p[1], p[2]);
  return buf;
}

std::string describe_tet(const vsdm::TetMesh& m, std::size_t t) {
  std::string s = "tet " + std::to_string(t) + ":";
  for (const auto v : m.tets[t]) s += " " + describe(m.points[static_cast<std::size_t>(v)]);
  return s;
}

void check_sign(const char* what, Sign got, Sign expected, const std::string& where) {
  if (got != expected)
    fail(std::string(what) + " says " + vsdm::to_string(got) + ", exact is " +
         vsdm::to_string(expected) + " for " + where);
}

/// The census must equal the oracle's counts and ascending id lists.
void check_census(const char* what, const vsdm::Census& c, const std::vector<std::int32_t>& ids,
                  const std::vector<Sign>& exact) {
  std::size_t pos = 0, zero = 0, neg = 0;
  std::vector<std::int32_t> zero_ids, neg_ids;
  for (const std::int32_t t : ids) {
    switch (exact[static_cast<std::size_t>(t)]) {
      case Sign::Positive: ++pos; break;
      case Sign::Zero: ++zero; zero_ids.push_back(t); break;
      case Sign::Negative: ++neg; neg_ids.push_back(t); break;
    }
  }
  std::sort(zero_ids.begin(), zero_ids.end());
  std::sort(neg_ids.begin(), neg_ids.end());
  if (c.positive != pos || c.zero != zero || c.negative != neg)
    fail(std::string(what) + ": counts " + std::to_string(c.positive) + "/" +
         std::to_string(c.zero) + "/" + std::to_string(c.negative) + ", exact " +
         std::to_string(pos) + "/" + std::to_string(zero) + "/" + std::to_string(neg));
  if (c.zero_ids != zero_ids) fail(std::string(what) + ": zero_ids differ from the oracle's");
  if (c.negative_ids != neg_ids) fail(std::string(what) + ": negative_ids differ from the oracle's");
  if (ids.empty() ? c.min_abs_volume_tet != -1
                  : std::find(ids.begin(), ids.end(), c.min_abs_volume_tet) == ids.end())
    fail(std::string(what) + ": min_abs_volume_tet " + std::to_string(c.min_abs_volume_tet) +
         " is not one of the tets counted");
}

template <typename F>
void expect_invalid_argument(const char* what, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument&) {
    return;  // the documented contract
  }
  fail(std::string(what) + ": no std::invalid_argument");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t flags = in.u8();

  vsdm::TetMesh mesh;
  const std::size_t num_points = 4 + in.u8() % 13;
  for (std::size_t i = 0; i < num_points; ++i) mesh.points.push_back(make_point(in, mesh.points));
  const std::size_t num_tets = 1 + in.u8() % 8;
  for (std::size_t t = 0; t < num_tets; ++t) {
    vsdm::Tet k;
    for (auto& v : k) v = static_cast<std::int32_t>(in.u8() % num_points);
    mesh.tets.push_back(k);
  }
  if (flags & 1) mesh.labels.assign(num_tets, 7);  // labels are optional for the census

  std::vector<Sign> exact(num_tets);
  for (std::size_t t = 0; t < num_tets; ++t) {
    const auto& k = mesh.tets[t];
    const Point3& a = mesh.points[static_cast<std::size_t>(k[0])];
    const Point3& b = mesh.points[static_cast<std::size_t>(k[1])];
    const Point3& c = mesh.points[static_cast<std::size_t>(k[2])];
    const Point3& d = mesh.points[static_cast<std::size_t>(k[3])];
    exact[t] = exact_sign(a, b, c, d);
    const std::string where = describe_tet(mesh, t);
    check_sign("orientation(a,b,c,d)", vsdm::orientation(a, b, c, d), exact[t], where);
    check_sign("tet_orientation", vsdm::tet_orientation(mesh, t), exact[t], where);
    // Other vertex orders take other differences and other filter paths: an
    // even permutation keeps the sign, an odd one flips it.
    check_sign("orientation(b,c,a,d)", vsdm::orientation(b, c, a, d), exact[t], where);
    check_sign("orientation(d,c,b,a)", vsdm::orientation(d, c, b, a), exact[t], where);
    check_sign("orientation(a,b,d,c)", vsdm::orientation(a, b, d, c), vsdm::opposite(exact[t]), where);
    // The inline filter: where it claims a sign, it is the exact one.
    const vsdm::OrientationEstimate e = vsdm::orientation_estimate(a, b, c, d);
    if (e.certain) check_sign("orientation_estimate", e.sign, exact[t], where);
    const vsdm::OrientationEstimate f = vsdm::orientation_estimate(b, a, c, d);
    if (f.certain) check_sign("orientation_estimate(b,a,c,d)", f.sign, vsdm::opposite(exact[t]), where);
    check_sign("filtered_orientation", vsdm::filtered_orientation(a, b, c, d), exact[t], where);
    check_sign("filtered_orientation(c,d,a,b)", vsdm::filtered_orientation(c, d, a, b), exact[t], where);
  }

  std::vector<std::int32_t> all(num_tets);
  for (std::size_t t = 0; t < num_tets; ++t) all[t] = static_cast<std::int32_t>(t);
  const vsdm::Census census = vsdm::exact_census(mesh);
  if (census.total() != num_tets) fail("census total differs from the number of tets");
  check_census("exact_census(mesh)", census, all, exact);
  // The pooled census, chunked over threads: the same census, field for field.
  for (const unsigned threads : {1u, 3u}) {
    vsdm::ThreadPool pool(threads);
    const vsdm::Census pc = vsdm::exact_census(mesh, pool);
    if (pc.positive != census.positive || pc.zero != census.zero || pc.negative != census.negative ||
        pc.zero_ids != census.zero_ids || pc.negative_ids != census.negative_ids ||
        pc.min_abs_volume_tet != census.min_abs_volume_tet || !same_figure(pc.min_abs_volume, census.min_abs_volume))
      fail("exact_census(mesh, pool) on " + std::to_string(threads) + " threads differs from exact_census(mesh)");
  }

  // The listed-tets overload, on a subset given in descending order (its id
  // lists must still come out ascending).
  const std::uint8_t mask = in.u8();
  std::vector<std::int32_t> subset;
  for (std::size_t t = num_tets; t-- > 0;)
    if (mask & (1u << t)) subset.push_back(static_cast<std::int32_t>(t));
  check_census("exact_census(mesh, ids)", vsdm::exact_census(mesh, subset), subset, exact);

  // Contracts: a non-finite coordinate and an out-of-range index are refused.
  if (flags & 2) {
    vsdm::TetMesh bad = mesh;
    const std::size_t t = in.u8() % num_tets;
    const std::size_t corner = in.u8() % 4;
    const std::uint8_t kind = in.u8();
    const double poison = kind % 3 == 0   ? std::numeric_limits<double>::quiet_NaN()
                          : kind % 3 == 1 ? std::numeric_limits<double>::infinity()
                                          : -std::numeric_limits<double>::infinity();
    auto& p = bad.points[static_cast<std::size_t>(bad.tets[t][corner])];
    p[(kind >> 2) % 3] = poison;
    expect_invalid_argument("exact_census with a non-finite coordinate",
                            [&] { vsdm::exact_census(bad); });
    const auto& k = bad.tets[t];
    expect_invalid_argument("orientation with a non-finite coordinate", [&] {
      vsdm::orientation(bad.points[static_cast<std::size_t>(k[0])],
                        bad.points[static_cast<std::size_t>(k[1])],
                        bad.points[static_cast<std::size_t>(k[2])],
                        bad.points[static_cast<std::size_t>(k[3])]);
    });
  }
  if (flags & 4) {
    vsdm::TetMesh bad = mesh;
    const std::size_t t = in.u8() % num_tets;
    const std::uint8_t v = in.u8();
    bad.tets[t][v % 4] = (v & 4) ? -1 - static_cast<std::int32_t>(v >> 3)
                                 : static_cast<std::int32_t>(num_points + (v >> 3));
    expect_invalid_argument("exact_census with an out-of-range index",
                            [&] { vsdm::exact_census(bad); });
    expect_invalid_argument("exact_census(ids) with an out-of-range id", [&] {
      vsdm::exact_census(mesh, std::vector<std::int32_t>{static_cast<std::int32_t>(num_tets)});
    });
  }
  return 0;
}
