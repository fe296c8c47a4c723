// mapping/target/inner_target.h: PCA pose on known ellipsoids, placement rules,
// the shell-room fit on hand-computed cases.
#include "mapping/target/inner_target.h"

#include <cmath>
#include <random>

#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"

#include <catch2/catch.hpp>

TEST_CASE("PCA recovers a rotated ellipsoid from its surface points", "[inner_target]") {
  vsdm::EllipsoidPose truth;
  truth.centre = {1, -2, 3};
  truth.axes = {5, 3, 1.5};
  const double c = std::cos(0.5), s = std::sin(0.5);
  truth.rotation = {{{c, s, 0}, {-s, c, 0}, {0, 0, 1}}};
  // Area-uniform-ish surface points: uniform directions mapped to the surface.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g;
  std::vector<vsdm::Point3> pts;
  for (int i = 0; i < 40000; ++i) {
    vsdm::Point3 u{g(rng), g(rng), g(rng)};
    const double l = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& x : u) x /= l;
    pts.push_back(truth.surface_point(u));
  }
  const vsdm::EllipsoidPose e = vsdm::fit_ellipsoid_pca(pts);
  for (int k = 0; k < 3; ++k) CHECK(e.centre[k] == Approx(truth.centre[k]).margin(0.05));
  // Uniform directions are not area-uniform on an elongated ellipsoid, so
  // the fitted axes are close, not equal.
  CHECK(e.axes[0] == Approx(5).epsilon(0.1));
  CHECK(e.axes[1] == Approx(3).epsilon(0.1));
  CHECK(e.axes[2] == Approx(1.5).epsilon(0.1));
  // The major axis direction (up to sign).
  CHECK(std::fabs(e.rotation[0][0] * c + e.rotation[0][1] * s) == Approx(1).margin(0.01));
  CHECK(e.level(truth.surface_point({1, 0, 0})) == Approx(1).epsilon(0.1));
  CHECK_THROWS_AS(vsdm::fit_ellipsoid_pca({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), std::invalid_argument);
}

TEST_CASE("placement keeps targets inside the outer one and apart", "[inner_target]") {
  vsdm::EllipsoidPose outer;
  outer.axes = {1, 1, 1};
  vsdm::EllipsoidPose a, b;
  a.centre = {0.3, 0, 0};
  a.axes = {0.5, 0.3, 0.3};  // pokes out of the unit ball and overlaps b
  b.centre = {-0.2, 0, 0};
  b.axes = {0.3, 0.2, 0.2};
  std::vector<vsdm::EllipsoidPose> in{a, b};
  const vsdm::PlacementReport r = vsdm::place_inner_targets(in, outer, 0.05);
  CHECK(r.ok);
  CHECK(r.scale[0] < 1.0);
  CHECK_FALSE(r.notes.empty());
  for (int i = 0; i < 2000; ++i) {
    const double t = i * 0.01;
    const vsdm::Point3 u{std::cos(t) * std::cos(3 * t), std::sin(t) * std::cos(3 * t), std::sin(3 * t)};
    CHECK(outer.level(in[0].surface_point(u)) < 1.0);
    CHECK(in[1].level(in[0].surface_point(u)) > 1.0);
    CHECK(in[0].level(in[1].surface_point(u)) > 1.0);
  }
  // Targets that already fit are left alone.
  std::vector<vsdm::EllipsoidPose> fine{b};
  CHECK(vsdm::place_inner_targets(fine, outer).scale[0] == 1.0);
}

