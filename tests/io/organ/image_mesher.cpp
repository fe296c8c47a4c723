// io/organ/image_mesher.h, io/organ/phantom.h, io/organ/organ_model.h: the phantom's shape,
// topology and labels; determinism; small subdomains kept by the seeding;
// the organ pipeline on synthetic images and on the real data, with the
// errors it must give.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/label_images.h"

#include "tests/support/shared_data.h"

#include "io/organ/image_mesher.h"
#include "io/image/label_image.h"
#include "io/organ/organ_model.h"
#include "io/organ/phantom.h"
#include "kernel/exact/census.h"
#include "kernel/mesh/validation.h"

using vsdm::LabelImage;
using vsdm::TetMesh;

using vsdm::test::shared_data;

using vsdm::test::ball_image;
using vsdm::test::paint_ball;

namespace {

std::set<std::int32_t> label_set(const TetMesh& m) { return {m.labels.begin(), m.labels.end()}; }

// Validation with the given structures; the facts a mapping needs.
vsdm::MeshValidation validate(const TetMesh& m, const std::vector<std::int32_t>& structures) {
  vsdm::ValidationOptions vo;
  for (std::int32_t s : structures) vo.structures.push_back({s});
  return vsdm::validate_mesh(m, vo);
}

void check_mappable(const TetMesh& m, const std::vector<std::int32_t>& structures) {
  const vsdm::MeshValidation v = validate(m, structures);
  for (const std::string& o : v.obstacles) INFO("obstacle: " << o);
  CHECK(v.valid());
  CHECK(v.tet_components == 1);
  CHECK(v.outer.is_sphere());
  REQUIRE(v.structures.size() == structures.size());
  for (const vsdm::StructureReport& s : v.structures) {
    CHECK(s.tets > 0);
    CHECK(s.tet_components == 1);
    CHECK(s.surface.is_sphere());
    CHECK_FALSE(s.touches_outer);
    CHECK(s.touches.empty());
  }
  CHECK(v.mappable_to_ball());
  const vsdm::Census c = vsdm::exact_census(m);
  CHECK(c.all_positive());
}

}  // namespace

TEST_CASE("phantom shape: putamina inside, star-shaped, and not convex", "[phantom]") {
  const vsdm::PhantomShape s = vsdm::make_phantom_shape(1);
  CHECK(vsdm::phantom_label(s, {0, 0, 0}) == vsdm::kPhantomBulk);
  CHECK(vsdm::phantom_label(s, s.putamina[0].centre) == vsdm::kPhantomLeftPutamen);
  CHECK(vsdm::phantom_label(s, s.putamina[1].centre) == vsdm::kPhantomRightPutamen);
  CHECK(s.putamina[0].centre[0] < 0);  // left is -x
  CHECK(s.putamina[1].centre[0] > 0);
  CHECK(vsdm::phantom_label(s, {200, 0, 0}) == 0);
  // Along rays from the centre: bulk or putamen, then outside for good (the
  // outer surface is a radial function: one genus-0 surface).
  const auto box = vsdm::phantom_box(s);
  for (int r = 0; r < 300; ++r) {
    const double z = -1 + 2 * (r + 0.5) / 300, phi = r * 2.399963229728653;
    const double rho = std::sqrt(1 - z * z);
    bool left = false;
    for (int t = 1; t <= 400; ++t) {
      const double d = t * 0.5;
      const vsdm::Point3 p{d * rho * std::cos(phi), d * rho * std::sin(phi), d * z};
      const std::int32_t l = vsdm::phantom_label(s, p);
      if (l == 0) left = true;
      else REQUIRE_FALSE(left);
    }
    REQUIRE(left);
  }
  for (int a = 0; a < 3; ++a) {
    vsdm::Point3 lo{0, 0, 0}, hi{0, 0, 0};
    lo[static_cast<std::size_t>(a)] = box[0][static_cast<std::size_t>(a)];
    hi[static_cast<std::size_t>(a)] = box[1][static_cast<std::size_t>(a)];
    CHECK(vsdm::phantom_label(s, lo) == 0);
    CHECK(vsdm::phantom_label(s, hi) == 0);
  }
  // The interhemispheric fissure: two points inside whose midpoint is
  // outside, so the surface is not convex.
  const auto top = [&](double x) {
    double z = 0;
    while (vsdm::phantom_label(s, {x, 0, z + 0.25}) != 0) z += 0.25;
    return z;
  };
  const double zt = std::min(top(-15), top(15)) - 0.5;
  CHECK(vsdm::phantom_label(s, {-15, 0, zt}) == vsdm::kPhantomBulk);
  CHECK(vsdm::phantom_label(s, {15, 0, zt}) == vsdm::kPhantomBulk);
  CHECK(vsdm::phantom_label(s, {0, 0, zt}) == 0);
  // Seeds change the shape.
  const vsdm::PhantomShape t = vsdm::make_phantom_shape(2);
  CHECK(t.semi_axes != s.semi_axes);
  CHECK(t.putamina[0].centre != s.putamina[0].centre);
}

