// mapping/metrics/volume_distortion.h: hand-computed errors and ratios.
#include "mapping/metrics/volume_distortion.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/generate/cube_mesh.h"

TEST_CASE("triangle angles", "[volume_distortion]") {
  double a[3];
  vsdm::triangle_angles({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, a);
  const double pi = std::acos(-1.0);
  CHECK(a[0] == Approx(pi / 2));
  CHECK(a[1] == Approx(pi / 4));
  CHECK(a[2] == Approx(pi / 4));
}

TEST_CASE("a similarity preserves everything, a stretch does not", "[volume_distortion]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  vsdm::TetMesh s = m;
  for (auto& p : s.points)
    for (double& x : p) x = 2.5 * x + 1.0;
  vsdm::VolumeDistortion d = vsdm::volume_distortion(m, s);
  CHECK(d.r_angle == 100.0);
  CHECK(d.r_vol == 100.0);
  CHECK(d.mean_e_angle < 1e-12);
  CHECK(d.angle_threshold == Approx(0.3 * std::acos(-1.0) / 3));
  CHECK(d.vol_threshold == Approx(0.3 / 162));

  // Stretch x by 10: every volume grows alike (e_vol = 0), angles change.
  vsdm::TetMesh t = m;
  for (auto& p : t.points) p[0] *= 10;
  d = vsdm::volume_distortion(m, t);
  CHECK(d.r_vol == 100.0);
  CHECK(d.mean_e_angle > 0.1);
  CHECK(d.r_angle < 100.0);

  // Move one interior vertex: only its tets change volume.
  vsdm::TetMesh u = m;
  u.points[21] = {1.0 / 3 + 0.15, 1.0 / 3 + 0.1, 1.0 / 3 + 0.05};  // grid vertex (1,1,1): interior
  d = vsdm::volume_distortion(m, u);
  std::size_t changed = 0;
  for (double e : d.e_vol) changed += e > 1e-15;
  CHECK(changed == 24);  // the 24 tets of a Kuhn grid's interior vertex
  CHECK(d.r_vol < 100.0);
  CHECK(d.r_vol > 50.0);
  vsdm::TetMesh bad = m;
  bad.tets.pop_back();
  CHECK_THROWS_AS(vsdm::volume_distortion(m, bad), std::invalid_argument);
}
