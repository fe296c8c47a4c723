// mapping/certificate/map_certificate.h on a hand-built map whose every property is
// known by construction: a layered ball (icosphere k = 1 directions) whose
// core, a cone over a polyhedron inscribed in a rotated ellipsoid, is
// structure A, and one prism of a middle layer, whose six vertices lie on a
// spheroid about the prism's axis, is structure B; the outer layer is
// inscribed in the unit sphere. That map certifies (also after a round trip
// through a MEDIT file); each property broken alone (one inverted tet, one
// vertex 1e-6 off the OTS or off an ITS, touching structures, a folded
// boundary, wrong triangles, a NaN) is not certified and the verdict names
// it. The separating plane is checked against sampled ellipsoid points.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"
#include "io/mesh/medit_reader.h"
#include "io/mesh/medit_writer.h"
#include "mapping/target/icosphere.h"
#include "mapping/certificate/map_certificate.h"
#include "mapping/rng.h"
#include "mapping/target/sphere_target.h"

using namespace vsdm;

namespace {

constexpr std::int32_t kBulk = 1, kLabelA = 12, kLabelB = 51;

Point3 add(const Point3& a, const Point3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Point3 scaled(const Point3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Point3 unit(const Point3& a) { return scaled(a, 1.0 / std::sqrt(dot(a, a))); }

// Rodrigues: the rotation by `angle` about `axis`, row-major.
Matrix3 rotation(const Point3& axis, double angle) {
  const Point3 k = unit(axis);
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = (i == j ? c : 0.0) + (1 - c) * k[i] * k[j];
  r[0][1] -= s * k[2];
  r[0][2] += s * k[1];
  r[1][0] += s * k[2];
  r[1][2] -= s * k[0];
  r[2][0] -= s * k[1];
  r[2][1] += s * k[0];
  return r;
}

// The rotation whose third column is u (its local z axis).
Matrix3 frame_with_z(const Point3& u) {
  const Point3 e1 = unit(cross(u, std::abs(u[0]) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0}));
  const Point3 e2 = cross(u, e1);
  Matrix3 r{};
  for (int i = 0; i < 3; ++i) {
    r[i][0] = e1[i];
    r[i][1] = e2[i];
    r[i][2] = u[i];
  }
  return r;
}

struct EllipsoidSpec {
  Point3 centre;  // relative to the ball's centre
  std::array<double, 3> axes;
  Matrix3 rotation;
};

// The layered ball. Vertex 0 is the centre; layer l (1..4) holds vertex i
// of the icosphere at id 1 + (l - 1) * 42 + i. Layer 1 lies on ellipsoid A
// (along the rays from the centre), layers 2, 3 and 4 on spheres of radius
// 0.5, 0.8 and 1. Core tets: label A. Between layers, each icosphere
// triangle spans a prism of 3 tets, split by the global vertex order
// (conforming); the prism over triangle prism_triangle between layers
// b_layer and b_layer + 1 has label B, the rest label 1.
struct Ball {
  Point3 centre{0.3, -0.1, 0.2};
  TetMesh mesh;
  int per_layer = 0;
  int b_layer = 2;
  std::int32_t prism_triangle = -1;
  Icosphere ico;
  SphereTarget outer{centre, 1.0};
  std::optional<EllipsoidTarget> a, b;
  MeshTopology topo;

  std::int32_t id(int layer, int v) const { return 1 + (layer - 1) * per_layer + v; }
  std::vector<InnerStructure> structures() const { return structures_of(mesh, topo); }
  std::vector<InnerStructure> structures_of(const TetMesh& m, const MeshTopology& t) const {
    return {{{kLabelA}, label_set_surface(m, t, {kLabelA}), &*a}, {{kLabelB}, label_set_surface(m, t, {kLabelB}), &*b}};
  }
  /// Certifies a moved or flipped copy of the mesh (its own topology).
  VolumeMapCertificate certify(const TetMesh& m) const {
    const MeshTopology t = MeshTopology::build(m);
    return certify_volume_map(m, t, outer, structures_of(m, t));
  }
};

Ball make_ball(const EllipsoidSpec& spec, int b_layer) {
  Ball ball;
  ball.b_layer = b_layer;
  ball.ico = make_icosphere(1);
  const Icosphere& ico = ball.ico;
  const int n = static_cast<int>(ico.points.size());
  ball.per_layer = n;
  ball.a.emplace(add(ball.centre, spec.centre), spec.axes, spec.rotation);
  const EllipsoidTarget& ea = *ball.a;

  TetMesh& m = ball.mesh;
  m.points.push_back(ball.centre);
  // Layer 1: where the ray from the centre along d meets ellipsoid A, by
  // the quadratic |D (y0 + t e)|^2 = 1 in A's frame (D = diag(1/axes)).
  const Point3 y0 = ea.to_local(ball.centre);
  for (const Point3& d : ico.points) {
    const Point3 far = ea.to_local(add(ball.centre, d));
    Point3 dy0{}, de{};
    for (int j = 0; j < 3; ++j) {
      dy0[j] = y0[j] / spec.axes[j];
      de[j] = (far[j] - y0[j]) / spec.axes[j];
    }
    const double qa = dot(de, de), qb = dot(de, dy0), qc = dot(dy0, dy0) - 1.0;
    const double t = (-qb + std::sqrt(qb * qb - qa * qc)) / qa;
    m.points.push_back(add(ball.centre, scaled(d, t)));
  }
  const double radius[5] = {0.0, 0.0, 0.5, 0.8, 1.0};
  for (int l = 2; l <= 4; ++l)
    for (const Point3& d : ico.points) m.points.push_back(add(ball.centre, scaled(d, radius[l])));

  // Structure B's triangle: the first equilateral one (a central triangle
  // of a subdivided icosahedron face), so that its prism's vertices lie on
  // two coaxial circles.
  for (std::size_t t = 0; t < ico.triangles.size() && ball.prism_triangle < 0; ++t) {
    double e[3];
    for (int k = 0; k < 3; ++k) {
      const Point3 &p = ico.points[ico.triangles[t][k]], &q = ico.points[ico.triangles[t][(k + 1) % 3]];
      const Point3 d{p[0] - q[0], p[1] - q[1], p[2] - q[2]};
      e[k] = std::sqrt(dot(d, d));
    }
    if (std::max({e[0], e[1], e[2]}) - std::min({e[0], e[1], e[2]}) < 1e-12) ball.prism_triangle = static_cast<std::int32_t>(t);
  }
  REQUIRE(ball.prism_triangle >= 0);

  auto push = [&](Tet t, std::int32_t label) {
    // Orient by the exact rational oracle (every tet here is far from flat).
    if (test::rational_orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) == Sign::Negative)
      std::swap(t[2], t[3]);
    m.tets.push_back(t);
    m.labels.push_back(label);
  };
  for (const Triangle& f : ico.triangles) push({0, ball.id(1, f[0]), ball.id(1, f[1]), ball.id(1, f[2])}, kLabelA);
  for (int l = 1; l <= 3; ++l)
    for (std::size_t t = 0; t < ico.triangles.size(); ++t) {
      Triangle s = ico.triangles[t];
      std::sort(s.begin(), s.end());
      const std::int32_t b0 = ball.id(l, s[0]), b1 = ball.id(l, s[1]), b2 = ball.id(l, s[2]);
      const std::int32_t t0 = ball.id(l + 1, s[0]), t1 = ball.id(l + 1, s[1]), t2 = ball.id(l + 1, s[2]);
      const std::int32_t label = l == b_layer && static_cast<std::int32_t>(t) == ball.prism_triangle ? kLabelB : kBulk;
      push({b0, b1, b2, t0}, label);
      push({b1, b2, t0, t1}, label);
      push({b2, t0, t1, t2}, label);
    }

  // Ellipsoid B: the spheroid about the prism's axis u through its bottom
  // circle (radius rb along the rays) and top circle (rt), centred on the
  // axis at h0, above the prism's middle: A rho^2 r^2 + B (h r - h0)^2 = 1
  // for r = rb, rt, with A = 1 / alpha^2 and B = 1 / beta^2.
  const Triangle& f = ico.triangles[ball.prism_triangle];
  const Point3 u = unit(add(add(ico.points[f[0]], ico.points[f[1]]), ico.points[f[2]]));
  const double h = dot(ico.points[f[0]], u), rho = std::sqrt(1.0 - h * h);
  auto layer_radius = [&](int l) {
    const Point3& p = m.points[ball.id(l, f[0])];
    const Point3 d{p[0] - ball.centre[0], p[1] - ball.centre[1], p[2] - ball.centre[2]};
    return std::sqrt(dot(d, d));
  };
  const double rb = layer_radius(b_layer), rt = layer_radius(b_layer + 1);
  const double h0 = h * (0.4 * rb + 0.6 * rt);
  const double p1 = rho * rho * rb * rb, q1 = (h * rb - h0) * (h * rb - h0);
  const double p2 = rho * rho * rt * rt, q2 = (h * rt - h0) * (h * rt - h0);
  const double det = p1 * q2 - p2 * q1;
  const double inv_alpha2 = (q2 - q1) / det, inv_beta2 = (p1 - p2) / det;
  REQUIRE(inv_alpha2 > 0.0);
  REQUIRE(inv_beta2 > 0.0);
  const double alpha = 1.0 / std::sqrt(inv_alpha2), beta = 1.0 / std::sqrt(inv_beta2);
  ball.b.emplace(add(ball.centre, scaled(u, h0)), std::array<double, 3>{alpha, alpha, beta}, frame_with_z(u));
  ball.topo = MeshTopology::build(m);
  return ball;
}

// Structure A on a rotated, offset ellipsoid; B in the layer between the
// spheres of radius 0.5 and 0.8, well apart from it.
Ball good_ball() {
  return make_ball({{0.01, -0.02, 0.015}, {0.3, 0.24, 0.2}, rotation({1, 2, 3}, 0.5)}, 2);
}

bool has_line(const std::vector<std::string>& lines, const std::string& part) {
  for (std::size_t k = 1; k < lines.size(); ++k)
    if (lines[k].find(part) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

}  // namespace

TEST_CASE("a layered ball mapped onto its targets certifies", "[map_certificate]") {
  const Ball ball = good_ball();
  // The construction, independently: every tet positive by the rational oracle.
  for (const Tet& t : ball.mesh.tets)
    REQUIRE(test::rational_orientation(ball.mesh.points[t[0]], ball.mesh.points[t[1]], ball.mesh.points[t[2]],
                                       ball.mesh.points[t[3]]) == Sign::Positive);
  const std::vector<InnerStructure> inner = ball.structures();
  REQUIRE(inner[0].triangles.size() == 80);
  REQUIRE(inner[1].triangles.size() == 8);  // a prism: 2 triangles and 3 split quads

  const VolumeMapCertificate c = certify_volume_map(ball.mesh, ball.topo, ball.outer, inner);
  const std::vector<std::string> v = c.verdict();
  INFO(joined(v));
  CHECK(c.certified());
  REQUIRE(v.size() == 1);
  CHECK(v[0].rfind("CERTIFIED: all 800 tets positive", 0) == 0);
  CHECK(c.census.positive == 800);
  CHECK(c.boundary.certified());
  CHECK(c.boundary.star.faces.positive == 80);
  CHECK(c.boundary.max_distance < 1e-15);
  REQUIRE(c.inner.size() == 2);
  for (const InnerCheck& k : c.inner) {
    CHECK(k.matches_labels);
    CHECK(k.surface.certified());
    CHECK(k.surface.max_distance < 1e-14);
    CHECK(k.inside_own);
    CHECK(std::abs(k.max_level - 1.0) < 1e-14);
  }
  CHECK(c.inner[0].surface.star.faces.positive == 80);
  CHECK(c.inner[1].surface.star.faces.positive == 8);
  CHECK(c.inner[0].outside_other == std::vector<std::int8_t>{-1, 1});
  CHECK(c.inner[1].outside_other == std::vector<std::int8_t>{1, -1});
  // Ellipsoid A lies within 0.3 + 0.027 of the centre, the spheroid's
  // nearest point is its pole (computed: 0.439 out), and the prism starts
  // at radius 0.5: both gaps are about a tenth.
  CHECK(c.inner[0].separation[1].gap > 0.05);
  CHECK(c.inner[1].separation[0].gap > 0.1);
}

TEST_CASE("the certificate of a written and read back map", "[map_certificate]") {
  const Ball ball = good_ball();
  const TetMesh back = read_medit(write_medit_string(ball.mesh), "mapped.mesh");
  REQUIRE(back.points == ball.mesh.points);  // shortest round-trip decimals
  REQUIRE(back.labels == ball.mesh.labels);
  const VolumeMapCertificate c = ball.certify(back);
  INFO(joined(c.verdict()));
  CHECK(c.certified());
}

TEST_CASE("one inverted tet is not certified", "[map_certificate]") {
  const Ball ball = good_ball();
  // A bulk tet of the middle layer whose prism shares no vertex with
  // structure B's: the only faces it changes are bulk-bulk faces.
  const Triangle& fb = ball.ico.triangles[ball.prism_triangle];
  std::size_t t = 0;
  for (std::size_t f = 0; f < ball.ico.triangles.size(); ++f) {
    bool apart = true;
    for (const std::int32_t v : ball.ico.triangles[f]) apart = apart && std::find(fb.begin(), fb.end(), v) == fb.end();
    if (apart) {
      t = 80 + 3 * 80 + 3 * f + 1;  // after the core and the first layer
      break;
    }
  }
  REQUIRE(ball.mesh.labels[t] == kBulk);
  TetMesh flipped = ball.mesh;
  std::swap(flipped.tets[t][2], flipped.tets[t][3]);
  const VolumeMapCertificate c = ball.certify(flipped);
  const std::vector<std::string> v = c.verdict();
  INFO(joined(v));
  CHECK_FALSE(c.certified());
  CHECK(c.census.negative == 1);
  CHECK(c.census.negative_ids == std::vector<std::int32_t>{static_cast<std::int32_t>(t)});
  CHECK(c.boundary.certified());
  CHECK(c.inner[0].certified());
  CHECK(c.inner[1].certified());
  REQUIRE(v.size() == 2);
  CHECK(v[0] == "NOT CERTIFIED: 1 failed check");
  CHECK(v[1] == "1 non-positive tet (1 inverted, 0 flat; first ids: " + std::to_string(t) + ")");
}

TEST_CASE("one OMS vertex 1e-6 off the sphere is not certified", "[map_certificate]") {
  const Ball ball = good_ball();
  TetMesh moved = ball.mesh;
  const std::int32_t v = ball.id(4, 5);
  for (int i = 0; i < 3; ++i) moved.points[v][i] = ball.centre[i] + (moved.points[v][i] - ball.centre[i]) * (1 + 1e-6);
  const VolumeMapCertificate c = ball.certify(moved);
  const std::vector<std::string> lines = c.verdict();
  INFO(joined(lines));
  CHECK_FALSE(c.certified());
  CHECK(c.census.all_positive());
  CHECK_FALSE(c.boundary.on_target);
  CHECK(c.boundary.star.bijective());  // still a radial bijection: only the distance fails
  CHECK(c.boundary.farthest_vertex == v);
  CHECK(c.boundary.max_distance == Approx(1e-6).epsilon(1e-6));
  REQUIRE(lines.size() == 2);
  CHECK(lines[1] == "OMS vertex " + std::to_string(v) + " is 1e-06 from the OTS (tolerance 1e-09)");
  // Within tolerance it certifies again.
  moved.points[v] = ball.mesh.points[v];
  for (int i = 0; i < 3; ++i) moved.points[v][i] = ball.centre[i] + (moved.points[v][i] - ball.centre[i]) * (1 + 1e-11);
  CHECK(ball.certify(moved).certified());
}

TEST_CASE("one IMS vertex off its ellipsoid is not certified", "[map_certificate]") {
  const Ball ball = good_ball();
  const std::int32_t v = ball.id(1, 7);
  const Point3 c = ball.a->centre();
  SECTION("outwards: off the target and outside it") {
    TetMesh moved = ball.mesh;
    for (int i = 0; i < 3; ++i) moved.points[v][i] = c[i] + (moved.points[v][i] - c[i]) * (1 + 1e-6);
    const VolumeMapCertificate r = ball.certify(moved);
    const std::vector<std::string> lines = r.verdict();
    INFO(joined(lines));
    CHECK_FALSE(r.certified());
    CHECK(r.census.all_positive());
    CHECK(r.boundary.certified());
    CHECK(r.inner[1].certified());
    CHECK_FALSE(r.inner[0].surface.on_target);
    CHECK(r.inner[0].surface.farthest_vertex == v);
    CHECK_FALSE(r.inner[0].inside_own);
    CHECK(r.inner[0].max_level_vertex == v);
    CHECK(r.inner[0].max_level == Approx(1 + 1e-6).epsilon(1e-12));
    REQUIRE(lines.size() == 3);
    CHECK(has_line(lines, "IMS 0 (labels 12) vertex " + std::to_string(v) + " is "));
    CHECK(has_line(lines, "from inner target 0 (tolerance 3e-10)"));
    CHECK(has_line(lines, "IMS 0 (labels 12) leaves inner target 0: vertex " + std::to_string(v) + " at level 1 + 1e-06"));
  }
  SECTION("inwards: off the target, still inside it") {
    TetMesh moved = ball.mesh;
    for (int i = 0; i < 3; ++i) moved.points[v][i] = c[i] + (moved.points[v][i] - c[i]) * (1 - 1e-6);
    const VolumeMapCertificate r = ball.certify(moved);
    const std::vector<std::string> lines = r.verdict();
    INFO(joined(lines));
    CHECK_FALSE(r.certified());
    CHECK(r.inner[0].inside_own);
    CHECK_FALSE(r.inner[0].surface.on_target);
    REQUIRE(lines.size() == 2);
    CHECK(lines[1].rfind("IMS 0 (labels 12) vertex " + std::to_string(v) + " is ", 0) == 0);
  }
}

TEST_CASE("touching structures with overlapping targets are not certified", "[map_certificate]") {
  // A on a sphere of radius 0.3; B in the first layer, on A's surface: its
  // spheroid passes through three points of A's sphere, so the targets
  // overlap and each IMS has vertices on the other's target.
  const Ball ball = make_ball({{0, 0, 0}, {0.3, 0.3, 0.3}, rotation({0, 0, 1}, 0.0)}, 1);
  const VolumeMapCertificate c = certify_volume_map(ball.mesh, ball.topo, ball.outer, ball.structures());
  const std::vector<std::string> lines = c.verdict();
  INFO(joined(lines));
  CHECK_FALSE(c.certified());
  CHECK(c.census.all_positive());
  CHECK(c.boundary.certified());
  for (const InnerCheck& k : c.inner) {
    CHECK(k.surface.certified());
    CHECK(k.inside_own);
    CHECK_FALSE(k.outside_others);
  }
  CHECK(c.inner[0].outside_other == std::vector<std::int8_t>{-1, 0});
  CHECK(c.inner[1].outside_other == std::vector<std::int8_t>{0, -1});
  // Points on the other ellipsoid: no plane clears it by the margin.
  CHECK(c.inner[0].separation[1].gap <= c.inner[0].separation[1].margin);
  REQUIRE(lines.size() == 3);
  CHECK(has_line(lines, "IMS 0 (labels 12) reaches inner target 1: no separating plane found"));
  CHECK(has_line(lines, "IMS 1 (labels 51) reaches inner target 0: no separating plane found"));
}

TEST_CASE("a folded boundary is not certified", "[map_certificate]") {
  const Ball ball = good_ball();
  // OMS vertex 0 of the icosphere moved along the sphere past a neighbour w:
  // the faces around it fold (and so do the tets under them).
  const Triangle& f = ball.ico.triangles[0];
  const std::int32_t v = f[0], w = f[1];
  const Point3 &dv = ball.ico.points[v], &dw = ball.ico.points[w];
  TetMesh moved = ball.mesh;
  moved.points[ball.id(4, v)] = add(ball.centre, unit({2 * dw[0] - dv[0], 2 * dw[1] - dv[1], 2 * dw[2] - dv[2]}));
  const VolumeMapCertificate c = ball.certify(moved);
  const std::vector<std::string> lines = c.verdict();
  INFO(joined(lines));
  CHECK_FALSE(c.certified());
  CHECK(c.boundary.on_target);
  CHECK(c.boundary.star.verdict == StarVerdict::FoldedFaces);
  CHECK(c.boundary.star.faces.folded() >= 1);
  CHECK(c.census.negative >= 1);
  CHECK(has_line(lines, "OMS: "));
  CHECK(has_line(lines, " folded and "));
  CHECK(has_line(lines, " non-positive tet"));
}

TEST_CASE("the triangles must be the surface of the labels", "[map_certificate]") {
  const Ball ball = good_ball();
  std::vector<InnerStructure> inner = ball.structures();
  inner[0].labels = {kLabelA, kLabelB};  // A's triangles, but labels that include B
  const VolumeMapCertificate c = certify_volume_map(ball.mesh, ball.topo, ball.outer, inner);
  const std::vector<std::string> lines = c.verdict();
  INFO(joined(lines));
  CHECK_FALSE(c.certified());
  CHECK_FALSE(c.inner[0].matches_labels);
  CHECK(c.inner[0].surface.certified());
  CHECK(has_line(lines, "IMS 0 (labels 12, 51): the triangles given are not the surface of its labels"));
  // Reversed triangles are not the surface either (and fold about the centre).
  inner = ball.structures();
  for (Triangle& t : inner[1].triangles) std::swap(t[1], t[2]);
  const VolumeMapCertificate r = certify_volume_map(ball.mesh, ball.topo, ball.outer, inner);
  CHECK_FALSE(r.inner[1].matches_labels);
  CHECK(r.inner[1].surface.star.verdict == StarVerdict::FoldedFaces);
  CHECK_FALSE(r.certified());
}

TEST_CASE("a non-finite coordinate and bad structures", "[map_certificate]") {
  const Ball ball = good_ball();
  TetMesh bad = ball.mesh;
  bad.points[ball.id(2, 3)][1] = std::numeric_limits<double>::quiet_NaN();
  const VolumeMapCertificate c = certify_volume_map(bad, ball.topo, ball.outer, ball.structures());
  CHECK_FALSE(c.certified());
  CHECK(c.non_finite_vertex == ball.id(2, 3));
  const std::vector<std::string> lines = c.verdict();
  REQUIRE(lines.size() == 2);
  CHECK(lines[1] == "vertex " + std::to_string(ball.id(2, 3)) + " has a non-finite coordinate");

  std::vector<InnerStructure> inner = ball.structures();
  inner[1].target = nullptr;
  CHECK_THROWS_AS(certify_volume_map(ball.mesh, ball.topo, ball.outer, inner), std::invalid_argument);
  inner = ball.structures();
  inner[0].triangles[3][1] = static_cast<std::int32_t>(ball.mesh.points.size());
  CHECK_THROWS_AS(certify_volume_map(ball.mesh, ball.topo, ball.outer, inner), std::invalid_argument);
  // Bad ids are refused even when a coordinate is not finite (found by
  // fuzz_map_certificate: the early return on the NaN skipped the check).
  CHECK_THROWS_AS(certify_volume_map(bad, ball.topo, ball.outer, inner), std::invalid_argument);
  // No inner structure: the outer checks alone.
  CHECK(certify_volume_map(ball.mesh, ball.topo, ball.outer, {}).certified());
}

TEST_CASE("separating planes against sampled ellipsoids", "[map_certificate]") {
  const EllipsoidTarget e({1.0, -0.5, 2.0}, {2.0, 0.7, 1.2}, rotation({0.3, -1.0, 0.4}, 1.1));
  Rng rng(3);
  // Surface points of the ellipsoid, as the set to_local describes.
  std::vector<Point3> surface;
  for (int k = 0; k < 20000; ++k) surface.push_back(e.sample(rng));

  SECTION("a far cluster is separated, and the plane really separates") {
    for (int trial = 0; trial < 20; ++trial) {
      // A cluster around a point at level 1.2 .. 2 in a random direction.
      Point3 d{rng.normal(), rng.normal(), rng.normal()};
      d = unit(d);
      const Point3 y{d[0] * 2.0, d[1] * 0.7, d[2] * 1.2};
      const Point3 p = e.to_world(scaled(y, 1.2 + 0.8 * rng.uniform()));
      std::vector<Point3> cloud;
      for (int k = 0; k < 50; ++k)
        cloud.push_back({p[0] + 0.02 * rng.normal(), p[1] + 0.02 * rng.normal(), p[2] + 0.02 * rng.normal()});
      // Level >= 1.2 and axes >= 0.7: the ellipsoid is at least 0.14 from
      // p, far beyond the cloud's spread, so the cloud's hull is outside.
      double nearest = HUGE_VAL;
      for (const Point3& q : cloud) nearest = std::min(nearest, e.distance(q));
      REQUIRE(nearest > 0.03);
      const SeparatingPlane s = separate_from_ellipsoid(cloud, e);
      INFO("trial " << trial);
      REQUIRE(s.found);
      CHECK(std::abs(dot(s.normal, s.normal) - 1.0) < 1e-12);
      for (const Point3& q : cloud) CHECK(dot(s.normal, q) > s.offset);
      double highest = -HUGE_VAL;
      for (const Point3& q : surface) highest = std::max(highest, dot(s.normal, q));
      CHECK(highest <= s.offset + 1e-12);
      CHECK(highest >= s.offset - 0.05);  // the support value is attained (to sampling)
      CHECK(s.gap <= nearest + 1e-12);    // a lower bound on the distance
    }
  }

  SECTION("a known answer: a unit sphere and a triangle") {
    const EllipsoidTarget sphere({0, 0, 0}, {1, 1, 1}, rotation({0, 0, 1}, 0.0));
    const SeparatingPlane s = separate_from_ellipsoid({{3, 0, 0}, {3, 1, 0}, {3, 0, 1}}, sphere);
    CHECK(s.found);
    CHECK(s.gap == Approx(2.0).epsilon(1e-9));
    CHECK(s.normal[0] == Approx(1.0).epsilon(1e-9));
    CHECK(s.offset == Approx(1.0).epsilon(1e-9));
  }

  SECTION("a single point just outside is separated, one on or inside is not") {
    const Point3 y{0.6, -0.3, 0.5};
    const double l = std::sqrt((y[0] / 2.0) * (y[0] / 2.0) + (y[1] / 0.7) * (y[1] / 0.7) + (y[2] / 1.2) * (y[2] / 1.2));
    const Point3 on = e.to_world(scaled(y, 1.0 / l));
    CHECK(separate_from_ellipsoid({e.to_world(scaled(y, (1.0 + 1e-6) / l))}, e).found);
    CHECK_FALSE(separate_from_ellipsoid({on}, e).found);
    CHECK_FALSE(separate_from_ellipsoid({e.to_world(scaled(y, (1.0 + 1e-14) / l))}, e).found);  // below the margin
    CHECK_FALSE(separate_from_ellipsoid({e.to_world(scaled(y, 0.999 / l))}, e).found);
    // A far cluster with one point inside: no plane.
    std::vector<Point3> cloud{e.to_world(scaled(y, 3.0 / l)), e.to_world(scaled(y, 2.5 / l)), e.to_world(scaled(y, 0.9 / l))};
    CHECK_FALSE(separate_from_ellipsoid(cloud, e).found);
  }

  SECTION("points around the ellipsoid, or none, are not separated") {
    std::vector<Point3> around;
    for (const Point3& q : surface) around.push_back(e.to_world(scaled(e.to_local(q), 1.5)));
    around.resize(200);
    CHECK_FALSE(separate_from_ellipsoid(around, e).found);
    CHECK_FALSE(separate_from_ellipsoid({}, e).found);
  }
}

TEST_CASE("a non-finite point separates from nothing, in any order", "[map_certificate]") {
  // Found by fuzz_map_certificate: a NaN point was skipped by min/max, so
  // the answer depended on where it stood in the list.
  const EllipsoidTarget unit({0, 0, 0}, {1, 1, 1}, rotation({0, 0, 1}, 0.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(separate_from_ellipsoid({{3, 0, 0}, {3, 0.1, 0}}, unit).found);
  CHECK_FALSE(separate_from_ellipsoid({{3, 0, 0}, {3, 0.1, 0}, {nan, 0, 0}}, unit).found);
  CHECK_FALSE(separate_from_ellipsoid({{nan, 0, 0}, {3, 0, 0}, {3, 0.1, 0}}, unit).found);
  CHECK_FALSE(separate_from_ellipsoid({{3, 0, 0}, {3, HUGE_VAL, 0}}, unit).found);
}
