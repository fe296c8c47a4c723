// io/image/label_image.h: INR round trips (plain and gzip), every voxel type, the
// bad-input catalogue with its exact messages, and the real liver image.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/shared_data.h"

#include "io/common/file_util.h"
#include "io/image/label_image.h"
#include "io/common/parse_error.h"
#include "io/common/zlib_stream.h"
#include "tests/support/temp_dir.h"

using vsdm::LabelImage;
using vsdm::ParseError;

using vsdm::test::shared_data;

namespace {

// A header as CGAL writes it: fields, padding, "##}" at the end of a
// 256-byte block.
std::string header(const std::string& fields) {
  std::string h = "#INRIMAGE-4#{\n" + fields;
  const std::size_t total = (h.size() + 4 + 255) / 256 * 256;
  h.append(total - 4 - h.size(), '\n');
  return h + "##}\n";
}

ParseError error_of(const std::string& bytes) {
  try {
    vsdm::parse_inr(bytes, "bad.inr");
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("no ParseError");
  return ParseError("", 0, "");
}

LabelImage sample(std::int32_t lo, std::int32_t hi) {
  LabelImage img = vsdm::make_label_image(5, 4, 3, {0.5, 0.75, 1.25}, {-10.5, 3.0, 0.1});
  for (std::size_t v = 0; v < img.labels.size(); ++v)
    img.labels[v] = lo + static_cast<std::int32_t>((static_cast<std::int64_t>(v) * 7919) % (std::int64_t(hi) - lo + 1));
  img.labels[0] = lo;
  img.labels[1] = hi;
  return img;
}

}  // namespace

TEST_CASE("INR: round trips choose the smallest type and keep every bit", "[inr]") {
  struct Case {
    std::int32_t lo, hi;
    const char* type;
    int bits;
  };
  const Case cases[] = {{0, 255, "unsigned fixed", 8},       {0, 65535, "unsigned fixed", 16},
                        {-128, 127, "signed fixed", 8},      {-32768, 32767, "signed fixed", 16},
                        {-2147483647 - 1, 2147483647, "signed fixed", 32}, {0, 70000, "signed fixed", 32}};
  for (const Case& c : cases) {
    const LabelImage img = sample(c.lo, c.hi);
    const std::string bytes = vsdm::inr_string(img);
    CHECK(bytes.find("##}\n") % 256 == 252);
    vsdm::InrInfo info;
    const LabelImage back = vsdm::parse_inr(bytes, "rt.inr", &info);
    CHECK(info.type == c.type);
    CHECK(info.bits == c.bits);
    CHECK(info.header_bytes == 256);
    CHECK(info.notes.empty());
    CHECK(back.nx == 5);
    CHECK(back.ny == 4);
    CHECK(back.nz == 3);
    CHECK(back.spacing == img.spacing);
    CHECK(back.origin == img.origin);
    CHECK(back.labels == img.labels);
  }
}

TEST_CASE("INR: gzip files read back, recognised by content not name", "[inr]") {
  const vsdm::test::TempDir dir;
  const LabelImage img = sample(0, 300);
  const std::string gz = dir / "a.inr.gz";
  vsdm::write_label_image(gz, img);
  const std::string raw = vsdm::read_file(gz);
  REQUIRE(raw.size() > 2);
  CHECK(static_cast<unsigned char>(raw[0]) == 0x1f);
  vsdm::InrInfo info;
  CHECK(vsdm::read_label_image(gz, &info).labels == img.labels);
  CHECK(info.gzip);
  // The same bytes under a plain name, and a plain file under a .gz-less name.
  const std::string renamed = dir / "b.inr";
  vsdm::write_file_atomic(renamed, raw);
  CHECK(vsdm::read_label_image(renamed).labels == img.labels);
  vsdm::write_label_image(renamed, img);
  vsdm::InrInfo plain;
  CHECK(vsdm::read_label_image(renamed, &plain).labels == img.labels);
  CHECK_FALSE(plain.gzip);
}

TEST_CASE("INR: big-endian words, floats holding whole numbers, origin fields", "[inr]") {
  // 16-bit big endian: 0x0102 = 258, 0xff00 = 65280.
  std::string b = header("XDIM=2\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=16 bits\nCPU=sun\nTX=-2.5\nTZ=7\n"
                         "XO=3\nRX=0\nRY=0.5\nCOLOR=red\n#a comment\n");
  b += std::string("\x01\x02\xff\x00", 4);
  vsdm::InrInfo be;
  const LabelImage img = vsdm::parse_inr(b, "be.inr", &be);
  CHECK(be.big_endian);
  CHECK(be.notes == std::vector<std::string>{
                        "RY=0.5 (line 12) ignored: the rotation is not applied, voxels are at origin + index * spacing",
                        "unknown header field 'COLOR' (line 13) ignored"});
  CHECK(img.labels == std::vector<std::int32_t>{258, 65280});
  CHECK(img.origin == std::array<double, 3>{-2.5, 0.0, 7.0});
  CHECK(img.spacing == std::array<double, 3>{1.0, 1.0, 1.0});

  std::string f = header("XDIM=3\nYDIM=1\nZDIM=1\nTYPE=float\nPIXSIZE=32 bits\nCPU=decm\n");
  const float vals[3] = {0.0f, 12.0f, -51.0f};
  f.append(reinterpret_cast<const char*>(vals), sizeof vals);
  CHECK(vsdm::parse_inr(f, "f.inr").labels == std::vector<std::int32_t>{0, 12, -51});
  const float half[3] = {0.0f, 0.5f, 1.0f};
  std::string g = f.substr(0, f.size() - sizeof vals);
  g.append(reinterpret_cast<const char*>(half), sizeof half);
  CHECK(error_of(g).message() ==
        "voxel (1, 0, 0) holds 0.5: a label image needs whole-number labels in int32 range (TYPE=float)");

  // A header that is not a multiple of 256 bytes is read, with a note.
  const std::string shortest = "#INRIMAGE-4#{\nXDIM=1\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n##}\n*";
  vsdm::InrInfo info;
  CHECK(vsdm::parse_inr(shortest, "s.inr", &info).labels == std::vector<std::int32_t>{42});
  REQUIRE(info.notes.size() == 1);
  CHECK(info.notes[0] == "the header is 74 bytes long, not a multiple of 256 (read as written)");
}

TEST_CASE("INR: the bad-input catalogue, each with its line and message", "[inr]") {
  struct Bad {
    std::string bytes;
    std::size_t line;
    std::string message;
  };
  const std::string voxels(1000, '\0');
  constexpr std::size_t kEndLine = 999999;  // the "##}" line
  const auto with = [](const std::string& fields) { return header(fields); };
  const std::string base = "XDIM=10\nYDIM=10\nZDIM=10\nTYPE=unsigned fixed\nPIXSIZE=8 bits\nCPU=decm\n";
  const Bad cases[] = {
      {"", 1, "expected '#INRIMAGE-4#{' (an INR label image), found end of file"},
      {"P5\n10 10\n", 1,
       "expected '#INRIMAGE-4#{' (an INR label image), found 'P5'"},
      {"#INRIMAGE-4#{\nXDIM=10\n", 2, "expected a line '##}' ending the header, found end of file"},
      {with("XDIM=ten\n") + voxels, 2, "expected a whole number in [1, 65535] for XDIM, found 'ten'"},
      {with("XDIM=0\n") + voxels, 2, "expected a whole number in [1, 65535] for XDIM, found '0'"},
      {with("XDIM=70000\n") + voxels, 2, "expected a whole number in [1, 65535] for XDIM, found '70000'"},
      {with("XDIM=10\nYDIM=10\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n") + voxels, kEndLine,
       "expected a field ZDIM= before the end of the header"},
      {with(base + "VDIM=3\n") + voxels, 8,
       "expected VDIM=1 (one label per voxel), found VDIM=3: vector images are not label images"},
      {with("XDIM=10\nYDIM=10\nZDIM=10\nTYPE=complex\nPIXSIZE=8 bits\n") + voxels, 5,
       "expected TYPE=unsigned fixed, signed fixed or float, found 'complex'"},
      {with("XDIM=10\nYDIM=10\nZDIM=10\nTYPE=unsigned fixed\nPIXSIZE=12 bits\n") + voxels, 6,
       "expected PIXSIZE=8, 16, 32 or 64 bits, found '12 bits'"},
      {with("XDIM=10\nYDIM=10\nZDIM=10\nTYPE=float\nPIXSIZE=8 bits\n") + voxels, 6,
       "expected PIXSIZE=32 bits or 64 bits for TYPE=float, found '8 bits'"},
      {with("XDIM=10\nYDIM=10\nZDIM=10\nTYPE=unsigned fixed\nPIXSIZE=8 bits\nCPU=vax\n") + voxels, 7,
       "expected CPU=decm, alpha, pc (little endian), sun or sgi (big endian), found 'vax'"},
      {with("XDIM=10\nYDIM=10\nZDIM=5\nTYPE=unsigned fixed\nPIXSIZE=16 bits\n") + voxels, kEndLine,
       "expected a field CPU= (the byte order of the 16-bit voxels)"},
      {with(base + "VX=-1\n") + voxels, 8, "expected a positive number (mm) for VX, found '-1'"},
      {with(base + "VY=nan\n") + voxels, 8, "expected a positive number (mm) for VY, found 'nan'"},
      {with(base + "TZ=inf\n") + voxels, 8, "expected a finite number (mm) for TZ, found 'inf'"},
      {with(base + "XDIM=10\n") + voxels, 8, "XDIM is given twice (lines 2 and 8)"},
      {with(base + "just words\n") + voxels, 8, "expected a header field KEY=VALUE or '##}', found 'just words'"},
      // Lying sizes: the header announces more (or fewer) voxels than follow.
      {with(base) + voxels.substr(1), 0,
       "expected 1000 bytes of voxel data after the 256-byte header (10 x 10 x 10 voxels of 8 bits), found 999 "
       "(truncated?)"},
      {with(base) + voxels + "x", 0,
       "expected 1000 bytes of voxel data after the 256-byte header (10 x 10 x 10 voxels of 8 bits), found 1001"},
      {with("XDIM=65535\nYDIM=65535\nZDIM=65535\nTYPE=unsigned fixed\nPIXSIZE=64 bits\nCPU=decm\n"), 0,
       "expected 2251696736043000 bytes of voxel data after the 256-byte header (65535 x 65535 x 65535 voxels of 64 "
       "bits), found 0 (truncated?)"},
      {with("XDIM=1\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=32 bits\nCPU=decm\n") + std::string(4, '\xff'), 0,
       "voxel (0, 0, 0) holds 4294967295 (unsigned fixed 32 bits), outside the int32 range of labels"},
  };
  for (const Bad& b : cases) {
    const ParseError e = error_of(b.bytes);
    INFO(b.message);
    CHECK(e.file() == "bad.inr");
    if (b.line == kEndLine) {
      // The line of "##}", after the padding.
      const std::size_t at = b.bytes.find("##}");
      CHECK(e.line() == 1 + static_cast<std::size_t>(std::count(b.bytes.begin(), b.bytes.begin() + at, '\n')));
      CHECK(e.line() > 100);
    } else {
      CHECK(e.line() == b.line);
    }
    CHECK(e.message() == b.message);
  }
}

TEST_CASE("INR: unreadable files and broken gzip", "[inr]") {
  try {
    vsdm::read_label_image("/nonexistent/brain.inr.gz");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(e.line() == 0);
    CHECK(e.message() == "cannot open: No such file or directory");
  }
  // A truncated .inr.gz file (the gzip cases are in tests/io/common/zlib_stream.cpp).
  const std::string gz = vsdm::gzip(vsdm::inr_string(sample(0, 9)));
  const vsdm::test::TempDir dir;
  const std::string half = dir / "half.inr.gz";
  vsdm::write_file_atomic(half, gz.substr(0, gz.size() / 2));
  try {
    vsdm::read_label_image(half);
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(e.what() == half + ": expected more gzip data, found end of file (truncated .gz)");
  }
}

TEST_CASE("INR: the real liver image (CGAL's data) has the documented grid and label counts", "[inr][data]") {
  vsdm::InrInfo info;
  const LabelImage img = vsdm::read_label_image(shared_data("liver.inr.gz"), &info);
  CHECK(info.gzip);
  CHECK(info.type == "unsigned fixed");
  CHECK(info.bits == 8);
  CHECK(img.nx == 438);
  CHECK(img.ny == 353);
  CHECK(img.nz == 165);
  CHECK(img.spacing[0] == 0.617188);
  CHECK(img.spacing[2] == 1.33333);
  std::size_t n0 = 0, n84 = 0, n85 = 0, n127 = 0, n255 = 0, other = 0;
  for (std::int32_t l : img.labels) {
    if (l == 0) ++n0;
    else if (l == 84) ++n84;
    else if (l == 85) ++n85;
    else if (l == 127) ++n127;
    else if (l == 255) ++n255;
    else ++other;
  }
  // data/SOURCES.md
  CHECK(n0 == 22019024);
  CHECK(n84 == 2);
  CHECK(n85 == 17702);
  CHECK(n127 == 314086);
  CHECK(n255 == 3160496);
  CHECK(other == 0);
}