TEST_CASE("phantom: the default mesh is mappable with both putamina, a few thousand tets", "[phantom][mesher]") {
  vsdm::PhantomInfo info;
  const TetMesh m = vsdm::make_phantom({}, &info);
  CHECK(m.tets.size() > 3000);
  CHECK(m.tets.size() < 8000);
  CHECK(label_set(m) ==
        std::set<std::int32_t>{vsdm::kPhantomBulk, vsdm::kPhantomLeftPutamen, vsdm::kPhantomRightPutamen});
  check_mappable(m, {vsdm::kPhantomLeftPutamen, vsdm::kPhantomRightPutamen});
  // Mesh_3's cells are positive in our convention: nothing was reordered.
  CHECK(info.stats.reordered == 0);
  CHECK(info.stats.seed_components == 3);  // bulk and the two putamina
  CHECK(info.stats.complex_cells == m.tets.size());
  // Every vertex is used and the order is canonical (sorted coordinates).
  CHECK(std::is_sorted(m.points.begin(), m.points.end()));
  const vsdm::MeshValidation v = validate(m, {});
  CHECK(v.used_vertices == m.points.size());
}

TEST_CASE("phantom: deterministic per seed, different across seeds", "[phantom][mesher]") {
  vsdm::PhantomOptions o;
  o.target_tets = 3000;
  const TetMesh a = vsdm::make_phantom(o);
  const TetMesh b = vsdm::make_phantom(o);
  CHECK(a.points == b.points);
  CHECK(a.tets == b.tets);
  CHECK(a.labels == b.labels);
  o.seed = 2;
  const TetMesh c = vsdm::make_phantom(o);
  CHECK(c.points != a.points);
  check_mappable(c, {vsdm::kPhantomLeftPutamen, vsdm::kPhantomRightPutamen});
}

TEST_CASE("phantom: the size grows the mesh, about as asked", "[phantom][mesher]") {
  CHECK(vsdm::phantom_cell_size(5000) > vsdm::phantom_cell_size(900000));
  CHECK(vsdm::phantom_cell_size(861983) == Approx(1.8));
  vsdm::PhantomOptions o;
  o.target_tets = 30000;
  const TetMesh m = vsdm::make_phantom(o);
  CHECK(m.tets.size() > 30000 * 0.7);
  CHECK(m.tets.size() < 30000 * 1.3);
  check_mappable(m, {vsdm::kPhantomLeftPutamen, vsdm::kPhantomRightPutamen});
}

