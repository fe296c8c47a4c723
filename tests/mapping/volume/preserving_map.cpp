// mapping/volume/preserving_map.h: Eqs. (7)-(10) go down, no tet inverts
// (GMP oracle), fixed vertices stay, the energy kept incrementally equals
// Eq. (7) recomputed from scratch by the Table 1 metrics, and the run is
// the same, bit for bit, for a seed on 1, 2 or 4 threads, with either search.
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

// E_v of Eq. (7) from the per-tet figures of volume_distortion (libm
// angles, its own volume sums): 12 e_angle is the sum of a tet's 12 angle
// errors, and each tet counts four times.
double energy_from_metrics(const vsdm::TetMesh& original, const vsdm::TetMesh& mapped, double mu, double psi) {
  const vsdm::VolumeDistortion d = vsdm::volume_distortion(original, mapped);
  double e = 0;
  for (std::size_t t = 0; t < d.e_angle.size(); ++t) e += 4 * ((1 - mu) * psi * 12 * d.e_angle[t] + mu * d.e_vol[t]);
  return e;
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

TEST_CASE("the energy kept move by move is Eq. (7) of the positions", "[preserving]") {
  for (const vsdm::PreservingSearch search : {vsdm::PreservingSearch::Gradient, vsdm::PreservingSearch::Pattern}) {
    Case c = squeezed_cube();
    const vsdm::MeshTopology t = vsdm::MeshTopology::build(c.original);
    vsdm::PreservingOptions opt;
    opt.fixed = c.fixed;
    opt.search = search;
    opt.max_sweeps = 5;
    std::vector<double> per_sweep;
    opt.progress = [&](std::size_t, std::size_t, double e) { per_sweep.push_back(e); };
    const vsdm::PreservingReport r = vsdm::preserve_angles_volumes(c.mapped, c.original, t, opt);
    REQUIRE(r.moves > 0);
    REQUIRE(r.trials >= r.moves);
    CHECK(r.colours >= 4);
    CHECK(r.energy_after == per_sweep.back());
    // Every sweep lowers the energy (each move does).
    for (std::size_t i = 1; i < per_sweep.size(); ++i) CHECK(per_sweep[i] < per_sweep[i - 1]);
    const double fresh = energy_from_metrics(c.original, c.mapped, opt.mu_v, r.psi_v);
    CHECK(r.energy_after == Approx(fresh).epsilon(1e-9));
  }
}

TEST_CASE("the preserving map is the same on 1, 2 and 4 threads", "[preserving]") {
  for (const vsdm::PreservingSearch search : {vsdm::PreservingSearch::Gradient, vsdm::PreservingSearch::Pattern}) {
    std::vector<vsdm::Point3> ref;
    vsdm::PreservingReport ref_rep;
    for (const unsigned threads : {1u, 2u, 4u}) {
      Case c = squeezed_cube();
      const vsdm::MeshTopology t = vsdm::MeshTopology::build(c.original);
      vsdm::PreservingOptions opt;
      opt.fixed = c.fixed;
      opt.search = search;
      opt.threads = threads;
      opt.seed = 5;
      const vsdm::PreservingReport r = vsdm::preserve_angles_volumes(c.mapped, c.original, t, opt);
      CHECK(r.threads == threads);
      REQUIRE(vsdm::exact_census(c.mapped).all_positive());
      if (ref.empty()) {
        ref = c.mapped.points;
        ref_rep = r;
        continue;
      }
      CHECK(c.mapped.points == ref);
      CHECK(r.moves == ref_rep.moves);
      CHECK(r.trials == ref_rep.trials);
      CHECK(r.refused == ref_rep.refused);
      CHECK(r.energy_after == ref_rep.energy_after);
    }
  }
  // Another seed, another result (the seed is used).
  Case a = squeezed_cube(), b = squeezed_cube();
  const vsdm::MeshTopology t = vsdm::MeshTopology::build(a.original);
  vsdm::PreservingOptions opt;
  opt.fixed = a.fixed;
  opt.max_sweeps = 3;
  vsdm::preserve_angles_volumes(a.mapped, a.original, t, opt);
  opt.seed = 2;
  vsdm::preserve_angles_volumes(b.mapped, b.original, t, opt);
  CHECK(a.mapped.points != b.mapped.points);
}

TEST_CASE("a tangle-prone map stays positive: every accepted move is exact", "[preserving]") {
  // A cube whose interior is squeezed hard towards a corner (x -> x^4 per
  // axis keeps the Kuhn tets positive), so that the tets there are tiny and
  // many trials cross a link face and must be refused.
  vsdm::CubeMeshOptions o;
  o.n = 6;
  Case c;
  c.original = vsdm::make_cube_mesh(o);
  c.mapped = c.original;
  const vsdm::MeshTopology t = vsdm::MeshTopology::build(c.original);
  c.fixed.resize(c.original.points.size());
  for (std::size_t v = 0; v < c.fixed.size(); ++v) {
    c.fixed[v] = t.on_boundary(static_cast<std::int32_t>(v));
    if (!c.fixed[v])
      for (double& x : c.mapped.points[v]) x = x * x * x * x;
  }
  REQUIRE(vsdm::exact_census(c.mapped).all_positive());
  vsdm::PreservingOptions opt;
  opt.fixed = c.fixed;
  opt.threads = 2;
  const vsdm::PreservingReport r = vsdm::preserve_angles_volumes(c.mapped, c.original, t, opt);
  CHECK(r.moves > 0);
  CHECK(r.refused > 0);
  for (const vsdm::Tet& k : c.mapped.tets)
    REQUIRE(vsdm::test::rational_orientation(c.mapped.points[k[0]], c.mapped.points[k[1]], c.mapped.points[k[2]],
                                             c.mapped.points[k[3]]) == vsdm::Sign::Positive);
}