TEST_CASE("fit_ellipsoid_to_surface recovers a rotated, offset ellipsoid from surface points", "[inner_target]") {
  vsdm::EllipsoidPose truth;
  truth.centre = {3, -2, 5};
  truth.axes = {4, 2.5, 1};
  const double c = std::cos(0.7), s = std::sin(0.7);
  truth.rotation = {{{c, s, 0}, {-s, c, 0}, {0, 0, 1}}};
  std::vector<vsdm::Point3> pts;
  for (int i = 0; i < 400; ++i) {  // uneven: denser towards one pole
    const double z = -1 + 2 * std::pow((i + 0.5) / 400, 1.5), r = std::sqrt(1 - z * z), phi = 2.399963 * i;
    pts.push_back(truth.surface_point({r * std::cos(phi), r * std::sin(phi), z}));
  }
  double dev = 1;
  const vsdm::EllipsoidPose e = vsdm::fit_ellipsoid_to_surface(pts, dev);
  CHECK(dev < 1e-9);
  for (int k = 0; k < 3; ++k) {
    CHECK(e.centre[k] == Approx(truth.centre[k]).margin(1e-8));
    CHECK(e.axes[k] == Approx(truth.axes[k]).epsilon(1e-8));
    // Same axis up to sign.
    double d = 0;
    for (int j = 0; j < 3; ++j) d += e.rotation[k][j] * truth.rotation[k][j];
    CHECK(std::fabs(d) == Approx(1).epsilon(1e-8));
  }
  // A cube's surface is not an ellipsoid: a large deviation.
  std::vector<vsdm::Point3> cube;
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; j <= 6; ++j) {
      const double a = i / 3.0 - 1, b = j / 3.0 - 1;
      for (const double f : {-1.0, 1.0}) {
        cube.push_back({f, a, b});
        cube.push_back({a, f, b});
        cube.push_back({a, b, f});
      }
    }
  vsdm::fit_ellipsoid_to_surface(cube, dev);
  CHECK(dev > 0.05);
  CHECK_THROWS_AS(vsdm::fit_ellipsoid_to_surface(std::vector<vsdm::Point3>(5, vsdm::Point3{1, 2, 3}), dev), std::invalid_argument);
}

namespace {

// n near-uniform unit directions (a spiral), independent of the library's.
std::vector<vsdm::Point3> spiral(int n, double twist = 2.399963) {
  std::vector<vsdm::Point3> d;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    d.push_back({r * std::cos(twist * i), r * std::sin(twist * i), z});
  }
  return d;
}

vsdm::EllipsoidPose sphere(double r, vsdm::Point3 c = {0, 0, 0}) {
  vsdm::EllipsoidPose e;
  e.centre = c;
  e.axes = {r, r, r};
  return e;
}

// A structure whose model shell is uniform: every IMS point has need n (its
// shell d S / V), the structure's share s; the points (as mapped by v1-v4)
// an off-centre cloud.
vsdm::ShellRoom uniform_room(double n, double s, const vsdm::Point3& offset, int count = 3000) {
  vsdm::ShellRoom room;
  for (const vsdm::Point3& u : spiral(count))
    room.points.push_back({offset[0] + 0.9 * u[0], offset[1] + 0.7 * u[1], offset[2] + 0.8 * u[2]});
  room.need.assign(room.points.size(), n);
  room.volume_share = s;
  return room;
}

}  // namespace

TEST_CASE("nearest_distances agrees with brute force", "[inner_target]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<vsdm::Point3> sites(700), queries(300);
  for (vsdm::Point3& p : sites) p = {u(rng), u(rng), 0.3 * u(rng)};
  for (vsdm::Point3& p : queries) p = {1.5 * u(rng), u(rng), u(rng)};
  sites.push_back(queries[7]);  // a query on a site: distance 0
  const std::vector<double> d = vsdm::nearest_distances(queries, sites);
  REQUIRE(d.size() == queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    double best = INFINITY;
    for (const vsdm::Point3& s : sites)
      best = std::min(best, std::sqrt((s[0] - queries[i][0]) * (s[0] - queries[i][0]) +
                                      (s[1] - queries[i][1]) * (s[1] - queries[i][1]) +
                                      (s[2] - queries[i][2]) * (s[2] - queries[i][2])));
    CHECK(d[i] == best);
  }
  CHECK(d[7] == 0.0);
  CHECK_THROWS_AS(vsdm::nearest_distances(queries, {}), std::invalid_argument);
}

