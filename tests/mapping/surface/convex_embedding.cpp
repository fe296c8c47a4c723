// mapping/surface/convex_embedding.cpp (m2's fallback) on the shape that
// failed in v5: a ball with a long arm of triangular cross-section wrapped
// almost all the way round it, the surface prepare leaves when it cuts a
// handle made of a one-tet-thick chain (phantom_handle, brain_handle). Built
// here, not read from the corpus. The evidence is the rational oracle
// (tests/support/exact_oracle.h): every face strictly positive about the
// target's centre, counted in GMP rationals, and the surface certificate.
#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/exact/surface_predicates.h"
#include "mapping/certificate/surface_certificate.h"
#include "mapping/surface/msdm.h"
#include "mapping/surface/msdm_stages.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/target/icosphere.h"
#include "tests/support/exact_oracle.h"

using namespace vsdm;

namespace {

// The unit icosphere (subdivisions 2) with the face nearest +x extruded
// `rings` times along a path that leaves the ball radially and then follows
// a circle of radius 1.6 about the z axis through `turn` radians: a tube
// whose cross-section is a triangle of half-width `width`, closed by the
// last ring's triangle. Outward triangles, genus 0.
Icosphere ball_with_arm(int rings, double turn, double width) {
  Icosphere m = make_icosphere(2);
  std::size_t start = 0;
  double best = -1.0;
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    double x = 0.0;
    for (const std::int32_t v : m.triangles[f]) x += m.points[v][0];
    if (x > best) {
      best = x;
      start = f;
    }
  }
  Triangle base = m.triangles[start];
  m.triangles.erase(m.triangles.begin() + static_cast<std::ptrdiff_t>(start));
  // The angle of each base vertex about the +x axis in the (y, z) plane,
  // kept for every ring so that the tube does not twist.
  double phase[3];
  for (int k = 0; k < 3; ++k) phase[k] = std::atan2(m.points[base[k]][2], m.points[base[k]][1]);
  const int radial = 3;
  for (int r = 1; r <= rings; ++r) {
    // The path point and its frame: n1 = z, n2 = the radial direction.
    double cx, cy, tx, ty;
    if (r <= radial) {
      const double rho = 1.0 + 0.6 * r / radial;
      cx = rho;
      cy = 0.0;
      tx = 1.0;
      ty = 0.0;
    } else {
      const double th = turn * (r - radial) / (rings - radial);
      cx = 1.6 * std::cos(th);
      cy = 1.6 * std::sin(th);
      tx = -std::sin(th);
      ty = std::cos(th);
    }
    // The cross-section: u along the normal left of the tangent in the xy
    // plane, w along z (at the start, the base's y and z).
    Triangle ring{};
    for (int k = 0; k < 3; ++k) {
      const double u = width * std::cos(phase[k]), w = width * std::sin(phase[k]);
      m.points.push_back({cx - u * ty, cy + u * tx, w});
      ring[k] = static_cast<std::int32_t>(m.points.size() - 1);
    }
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = base[k], b = base[(k + 1) % 3], a2 = ring[k], b2 = ring[(k + 1) % 3];
      m.triangles.push_back({a, b, b2});
      m.triangles.push_back({a, b2, a2});
    }
    base = ring;
  }
  m.triangles.push_back(base);
  return m;
}

// The faces that are not strictly positive about o, in GMP rationals.
std::size_t oracle_folded(const std::vector<Point3>& x, const std::vector<Triangle>& tris, const Point3& o) {
  std::size_t n = 0;
  for (const Triangle& t : tris) n += test::rational_orientation(o, x[t[0]], x[t[1]], x[t[2]]) != Sign::Positive;
  return n;
}

bool stage_converged(const MsdmResult& r, const std::string& name) {
  for (const StageReport& s : r.stages)
    if (s.name == name) return s.converged;
  return false;
}

// An ellipsoid about the ball and its arm, as v5's automatic target would be
// (wider in the arm's plane than across it).
EllipsoidTarget arm_target() {
  const double c = std::cos(0.3), s = std::sin(0.3);
  return EllipsoidTarget({0.1, -0.05, 0.02}, {1.7, 1.5, 0.7}, Matrix3{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}});
}

}  // namespace

