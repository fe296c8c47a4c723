// io/organ/organ_image.h: the organ preparation on small label images made
// here: the label convention, the repairs, contacts, errors.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/label_images.h"

#include "io/organ/organ_image.h"
#include "io/image/label_image.h"

using vsdm::LabelImage;

using vsdm::test::ball_image;
using vsdm::test::paint_ball;

namespace {

std::size_t count_label(const LabelImage& img, std::int32_t l) {
  return static_cast<std::size_t>(std::count(img.labels.begin(), img.labels.end(), l));
}

// Voxels of `label` with a face neighbour labelled `other` (brute force; the
// grid border counts as 0).
std::size_t face_contacts(const LabelImage& img, std::int32_t label, std::int32_t other) {
  std::size_t n = 0;
  const std::int64_t off[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (std::int64_t k = 0; k < img.nz; ++k)
    for (std::int64_t j = 0; j < img.ny; ++j)
      for (std::int64_t i = 0; i < img.nx; ++i) {
        if (img.at(i, j, k) != label) continue;
        bool hit = false;
        for (const auto& o : off) {
          const std::int64_t a = i + o[0], b = j + o[1], c = k + o[2];
          const bool inside = a >= 0 && b >= 0 && c >= 0 && a < img.nx && b < img.ny && c < img.nz;
          const std::int32_t l = inside ? img.at(a, b, c) : 0;
          if (l == other) hit = true;
        }
        n += hit;
      }
  return n;
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("organ: a blob with a cavity is filled and relabelled to the bulk", "[repair][organ]") {
  LabelImage img = ball_image(28, 9, 5);
  const std::size_t cavity = paint_ball(img, 13.5, 13.5, 13.5, 3, 0);
  REQUIRE(cavity > 0);
  img.origin = {-3.5, 10.0, 0.25};
  img.spacing = {1.0, 1.0, 1.0};
  const std::size_t organ = count_label(img, 5);
  vsdm::OrganSpec spec;
  const vsdm::OrganImage r = vsdm::prepare_organ_image(img, spec, {}, "blob.inr");
  CHECK(r.organ_input_voxels == organ);
  CHECK(r.organ_before.cavities == 1);
  CHECK(r.organ_after.is_ball());
  CHECK(r.organ_after.voxels == organ + cavity);
  REQUIRE(r.steps.size() == 1);
  CHECK(r.steps[0].action == "fill_cavities");
  CHECK(r.steps[0].added == cavity);
  CHECK(r.steps[0].message ==
        "organ: filled 1 cavity (" + std::to_string(cavity) + " voxels added to the bulk)");
  CHECK(r.warnings.empty());
  CHECK(count_label(r.image, 1) == organ + cavity);
  CHECK(count_label(r.image, 1) + count_label(r.image, 0) == r.image.size());
  // Cropped to the organ (voxels 5 to 22 along each axis: |i - 13.5| <=
  // sqrt(81 - 2 * 0.25)) plus a margin of 2 on each side.
  CHECK(r.image.nx == 18 + 4);
  CHECK(r.image.ny == 18 + 4);
  CHECK(r.image.nz == 18 + 4);
  CHECK(r.offset == std::array<std::int64_t, 3>{3, 3, 3});
  CHECK(r.image.origin == std::array<double, 3>{-0.5, 13.0, 3.25});
  CHECK(r.image.at(2, 11, 11) == 1);  // input voxel (5, 14, 14)
  CHECK(r.image.at(1, 11, 11) == 0);
}

TEST_CASE("organ: of two components the largest is kept", "[repair][organ]") {
  LabelImage img = vsdm::make_label_image(40, 24, 24);
  const std::size_t big = paint_ball(img, 10, 12, 12, 7, 2);
  const std::size_t small = paint_ball(img, 31, 12, 12, 3, 2);
  vsdm::OrganSpec spec;
  spec.organ = {2};
  const vsdm::OrganImage r = vsdm::prepare_organ_image(img, spec, {}, "two.inr");
  CHECK(r.organ_before.components == 2);
  REQUIRE(!r.steps.empty());
  CHECK(r.steps[0].action == "largest_component");
  CHECK(r.steps[0].removed == small);
  CHECK(r.steps[0].message == "organ: kept the largest of 2 components (" + std::to_string(big) +
                                  " voxels), removed " + std::to_string(small) + " voxels");
  CHECK(count_label(r.image, 1) == big);
  CHECK(r.image.nx == 15 + 4);  // the small ball is cropped away
  CHECK(r.organ_after.is_ball());
}

TEST_CASE("organ: structures keep their first label, contacts are found, --detach-inner separates them",
          "[repair][organ]") {
  LabelImage img = ball_image(30, 10, 3);
  // Structure 7 pokes out of the organ; 9 and 11 touch each other inside.
  paint_ball(img, 14.5 + 8, 14.5, 14.5, 4, 7);
  paint_ball(img, 10, 14.5, 14.5, 2.5, 9);
  paint_ball(img, 10, 19, 14.5, 2.5, 11);
  paint_ball(img, 10, 19, 17.5, 1.5, 13);  // overlaps 11: --inner 11,13 is one structure
  const std::size_t out7 = face_contacts(img, 7, 0);
  const std::size_t with11 = face_contacts(img, 9, 11);
  REQUIRE(out7 > 0);
  REQUIRE(with11 > 0);
  vsdm::OrganSpec spec;
  spec.inner = {{7}, {9}, {11, 13}};
  spec.bulk_label = 4;
  const vsdm::OrganImage r = vsdm::prepare_organ_image(img, spec, {}, "touch.inr");
  CHECK(r.structure_labels == std::vector<std::int32_t>{7, 9, 11});
  CHECK(r.input_voxels[2] == count_label(img, 11) + count_label(img, 13));
  CHECK(count_label(r.image, 13) == 0);  // 13 became 11
  CHECK(count_label(r.image, 3) == 0);   // the bulk is 4
  CHECK(count_label(r.image, 4) == count_label(img, 3));
  REQUIRE(r.contacts.size() == 3);
  CHECK(r.contacts[0].touching_outside == out7);
  CHECK(r.contacts[1].touching_outside == 0);
  REQUIRE(r.contacts[1].touching.size() == 1);
  CHECK(r.contacts[1].touching[0].first == 11);
  CHECK(r.contacts[1].touching[0].second == with11);
  CHECK(std::find(r.warnings.begin(), r.warnings.end(),
                  "structure 7 touches the outside of the organ at " + std::to_string(out7) +
                      " voxels: --detach-inner moves them to the bulk") != r.warnings.end());
  CHECK(std::find(r.warnings.begin(), r.warnings.end(),
                  "structure 9 touches structure 11 at " + std::to_string(with11) +
                      " voxels: --detach-inner separates them") != r.warnings.end());

  vsdm::RepairOptions detach;
  detach.detach_inner = true;
  const vsdm::OrganImage d = vsdm::prepare_organ_image(img, spec, detach, "touch.inr");
  for (const auto& c : d.contacts) {
    CHECK(c.touching_outside == 0);
    CHECK(c.touching.empty());
  }
  CHECK(d.warnings.empty());
  std::size_t detached = 0;
  for (const auto& s : d.steps) detached += s.action == "detach";
  CHECK(detached == 3);
  // One layer of bulk now separates 7 from the outside (26-neighbourhood).
  CHECK(face_contacts(d.image, 7, 0) == 0);
  CHECK(face_contacts(d.image, 9, 11) == 0);
}

TEST_CASE("organ: without repairs the facts stay and the warnings say what would fix them", "[repair][organ]") {
  LabelImage img = ball_image(24, 8, 6);
  paint_ball(img, 11.5, 11.5, 11.5, 2, 0);
  vsdm::RepairOptions none;
  none.repair = false;
  const vsdm::OrganImage r = vsdm::prepare_organ_image(img, {}, none, "raw.inr");
  CHECK(r.steps.empty());
  CHECK(r.organ_after.cavities == 1);
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0] ==
        "the organ has 1 component, 1 cavity, 0 tunnels: the repairs (without --no-repair) would keep the largest "
        "component, fill cavities and close tunnels");
}

TEST_CASE("organ: bad requests and impossible models, with their messages", "[repair][organ]") {
  LabelImage img = ball_image(16, 5, 3);
  paint_ball(img, 7.5, 7.5, 7.5, 1.5, 12);
  paint_ball(img, 1, 1, 1, 0.5, 8);  // one stray voxel of 8, outside the organ ball
  const auto prepare = [&](const vsdm::OrganSpec& s) { vsdm::prepare_organ_image(img, s, {}, "x.inr"); };
  const std::string present = "(labels present: 0 (" + std::to_string(count_label(img, 0)) + "), 3 (" +
                              std::to_string(count_label(img, 3)) + "), 8 (1), 12 (" +
                              std::to_string(count_label(img, 12)) + "))";
  vsdm::OrganSpec s;
  s.inner = {{99}};
  CHECK(error_of([&] { prepare(s); }) == "--inner 99: label 99 has no voxel in x.inr " + present);
  s.inner = {{12, 98}};
  CHECK(error_of([&] { prepare(s); }) == "--inner 12,98: label 98 has no voxel in x.inr " + present);
  s.inner = {};
  s.organ = {4};
  CHECK(error_of([&] { prepare(s); }) == "--organ 4: label 4 has no voxel in x.inr " + present);
  s = {};
  s.inner = {{12}};
  s.bulk_label = 12;
  CHECK(error_of([&] { prepare(s); }) ==
        "--bulk-label 12 collides with --inner 12 (an internal structure keeps its first image label, 12); choose "
        "another --bulk-label");
  s = {};
  s.inner = {{12}, {3, 12}};
  CHECK(error_of([&] { prepare(s); }) == "label 12 is in two --inner structures (12 and 3,12)");
  s = {};
  s.bulk_label = 0;
  CHECK(error_of([&] { prepare(s); }) == "--bulk-label 0 is the outside; choose a non-zero bulk label");
  s = {};
  s.inner = {{0}};
  CHECK(error_of([&] { prepare(s); }) == "--inner 0: label 0 is the outside and cannot be an internal structure");
  s = {};
  s.inner = {{8}};  // only in the stray voxel, which the largest component drops
  try {
    prepare(s);
    FAIL("no error");
  } catch (const vsdm::OrganDataError& e) {
    CHECK(std::string(e.what()) ==
          "structure 8: none of its 1 voxels lies in the organ's largest component (try --organ with the labels "
          "around it)");
  }
  try {
    s = {};
    s.inner = {{77}};
    prepare(s);
    FAIL("no error");
  } catch (const vsdm::OrganSpecError&) {
    SUCCEED("a request error is an OrganSpecError");
  }
  const LabelImage empty = vsdm::make_label_image(4, 4, 4);
  CHECK(error_of([&] { vsdm::prepare_organ_image(empty, {}, {}, "empty.inr"); }) ==
        "the organ is empty: empty.inr has no non-zero voxel");
}
