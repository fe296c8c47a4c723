// Tests for io/image/nifti_image.h: headers nibabel wrote, broken field by
// field, and the NIfTI-2 writer read back bit for bit.

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>

#include "io/common/parse_error.h"
#include "io/common/zlib_stream.h"
#include "io/image/nifti_image.h"
#include "tests/io/image/fixture_images.h"

using Catch::Matchers::Contains;
using vsdm::ParseError;

namespace {

// The NIfTI-1 fixture nibabel wrote (little endian, qform only, int16).
std::string qform_file() { return vsdm::test::image_fixture_bytes("nifti1_qform_flipped.nii"); }

void put_le(std::string& s, std::size_t at, std::uint64_t w, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) s[at + i] = static_cast<char>((w >> (8 * i)) & 0xff);
}
void put_f32(std::string& s, std::size_t at, float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, 4);
  put_le(s, at, u, 4);
}

std::string nifti_error(const std::string& bytes) {
  try {
    vsdm::parse_nifti(bytes, "bad.nii");
  } catch (const ParseError& e) {
    CHECK(e.file() == "bad.nii");
    CHECK(e.line() == 0);
    return e.message();
  }
  FAIL("parse_nifti accepted the file");
  return {};
}

std::string with_i16(std::size_t at, std::int16_t v) {
  std::string s = qform_file();
  put_le(s, at, static_cast<std::uint16_t>(v), 2);
  return s;
}

std::string with_f32(std::size_t at, float v) {
  std::string s = qform_file();
  put_f32(s, at, v);
  return s;
}

}  // namespace

TEST_CASE("NIfTI: each header field that matters is checked", "[nifti]") {
  REQUIRE_NOTHROW(vsdm::parse_nifti(qform_file(), "good.nii"));
  std::string s = qform_file();
  put_le(s, 0, 349, 4);
  CHECK_THAT(nifti_error(s), Contains("expected a NIfTI-1 or Analyze 7.5 header (sizeof_hdr 348) or a NIfTI-2 header "
                                      "(540), found sizeof_hdr 349"));
  CHECK_THAT(nifti_error(qform_file().substr(0, 200)), Contains("expected a 348-byte header, found 200 bytes"));
  // dim: 40 + 2 d.
  CHECK_THAT(nifti_error(with_i16(40, 8)), Contains("expected dim[0] (the number of dimensions) in 1..7, found 8"));
  CHECK_THAT(nifti_error(with_i16(42, 0)), Contains("expected dim[1] in 1..65535, found 0"));
  CHECK_THAT(nifti_error(with_i16(44, -3)), Contains("expected dim[2] in 1..65535, found -3"));
  {
    std::string four = with_i16(40, 4);
    put_le(four, 48, 3, 2);
    CHECK_THAT(nifti_error(four), Contains("expected one 3D volume (dim[4] = 1), found dim[4] = 3"));
  }
  CHECK_THAT(nifti_error(with_i16(42, 8)),  // 8 x 6 x 5 int16 need 480 bytes, the file has 420
             Contains("expected 480 bytes of voxel data at vox_offset 352 (8 x 6 x 5 int16), found 420 (truncated?)"));
  CHECK_THAT(nifti_error(qform_file() + "xx"), Contains("expected 420 bytes of voxel data at vox_offset 352 (7 x 6 x 5 "
                                                        "int16), found 422"));
  // datatype 70, bitpix 72.
  CHECK_THAT(nifti_error(with_i16(70, 32)), Contains("found datatype 32 (complex64)"));
  CHECK_THAT(nifti_error(with_i16(70, 128)), Contains("found datatype 128 (RGB24)"));
  CHECK_THAT(nifti_error(with_i16(70, 3)), Contains("found datatype 3"));
  CHECK_THAT(nifti_error(with_i16(72, 8)), Contains("expected bitpix 16 for datatype 4 (int16), found 8"));
  // vox_offset 108.
  CHECK_THAT(nifti_error(with_f32(108, 100)), Contains("expected vox_offset to be a whole number >= 352"));
  CHECK_THAT(nifti_error(with_f32(108, 352.5f)), Contains("found 352.5"));
  CHECK_THAT(nifti_error(with_f32(108, 368)), Contains("at vox_offset 368 (7 x 6 x 5 int16), found 404"));
  // The qform: pixdim (76 + 4 d) and the quaternion (256, 260, 264).
  CHECK_THAT(nifti_error(with_f32(80, 0)), Contains("expected pixdim[1] > 0 (the qform scales by it), found 0"));
  {
    std::string q = with_f32(256, 0.9f);
    put_f32(q, 260, 0.9f);
    CHECK_THAT(nifti_error(q), Contains("expected a qform quaternion (quatern_b, quatern_c, quatern_d) of norm at most 1"));
  }
  // The sform (code 254, rows 280..): a singular one is refused.
  {
    std::string z = with_i16(254, 1);
    for (std::size_t k = 0; k < 12; ++k) put_f32(z, 280 + 4 * k, 0);
    CHECK_THAT(nifti_error(z), Contains("expected a usable voxel-to-world affine, found: the voxel-to-world affine is singular"));
  }
  // The magic says which kind.
  {
    std::string pair = qform_file();
    pair.replace(344, 4, std::string("ni1\0", 4));
    CHECK_THAT(nifti_error(pair), Contains("found a pair header: its voxels are in a separate .img file"));
    CHECK_THROWS_WITH(vsdm::parse_nifti_pair(qform_file(), "", "a.hdr", "a.img"), Contains("read it as .nii"));
  }
  // NIfTI-2: the magic after sizeof_hdr 540.
  std::string n2 = vsdm::gunzip(vsdm::test::image_fixture_bytes("nifti2_be.nii.gz"), "n2");
  REQUIRE_NOTHROW(vsdm::parse_nifti(n2, "good.nii"));
  n2[5] = 'x';
  CHECK_THAT(nifti_error(n2), Contains("expected the NIfTI-2 magic"));
}

