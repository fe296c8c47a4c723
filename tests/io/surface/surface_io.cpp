// io/surface/surface_io.h: OFF, OBJ and STL (ASCII and binary) readers and writers:
// valid files, exact welding of STL vertices, each kind of malformed file
// with its expected error, and bit-exact round trips.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "io/common/parse_error.h"
#include "io/surface/surface_io.h"

using vsdm::ParseError;
using vsdm::Point3;
using vsdm::SurfaceMesh;
using vsdm::Triangle;

namespace {

// A tetrahedron's surface, outward, its vertices numbered in order of first
// appearance in the triangles (as STL reading numbers them).
SurfaceMesh tetra() {
  SurfaceMesh m;
  m.points = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {2, 1, 3}};
  return m;
}

const std::vector<Triangle> kParsedTriangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

template <typename Read>
ParseError error_of(Read&& read) {
  try {
    read();
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("no ParseError");
  return ParseError("", 0, "");
}

void put_u32(std::string& s, std::uint32_t u) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((u >> (8 * i)) & 0xff);
}
void put_f32(std::string& s, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(s, u);
}

std::string binary_stl(const std::vector<std::array<float, 9>>& facets, std::uint32_t count_field) {
  std::string s(80, ' ');
  put_u32(s, count_field);
  for (const auto& f : facets) {
    for (int i = 0; i < 3; ++i) put_f32(s, 0.0f);
    for (const float x : f) put_f32(s, x);
    s += std::string(2, '\0');
  }
  return s;
}

}  // namespace

