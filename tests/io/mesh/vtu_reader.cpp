// Tests for io/mesh/vtu_reader.h (and io/mesh/vtu_data_array.h): files that
// meshio and VTK wrote (tests/io/mesh/fixtures/, with what meshio and VTK's
// own reader found in them), vsdm's own writer read back, and bad input.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "io/common/base64.h"
#include "io/common/parse_error.h"
#include "io/common/zlib_stream.h"
#include "io/mesh/mesh_io.h"
#include "io/mesh/vtu_reader.h"
#include "io/mesh/vtu_writer.h"
#include "kernel/generate/cube_mesh.h"
#include "tests/io/mesh/fixture_meshes.h"
#include "tests/io/mesh/read_info_helpers.h"

using Catch::Matchers::Contains;
using vsdm::ParseError;
using vsdm::read_vtu;
using vsdm::TetMesh;
using vsdm::test::has_note;
using vsdm::test::require_same_mesh;
using vsdm::test::replace;

namespace {

ParseError vtu_error(const std::string& text) {
  try {
    read_vtu(text, "bad.vtu");
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("read_vtu accepted:\n" << text.substr(0, 2000));
  throw std::logic_error("unreachable");
}

void require_vtu_error(const std::string& text, std::size_t line, const std::string& part) {
  const ParseError e = vtu_error(text);
  INFO(e.what());
  CHECK(e.file() == "bad.vtu");
  CHECK(e.line() == line);
  CHECK_THAT(e.message(), Contains(part));
}

// A one-piece ASCII file: 5 points, cells as given, and the cell arrays.
std::string ascii_vtu(const std::string& connectivity, const std::string& offsets, const std::string& types,
                      std::size_t cells, const std::string& cell_data = "", const std::string& points =
                      "0 0 0  1 0 0  0 1 0  0 0 1  1 1 1") {
  return "<?xml version=\"1.0\"?>\n"                                                          // 1
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"   // 2
         "<UnstructuredGrid>\n"                                                               // 3
         "<Piece NumberOfPoints=\"5\" NumberOfCells=\"" + std::to_string(cells) + "\">\n"      // 4
         "<Points>\n"                                                                         // 5
         "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" + points +  // 6
         "</DataArray>\n"
         "</Points>\n"                                                                        // 7
         "<Cells>\n"                                                                          // 8
         "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" + connectivity + "</DataArray>\n"  // 9
         "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" + offsets + "</DataArray>\n"  // 10
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" + types + "</DataArray>\n"  // 11
         "</Cells>\n"                                                                         // 12
         "<CellData>\n" + cell_data +                                                         // 13
         "</CellData>\n"
         "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

const std::string kTwoTets = "0 1 2 3  1 2 3 4";

std::string cell_array(const std::string& name, const std::string& type, const std::string& values,
                       const std::string& extra = "") {
  return "<DataArray type=\"" + type + "\" Name=\"" + name + "\"" + extra + " format=\"ascii\">" + values +
         "</DataArray>\n";
}

}  // namespace

TEST_CASE("vtu: every fixture written by meshio and VTK reads as they read it, bit for bit", "[vtu]") {
  struct Case {
    const char* file;
    const char* data_note;  ///< part of the "data:" note
  };
  const Case cases[] = {
      {"meshio_ascii.vtu", "data: ascii"},
      {"meshio_binary.vtu", "data: inline base64, UInt32 headers, little endian"},
      {"meshio_binary_u64.vtu", "data: inline base64, UInt64 headers"},
      {"meshio_zlib.vtu", "data: inline base64, zlib, UInt32 headers"},
      {"meshio_zlib_u64_f32_i32.vtu", "data: inline base64, zlib, UInt64 headers"},
      {"vtk_appended_raw.vtu", "data: appended raw, UInt64 headers, little endian"},
      {"vtk_appended_raw_zlib.vtu", "data: appended raw, zlib, UInt32 headers"},
      {"vtk_appended_base64.vtu", "data: appended base64, UInt32 headers"},
      {"vtk_appended_base64_zlib_be.vtu", "data: appended base64, zlib, UInt64 headers, big endian"},
      {"vtk_binary_zlib_be.vtu", "data: inline base64, zlib, UInt32 headers, big endian"},
      {"vtk_ascii.vtu", "data: ascii"},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    vsdm::ReadInfo info;
    const TetMesh m = vsdm::read_mesh(vsdm::test::mesh_fixture_path(c.file), &info);
    require_same_mesh(m, vsdm::test::expected_fixture_mesh(c.file));
    CHECK(info.format == vsdm::MeshFormat::Vtu);
    CHECK(has_note(info, c.data_note));
    // The physical surface's 4 triangles are read past.
    CHECK(has_note(info, "skipped 4 cells of dimension 0-2 (4 triangle)"));
    const bool vtk = std::string(c.file).rfind("vtk_", 0) == 0;
    // meshio names the label gmsh:physical (gmsh:geometrical is an integer
    // array too, ranked below it); the VTK files call it Label.
    CHECK(has_note(info, vtk ? "label: cell array 'Label' (Int32)" : "label: cell array 'gmsh:physical'"));
  }
  // The fixture has two labelled volumes.
  const TetMesh m = vsdm::test::expected_fixture_mesh("vtk_appended_raw.vtu");
  CHECK(std::count(m.labels.begin(), m.labels.end(), 7) > 0);
  CHECK(std::count(m.labels.begin(), m.labels.end(), 12) > 0);
  CHECK(m.labels.size() == 48);
}

TEST_CASE("vtu: vsdm's own writer reads back bit for bit", "[vtu]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  o.jitter = 0.2;
  TetMesh m = vsdm::make_cube_mesh(o);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-1e-3, 1e-3);
  for (auto& p : m.points)
    for (double& x : p) x += d(rng) * x + 1e-300;  // digits everywhere, and tiny numbers
  for (std::size_t t = 0; t < m.labels.size(); ++t) m.labels[t] = static_cast<std::int32_t>(t % 3) - 1;
  vsdm::MeshFields fields;
  fields.cell_fields.push_back({"e_angle", std::vector<double>(m.tets.size(), 0.25)});
  fields.point_int_fields.push_back({"class", std::vector<std::int32_t>(m.points.size(), 2)});
  for (const bool binary : {true, false}) {
    INFO("binary " << binary);
    vsdm::ReadInfo info;
    const TetMesh back = read_vtu(vsdm::write_vtu_string(m, fields, binary), "own.vtu", &info);
    require_same_mesh(back, m);
    CHECK(has_note(info, "label: cell array 'label' (Int32)"));
  }
}

TEST_CASE("vtu: the label array is chosen by name, else the first integer array", "[vtu]") {
  const auto labels_of = [](const std::string& cell_data, vsdm::ReadInfo* info = nullptr) {
    return read_vtu(ascii_vtu(kTwoTets, "4 8", "10 10", 2, cell_data), "t.vtu", info).labels;
  };
  using L = std::vector<std::int32_t>;
  CHECK(labels_of(cell_array("gmsh:geometrical", "Int32", "5 6") + cell_array("gmsh:physical", "Int32", "7 8")) ==
        L{7, 8});
  CHECK(labels_of(cell_array("gmsh:physical", "Int32", "7 8") + cell_array("label", "Int32", "1 2")) == L{1, 2});
  CHECK(labels_of(cell_array("MeshDomain", "Int32", "3 4")) == L{3, 4});
  CHECK(labels_of(cell_array("medit:ref", "Float64", "3 4")) == L{3, 4});  // integral reals under a label name
  CHECK(labels_of(cell_array("quality", "Float64", "0.5 0.25") + cell_array("anything", "Int16", "-2 9")) == L{-2, 9});
  vsdm::ReadInfo info;
  CHECK(labels_of(cell_array("ref", "Float32", "1.5 2") + cell_array("zone", "UInt8", "4 5"), &info) == L{4, 5});
  CHECK(has_note(info, "cell array 'ref' has non-integral values: not used as label"));
  vsdm::ReadInfo none;
  CHECK(labels_of(cell_array("quality", "Float64", "0.5 0.25"), &none) == L{0, 0});
  CHECK(has_note(none, "no label array: all tets labelled 0"));
  vsdm::ReadInfo vec;
  CHECK(labels_of(cell_array("label", "Int32", "1 2 3 4", " NumberOfComponents=\"2\""), &vec) == L{0, 0});
  CHECK(has_note(vec, "cell array 'label' has 2 components: not used as label"));
}

TEST_CASE("vtu: cells other than tets", "[vtu]") {
  // A triangle and a vertex are read past; the tet keeps its place in the id order.
  vsdm::ReadInfo info;
  const TetMesh m = read_vtu(ascii_vtu("0 1 2  4  0 1 2 3", "3 4 8", "5 1 10", 3,
                                       cell_array("label", "Int32", "9 9 5")),
                             "t.vtu", &info);
  REQUIRE(m.tets.size() == 1);
  CHECK(m.tets[0] == vsdm::Tet{0, 1, 2, 3});
  CHECK(m.labels[0] == 5);
  CHECK(has_note(info, "skipped 2 cells of dimension 0-2 (1 vertex, 1 triangle)"));
  // Another volume cell is an error naming it.
  require_vtu_error(ascii_vtu("0 1 2 3 4 0 1 2", "8", "12", 1), 11,
                    "unsupported 3D cell type 12 (hexahedron) at cell 0");
  require_vtu_error(ascii_vtu("0 1 2 3 4 0", "6", "13", 1), 11, "(wedge)");
  require_vtu_error(ascii_vtu("0 1 2 3 4", "5", "10", 1), 11, "cell 0 is a tetra (10) with 5 points; expected 4");
  require_vtu_error(ascii_vtu("0 1 2", "3", "5", 1), 3, "expected at least one tetra cell, found 1 cells");
  require_vtu_error(ascii_vtu(kTwoTets, "4 8", "10 99", 2), 11, "expected a VTK cell type, found 99");
}

TEST_CASE("vtu: bad input gets an error with the file and the line", "[vtu]") {
  require_vtu_error("not xml", 1, "expected well-formed XML");
  require_vtu_error("<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid>", 1, "expected well-formed XML");
  require_vtu_error("<Mesh/>", 1, "expected the root element <VTKFile>");
  require_vtu_error("<VTKFile type=\"PolyData\"/>", 1, "found type=\"PolyData\"");
  require_vtu_error("<VTKFile type=\"PUnstructuredGrid\"/>", 1, "a parallel .pvtu index");
  require_vtu_error("<!DOCTYPE x [<!ENTITY a \"aaaa\">]>\n<VTKFile/>", 1, "no document type declaration");
  require_vtu_error(replace(ascii_vtu(kTwoTets, "4 8", "10 10", 2), "byte_order=\"LittleEndian\"",
                            "compressor=\"vtkLZMADataCompressor\""),
                    2, "expected compressor=\"vtkZLibDataCompressor\"");
  require_vtu_error(replace(ascii_vtu(kTwoTets, "4 8", "10 10", 2), "NumberOfPoints=\"5\"", "NumberOfPoints=\"-5\""),
                    4, "expected NumberOfPoints to be a count");
  // Values: counts, types, ranges.
  require_vtu_error(ascii_vtu(kTwoTets, "4 8", "10 10", 2, "", "0 0 0  1 0 0  0 1 0  0 0 1  1 1"), 6,
                    "DataArray '': expected 15 values, found 14");
  require_vtu_error(ascii_vtu(kTwoTets, "4 8", "10 10", 2, "", "0 0 0  1 0 0  0 1 0  0 0 1  1 1 nan"), 6,
                    "expected finite coordinates, found NaN in point 4");
  require_vtu_error(ascii_vtu(kTwoTets, "4 8", "10 10", 2, "", "0 0 0  1 0 0  0 1 0  0 0 1  1 1 x"), 6,
                    "expected value 14 to be a number, found 'x'");
  require_vtu_error(ascii_vtu("0 1 2 3  1 2 3 5", "4 8", "10 10", 2), 9,
                    "expected point indices in [0, 5), found 5 in cell 1");
  require_vtu_error(ascii_vtu(kTwoTets, "8 4", "10 10", 2), 10, "expected offsets that never decrease");
  require_vtu_error(ascii_vtu(kTwoTets, "4 8", "10 300", 2), 11, "to be an integer of type UInt8, found '300'");
  require_vtu_error(ascii_vtu(kTwoTets, "4 8", "10 10", 2, cell_array("label", "Int64", "1 3000000000")), 14,
                    "expected labels in the int32 range, found 3000000000 for cell 1");
  require_vtu_error(replace(ascii_vtu(kTwoTets, "4 8", "10 10", 2), "type=\"Int64\" Name=\"offsets\"",
                            "type=\"Float32\" Name=\"offsets\""),
                    10, "expected an integer type for the offsets array, found Float32");
  require_vtu_error(replace(ascii_vtu(kTwoTets, "4 8", "10 10", 2), " NumberOfComponents=\"3\"", ""), 6,
                    "NumberOfComponents=\"3\", found none");
  require_vtu_error(replace(ascii_vtu(kTwoTets, "4 8", "10 10", 2), "<Points>", "<Points/><Points>"), 5,
                    "expected one <Points> in the piece, found a second");
  require_vtu_error(replace(ascii_vtu(kTwoTets, "4 8", "10 10", 2), "Name=\"types\"", "Name=\"typ\""), 8,
                    "missing 'types'");
}

namespace {

// An inline-binary file built from raw little-endian bytes, uncompressed
// (one base64 stream, UInt32 header) or zlib-compressed in blocks.
std::string le_bytes(const std::vector<double>& v) {
  std::string s(v.size() * 8, '\0');
  std::memcpy(s.data(), v.data(), s.size());  // the test host is little endian (x86-64)
  return s;
}
std::string le_bytes(const std::vector<std::int64_t>& v) {
  std::string s(v.size() * 8, '\0');
  std::memcpy(s.data(), v.data(), s.size());
  return s;
}
std::string u32(std::uint32_t w) { return std::string(reinterpret_cast<const char*>(&w), 4); }

std::string b64(const std::string& s) { return vsdm::base64_encode(s.data(), s.size()); }

std::string plain(const std::string& data) { return b64(u32(static_cast<std::uint32_t>(data.size())) + data); }

// zlib in blocks of block_size bytes, header and blocks as two streams.
std::string zlib_blocks(const std::string& data, std::size_t block_size) {
  std::vector<std::string> blocks;
  for (std::size_t i = 0; i < data.size(); i += block_size)
    blocks.push_back(vsdm::deflate_zlib(std::string_view(data).substr(i, block_size)));
  std::string header = u32(static_cast<std::uint32_t>(blocks.size())) + u32(static_cast<std::uint32_t>(block_size)) +
                       u32(static_cast<std::uint32_t>(data.size() % block_size));
  std::string joined;
  for (const std::string& b : blocks) {
    header += u32(static_cast<std::uint32_t>(b.size()));
    joined += b;
  }
  return b64(header) + b64(joined);
}

struct Arrays {
  std::string points, connectivity, offsets, types;  // element contents (base64)
};

std::string binary_vtu(const Arrays& a, bool zlib) {
  return std::string("<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\"") +
         (zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") + ">\n"  // 1
         "<UnstructuredGrid><Piece NumberOfPoints=\"5\" NumberOfCells=\"2\">\n"  // 2
         "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"binary\">" + a.points +
         "</DataArray></Points>\n"  // 3
         "<Cells>\n"  // 4
         "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"binary\">" + a.connectivity + "</DataArray>\n"  // 5
         "<DataArray type=\"Int64\" Name=\"offsets\" format=\"binary\">" + a.offsets + "</DataArray>\n"  // 6
         "<DataArray type=\"Int64\" Name=\"types\" format=\"binary\">" + a.types + "</DataArray>\n"  // 7
         "</Cells></Piece></UnstructuredGrid></VTKFile>\n";
}

const std::vector<double> kPoints = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.1, 0.2, 0.3};
const std::vector<std::int64_t> kConn = {0, 1, 2, 3, 1, 2, 3, 4};

}  // namespace

TEST_CASE("vtu: binary data, plain and zlib in blocks, and what lies about its size", "[vtu]") {
  const Arrays plain_arrays{plain(le_bytes(kPoints)), plain(le_bytes(kConn)), plain(le_bytes(std::vector<std::int64_t>{4, 8})),
                            plain(le_bytes(std::vector<std::int64_t>{10, 10}))};
  const TetMesh m = read_vtu(binary_vtu(plain_arrays, false), "p.vtu");
  REQUIRE(m.points.size() == 5);
  CHECK(m.points[4] == vsdm::Point3{0.1, 0.2, 0.3});
  CHECK(m.tets[1] == vsdm::Tet{1, 2, 3, 4});
  // A header base64-encoded on its own (as some writers do) is recognised.
  Arrays separate = plain_arrays;
  separate.points = b64(u32(120)) + b64(le_bytes(kPoints));
  CHECK(read_vtu(binary_vtu(separate, false), "s.vtu").points == m.points);

  // zlib, in blocks of 16 bytes: the points are 8 blocks, the last one partial.
  const Arrays z{zlib_blocks(le_bytes(kPoints), 16), zlib_blocks(le_bytes(kConn), 16),
                 zlib_blocks(le_bytes(std::vector<std::int64_t>{4, 8}), 16),
                 zlib_blocks(le_bytes(std::vector<std::int64_t>{10, 10}), 16)};
  const TetMesh mz = read_vtu(binary_vtu(z, true), "z.vtu");
  CHECK(mz.points == m.points);
  CHECK(mz.tets == m.tets);

  // Sizes that lie.
  Arrays lie = plain_arrays;
  lie.points = b64(u32(128) + le_bytes(kPoints));
  require_vtu_error(binary_vtu(lie, false), 3, "its header announces 128 bytes, expected 120 bytes (15 values of Float64)");
  lie.points = plain(le_bytes(kPoints)).substr(0, 40);
  require_vtu_error(binary_vtu(lie, false), 3, "DataArray ''");
  Arrays zlie = z;
  // 9 blocks of 16 bytes: 144 bytes, not 120.
  zlie.points = zlib_blocks(le_bytes(kPoints) + std::string(24, '\0'), 16);
  require_vtu_error(binary_vtu(zlie, true), 3, "its compression header announces 144 bytes, expected 120 bytes");

  // A block that does not inflate: a compressed byte changed.
  std::string pts = le_bytes(kPoints);
  std::string block = vsdm::deflate_zlib(pts);
  block[block.size() / 2] = static_cast<char>(block[block.size() / 2] ^ 0x55);
  Arrays bad = z;
  bad.points = b64(u32(1) + u32(120) + u32(0) + u32(static_cast<std::uint32_t>(block.size()))) + b64(block);
  require_vtu_error(binary_vtu(bad, true), 3, "compressed block 1 of 1");
  // A block that inflates to fewer bytes than announced.
  bad.points = b64(u32(1) + u32(128) + u32(0) + u32(static_cast<std::uint32_t>(vsdm::deflate_zlib(pts).size()))) +
               b64(vsdm::deflate_zlib(pts));
  require_vtu_error(binary_vtu(bad, true), 3, "announces 128 bytes, expected 120");
  bad.points = b64(u32(2) + u32(64) + u32(56) + u32(static_cast<std::uint32_t>(vsdm::deflate_zlib(pts.substr(0, 60)).size())) +
                   u32(static_cast<std::uint32_t>(vsdm::deflate_zlib(pts.substr(60)).size()))) +
               b64(vsdm::deflate_zlib(pts.substr(0, 60)) + vsdm::deflate_zlib(pts.substr(60)));
  require_vtu_error(binary_vtu(bad, true), 3, "compressed block 1 of 2 (");
  // More blocks than the data can hold.
  bad.points = b64(u32(1000000) + u32(16) + u32(0));
  require_vtu_error(binary_vtu(bad, true), 3, "announces 1000000 blocks");
  // Not base64.
  bad.points = "AAAA%%%%";
  require_vtu_error(binary_vtu(bad, false), 3, "expected base64 data");
}

namespace {

// The appended-raw fixture that VTK wrote, with one of its texts replaced.
std::string vtk_raw_fixture() { return vsdm::test::mesh_fixture_bytes("vtk_appended_raw.vtu"); }

std::string cut_at(const std::string& s, const std::string& marker, std::size_t extra) {
  const std::size_t at = s.find(marker);
  REQUIRE(at != std::string::npos);
  return s.substr(0, at + marker.size() + extra);
}

std::size_t line_of(const std::string& s, const std::string& part) {
  const std::size_t at = s.find(part);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<std::size_t>(std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

}  // namespace

TEST_CASE("vtu: appended data that VTK wrote, then broken", "[vtu]") {
  const std::string good = vtk_raw_fixture();
  REQUIRE_NOTHROW(read_vtu(good, "bad.vtu"));
  const std::size_t points_line = line_of(good, "Name=\"Points\"");

  // A wrong offset: the points' offset moved by 8 bytes reads a header
  // that does not announce the points' size.
  const std::size_t at = good.find("offset=\"", good.find("Name=\"Points\""));
  const std::size_t end = good.find('"', at + 8);
  const std::uint64_t offset = std::stoull(good.substr(at + 8, end - at - 8));
  std::string moved = good;
  moved.replace(at + 8, end - at - 8, std::to_string(offset + 8));
  require_vtu_error(moved, points_line, "DataArray 'Points' (offset " + std::to_string(offset + 8) + "): its header announces");
  // An offset beyond the end of the appended data.
  moved = good;
  moved.replace(at + 8, end - at - 8, "999999");
  require_vtu_error(moved, points_line, "its offset 999999 is beyond the end of the appended data");
  // An offset that is another array's (the point data 'distance' is 23
  // Float32, the cell array 'quality' 52 Float64: the label's offset moved
  // onto 'quality' announces 416 bytes, not 208).
  const std::size_t label_line = line_of(good, "Name=\"Label\"");
  const std::size_t lat = good.find("offset=\"", good.find("Name=\"Label\""));
  const std::size_t lend = good.find('"', lat + 8);
  const std::size_t qat = good.find("offset=\"", good.find("Name=\"quality\""));
  const std::string qoff = good.substr(qat + 8, good.find('"', qat + 8) - qat - 8);
  moved = good;
  moved.replace(lat + 8, lend - lat - 8, qoff);
  require_vtu_error(moved, label_line, "DataArray 'Label' (offset " + qoff + "): its header announces 416 bytes");

  // A truncated appended section.
  require_vtu_error(cut_at(good, "<AppendedData encoding=\"raw\">\n   _", 700), line_of(good, "<AppendedData"),
                    "truncated appended section");
  require_vtu_error(cut_at(good, "<AppendedData encoding=\"raw\">", 0), line_of(good, "<AppendedData"),
                    "expected '_' to start the appended data");
  // A section cut short but closed: the last array runs past its end.
  const std::size_t data_end = good.rfind("</AppendedData>");
  std::string short_section = good.substr(0, data_end - 40) + good.substr(data_end);
  require_vtu_error(short_section, line_of(good, "Name=\"types\""), "its header announces 52 bytes, more than the data holds (15 bytes left)");
  // No appended section at all.
  require_vtu_error(good.substr(0, good.find("  <AppendedData")) + "</VTKFile>\n", points_line,
                    "format=\"appended\", but the file has no <AppendedData> section");
}

TEST_CASE("vtu: zlib blocks that VTK wrote, then corrupted", "[vtu]") {
  const std::string good = vsdm::test::mesh_fixture_bytes("vtk_appended_raw_zlib.vtu");
  REQUIRE_NOTHROW(read_vtu(good, "bad.vtu"));
  // The points are the 4th array; their blocks follow their header. Change
  // a byte in the middle of the section taken by the points.
  const std::size_t at = good.find("offset=\"", good.find("Name=\"Points\""));
  const std::uint64_t points_offset = std::stoull(good.substr(at + 8, good.find('"', at + 8) - at - 8));
  const std::size_t cat = good.find("offset=\"", good.find("Name=\"connectivity\""));
  const std::uint64_t next_offset = std::stoull(good.substr(cat + 8, good.find('"', cat + 8) - cat - 8));
  const std::size_t data = good.find('_', good.find("<AppendedData")) + 1;
  std::string bad = good;
  const std::size_t victim = data + (points_offset + next_offset) / 2;
  bad[victim] = static_cast<char>(bad[victim] ^ 0xff);
  require_vtu_error(bad, line_of(good, "Name=\"Points\""), "DataArray 'Points' (offset " + std::to_string(points_offset) +
                                                              "): compressed block");
}