TEST_CASE("mesher: a structure of a few voxels survives (the triangulation is seeded from it)", "[mesher]") {
  LabelImage img = ball_image(32, 13, 1);
  const std::size_t small = paint_ball(img, 20, 15.5, 15.5, 1.5, 5);
  REQUIRE(small < 40);
  vsdm::MesherOptions o;
  o.criteria.facet_size = o.criteria.cell_size = 4;
  o.criteria.facet_distance = 1;
  o.manifold = true;
  vsdm::MesherStats st;
  const TetMesh m = vsdm::mesh_label_image(img, o, &st);
  CHECK(label_set(m) == std::set<std::int32_t>{1, 5});
  CHECK(st.seed_components == 2);
  check_mappable(m, {5});
  // The same image and options: the same mesh.
  const TetMesh again = vsdm::mesh_label_image(img, o);
  CHECK(again.points == m.points);
  CHECK(again.tets == m.tets);
  // A finer size for a structure: many more of its tets.
  LabelImage big = ball_image(40, 17, 1);
  paint_ball(big, 26, 19.5, 19.5, 6, 5);
  vsdm::MesherOptions coarse = o;
  coarse.criteria.facet_size = coarse.criteria.cell_size = 6;
  coarse.criteria.facet_distance = 1.5;
  vsdm::MesherOptions fine = coarse;
  fine.label_sizes = {{5, 1.5}};
  const TetMesh mc = vsdm::mesh_label_image(big, coarse), mf = vsdm::mesh_label_image(big, fine);
  const auto tets_of = [](const TetMesh& t, std::int32_t l) { return std::count(t.labels.begin(), t.labels.end(), l); };
  CHECK(tets_of(mf, 5) > 3 * tets_of(mc, 5));  // measured 4.4 times (303 -> 1336)
  check_mappable(mf, {5});
  // Image coordinates are in mm, from the origin.
  LabelImage moved = img;
  moved.origin = {100, -50, 0.5};
  const TetMesh mm = vsdm::mesh_label_image(moved, o);
  double xmin = 1e9;
  for (const auto& p : mm.points) xmin = std::min(xmin, p[0]);
  CHECK(xmin > 100 + 15.5 - 13 - 1.5);
  CHECK(xmin < 100 + 15.5 - 13 + 1.5);
}