TEST_CASE("NIfTI: scl_slope and scl_inter, and what they cannot make a label", "[nifti]") {
  // The fixture stores 0 1 3 5 with slope 2, inter -1: labels -1 1 5 9.
  const vsdm::LabelImage img = vsdm::parse_nifti(vsdm::test::image_fixture_bytes("nifti1_scaled.nii"), "s.nii");
  CHECK(img.labels == vsdm::test::expected_fixture_image("nifti1_scaled.nii").labels);
  std::string half = vsdm::test::image_fixture_bytes("nifti1_scaled.nii");
  put_f32(half, 112, 0.5f);
  try {
    vsdm::parse_nifti(half, "half.nii");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK_THAT(e.message(), Contains("voxel (1, 0, 0) holds 5 scaled to 1.5 (scl_slope 0.5, scl_inter -1): a label image needs "
                                     "whole-number labels in int32 range (int16)"));
  }
  // scl_slope 0 means no scaling.
  std::string none = vsdm::test::image_fixture_bytes("nifti1_scaled.nii");
  put_f32(none, 112, 0);
  const vsdm::LabelImage raw = vsdm::parse_nifti(none, "raw.nii");
  for (std::size_t v = 0; v < img.size(); ++v) CHECK(img.labels[v] == 2 * raw.labels[v] - 1);
}

TEST_CASE("NIfTI: the NIfTI-2 writer reads back bit for bit", "[nifti]") {
  for (const char* f : {"nifti1_sform_oblique.nii.gz", "nifti1_qform_flipped.nii", "nifti2_be.nii.gz", "analyze.hdr",
                        "freesurfer.mgz"}) {
    INFO(f);
    std::string bytes = vsdm::test::image_fixture_bytes(f);
    if (vsdm::is_gzip(bytes)) bytes = vsdm::gunzip(bytes, f);
    vsdm::LabelImage img;
    const vsdm::LabelImage want = vsdm::test::expected_fixture_image(f);
    img = want;
    vsdm::set_world_affine(img, want.affine);
    const vsdm::LabelImage back = vsdm::parse_nifti(vsdm::nifti2_string(img), "back.nii");
    CHECK(back.labels == img.labels);
    CHECK(back.affine == img.affine);
    CHECK(back.spacing == img.spacing);
    CHECK(back.origin == img.origin);
  }
  // Random labels of every width, random affines.
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    vsdm::LabelImage img = vsdm::make_label_image(1 + static_cast<std::int64_t>(rng() % 5),
                                                  1 + static_cast<std::int64_t>(rng() % 4), 1 + static_cast<std::int64_t>(rng() % 3));
    const std::int64_t range = trial % 3 == 0 ? 200 : trial % 3 == 1 ? 30000 : 2000000000;
    for (std::int32_t& l : img.labels) l = static_cast<std::int32_t>(static_cast<std::int64_t>(rng() % (2 * range)) - range / 2);
    vsdm::Affine3 a{};
    std::uniform_real_distribution<double> u(-2, 2);
    for (auto& row : a)
      for (double& x : row) x = u(rng);
    vsdm::set_world_affine(img, a);
    const vsdm::LabelImage back = vsdm::parse_nifti(vsdm::nifti2_string(img), "r.nii");
    CHECK(back.labels == img.labels);
    CHECK(back.affine == img.affine);
  }
}