TEST_CASE("shell_room on hand-computed spheres", "[inner_target]") {
  const vsdm::EllipsoidPose outer = sphere(1);
  // A sphere of radius 0.8 at the centre: every point lands at radius 0.8,
  // gap 0.2, column ratio 3 * 0.2 / 0.6 = 1; structure 0.512 / 0.512 = 1.
  const vsdm::ShellRoom room = uniform_room(0.6, 0.512, {0.1, -0.05, 0.02});
  vsdm::ShellRoomFigures f = vsdm::shell_room(sphere(0.8), outer, room);
  CHECK(f.columns == Approx(1).epsilon(1e-12));
  CHECK(f.structure == Approx(1).epsilon(1e-12));
  // Off-centre by 0.1 along x: the thinnest column is the one towards +x,
  // gap 1 - 0.9 (the landing points are dense, so within 1e-3 of it).
  f = vsdm::shell_room(sphere(0.8, {0.1, 0, 0}), outer, room);
  CHECK(f.columns == Approx(3 * 0.1 / 0.6).margin(2e-3));
  CHECK(f.columns >= 3 * 0.1 / 0.6);
  CHECK(room.points[f.thinnest][0] > 0.8);
  // A point on the outer surface (need 0) does not count; a doubled need
  // halves the ratio. The outer target's size cancels (its normalised frame).
  vsdm::ShellRoom two = room;
  two.need.assign(two.need.size(), 0.0);
  two.need[5] = 1.2;
  f = vsdm::shell_room(sphere(0.8), outer, two);
  CHECK(f.thinnest == 5);
  CHECK(f.columns == Approx(0.5).epsilon(1e-12));
  vsdm::ShellRoom big = room;
  for (vsdm::Point3& p : big.points)
    for (double& x : p) x *= 3;
  f = vsdm::shell_room(sphere(2.4), sphere(3), big);
  CHECK(f.columns == Approx(1).epsilon(1e-12));
  CHECK(f.structure == Approx(1).epsilon(1e-12));
}

// The optimum by hand: an ellipsoid of volume fraction V = a0 a1 a2 has a
// largest semi-axis of at least V^(1/3), so some surface point is at least
// V^(1/3) from the outer centre when centred and farther when not; its
// column ratio is at most 3 (1 - V^(1/3)) / n, its structure ratio V / s.
// With n = 0.3 and s = 0.729 both are 1 at the centred sphere of radius 0.9,
// and no ellipsoid does better than min = 1.
TEST_CASE("fit_inner_targets_to_shell finds the hand-computed optimum from an off-centre start", "[inner_target]") {
  const vsdm::EllipsoidPose outer = sphere(1);
  const vsdm::ShellRoom room = uniform_room(0.3, 0.729, {0.06, 0.02, -0.04});
  // PCA of the cloud, then the old placement: shrunk about its centre.
  std::vector<vsdm::EllipsoidPose> in{vsdm::fit_ellipsoid_pca(room.points)};
  const vsdm::PlacementReport placed = vsdm::place_inner_targets(in, outer, 0.05);
  REQUIRE(placed.ok);
  const double old_worst = vsdm::shell_room(in[0], outer, room).worst();
  CHECK(old_worst < 0.9);  // what the old placement leaves: an off-centre target
  const vsdm::PlacementReport r = vsdm::fit_inner_targets_to_shell(in, outer, {room}, 0.05);
  const vsdm::ShellRoomFigures f = vsdm::shell_room(in[0], outer, room);
  CHECK(f.worst() > 0.97);
  CHECK(f.worst() <= 1.0 + 2e-3);  // the bound above (landing points dense within 1e-3)
  for (int k = 0; k < 3; ++k) {
    CHECK(in[0].centre[k] == Approx(0).margin(0.02));
    CHECK(in[0].axes[k] == Approx(0.9).epsilon(0.03));
  }
  REQUIRE(r.notes.size() == 1);
  CHECK(r.notes[0].find("fitted to the model's shell") != std::string::npos);
  CHECK(r.scale[0] != 1.0);
}

