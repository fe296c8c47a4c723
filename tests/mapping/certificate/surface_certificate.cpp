// mapping/certificate/surface_certificate.h on written files: a map written as OFF,
// read back and certified; the same file with one vertex nudged off the
// target, with one vertex pushed through its neighbours, or read with the
// wrong orientation, is not certified; a target without a star centre never
// certifies.
#include <cmath>

#include <catch2/catch.hpp>

#include "io/surface/surface_io.h"
#include "mapping/target/mesh_target.h"
#include "mapping/surface/msdm.h"
#include "mapping/target/sphere_target.h"
#include "mapping/certificate/surface_certificate.h"
#include "tests/mapping/test_surfaces.h"

using namespace vsdm;

TEST_CASE("certificate of a written file, and of tampered copies", "[surface_certificate]") {
  const Icosphere model = test::bumpy_surface(3, 1);
  const SphereTarget sphere({0.5, 0, 0}, 3.0);
  const MsdmResult r = run_msdm(model.points, model.triangles, sphere, {}, MsdmOptions{});
  REQUIRE(r.fold_free);
  const std::string text = write_off_string({r.points, model.triangles});
  const SurfaceMesh back = read_off(text, "mapped.off");
  REQUIRE(back.points == r.points);  // shortest round-trip decimals: the same doubles
  const SurfaceCertificate ok = certify_surface_map(back.points, back.triangles, sphere, false);
  CHECK(ok.certified());
  CHECK(ok.verdict().rfind("CERTIFIED", 0) == 0);
  CHECK(ok.max_distance < 1e-14);

  // One vertex 1e-6 (relative) off the sphere: beyond the 1e-9 tolerance.
  SurfaceMesh off = back;
  const Point3 c = sphere.centre();
  Point3& p = off.points[17];
  for (int i = 0; i < 3; ++i) p[i] = c[i] + (p[i] - c[i]) * (1.0 + 1e-6);
  const SurfaceCertificate far = certify_surface_map(off.points, off.triangles, sphere, false);
  CHECK_FALSE(far.certified());
  CHECK_FALSE(far.on_target);
  CHECK(far.farthest_vertex == 17);
  CHECK(far.verdict().find("vertex 17 is") != std::string::npos);

  // One vertex pushed to the antipode of its position: its faces fold.
  SurfaceMesh folded = back;
  Point3& q = folded.points[40];
  for (int i = 0; i < 3; ++i) q[i] = 2 * c[i] - q[i];
  const SurfaceCertificate bad = certify_surface_map(folded.points, folded.triangles, sphere, false);
  CHECK_FALSE(bad.certified());
  CHECK(bad.on_target);
  CHECK(bad.star.verdict == StarVerdict::FoldedFaces);
  CHECK(bad.star.faces.folded() >= 5);

  // Read as if the model's triangles were inward: every face folds.
  CHECK(certify_surface_map(back.points, back.triangles, sphere, true).star.faces.negative == back.triangles.size());

  // A triangle dropped: not a closed surface any more.
  SurfaceMesh open = back;
  open.triangles.pop_back();
  const SurfaceCertificate holed = certify_surface_map(open.points, open.triangles, sphere, false);
  CHECK_FALSE(holed.genus0);
  CHECK_FALSE(holed.certified());
}

TEST_CASE("a mesh target without a star centre never certifies", "[surface_certificate]") {
  const Icosphere bent = test::bumpy_surface(3, 1);
  const MeshTarget target(bent.points, bent.triangles);
  REQUIRE_FALSE(target.star_centre().has_value());
  // The target's own vertices: on the target, no fold by the approximate
  // test, and still not certified.
  const SurfaceCertificate c = certify_surface_map(bent.points, bent.triangles, target, false);
  CHECK(c.genus0);
  CHECK(c.on_target);
  CHECK_FALSE(c.exact);
  CHECK_FALSE(c.certified());
  CHECK(c.approximate_folds.folded() == 0);
  CHECK(c.verdict().find("not star-shaped") != std::string::npos);
}