TEST_CASE("m2's fallback: a ball with an arm wrapped round it is mapped fold-free", "[msdm][convex_embedding]") {
  const Icosphere model = ball_with_arm(24, 5.0, 0.12);
  REQUIRE_NOTHROW(check_genus0_surface(model.points, model.triangles));
  CHECK_FALSE(check_genus0_surface(model.points, model.triangles));  // outward
  const EllipsoidTarget target = arm_target();
  const Point3 o = *target.star_centre();
  // Not star-shaped about the target's centre: the arm's faces across the
  // ball look towards it.
  CHECK(oracle_folded(model.points, model.triangles, o) > 0);
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    INFO("seed " << seed);
    MsdmOptions opt;
    opt.seed = seed;
    // Without the fallback (the code before it), Eq. (1)'s sweeps stall with
    // folded faces: the arm crumples into a fixed point of the sweeps.
    MsdmOptions old = opt;
    old.m2_embedding.enabled = false;
    const MsdmResult before = run_msdm(model.points, model.triangles, target, {}, old);
    CHECK_FALSE(before.fold_free);
    CHECK(oracle_folded(before.points, model.triangles, o) > 0);
    // With it, the map is fold-free by the rational oracle and certified.
    const MsdmResult r = run_msdm(model.points, model.triangles, target, {}, opt);
    REQUIRE(r.fold_free);
    CHECK(oracle_folded(r.points, model.triangles, o) == 0);
    const SurfaceCertificate cert = certify_surface_map(r.points, model.triangles, target, false);
    INFO(cert.verdict());
    CHECK(cert.certified());
    bool embedded = false;
    for (const StageReport& s : r.stages) embedded = embedded || s.name == "m2 embedding";
    CHECK(embedded == !stage_converged(r, "m2"));
  }
}

TEST_CASE("m2's fallback on its own: fold-free by the rational oracle from any start", "[msdm][convex_embedding]") {
  const Icosphere model = ball_with_arm(30, 5.5, 0.08);
  const EllipsoidTarget target = arm_target();
  const Point3 o = *target.star_centre();
  SurfaceMapProblem problem(model.points, model.triangles, target, {});
  std::vector<Point3> x = model.points;  // the model itself: folded about o
  REQUIRE(oracle_folded(x, model.triangles, o) > 0);
  StageReport report;
  embed_convex(problem, x, EmbeddingOptions{}, report);
  INFO(report.notes.back());
  REQUIRE(report.converged);
  CHECK(report.iterations >= 1);
  CHECK(report.iterations <= 8);
  CHECK(oracle_folded(x, model.triangles, o) == 0);
  for (const Point3& p : x) CHECK(target.distance(p) <= 1e-12 * target.size());
  // Degree one, not only every face positive.
  CHECK(certify_radial_bijection(x, model.triangles, o).verdict == StarVerdict::Bijective);
}

TEST_CASE("m2's fallback is not tried with locked vertices or a validator", "[msdm][convex_embedding]") {
  const Icosphere model = ball_with_arm(12, 4.0, 0.12);
  const EllipsoidTarget target = arm_target();
  std::vector<Point3> x = model.points;
  {
    MsdmConstraints c;
    c.locked.assign(model.points.size(), 0);
    c.locked[0] = 1;
    std::vector<Point3> on = model.points;
    on[0] = target.project(on[0]);
    SurfaceMapProblem problem(on, model.triangles, target, c);
    StageReport report;
    embed_convex(problem, x, EmbeddingOptions{}, report);
    CHECK_FALSE(report.converged);
    CHECK(x == model.points);
    REQUIRE_FALSE(report.notes.empty());
    CHECK(report.notes.back().find("locked") != std::string::npos);
  }
  {
    MsdmConstraints c;
    c.validator = [](std::int32_t, const Point3&, const std::vector<Point3>&) { return true; };
    SurfaceMapProblem problem(model.points, model.triangles, target, c);
    StageReport report;
    embed_convex(problem, x, EmbeddingOptions{}, report);
    CHECK_FALSE(report.converged);
    CHECK(x == model.points);
    CHECK(report.notes.back().find("validator") != std::string::npos);
  }
}