TEST_CASE("fit_inner_targets_to_shell moves a target towards the thick side of the shell", "[inner_target]") {
  // The model's shell is twice as thick on the +x side as on the -x side:
  // need 3 g(u), g the gaps of a sphere of radius 0.85 centred at
  // (-0.05, 0, 0) (0.2 towards +x, 0.1 towards -x), the structure's share
  // 0.85^3, and the points (as v4 left them) 1.1 times as far from that
  // centre. That sphere has every ratio 1 (hand-computed: each point lands
  // where its need was taken); the fit, started at the centre, must move the
  // target towards -x, where the model's shell is thin.
  const vsdm::EllipsoidPose outer = sphere(1);
  const vsdm::EllipsoidPose best = sphere(0.85, {-0.05, 0, 0});
  vsdm::ShellRoom room;
  for (const vsdm::Point3& u : spiral(3000)) {
    const vsdm::Point3 q{best.centre[0] + 0.85 * u[0], 0.85 * u[1], 0.85 * u[2]};
    room.points.push_back({best.centre[0] + 0.935 * u[0], 0.935 * u[1], 0.935 * u[2]});
    room.need.push_back(3 * (1 - std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2])));
  }
  room.volume_share = 0.85 * 0.85 * 0.85;
  const vsdm::ShellRoomFigures at_best = vsdm::shell_room(best, outer, room);
  CHECK(at_best.columns == Approx(1).epsilon(1e-9));
  CHECK(at_best.structure == Approx(1).epsilon(1e-9));
  std::vector<vsdm::EllipsoidPose> in{sphere(0.85)};
  CHECK(vsdm::shell_room(in[0], outer, room).worst() < 0.8);
  vsdm::fit_inner_targets_to_shell(in, outer, {room}, 0.05);
  const vsdm::ShellRoomFigures f = vsdm::shell_room(in[0], outer, room);
  CHECK(f.worst() > 0.95);
  CHECK(in[0].centre[0] < -0.03);
  // No nearby pose (random steps in all six parameters, not only the
  // search's coordinate steps) is better by more than 1 %.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> step(-0.03, 0.03);
  for (int t = 0; t < 300; ++t) {
    vsdm::EllipsoidPose e = in[0];
    for (int k = 0; k < 3; ++k) {
      e.centre[k] += step(rng);
      e.axes[k] *= std::exp(step(rng));
    }
    CHECK(vsdm::shell_room(e, outer, room).worst() < 1.01 * f.worst());
  }
}

TEST_CASE("fit_inner_targets_to_shell keeps targets inside the outer one and apart", "[inner_target]") {
  vsdm::EllipsoidPose outer;
  outer.centre = {1, 2, 3};
  outer.axes = {2, 1.5, 1.2};
  const double c = std::cos(0.4), s = std::sin(0.4);
  outer.rotation = {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
  // Two structures side by side whose shells would like them larger than
  // they may be: the clearance rules must win.
  std::vector<vsdm::EllipsoidPose> in(2);
  std::vector<vsdm::ShellRoom> rooms(2);
  for (int k = 0; k < 2; ++k) {
    vsdm::Point3 local{k == 0 ? -0.45 : 0.45, 0.1, 0};
    vsdm::Point3 centre = outer.centre;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) centre[j] += outer.rotation[i][j] * outer.axes[i] * local[i];
    in[k] = sphere(0.3, centre);
    in[k].rotation = outer.rotation;
    rooms[k] = uniform_room(0.05, 0.2, centre, 500);
  }
  const vsdm::PlacementReport r = vsdm::fit_inner_targets_to_shell(in, outer, rooms, 0.05);
  CHECK(r.scale[0] > 1.0);
  CHECK(r.scale[1] > 1.0);
  // Independent sampling: 20000 random surface points of each target.
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g;
  for (int t = 0; t < 20000; ++t) {
    vsdm::Point3 u{g(rng), g(rng), g(rng)};
    const double l = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& x : u) x /= l;
    for (int k = 0; k < 2; ++k) {
      const vsdm::Point3 p = in[k].surface_point(u);
      CHECK(outer.level(p) < 1.0 - 0.05 + 1e-3);
      CHECK(in[1 - k].level(p) > 1.0 + 0.05 - 1e-3);
    }
  }
  for (int k = 0; k < 2; ++k) CHECK(in[1 - k].level(in[k].centre) > 1.0);
}

