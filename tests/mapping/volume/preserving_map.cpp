// mapping/volume/preserving_map.h: Eqs. (7)-(10) go down, no tet inverts, fixed
// vertices stay, and the run is deterministic for a seed.
#include "mapping/volume/preserving_map.h"

#include <catch2/catch.hpp>

#include "tests/support/exact_oracle.h"
#include "kernel/exact/census.h"
#include "kernel/generate/cube_mesh.h"
#include "mapping/volume/relaxation.h"
#include "mapping/metrics/volume_distortion.h"

namespace {

struct Case {
  vsdm::TetMesh original, mapped;
  std::vector<std::uint8_t> fixed;
};

// The original: a regular cube. The mapped model: the same cube with its
// boundary fixed and its interior squeezed towards one corner (a smooth,
// positive, distorted map), as a relaxation would leave it.
Case squeezed_cube() {
  vsdm::CubeMeshOptions o;
  o.n = 5;
  Case c;
  c.original = vsdm::make_cube_mesh(o);
  c.mapped = c.original;
  const vsdm::MeshTopology t = vsdm::MeshTopology::build(c.original);
  c.fixed.resize(c.original.points.size());
  for (std::size_t v = 0; v < c.fixed.size(); ++v) {
    c.fixed[v] = t.on_boundary(static_cast<std::int32_t>(v));
    if (!c.fixed[v])
      for (double& x : c.mapped.points[v]) x = x * x;  // monotone: stays positive
  }
  return c;
}

}  // namespace

TEST_CASE("the preserving map lowers E_v and improves r_angle and r_vol", "[preserving]") {
  Case c = squeezed_cube();
  REQUIRE(vsdm::exact_census(c.mapped).all_positive());
  const vsdm::VolumeDistortion before = vsdm::volume_distortion(c.original, c.mapped);
  const vsdm::MeshTopology t = vsdm::MeshTopology::build(c.original);
  vsdm::PreservingOptions opt;
  opt.fixed = c.fixed;
  const vsdm::TetMesh start = c.mapped;
  const vsdm::PreservingReport r = vsdm::preserve_angles_volumes(c.mapped, c.original, t, opt);
  const vsdm::VolumeDistortion after = vsdm::volume_distortion(c.original, c.mapped);
  CHECK(r.moves > 0);
  CHECK(r.energy_after < 0.5 * r.energy_before);
  CHECK(after.r_vol > before.r_vol);
  CHECK(after.r_angle >= before.r_angle);
  CHECK(after.mean_e_vol < before.mean_e_vol);
  for (const vsdm::Tet& k : c.mapped.tets)
    REQUIRE(vsdm::test::rational_orientation(c.mapped.points[k[0]], c.mapped.points[k[1]], c.mapped.points[k[2]],
                                             c.mapped.points[k[3]]) == vsdm::Sign::Positive);
  for (std::size_t v = 0; v < c.fixed.size(); ++v)
    if (c.fixed[v]) REQUIRE(c.mapped.points[v] == start.points[v]);
  // Determinism.
  Case d = squeezed_cube();
  vsdm::preserve_angles_volumes(d.mapped, d.original, t, opt);
  CHECK(d.mapped.points == c.mapped.points);
}

TEST_CASE("mu_v selects the term", "[preserving]") {
  for (double mu : {0.0, 1.0}) {
    Case c = squeezed_cube();
    const vsdm::MeshTopology t = vsdm::MeshTopology::build(c.original);
    const vsdm::VolumeDistortion before = vsdm::volume_distortion(c.original, c.mapped);
    vsdm::PreservingOptions opt;
    opt.fixed = c.fixed;
    opt.mu_v = mu;
    vsdm::preserve_angles_volumes(c.mapped, c.original, t, opt);
    const vsdm::VolumeDistortion after = vsdm::volume_distortion(c.original, c.mapped);
    if (mu == 0.0) CHECK(after.mean_e_angle < before.mean_e_angle);
    else CHECK(after.mean_e_vol < before.mean_e_vol);
  }
  Case c = squeezed_cube();
  vsdm::PreservingOptions bad;
  bad.fixed = c.fixed;
  bad.mu_v = 1.5;
  CHECK_THROWS_AS(vsdm::preserve_angles_volumes(c.mapped, c.original, vsdm::MeshTopology::build(c.original), bad),
                  std::invalid_argument);
}