TEST_CASE("OFF: valid files, comments, colours", "[surface_io]") {
  const SurfaceMesh m = vsdm::read_off(
      "OFF\n# a comment\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1.5e-1\n3 0 2 1\n3 0 1 3 255 0 0\n3 0 3 2\n3 1 2 3 0.5 0.5 "
      "0.5 1\n",
      "t.off");
  REQUIRE(m.points.size() == 4);
  CHECK(m.points[3][2] == 0.15);
  CHECK(m.triangles == kParsedTriangles);
  // Counts on the header line.
  CHECK(vsdm::read_off("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "h.off").triangles.size() == 1);
}

TEST_CASE("OFF: malformed files give file:line: expected ..., found ...", "[surface_io]") {
  struct Case {
    std::string text;
    std::size_t line;
    std::string contains;
  };
  const std::vector<Case> cases = {
      {"", 1, "expected 'OFF', found end of file"},
      {"COFF\n3 1 0\n", 1, "expected 'OFF' (plain ASCII OFF), found 'COFF'"},
      {"OFF BINARY\n", 1, "binary OFF is not supported"},
      {"OFF\n3 x 0\n", 2, "expected face count in [0, 2147483647], found 'x'"},
      {"OFF\n-3 1 0\n", 2, "expected vertex count in [0, 2147483647], found '-3'"},
      {"OFF\n1000000000 1 0\n0 0 0\n", 2, "vertex count 1000000000 exceeds what the remaining"},
      {"OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", 4, "expected z coordinate, found end of line"},
      {"OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", 4, "expected finite z coordinate, found 'nan'"},
      {"OFF\n3 1 0\n0 0 0 7\n1 0 0\n0 1 0\n3 0 1 2\n", 3, "expected end of line after a vertex's three coordinates, found '7'"},
      {"OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n", 7, "expected 3 (a triangle: mSDM needs triangle faces), found 4"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 6, "expected a vertex index in [0, 2], found 3"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", 6, "expected a vertex index in [0, 2], found -1"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n", 6, "expected a triangle with three distinct vertices, found '0 1 1'"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", 6, "expected vertex index, found end of"},
      {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 5, "face count 2 exceeds what the remaining 9 bytes"},
      {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n          \n", 8, "expected vertex count of a face, found end of file"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", 7, "expected end of file after 1 faces, found '3'"},
      {"OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", 5, "the file has no triangle"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1 2 3 4 5\n", 6, "expected end of line after a face's colour"},
  };
  for (const Case& c : cases) {
    const ParseError e = error_of([&] { vsdm::read_off(c.text, "bad.off"); });
    INFO(c.text << "\n-> " << e.what());
    CHECK(e.file() == "bad.off");
    CHECK(e.line() == c.line);
    CHECK(e.message().find(c.contains) != std::string::npos);
  }
}

TEST_CASE("OBJ: valid files with the usual statements", "[surface_io]") {
  vsdm::SurfaceReadInfo info;
  const SurfaceMesh m = vsdm::read_obj(
      "# exported\nmtllib x.mtl\no tet\nv 0 0 0\nv 1 0 0 1\nv 0 1 0 0.5 0.5 0.5\nv 0 0 1\nvn 0 0 1\nvt 0 0\n"
      "g side\nusemtl red\ns off\nf 1 3 2\nf 1/1 2/1 4/1\nf 1//1 4//1 3//1\nf -3/1/1 -2/1/1 -1/1/1\nl 1 2\n",
      "t.obj", &info);
  CHECK(m.points.size() == 4);
  CHECK(m.triangles == kParsedTriangles);
  CHECK(info.notes.size() == 3);
  // A face may name a vertex defined later.
  CHECK(vsdm::read_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "fwd.obj").triangles.size() == 1);
}

TEST_CASE("OBJ: malformed files", "[surface_io]") {
  struct Case {
    std::string text;
    std::size_t line;
    std::string contains;
  };
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::vector<Case> cases = {
      {"", 1, "the file has no triangle"},
      {v3, 3, "the file has no triangle"},
      {"v 0 0\n", 1, "expected z coordinate, found end of line"},
      {"v 0 0 inf\n", 1, "expected finite z coordinate, found 'inf'"},
      {"v 0 0 0 2\n", 1, "expected a vertex weight w = 1"},
      {"v 0 0 0 1 1\n", 1, "found five numbers"},
      {"v 0 0 0 1 1 1 1\n", 1, "expected end of line after 'v x y z'"},
      {v3 + "f 1 2\n", 4, "expected 3 face corners, found 2"},
      {v3 + "v 1 1 0\nf 1 2 3 4\n", 5, "expected a triangle (mSDM needs triangle faces), found a face with more than 3 corners"},
      {v3 + "f 1 2 4\n", 4, "expected a vertex index in [1, 3], found 4"},
      {v3 + "f 0 1 2\n", 4, "expected a vertex index (1-based, or negative relative), found 0"},
      {v3 + "f -4 1 2\n", 4, "expected a relative vertex index in [-3, -1], found -4"},
      {v3 + "f 1 2 2\n", 4, "expected a triangle with three distinct vertices, found '1 2 2'"},
      {v3 + "f 1/x 2 3\n", 4, "expected a face corner 'i', 'i/t', 'i//n' or 'i/t/n', found '1/x'"},
      {v3 + "f 1/2/3/4 2 3\n", 4, "found '1/2/3/4'"},
      {v3 + "f 1// 2 3\n", 4, "found '1//'"},
      {v3 + "f 99999999999 2 3\n", 4, "expected a vertex index in int32 range"},
      {"curv 0 1 1 2\n", 1, "free-form geometry is not supported"},
      {"vx 1 2 3\n", 1, "expected an OBJ statement (v, f, vn, vt, vp, g, o, s, usemtl, mtllib, l, p), found 'vx'"},
  };
  for (const Case& c : cases) {
    const ParseError e = error_of([&] { vsdm::read_obj(c.text, "bad.obj"); });
    INFO(c.text << "\n-> " << e.what());
    CHECK(e.line() == c.line);
    CHECK(e.message().find(c.contains) != std::string::npos);
  }
}

TEST_CASE("STL ASCII: welding, multiple solids, errors", "[surface_io]") {
  const std::string facet =
      "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 0 1 0\n  vertex 1 0 0\n endloop\nendfacet\n";
  vsdm::SurfaceReadInfo info;
  const SurfaceMesh m = vsdm::read_stl(vsdm::write_stl_ascii_string(tetra()), "t.stl", &info);
  CHECK(info.format == vsdm::SurfaceFormat::StlAscii);
  CHECK(m.points == tetra().points);
  CHECK(m.triangles == tetra().triangles);
  REQUIRE(info.notes.size() == 1);
  CHECK(info.notes[0].find("welded 12 STL facet corners into 4 vertices") != std::string::npos);
  // -0 and +0 are the same coordinate; upper-case keywords; two solids.
  const SurfaceMesh w = vsdm::read_stl(
      "SOLID a\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX -0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\nENDLOOP\nENDFACET\nENDSOLID a\n"
      "solid b\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid\n",
      "w.stl");
  CHECK(w.points.size() == 4);
  CHECK(w.triangles[1][0] == 0);

  struct Case {
    std::string text;
    std::size_t line;
    std::string contains;
  };
  const std::vector<Case> cases = {
      {"solid x\nendsolid x\n", 2, "the file has no facet"},
      {"solid x\n" + facet, 9, "expected 'facet' or 'endsolid', found end of file"},
      {"solid x\nfacet normal 0 0\n outer loop\n", 3, "expected normal component, found 'outer'"},
      {"solid x\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 1 0\n vertex 1 1 0\n", 7,
       "expected 'endloop' (STL facets are triangles), found a fourth vertex"},
      {"solid x\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 0 nan\n endloop\n", 6,
       "expected finite vertex coordinate, found 'nan'"},
      {"solid x\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 0 0\n endloop\nendfacet\n",
       2, "expected a facet with three distinct vertices, found two equal vertices"},
      {"solid x\nfacet normal 0 0 1\n loop\n", 3, "expected 'outer', found 'loop'"},
      {"solid x\nfacet\n", 3, "expected 'normal', found end of file"},
      {"hello", 0, "expected an STL file ('solid ...' or an 84-byte binary header), found 5 bytes"},
  };
  for (const Case& c : cases) {
    const ParseError e = error_of([&] { vsdm::read_stl(c.text, "bad.stl"); });
    INFO(c.text << "\n-> " << e.what());
    CHECK(e.line() == c.line);
    CHECK(e.message().find(c.contains) != std::string::npos);
  }
}

TEST_CASE("STL binary: reading, welding, errors", "[surface_io]") {
  const std::vector<std::array<float, 9>> facets = {{0, 0, 0, 0, 1, 0, 1, 0, 0}, {0, 0, 0, 1, 0, 0, 0, 0, 1},
                                                    {0, 0, 0, 0, 0, 1, 0, 1, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
  vsdm::SurfaceReadInfo info;
  const SurfaceMesh m = vsdm::read_stl(binary_stl(facets, 4), "t.stl", &info);
  CHECK(info.format == vsdm::SurfaceFormat::StlBinary);
  CHECK(m.points.size() == 4);
  CHECK(m.triangles.size() == 4);
  CHECK(m.triangles[3] == Triangle{2, 1, 3});
  // A header that starts with "solid" but the exact binary size: binary.
  std::string solid_header = binary_stl(facets, 4);
  solid_header.replace(0, 5, "solid");
  CHECK(vsdm::read_stl(solid_header, "s.stl").triangles.size() == 4);

  const ParseError lying = error_of([&] { vsdm::read_stl(binary_stl(facets, 5), "bad.stl"); });
  CHECK(lying.message().find("expected 84 + 50 x 5 = 334 bytes for a binary STL file announcing 5 triangles, found 284") !=
        std::string::npos);
  const ParseError huge = error_of([&] { vsdm::read_stl(binary_stl(facets, 0xffffffffu), "bad.stl"); });
  CHECK(huge.message().find("announcing 4294967295 triangles") != std::string::npos);
  auto with_nan = facets;
  with_nan[2][4] = std::numeric_limits<float>::quiet_NaN();
  const ParseError nan = error_of([&] { vsdm::read_stl(binary_stl(with_nan, 4), "bad.stl"); });
  CHECK(nan.message() == "triangle 2 (byte 184): expected a finite vertex coordinate, found nan");
  auto repeated = facets;
  repeated[1] = {0, 0, 0, 1, 0, 0, 1, 0, 0};
  const ParseError rep = error_of([&] { vsdm::read_stl(binary_stl(repeated, 4), "bad.stl"); });
  CHECK(rep.message().find("triangle 1 (byte 134): expected three distinct vertices") != std::string::npos);
  const ParseError empty = error_of([&] { vsdm::read_stl(binary_stl({}, 0), "bad.stl"); });
  CHECK(empty.message().find("no triangle") != std::string::npos);
}

TEST_CASE("surface writers read back bit for bit", "[surface_io]") {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  SurfaceMesh m = tetra();
  for (Point3& p : m.points)
    for (double& x : p) x = u(gen) * std::pow(10.0, static_cast<int>(gen() % 20) - 10);
  m.points[0][0] = 5e-324;
  m.points[1][1] = -0.0;
  m.points[2][2] = 1.7976931348623157e308;
  const SurfaceMesh off = vsdm::read_off(vsdm::write_off_string(m), "r.off");
  const SurfaceMesh obj = vsdm::read_obj(vsdm::write_obj_string(m), "r.obj");
  const SurfaceMesh stl = vsdm::read_stl(vsdm::write_stl_ascii_string(m), "r.stl");
  for (const SurfaceMesh* back : {&off, &obj, &stl}) {
    REQUIRE(back->points.size() == m.points.size());
    CHECK(std::memcmp(back->points.data(), m.points.data(), m.points.size() * sizeof(Point3)) == 0);
    CHECK(back->triangles == m.triangles);
  }
  // Binary STL is float32: exact only for float32 coordinates.
  const SurfaceMesh f = vsdm::read_stl(vsdm::write_stl_binary_string(tetra()), "r.stl");
  CHECK(f.points == tetra().points);
  CHECK(f.triangles == tetra().triangles);
  CHECK(vsdm::is_surface_path("a/B.OFF"));
  CHECK_FALSE(vsdm::is_surface_path("a.mesh"));
}