TEST_CASE("mesher: bad arguments are errors, not crashes", "[mesher]") {
  const LabelImage img = ball_image(8, 3, 1);
  vsdm::MesherOptions o;
  o.criteria.facet_size = 0;
  CHECK_THROWS_AS(vsdm::mesh_label_image(img, o), std::invalid_argument);
  o = {};
  o.criteria.facet_angle = 40;  // Mesh_3 may not terminate above 30 degrees
  CHECK_THROWS_AS(vsdm::mesh_label_image(img, o), std::invalid_argument);
  o = {};
  o.label_sizes = {{1, -1.0}};
  CHECK_THROWS_AS(vsdm::mesh_label_image(img, o), std::invalid_argument);
  LabelImage broken = img;
  broken.labels.pop_back();
  CHECK_THROWS_AS(vsdm::mesh_label_image(broken, {}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::mesh_label_function({}, {vsdm::Point3{0, 0, 0}, vsdm::Point3{1, 1, 1}}, img, {}),
                  std::invalid_argument);
  const vsdm::LabelFunction f = [](const vsdm::Point3&) { return 1; };
  CHECK_THROWS_AS(vsdm::mesh_label_function(f, {vsdm::Point3{0, 0, 0}, vsdm::Point3{1, 0, 1}}, img, {}),
                  std::invalid_argument);
}

TEST_CASE("organ model: repaired synthetic organs come out mappable with their labels", "[organ][mesher]") {
  // A blob with a cavity, a stray component and a handle-free inner body.
  LabelImage img = vsdm::make_label_image(44, 34, 34);
  paint_ball(img, 16, 16.5, 16.5, 13, 3);
  paint_ball(img, 16, 16.5, 16.5, 3, 0);      // cavity
  paint_ball(img, 38, 16.5, 16.5, 2.5, 3);    // second component
  paint_ball(img, 22, 16.5, 16.5, 3.5, 12);   // inner structure
  vsdm::OrganModelOptions o;
  o.spec.inner = {{12}};
  o.size = 4;
  const vsdm::OrganModel m = vsdm::build_organ_model(img, o, "synthetic.inr");
  CHECK(m.manifold);
  CHECK(label_set(m.mesh) == std::set<std::int32_t>{1, 12});
  check_mappable(m.mesh, {12});
  std::set<std::string> actions;
  for (const auto& s : m.prepared.steps) actions.insert(s.action);
  CHECK(actions == std::set<std::string>{"largest_component", "fill_cavities"});
  const vsdm::OrganModel again = vsdm::build_organ_model(img, o, "synthetic.inr");
  CHECK(again.mesh.points == m.mesh.points);
  CHECK(again.mesh.tets == m.mesh.tets);
  CHECK(again.mesh.labels == m.mesh.labels);

  // A structure touching the outside: found, not mappable as it is;
  // --detach-inner makes it mappable.
  LabelImage t = ball_image(30, 11, 3);
  paint_ball(t, 14.5 + 9, 14.5, 14.5, 4, 7);
  vsdm::OrganModelOptions to;
  to.spec.inner = {{7}};
  to.size = 3;
  const vsdm::OrganModel raw = vsdm::build_organ_model(t, to, "touch.inr");
  CHECK_FALSE(raw.manifold);
  const vsdm::MeshValidation rv = validate(raw.mesh, {7});
  REQUIRE(rv.structures.size() == 1);
  CHECK(rv.structures[0].touches_outer);
  CHECK_FALSE(rv.mappable_to_ball());
  to.repair.detach_inner = true;
  const vsdm::OrganModel fixed = vsdm::build_organ_model(t, to, "touch.inr");
  CHECK(fixed.manifold);
  check_mappable(fixed.mesh, {7});
}

TEST_CASE("organ model: every requested label must be in the mesh", "[organ][mesher]") {
  // The structure fills the organ: no bulk is left to mesh.
  const LabelImage img = ball_image(20, 7, 12);
  vsdm::OrganModelOptions o;
  o.spec.inner = {{12}};
  o.size = 3;
  try {
    vsdm::build_organ_model(img, o, "full.inr");
    FAIL("no error");
  } catch (const vsdm::OrganDataError& e) {
    CHECK(std::string(e.what()) ==
          "the bulk (label 1) is missing from the mesh: the internal structures fill the organ");
  }
  // Even a structure of one voxel is meshed (and so found): the seeding
  // puts points on its surface.
  LabelImage one = ball_image(30, 12, 1);
  one.labels[one.index(20, 14, 14)] = 7;
  o.spec.inner = {{7}};
  o.size = 6;
  const vsdm::OrganModel m = vsdm::build_organ_model(one, o, "one.inr");
  CHECK(label_set(m.mesh) == std::set<std::int32_t>{1, 7});
}

TEST_CASE("organ model: the real data, at a coarse size", "[organ][mesher][data]") {
  SECTION("brain_seg with both putamina") {
    const LabelImage img = vsdm::read_label_image(shared_data("brain_seg.inr.gz"));
    vsdm::OrganModelOptions o;
    o.spec.inner = {{12}, {51}};
    o.size = 6;
    const vsdm::OrganModel m = vsdm::build_organ_model(img, o, "brain_seg.inr.gz");
    CHECK(m.prepared.organ_before.components == 3);
    CHECK(m.prepared.organ_after.is_ball());
    CHECK(label_set(m.mesh) == std::set<std::int32_t>{1, 12, 51});
    check_mappable(m.mesh, {12, 51});
  }
  SECTION("liver, organ label 255") {
    const LabelImage img = vsdm::read_label_image(shared_data("liver.inr.gz"));
    vsdm::OrganModelOptions o;
    o.spec.organ = {255};
    o.size = 8;
    const vsdm::OrganModel m = vsdm::build_organ_model(img, o, "liver.inr.gz");
    CHECK(m.prepared.organ_input_voxels == 3160496);
    CHECK(m.prepared.steps.empty());
    CHECK(label_set(m.mesh) == std::set<std::int32_t>{1});
    check_mappable(m.mesh, {});
  }
}