TEST_CASE("fit_inner_targets_to_shell leaves well-placed and given targets alone", "[inner_target]") {
  const vsdm::EllipsoidPose outer = sphere(1);
  const vsdm::ShellRoom room = uniform_room(0.3, 0.729, {0.1, 0, 0});
  std::vector<vsdm::EllipsoidPose> in{sphere(0.9)};  // the hand optimum above
  const vsdm::PlacementReport r = vsdm::fit_inner_targets_to_shell(in, outer, {room}, 0.05);
  CHECK(in[0].centre == vsdm::Point3{0, 0, 0});
  CHECK(in[0].axes == std::array<double, 3>{0.9, 0.9, 0.9});
  CHECK(r.scale[0] == 1.0);
  REQUIRE(r.notes.size() == 1);
  CHECK(r.notes[0].find("kept") != std::string::npos);
  CHECK(r.notes[0].find("deep") == std::string::npos);
  // A structure deep inside (median need 0.6 > 0.5) keeps even a badly
  // placed target: the thin-shell estimate does not hold there.
  std::vector<vsdm::EllipsoidPose> deep{sphere(0.5, {0.3, 0, 0})};
  const vsdm::PlacementReport rd = vsdm::fit_inner_targets_to_shell(deep, outer, {uniform_room(0.6, 0.1, {0.3, 0, 0})}, 0.05);
  CHECK(deep[0].centre == vsdm::Point3{0.3, 0, 0});
  CHECK(deep[0].axes == std::array<double, 3>{0.5, 0.5, 0.5});
  REQUIRE(rd.notes.size() == 1);
  CHECK(rd.notes[0].find("deep") != std::string::npos);
  // Given (frozen) and room-less targets never change, however badly placed.
  std::vector<vsdm::EllipsoidPose> bad{sphere(0.5, {0.3, 0, 0}), sphere(0.2, {-0.6, 0, 0})};
  const std::vector<vsdm::EllipsoidPose> was = bad;
  vsdm::fit_inner_targets_to_shell(bad, outer, {room, vsdm::ShellRoom{}}, 0.05, {1, 0});
  for (int k = 0; k < 2; ++k) {
    CHECK(bad[k].centre == was[k].centre);
    CHECK(bad[k].axes == was[k].axes);
  }
  CHECK_THROWS_AS(vsdm::fit_inner_targets_to_shell(bad, outer, {room}, 0.05), std::invalid_argument);
}

TEST_CASE("model_shell_room on a cube with a cube inside", "[inner_target]") {
  // The unit cube in 4 x 4 x 4 cells, the middle 2 x 2 x 2 labelled 2: the
  // outer area 6, the volume 1 (S / V = 6), the structure's share 8 / 64,
  // and every vertex of the inner block's surface a quarter from the
  // nearest outer-surface vertex: need 0.25 * 6 = 1.5.
  vsdm::CubeMeshOptions o;
  o.n = 4;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    vsdm::Point3 c{0, 0, 0};
    for (const std::int32_t v : m.tets[t])
      for (int k = 0; k < 3; ++k) c[k] += 0.25 * m.points[v][k];
    const bool in = c[0] > 0.25 && c[0] < 0.75 && c[1] > 0.25 && c[1] < 0.75 && c[2] > 0.25 && c[2] < 0.75;
    m.labels[t] = in ? 2 : 1;
  }
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::vector<std::int32_t> ims;
  std::vector<vsdm::Point3> mapped;
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    const vsdm::Point3& p = m.points[v];
    bool in_block = true, on_face = false;
    for (int k = 0; k < 3; ++k) {
      in_block = in_block && p[k] > 0.2 && p[k] < 0.8;
      on_face = on_face || std::fabs(p[k] - 0.25) < 1e-12 || std::fabs(p[k] - 0.75) < 1e-12;
    }
    if (in_block && on_face) {
      ims.push_back(static_cast<std::int32_t>(v));
      mapped.push_back({p[0] * 2, p[1] * 2, p[2] * 2});
    }
  }
  REQUIRE(ims.size() == 26);  // the 3 x 3 x 3 block's surface vertices
  ims.push_back(0);           // a vertex of the outer surface: need 0
  mapped.push_back({0, 0, 0});
  const vsdm::ShellRoom r = vsdm::model_shell_room(m, topo.boundary_triangles(), ims, {2}, mapped);
  REQUIRE(r.need.size() == ims.size());
  for (std::size_t i = 0; i + 1 < ims.size(); ++i) CHECK(r.need[i] == Approx(1.5).epsilon(1e-12));
  CHECK(r.need.back() == 0.0);
  CHECK(r.volume_share == Approx(0.125).epsilon(1e-12));
  CHECK(r.points == mapped);
  CHECK_THROWS_AS(vsdm::model_shell_room(m, {}, ims, {2}, mapped), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::model_shell_room(m, topo.boundary_triangles(), ims, {2}, {}), std::invalid_argument);
}
