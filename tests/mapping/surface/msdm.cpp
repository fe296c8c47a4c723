// mapping/surface/msdm.h (steps m1-m4) and mapping/certificate/surface_certificate.h: bumpy,
// bent (not star-shaped) genus-0 surfaces onto a sphere and onto an
// elongated rotated ellipsoid, certified, with the distortion figures held to
// a recorded baseline; landmarks landing exactly; locked vertices and the
// validator hook honoured; bad surfaces refused with clear messages.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/exact/surface_predicates.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/surface/msdm.h"
#include "mapping/target/sphere_target.h"
#include "mapping/certificate/surface_certificate.h"
#include "tests/mapping/test_surfaces.h"

using namespace vsdm;

namespace {

// Figures of the two mappings below after m4 (seed 1), recorded when the
// stages were tuned (seeds 1-8 spread about +-2 points in r_angle, +-4 in
// r_area, +-0.7 degree in the mean angle error, and all certified); a
// change of the algorithm that moves them beyond the margins must update
// them deliberately. m2 alone gives about r_angle 10-20%.
constexpr double BASELINE_SPHERE_R_ANGLE = 51.2;
constexpr double BASELINE_SPHERE_R_AREA = 70.7;
constexpr double BASELINE_SPHERE_ANGLE_ERR = 17.04;
constexpr double BASELINE_ELLIPSOID_R_ANGLE = 56.9;
constexpr double BASELINE_ELLIPSOID_R_AREA = 63.4;
constexpr double BASELINE_ELLIPSOID_ANGLE_ERR = 14.34;
constexpr double kFigureMargin = 6.0;       // percentage points
constexpr double kAngleErrorMargin = 1.5;   // degrees

Point3 centroid(const std::vector<Point3>& pts) {
  Point3 c{0, 0, 0};
  for (const Point3& p : pts)
    for (int i = 0; i < 3; ++i) c[i] += p[i] / static_cast<double>(pts.size());
  return c;
}

EllipsoidTarget elongated_ellipsoid() {
  const double c = std::cos(0.5), s = std::sin(0.5);
  const Matrix3 r{{{c, -s, 0}, {s * 0.8, c * 0.8, -0.6}, {s * 0.6, c * 0.6, 0.8}}};
  return EllipsoidTarget({1, 2, 3}, {3.0, 1.0, 0.6}, r);
}

const StageReport& stage(const MsdmResult& r, const std::string& name) {
  for (const StageReport& s : r.stages)
    if (s.name == name) return s;
  FAIL("no stage " << name);
  return r.stages.front();
}

std::string refusal(const Icosphere& s) {
  try {
    check_genus0_surface(s.points, s.triangles);
  } catch (const SurfaceInputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("mSDM: a bent bumpy surface onto a sphere, certified", "[msdm]") {
  const Icosphere model = test::bumpy_surface(4, 2);
  // The model is not star-shaped about its centroid: a radial projection
  // could not map it; mSDM must unfold it.
  CHECK(certify_radial_bijection(model.points, model.triangles, centroid(model.points)).verdict ==
        StarVerdict::FoldedFaces);
  const SphereTarget sphere({0.1, -0.2, 0.3}, 2.0);
  const MsdmResult r = run_msdm(model.points, model.triangles, sphere, {}, MsdmOptions{});
  REQUIRE(r.fold_free);
  CHECK_FALSE(r.reversed_orientation);
  const SurfaceCertificate cert = certify_surface_map(r.points, model.triangles, sphere, false);
  INFO(cert.verdict());
  REQUIRE(cert.certified());
  CHECK(cert.star.crossings == 1);
  CHECK(cert.max_distance <= 1e-9 * 2.0);
  // Stages in order, each with its census and figures.
  REQUIRE(r.stages.size() == 3);
  CHECK(r.stages[0].name == "m1");
  CHECK(r.stages[1].name == "m2");
  CHECK(r.stages[2].name == "m4");
  CHECK(stage(r, "m1").folds.exact);
  CHECK(stage(r, "m1").folds.folded() > 0);  // m1 alone leaves foldovers here
  CHECK(stage(r, "m2").folds.folded() == 0);
  CHECK(stage(r, "m4").folds.folded() == 0);
  // Recorded baseline (seed 1), with tolerance: m4 must improve both
  // figures well beyond m2's.
  const SurfaceDistortion& d2 = stage(r, "m2").distortion;
  const SurfaceDistortion& d4 = stage(r, "m4").distortion;
  CHECK(d4.r_angle == Approx(BASELINE_SPHERE_R_ANGLE).margin(kFigureMargin));
  CHECK(d4.r_area == Approx(BASELINE_SPHERE_R_AREA).margin(kFigureMargin));
  CHECK(d4.mean_angle_error_deg == Approx(BASELINE_SPHERE_ANGLE_ERR).margin(kAngleErrorMargin));
  CHECK(d4.r_angle > d2.r_angle + 15.0);
  CHECK(d4.energy < d2.energy);
  // Deterministic for a seed, different for another.
  const MsdmResult again = run_msdm(model.points, model.triangles, sphere, {}, MsdmOptions{});
  CHECK(again.points == r.points);
  MsdmOptions other;
  other.seed = 2;
  CHECK(run_msdm(model.points, model.triangles, sphere, {}, other).points != r.points);
}

TEST_CASE("mSDM: a bent bumpy surface onto an elongated rotated ellipsoid, certified", "[msdm]") {
  const Icosphere model = test::bumpy_surface(4, 2);
  const EllipsoidTarget ell = elongated_ellipsoid();
  const MsdmResult r = run_msdm(model.points, model.triangles, ell, {}, MsdmOptions{});
  REQUIRE(r.fold_free);
  const SurfaceCertificate cert = certify_surface_map(r.points, model.triangles, ell, false);
  INFO(cert.verdict());
  REQUIRE(cert.certified());
  CHECK(cert.max_distance <= 1e-9 * 3.0);
  const SurfaceDistortion& d4 = stage(r, "m4").distortion;
  CHECK(d4.r_angle == Approx(BASELINE_ELLIPSOID_R_ANGLE).margin(kFigureMargin));
  CHECK(d4.r_area == Approx(BASELINE_ELLIPSOID_R_AREA).margin(kFigureMargin));
  CHECK(d4.mean_angle_error_deg == Approx(BASELINE_ELLIPSOID_ANGLE_ERR).margin(kAngleErrorMargin));
  CHECK(d4.r_angle > stage(r, "m2").distortion.r_angle + 15.0);
}

TEST_CASE("mSDM: an inward-oriented model keeps its orientation", "[msdm]") {
  Icosphere model = test::bumpy_surface(3, 1);
  for (Triangle& t : model.triangles) std::swap(t[1], t[2]);
  const SphereTarget sphere({0, 0, 0}, 1.0);
  const MsdmResult r = run_msdm(model.points, model.triangles, sphere, {}, MsdmOptions{});
  REQUIRE(r.fold_free);
  CHECK(r.reversed_orientation);
  CHECK(certify_surface_map(r.points, model.triangles, sphere, true).certified());
  // Read as outward, every face looks towards the centre: not a bijection
  // that keeps the orientation.
  const SurfaceCertificate wrong = certify_surface_map(r.points, model.triangles, sphere, false);
  CHECK_FALSE(wrong.certified());
  CHECK(wrong.star.faces.negative == model.triangles.size());
}

TEST_CASE("mSDM: landmarks land exactly", "[msdm]") {
  const Icosphere model = test::bumpy_surface(4, 2);
  const SphereTarget sphere({0.1, -0.2, 0.3}, 2.0);
  MsdmOptions quick;
  quick.run_m4 = false;
  const MsdmResult free_map = run_msdm(model.points, model.triangles, sphere, {}, quick);
  REQUIRE(free_map.fold_free);
  // Landmarks: eight vertices' free positions turned by 0.3 rad about the
  // vertical axis through the centre (a coherent displacement of about a
  // third of the radius), slightly off the sphere (they are projected).
  MsdmConstraints c;
  Rng rng(5);
  for (int i = 0; i < 8; ++i) {
    const auto v = static_cast<std::int32_t>(rng.below(model.points.size()));
    const Point3 p = free_map.points[v];
    const double dx = p[0] - 0.1, dy = p[1] + 0.2;
    c.landmarks.push_back({v, {0.1 + 1.01 * (std::cos(0.3) * dx - std::sin(0.3) * dy),
                               -0.2 + 1.01 * (std::sin(0.3) * dx + std::cos(0.3) * dy), 0.3 + 1.01 * (p[2] - 0.3)}});
  }
  const MsdmResult r = run_msdm(model.points, model.triangles, sphere, c, MsdmOptions{});
  REQUIRE(r.fold_free);
  REQUIRE(r.landmarks.size() == 8);
  for (std::size_t i = 0; i < r.landmarks.size(); ++i) {
    const Landmark& l = r.landmarks[i];
    CHECK(l.vertex == c.landmarks[i].vertex);
    CHECK(l.point == sphere.project(c.landmarks[i].point));  // the projected point...
    CHECK(r.points[l.vertex] == l.point);                    // ...bit for bit
  }
  CHECK(stage(r, "m3").landmark_max_error == 0.0);
  CHECK(stage(r, "m4").landmark_max_error == 0.0);
  CHECK(stage(r, "m2").landmark_max_error > 0.01);  // m3 had work to do
  CHECK(certify_surface_map(r.points, model.triangles, sphere, false).certified());
}

TEST_CASE("mSDM: locked vertices stay and the validator is obeyed", "[msdm]") {
  // A model already on the target: an icosphere on the unit sphere.
  const Icosphere model = make_icosphere(3);
  const SphereTarget sphere({0, 0, 0}, 1.0);
  MsdmConstraints c;
  c.locked.assign(model.points.size(), 0);
  for (const std::int32_t v : {0, 5, 11, 100, 400}) c.locked[v] = 1;
  // Vertices 1 and 2 may never move after the validator first sees them.
  std::vector<Point3> first(3, {NAN, NAN, NAN});
  std::size_t calls = 0, refused = 0;
  c.validator = [&](std::int32_t v, const Point3&, const std::vector<Point3>& x) {
    ++calls;
    if (v != 1 && v != 2) return true;
    if (std::isnan(first[v][0])) first[v] = x[v];
    ++refused;
    return false;
  };
  const MsdmResult r = run_msdm(model.points, model.triangles, sphere, c, MsdmOptions{});
  REQUIRE(r.fold_free);
  for (const std::int32_t v : {0, 5, 11, 100, 400}) CHECK(r.points[v] == model.points[v]);
  CHECK(calls > 1000);
  CHECK(refused > 0);
  for (const std::int32_t v : {1, 2})
    if (!std::isnan(first[v][0])) CHECK(r.points[v] == first[v]);
  std::size_t counted = 0;
  for (const StageReport& s : r.stages) counted += s.refused_validator;
  CHECK(counted == refused);
  CHECK(certify_surface_map(r.points, model.triangles, sphere, false).certified());
  // A locked vertex off the target is refused.
  MsdmConstraints off;
  off.locked.assign(model.points.size(), 0);
  off.locked[3] = 1;
  Icosphere moved = model;
  moved.points[3] = {2, 0, 0};
  CHECK_THROWS_AS(run_msdm(moved.points, moved.triangles, sphere, off, MsdmOptions{}), SurfaceInputError);
}

TEST_CASE("mSDM: m4 gives the same map on 1, 2 and 4 threads, validator and all", "[msdm]") {
  // m4 ranks a colour's trials concurrently and asks the validator one
  // vertex at a time: every thread count must give the same bits, the same
  // counts, and the validator the same calls in the same order.
  const Icosphere model = test::bumpy_surface(3, 1);
  const SphereTarget sphere({0, 0, 0}, 1.0);
  std::vector<Point3> ref;
  std::vector<std::int32_t> ref_calls;
  std::size_t ref_moves = 0, ref_refused = 0;
  for (const unsigned threads : {1u, 2u, 4u}) {
    std::vector<std::int32_t> calls;
    MsdmConstraints c;
    // Refuses every move of a vertex whose id is a multiple of 7: some
    // candidates are then taken from further down the ranking.
    c.validator = [&](std::int32_t v, const Point3&, const std::vector<Point3>&) {
      calls.push_back(v);
      return v % 7 != 0;
    };
    c.validate_m2 = false;  // m2 must be free to remove m1's folds
    MsdmOptions o;
    o.m4.threads = threads;
    const MsdmResult r = run_msdm(model.points, model.triangles, sphere, c, o);
    REQUIRE(r.fold_free);
    const StageReport& m4 = stage(r, "m4");
    REQUIRE(m4.moves > 0);
    REQUIRE(m4.refused_validator > 0);
    if (ref.empty()) {
      ref = r.points;
      ref_calls = calls;
      ref_moves = m4.moves;
      ref_refused = m4.refused_validator;
      continue;
    }
    CHECK(r.points == ref);
    CHECK(calls == ref_calls);
    CHECK(m4.moves == ref_moves);
    CHECK(m4.refused_validator == ref_refused);
  }
}

TEST_CASE("mSDM: surfaces that are not one closed genus-0 surface are refused", "[msdm]") {
  const Icosphere torus = test::torus_surface(16, 8);
  const std::string why = refusal(torus);
  CHECK(why.find("genus 1") != std::string::npos);
  CHECK(why.find("Euler characteristic 0") != std::string::npos);
  const SphereTarget sphere({0, 0, 0}, 1.0);
  CHECK_THROWS_AS(run_msdm(torus.points, torus.triangles, sphere, {}, MsdmOptions{}), SurfaceInputError);

  Icosphere two = make_icosphere(1);
  const Icosphere second = make_icosphere(1);
  const auto n = static_cast<std::int32_t>(two.points.size());
  for (const Point3& p : second.points) two.points.push_back({p[0] + 3, p[1], p[2]});
  for (const Triangle& t : second.triangles) two.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  CHECK(refusal(two).find("2 components") != std::string::npos);

  Icosphere open = make_icosphere(1);
  open.triangles.pop_back();
  CHECK(refusal(open).find("boundary edges") != std::string::npos);

  Icosphere unused = make_icosphere(1);
  unused.points.push_back({0, 0, 0});
  CHECK(refusal(unused).find("is in no triangle") != std::string::npos);

  Icosphere mixed = make_icosphere(1);
  std::swap(mixed.triangles[0][1], mixed.triangles[0][2]);
  CHECK(refusal(mixed).find("inconsistent orientation") != std::string::npos);

  MsdmConstraints bad;
  bad.landmarks.push_back({100000, {1, 0, 0}});
  const Icosphere ok = make_icosphere(1);
  CHECK_THROWS_AS(run_msdm(ok.points, ok.triangles, sphere, bad, MsdmOptions{}), SurfaceInputError);
}

TEST_CASE("mSDM: an m1 neighbourhood that starts no wider than it ends stays finite", "[msdm]") {
  // sigma0 = max(end, start sqrt(V)) = end made m1's learning-rate schedule
  // 0/0 (NaN positions, then an out-of-range winner).
  const Icosphere model = test::bumpy_surface(2, 1);
  const SphereTarget sphere({0, 0, 0}, 1.0);
  MsdmOptions o;
  o.m1.neighbourhood_start = 0.01;
  const MsdmResult r = run_msdm(model.points, model.triangles, sphere, {}, o);
  for (const Point3& p : r.points)
    for (const double x : p) REQUIRE(std::isfinite(x));
  CHECK(r.fold_free);
  CHECK(certify_surface_map(r.points, model.triangles, sphere, false).certified());
}

namespace {

// A unit icosphere (subdivision 3) scaled by `axes` along the rows of `rot`.
Icosphere scaled_sphere(const std::array<double, 3>& axes, const Matrix3& rot) {
  Icosphere s = make_icosphere(3);
  for (Point3& p : s.points) {
    Point3 q{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) q[i] += axes[k] * p[k] * rot[k][i];
    p = q;
  }
  return s;
}

double median_turn_degrees(const std::vector<Point3>& a, const std::vector<Point3>& b) {
  std::vector<double> deg;
  for (std::size_t v = 0; v < a.size(); ++v) {
    const double d = a[v][0] * b[v][0] + a[v][1] * b[v][1] + a[v][2] * b[v][2];
    const double na = std::sqrt(a[v][0] * a[v][0] + a[v][1] * a[v][1] + a[v][2] * a[v][2]);
    const double nb = std::sqrt(b[v][0] * b[v][0] + b[v][1] * b[v][1] + b[v][2] * b[v][2]);
    deg.push_back(std::acos(std::clamp(d / (na * nb), -1.0, 1.0)) * 180.0 / M_PI);
  }
  std::nth_element(deg.begin(), deg.begin() + deg.size() / 2, deg.end());
  return deg[deg.size() / 2];
}

// The placement alone: m1 with no control points (place, then project), m2,
// no m4. The result must be a certified map.
std::vector<Point3> placed_and_projected(const Icosphere& model, const EllipsoidTarget& ell) {
  MsdmOptions o;
  o.m1.iterations_per_vertex = 0.0;
  o.run_m4 = false;
  const MsdmResult r = run_msdm(model.points, model.triangles, ell, {}, o);
  REQUIRE(r.fold_free);
  REQUIRE(certify_surface_map(r.points, model.triangles, ell, false).certified());
  return r.points;
}

}  // namespace

TEST_CASE("mSDM: a surface is mapped from where it lies when two extents are close", "[msdm]") {
  // The brain in a TetGen head: semi-axes within 4% of each other, and the
  // model's area-weighted PCA orders its two longest spreads the other way
  // round from the target's extents. Matching largest onto largest turned
  // the map a quarter turn about the third axis (median turn ~70 degrees);
  // the placement takes the assignment of least rotation when the scaling
  // barely differs. Checked on the placement alone (m1 with no control
  // points: place, then project): m1's learning may turn a round surface
  // further, by an amount that depends on the seed.
  const double c = std::cos(0.4), s = std::sin(0.4);
  const Matrix3 rot{{{c, -s, 0}, {s * 0.8, c * 0.8, -0.6}, {s * 0.6, c * 0.6, 0.8}}};
  const Icosphere model = scaled_sphere({1.0, 0.96, 0.9}, rot);
  // The same frame (EllipsoidTarget takes the axes as columns), the first
  // two extents swapped: 0.96 along the model's longest axis, 1.0 along its
  // second.
  Matrix3 columns{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) columns[i][j] = rot[j][i];
  const EllipsoidTarget ell({0, 0, 0}, {0.96, 1.0, 0.9}, columns);
  const std::vector<Point3> r = placed_and_projected(model, ell);
  CHECK(median_turn_degrees(model.points, r) < 5.0);
}

TEST_CASE("mSDM: an elongated surface still goes long axis onto long axis", "[msdm]") {
  const Matrix3 id{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const Icosphere model = scaled_sphere({2.0, 1.0, 0.5}, id);
  // The target's long axis along y (the columns are the axes): a quarter
  // turn about z is the placement.
  const Matrix3 quarter{{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}};
  const EllipsoidTarget ell({0, 0, 0}, {2.0, 1.0, 0.5}, quarter);
  const std::vector<Point3> r = placed_and_projected(model, ell);
  std::size_t tip = 0;
  for (std::size_t v = 1; v < model.points.size(); ++v)
    if (model.points[v][0] > model.points[tip][0]) tip = v;
  // The model's tip (x = 2) lands near an end of the target's long axis.
  CHECK(std::fabs(r[tip][1]) > 1.6);
  CHECK(std::fabs(r[tip][0]) < 0.6);
}
