// Tests for io/image/mgh_image.h: FreeSurfer MGH files nibabel wrote, broken
// field by field.

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <string>

#include "io/common/parse_error.h"
#include "io/image/mgh_image.h"
#include "tests/io/image/fixture_images.h"

using Catch::Matchers::Contains;
using vsdm::ParseError;

namespace {

std::string mgh() { return vsdm::test::image_fixture_bytes("freesurfer_int16.mgh"); }

void put_be(std::string& s, std::size_t at, std::uint32_t w, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) s[at + i] = static_cast<char>((w >> (8 * (n - 1 - i))) & 0xff);
}

std::string with_be(std::size_t at, std::uint32_t w, std::size_t n = 4) {
  std::string s = mgh();
  put_be(s, at, w, n);
  return s;
}

std::string mgh_error(const std::string& bytes) {
  try {
    vsdm::parse_mgh(bytes, "bad.mgh");
  } catch (const ParseError& e) {
    CHECK(e.file() == "bad.mgh");
    return e.message();
  }
  FAIL("parse_mgh accepted the file");
  return {};
}

}  // namespace

TEST_CASE("MGH: the header is checked", "[mgh]") {
  vsdm::MghInfo info;
  const vsdm::LabelImage img = vsdm::parse_mgh(mgh(), "good.mgh", &info);
  CHECK(img.labels == vsdm::test::expected_fixture_image("freesurfer_int16.mgh").labels);
  CHECK(info.type == vsdm::VoxelType::Int16);
  CHECK_THAT(mgh_error(mgh().substr(0, 100)), Contains("expected a 284-byte MGH header, found 100 bytes"));
  CHECK_THAT(mgh_error(with_be(0, 2)), Contains("expected MGH version 1 (big endian), found 2"));
  CHECK_THAT(mgh_error(with_be(0, 0x01000000u)), Contains("expected MGH version 1"));
  CHECK_THAT(mgh_error(with_be(4, 0)), Contains("expected the width in 1..65535, found 0"));
  CHECK_THAT(mgh_error(with_be(16, 3)), Contains("expected one frame, found 3"));
  CHECK_THAT(mgh_error(with_be(20, 2)), Contains("expected an MGH voxel type 0 (uchar), 1 (int), 3 (float) or 4 (short), found 2"));
  CHECK_THAT(mgh_error(with_be(30, 0)), Contains("expected voxel size 0 > 0, found 0"));
  CHECK_THAT(mgh_error(mgh().substr(0, 284 + 100)), Contains("expected 420 bytes of voxel data after the header (7 x 6 x 5 int16), found 100"));
  // The optional footer after the voxels is allowed.
  CHECK_NOTHROW(vsdm::parse_mgh(mgh() + std::string(20, '\0'), "footer.mgh"));
  // A singular direction matrix.
  std::string flat = mgh();
  for (std::size_t k = 0; k < 9; ++k) put_be(flat, 42 + 4 * k, 0, 4);
  CHECK_THAT(mgh_error(flat), Contains("expected a usable vox2ras"));
}

TEST_CASE("MGH: goodRASFlag 0 means FreeSurfer's default frame", "[mgh]") {
  std::string s = with_be(28, 0, 2);
  // Garbage in the geometry fields must not matter then.
  for (std::size_t at = 30; at < 90; ++at) s[at] = static_cast<char>(0xff);
  vsdm::MghInfo info;
  const vsdm::LabelImage img = vsdm::parse_mgh(s, "d.mgh", &info);
  CHECK_FALSE(info.good_ras);
  REQUIRE(info.notes.size() == 1);
  // FreeSurfer's conformed LIA frame (x -> Left, y -> Inferior, z ->
  // Anterior), 1 mm, voxel (7, 6, 5) / 2 at 0.
  const vsdm::Affine3 want{{{-1, 0, 0, 3.5}, {0, 0, -1, 2.5}, {0, 1, 0, -3}}};
  CHECK(img.affine == want);
}
