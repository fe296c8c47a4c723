// Tests for io/image/image_io.h: every fixture nibabel wrote reads as nibabel
// reads it (dimensions, labels, and the voxel-to-world affine: bit for bit
// where the file holds the affine's numbers, within float32 rounding where
// nibabel computes it in float32), by magic and by name.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "io/common/file_util.h"
#include "io/common/parse_error.h"
#include "io/common/zlib_stream.h"
#include "io/image/image_io.h"
#include "tests/io/image/fixture_images.h"
#include "tests/support/temp_dir.h"

using Catch::Matchers::Contains;
using vsdm::ParseError;

namespace {

bool has_note(const vsdm::ImageInfo& info, const std::string& part) {
  return std::any_of(info.notes.begin(), info.notes.end(),
                     [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

}  // namespace

TEST_CASE("image: every nibabel fixture reads as nibabel reads it", "[image]") {
  struct Case {
    const char* file;
    const char* format;
    const char* type;
    const char* source;  ///< start of affine_source
    bool exact;          ///< the affine bit for bit (else nibabel's float32 arithmetic)
  };
  const Case cases[] = {
      {"nifti1_sform_oblique.nii.gz", "NIfTI-1", "uint8", "sform (code 2, aligned)", true},
      {"nifti1_qform_flipped.nii", "NIfTI-1", "int16", "qform (code 1, scanner, qfac -1)", false},
      {"nifti1_both.nii", "NIfTI-1", "uint16", "sform (code 4, mni)", true},
      {"nifti1_codes0.nii", "NIfTI-1", "float32", "pixdim (qform_code and sform_code 0", true},
      {"nifti1_scaled.nii", "NIfTI-1", "int16", "sform", true},
      {"nifti2_be.nii.gz", "NIfTI-2", "int32", "sform (code 2, aligned)", true},
      {"nifti1_pair.hdr", "NIfTI-1 pair", "uint8", "qform (code 2, aligned)", false},
      {"nifti1_pair.img", "NIfTI-1 pair", "uint8", "qform (code 2, aligned)", false},
      {"analyze.hdr", "Analyze 7.5", "int16", "pixdim (Analyze 7.5 holds no orientation", true},
      {"freesurfer.mgz", "MGH", "uint8", "vox2ras", false},
      {"freesurfer_int16.mgh", "MGH", "int16", "vox2ras", true},
      {"ball_oblique.nii.gz", "NIfTI-1", "uint8", "sform", true},
      {"ball_flipped.nii.gz", "NIfTI-1", "uint8", "qform", false},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    vsdm::ImageInfo info;
    info.want_sha256 = true;
    const vsdm::LabelImage img = vsdm::read_image(vsdm::test::image_fixture_path(c.file), &info);
    const std::string expected_name = std::string(c.file) == "nifti1_pair.img" ? "nifti1_pair.hdr" : c.file;
    const vsdm::LabelImage want = vsdm::test::expected_fixture_image(expected_name);
    CHECK(info.format == c.format);
    CHECK(info.type == c.type);
    CHECK(info.affine_source.rfind(c.source, 0) == 0);
    CHECK(img.nx == want.nx);
    CHECK(img.ny == want.ny);
    CHECK(img.nz == want.nz);
    CHECK(img.labels == want.labels);
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t k = 0; k < 4; ++k) {
        if (c.exact) CHECK(img.affine[r][k] == want.affine[r][k]);
        else CHECK(std::abs(img.affine[r][k] - want.affine[r][k]) <= 2e-6 * std::max(1.0, std::abs(want.affine[r][k])));
      }
    // The files read, with their digests.
    const bool pair = std::string(c.format).find("pair") != std::string::npos || std::string(c.format) == "Analyze 7.5";
    CHECK(info.files.size() == (pair ? 2u : 1u));
    for (const auto& f : info.files) CHECK(f.sha256.size() == 64);
    CHECK(info.gzip == (std::string(c.file).find(".gz") != std::string::npos || std::string(c.file).find(".mgz") != std::string::npos));
  }
}

TEST_CASE("image: the grid frame Mesh_3 meshes in, and the world frame", "[image]") {
  // A positive diagonal affine is the grid itself: no transform after meshing.
  const vsdm::LabelImage codes0 = vsdm::read_image(vsdm::test::image_fixture_path("nifti1_codes0.nii"));
  CHECK(vsdm::world_is_grid(codes0));
  CHECK(codes0.spacing == std::array<double, 3>{1.5, 2.0, 2.5});
  // An oblique one: spacing = the columns' lengths, origin 0, and
  // grid_to_world(index * spacing) = affine * index.
  const vsdm::LabelImage obl = vsdm::read_image(vsdm::test::image_fixture_path("nifti1_sform_oblique.nii.gz"));
  CHECK_FALSE(vsdm::world_is_grid(obl));
  CHECK(obl.origin == std::array<double, 3>{0, 0, 0});
  CHECK(obl.spacing[0] == Approx(0.9).epsilon(1e-6));
  CHECK(obl.spacing[1] == Approx(1.1).epsilon(1e-6));
  CHECK(obl.spacing[2] == Approx(1.3).epsilon(1e-6));
  const vsdm::Point3 w = vsdm::grid_to_world(obl, {2 * obl.spacing[0], 3 * obl.spacing[1], 4 * obl.spacing[2]});
  for (std::size_t r = 0; r < 3; ++r)
    CHECK(w[r] == Approx(obl.affine[r][0] * 2 + obl.affine[r][1] * 3 + obl.affine[r][2] * 4 + obl.affine[r][3]).margin(1e-12));
  CHECK(vsdm::affine_determinant(obl.affine) > 0);
  CHECK(vsdm::affine_determinant(vsdm::read_image(vsdm::test::image_fixture_path("nifti1_qform_flipped.nii")).affine) <
        0);
  // INR: the grid, with the origin.
  vsdm::LabelImage inr = vsdm::make_label_image(3, 2, 2, {0.5, 1, 2}, {1, 2, 3});
  CHECK(vsdm::world_is_grid(inr));
  CHECK(vsdm::grid_to_world(inr, {1.25, 3, 7}) == vsdm::Point3{1.25, 3, 7});
}

TEST_CASE("image: notes and refusals", "[image]") {
  vsdm::ImageInfo info;
  vsdm::read_image(vsdm::test::image_fixture_path("nifti1_scaled.nii"), &info);
  CHECK(has_note(info, "voxels scaled by scl_slope 2 and scl_inter -1"));
  vsdm::ImageInfo both;
  vsdm::read_image(vsdm::test::image_fixture_path("nifti1_both.nii"), &both);
  CHECK(has_note(both, "the qform (code 1, scanner) is not used"));
  vsdm::ImageInfo be;
  vsdm::read_image(vsdm::test::image_fixture_path("nifti2_be.nii.gz"), &be);
  CHECK(be.big_endian);

  // A fraction is not a label.
  try {
    vsdm::read_image(vsdm::test::image_fixture_path("nifti1_fraction.nii"));
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK_THAT(e.what(), Contains("voxel (3, 2, 1) holds 0.5: a label image needs whole-number labels in int32 range (float32)"));
  }
  const vsdm::test::TempDir dir;
  // A truncated .nii.gz: the gzip stream ends early.
  const std::string gz = vsdm::test::image_fixture_bytes("ball_oblique.nii.gz");
  vsdm::write_file_atomic(dir / "cut.nii.gz", gz.substr(0, gz.size() - 20));
  CHECK_THROWS_WITH(vsdm::read_image(dir / "cut.nii.gz"), Contains("expected more gzip data, found end of file"));
  // A stream that does not inflate.
  std::string bad = gz;
  for (std::size_t i = 20; i < 40; ++i) bad[i] = static_cast<char>(bad[i] ^ 0x33);
  vsdm::write_file_atomic(dir / "bad.nii.gz", bad);
  CHECK_THROWS_WITH(vsdm::read_image(dir / "bad.nii.gz"), Contains("corrupt gzip data"));
  // The voxels of a .nii.gz cut short, the gzip intact.
  const std::string raw = vsdm::gunzip(gz, "x");
  vsdm::write_file_atomic(dir / "short.nii.gz", vsdm::gzip(raw.substr(0, raw.size() - 7)));
  CHECK_THROWS_WITH(vsdm::read_image(dir / "short.nii.gz"),
                    Contains("expected 5832 bytes of voxel data at vox_offset 352 (18 x 18 x 18 uint8), found 5825 (truncated?)"));
  // A pair without its image.
  vsdm::write_file_atomic(dir / "lonely.hdr", vsdm::test::image_fixture_bytes("analyze.hdr"));
  CHECK_THROWS_WITH(vsdm::read_image(dir / "lonely.hdr"), Contains("expected the .img file of this .hdr"));
  // Not an image at all.
  vsdm::write_file_atomic(dir / "notes.txt", "hello");
  CHECK_THROWS_WITH(vsdm::read_image(dir / "notes.txt"), Contains("expected a label image: INR"));
}
