// Tests for io/mesh/vtk_legacy_reader.h and io/mesh/vtk_legacy_writer.h.

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/common/parse_error.h"
#include "io/mesh/vtk_legacy_reader.h"
#include "io/mesh/vtk_legacy_writer.h"
#include "kernel/generate/cube_mesh.h"

namespace {

using vsdm::ParseError;
using vsdm::ReadInfo;
using vsdm::TetMesh;

TetMesh read(const std::string& text, ReadInfo* info = nullptr) {
  return vsdm::read_vtk_legacy(text, "test.vtk", info);
}

/// The ParseError that reading text throws (FAIL if none).
ParseError error_of(const std::string& text) {
  try {
    read(text);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("no ParseError for:\n" << text);
  return ParseError("", 0, "");
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

bool has_note(const ReadInfo& info, const std::string& part) {
  for (const std::string& n : info.notes)
    if (contains(n, part)) return true;
  return false;
}

bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// Two tets sharing the face (0,1,2); 5 points. Line numbers matter below.
const std::string kHeader =
    "# vtk DataFile Version 3.0\n"  // 1
    "two tets\n"                    // 2
    "ASCII\n"                       // 3
    "DATASET UNSTRUCTURED_GRID\n";  // 4
const std::string kPoints =
    "POINTS 5 double\n"         // 5
    "0 0 0\n"                   // 6
    "1 0 0\n"                   // 7
    "0 1 0\n"                   // 8
    "0.1 0.2 0.30000000000000004\n"  // 9
    "-1e-300 5e-324 -0\n";      // 10
const std::string kCells =
    "CELLS 2 10\n"   // 11
    "4 0 1 2 3\n"    // 12
    "4 0 2 1 4\n"    // 13
    "CELL_TYPES 2\n" // 14
    "10\n"           // 15
    "10\n";          // 16
const std::string kLabels =
    "CELL_DATA 2\n"           // 17
    "SCALARS label int 1\n"   // 18
    "LOOKUP_TABLE default\n"  // 19
    "17\n"                    // 20
    "-3\n";                   // 21
const std::string kTwoTets = kHeader + kPoints + kCells + kLabels;

}  // namespace

TEST_CASE("vtk legacy: classic CELLS with a SCALARS label", "[vtk]") {
  ReadInfo info;
  const TetMesh m = read(kTwoTets, &info);
  REQUIRE(m.points.size() == 5);
  CHECK(m.points[3][0] == 0.1);
  CHECK(m.points[3][1] == 0.2);
  CHECK(m.points[3][2] == 0.30000000000000004);
  CHECK(m.points[3][2] != 0.3);
  CHECK(m.points[4][0] == -1e-300);
  CHECK(m.points[4][1] == 5e-324);
  CHECK(m.points[4][2] == 0.0);
  CHECK(std::signbit(m.points[4][2]));
  REQUIRE(m.tets.size() == 2);
  CHECK(m.tets[0] == vsdm::Tet{0, 1, 2, 3});
  CHECK(m.tets[1] == vsdm::Tet{0, 2, 1, 4});
  CHECK(m.labels == std::vector<std::int32_t>{17, -3});
  CHECK(info.format == vsdm::MeshFormat::VtkLegacy);
  CHECK(info.version == "3.0");
  CHECK(has_note(info, "label: cell array SCALARS 'label'"));
  CHECK_FALSE(has_note(info, "no label"));
}

TEST_CASE("vtk legacy: the 5.1 OFFSETS / CONNECTIVITY form with METADATA", "[vtk]") {
  const std::string text =
      "# vtk DataFile Version 5.1\n"
      "vtk output\n"
      "ASCII\n"
      "DATASET UNSTRUCTURED_GRID\n"
      "FIELD FieldData 2\n"
      "TIME 1 1 double\n"
      "2.5\n"
      "names 1 2 string\n"
      "first%20name\n"
      "\n"
      "POINTS 5 float\n"
      "0 0 0 1 0 0 0 1 0\n"
      "0 0 1 1 1 1\n"
      "METADATA\n"
      "INFORMATION 2\n"
      "NAME L2_NORM_RANGE LOCATION vtkDataArray\n"
      "DATA 2 0 1.73205\n"
      "NAME L2_NORM_FINITE_RANGE LOCATION vtkDataArray\n"
      "DATA 2 0 1.73205\n"
      "\n"
      "CELLS 3 8\n"
      "OFFSETS vtktypeint64\n"
      "0 4 8\n"
      "CONNECTIVITY vtktypeint64\n"
      "0 1 2 3\n"
      "1 2 3 4\n"
      "CELL_TYPES 2\n"
      "10\n"
      "10\n"
      "CELL_DATA 2\n"
      "FIELD FieldData 2\n"
      "quality 1 2 double\n"
      "0.5 0.25\n"
      "gmsh:physical 1 2 int\n"
      "4 9\n";
  ReadInfo info;
  const TetMesh m = read(text, &info);
  CHECK(info.version == "5.1");
  REQUIRE(m.points.size() == 5);
  CHECK(m.points[4] == vsdm::Point3{1.0, 1.0, 1.0});
  REQUIRE(m.tets.size() == 2);
  CHECK(m.tets[0] == vsdm::Tet{0, 1, 2, 3});
  CHECK(m.tets[1] == vsdm::Tet{1, 2, 3, 4});
  CHECK(m.labels == std::vector<std::int32_t>{4, 9});
  CHECK(has_note(info, "FIELD array 'gmsh:physical'"));
}

TEST_CASE("vtk legacy: triangles and lines are skipped, labels follow the tets", "[vtk]") {
  const std::string text = kHeader + kPoints +
                           "CELLS 5 21\n"
                           "3 0 1 2\n"
                           "4 0 1 2 3\n"
                           "2 3 4\n"
                           "4 0 2 1 4\n"
                           "3 0 1 3\n"
                           "CELL_TYPES 5\n"
                           "5 10 3 10 5\n"
                           "CELL_DATA 5\n"
                           "SCALARS MaterialID long\n"
                           "100 1 200 2 300\n";
  ReadInfo info;
  const TetMesh m = read(text, &info);
  REQUIRE(m.tets.size() == 2);
  CHECK(m.tets[0] == vsdm::Tet{0, 1, 2, 3});
  CHECK(m.tets[1] == vsdm::Tet{0, 2, 1, 4});
  CHECK(m.labels == std::vector<std::int32_t>{1, 2});
  CHECK(has_note(info, "skipped 3 cells of dimension 0-2 (1 line, 2 triangle)"));
  CHECK(has_note(info, "'MaterialID'"));
}

TEST_CASE("vtk legacy: label choice by name, then the first integer array", "[vtk]") {
  const std::string cells = kHeader + kPoints + kCells;
  SECTION("a label-like name wins over an earlier integer array; 'label' over 'region'") {
    ReadInfo info;
    const TetMesh m = read(cells +
                               "CELL_DATA 2\n"
                               "SCALARS ids int 1\nLOOKUP_TABLE default\n5 6\n"
                               "SCALARS Region float 1\nLOOKUP_TABLE default\n1 2\n"
                               "SCALARS LABEL short 1\nLOOKUP_TABLE default\n7 8\n"
                               "SCALARS subdomain int 1\nLOOKUP_TABLE default\n9 10\n",
                           &info);
    CHECK(m.labels == std::vector<std::int32_t>{7, 8});
    CHECK(has_note(info, "label: cell array SCALARS 'LABEL' (short)"));
  }
  SECTION("a float array named like a label, with integral values, is used") {
    const TetMesh m = read(cells + "CELL_DATA 2\nSCALARS region double\n3.0 -4e0\n");
    CHECK(m.labels == std::vector<std::int32_t>{3, -4});
  }
  SECTION("a float array named like a label with fractions is not, the fallback is") {
    ReadInfo info;
    const TetMesh m = read(cells +
                               "CELL_DATA 2\n"
                               "SCALARS ref double\n0.5 1\n"
                               "FIELD FieldData 1\nblock_id 1 2 unsigned_char\n3 4\n",
                           &info);
    CHECK(m.labels == std::vector<std::int32_t>{3, 4});
    CHECK(has_note(info, "'ref' (double) has non-integral values"));
    CHECK(has_note(info, "label: cell array FIELD array 'block_id' (unsigned_char)"));
  }
  SECTION("unnamed fallback: the first integer one-component array, not a float one") {
    const TetMesh m = read(cells +
                           "CELL_DATA 2\n"
                           "SCALARS volume double 1\nLOOKUP_TABLE default\n1 2\n"
                           "SCALARS pair int 2\nLOOKUP_TABLE default\n1 2 3 4\n"
                           "SCALARS first_int int 1\nLOOKUP_TABLE default\n11 12\n"
                           "SCALARS second_int int 1\nLOOKUP_TABLE default\n13 14\n");
    CHECK(m.labels == std::vector<std::int32_t>{11, 12});
  }
  SECTION("a label with two components is not used") {
    ReadInfo info;
    const TetMesh m = read(cells + "CELL_DATA 2\nSCALARS label int 2\n1 2 3 4\n", &info);
    CHECK(m.labels == std::vector<std::int32_t>{0, 0});
    CHECK(has_note(info, "has 2 components"));
    CHECK(has_note(info, "no label field"));
  }
  SECTION("no cell data at all") {
    ReadInfo info;
    const TetMesh m = read(cells, &info);
    CHECK(m.labels == std::vector<std::int32_t>{0, 0});
    CHECK(has_note(info, "no label field"));
  }
  SECTION("an integer point array is never the label") {
    ReadInfo info;
    const TetMesh m = read(cells + "POINT_DATA 5\nSCALARS label int\n1 2 3 4 5\n", &info);
    CHECK(m.labels == std::vector<std::int32_t>{0, 0});
    CHECK(has_note(info, "no label field"));
  }
}

TEST_CASE("vtk legacy: every attribute kind is skipped by its value count", "[vtk]") {
  // If any count were wrong, the label after them would be misread or the
  // next keyword would be taken for a value.
  const std::string text = kHeader + kPoints + kCells +
                           "POINT_DATA 5\n"
                           "VECTORS v float\n1 2 3 4 5 6 7 8 9 10 11 12 13 14 15\n"
                           "NORMALS n double\n1 0 0 1 0 0 1 0 0 1 0 0 1 0 0\n"
                           "TEXTURE_COORDINATES t 2 float\n0 0 1 1 2 2 3 3 4 4\n"
                           "GLOBAL_IDS g vtkIdType\n0 1 2 3 4\n"
                           "CELL_DATA 2\n"
                           "TENSORS t double\n1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8 9\n"
                           "COLOR_SCALARS c 4\n0 0.5 1 1\n1 1 1 1\n"
                           "lookup_table lut 2\n0 0 0 1\n1 1 1 1\n"
                           "SCALARS rgb float 3\nLOOKUP_TABLE lut\n1 2 3 4 5 6\n"
                           "FIELD f 2\n"
                           "NULL_ARRAY\n"
                           "names 1 2 string\n"
                           "a%20b\n"
                           "c\n"
                           "scalars Label int\nlookup_table default\n21 22\n"
                           "NORMALS nn float\n1 0 0 0 1 0\n";
  const TetMesh m = read(text);
  CHECK(m.labels == std::vector<std::int32_t>{21, 22});
  CHECK(m.tets.size() == 2);
}

TEST_CASE("vtk legacy: keywords are case-insensitive and CRLF is accepted", "[vtk]") {
  std::string text = "# VTK datafile version 4.2\r\nTitle # with a hash\r\nascii\r\ndataset unstructured_grid\r\n"
                     "points 4 Double\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n"
                     "cells 1 5\r\n4 0 1 2 3\r\ncell_types 1\r\n10\r\n"
                     "cell_data 1\r\nscalars Labels int 1\r\nlookup_table default\r\n42\r\n";
  ReadInfo info;
  const TetMesh m = read(text, &info);
  CHECK(info.version == "4.2");
  CHECK(m.points[3] == vsdm::Point3{0.0, 0.0, 1.0});
  CHECK(m.labels == std::vector<std::int32_t>{42});
}

TEST_CASE("vtk legacy: versions 2.0 to 5.1 only", "[vtk]") {
  const std::string body = std::string(kTwoTets).substr(kTwoTets.find('\n'));
  for (const char* v : {"2.0", "3.0", "4.0", "4.2", "5.0", "5.1"}) {
    ReadInfo info;
    read(std::string("# vtk DataFile Version ") + v + body, &info);
    CHECK(info.version == v);
  }
  for (const char* v : {"1.0", "5.2", "6.0", "4", "4.2.1", "x.y"}) {
    const ParseError e = error_of(std::string("# vtk DataFile Version ") + v + body);
    CHECK(e.line() == 1);
    CHECK(contains(e.message(), "a DataFile version from 2.0 to 5.1"));
  }
}

TEST_CASE("vtk legacy: malformed header lines", "[vtk]") {
  SECTION("empty file") {
    const ParseError e = error_of("");
    CHECK(e.line() == 1);
    CHECK(contains(e.message(), "found end of file"));
  }
  SECTION("not a VTK header") {
    const ParseError e = error_of("# gmsh file\n" + kTwoTets.substr(kTwoTets.find('\n') + 1));
    CHECK(e.line() == 1);
    CHECK(contains(e.message(), "expected '# vtk DataFile Version X.Y', found '# gmsh file'"));
  }
  SECTION("BINARY") {
    std::string text = kTwoTets;
    text.replace(text.find("ASCII"), 5, "BINARY");
    const ParseError e = error_of(text);
    CHECK(e.line() == 3);
    CHECK(e.message() == "expected ASCII, found 'BINARY' (binary legacy VTK is not supported)");
    CHECK(e.file() == "test.vtk");
  }
  SECTION("another dataset") {
    std::string text = kTwoTets;
    text.replace(text.find("UNSTRUCTURED_GRID"), 17, "POLYDATA");
    const ParseError e = error_of(text);
    CHECK(e.line() == 4);
    CHECK(contains(e.message(), "expected DATASET UNSTRUCTURED_GRID, found 'POLYDATA'"));
  }
  SECTION("no DATASET") {
    const ParseError e = error_of("# vtk DataFile Version 3.0\nt\nASCII\nPOINTS 0 double\n");
    CHECK(e.line() == 4);
    CHECK(contains(e.message(), "expected 'DATASET', found 'POINTS'"));
  }
}

TEST_CASE("vtk legacy: every truncation of a valid file is an error", "[vtk]") {
  // The only prefixes that are themselves valid: the file without its
  // CELL_DATA arrays (with or without the line "CELL_DATA 2", with or
  // without the last newline) and the file without its last newline.
  const std::size_t no_cell_data = (kHeader + kPoints + kCells).size();
  for (std::size_t n = 0; n < kTwoTets.size(); ++n) {
    if (n == no_cell_data || n == no_cell_data - 1 || n == kTwoTets.size() - 1) continue;
    // "CELL_DATA 2" with no array after it is a valid file too.
    if (n == no_cell_data + 11 || n == no_cell_data + 12) continue;
    INFO("prefix of " << n << " bytes");
    REQUIRE_THROWS_AS(read(kTwoTets.substr(0, n)), ParseError);
  }
  CHECK(read(kTwoTets.substr(0, no_cell_data)).labels == std::vector<std::int32_t>{0, 0});
  CHECK(read(kTwoTets.substr(0, kTwoTets.size() - 1)).labels == std::vector<std::int32_t>{17, -3});

  SECTION("inside POINTS") {
    // (Long enough that the count check lets it through.)
    const ParseError e = error_of(kHeader + "POINTS 2 double\n0.5 0.5 0.5\n1.5 0.5");
    CHECK(e.line() == 7);
    CHECK(contains(e.message(), "expected point coordinate, found end of file"));
  }
  SECTION("inside CELLS: the next keyword is not a point index") {
    const ParseError e = error_of(kHeader + kPoints + "CELLS 2 10\n4 0 1 2 3\n4 0 2\nCELL_TYPES 2\n10\n10\n");
    CHECK(e.line() == 14);
    CHECK(contains(e.message(), "expected a point index, found 'CELL_TYPES'"));
  }
  SECTION("inside CELL_DATA: fewer labels than cells") {
    const ParseError e =
        error_of(kHeader + kPoints + kCells + "CELL_DATA 2\nSCALARS label int 1\nLOOKUP_TABLE default\n17\n"
                                              "POINT_DATA 5\n");
    CHECK(e.line() == 21);
    CHECK(contains(e.message(), "found 'POINT_DATA'"));
  }
  SECTION("no CELL_TYPES") {
    const ParseError e = error_of(kHeader + kPoints + "CELLS 2 10\n4 0 1 2 3\n4 0 2 1 4\n");
    INFO(e.what());
    CHECK(contains(e.message(), "expected CELL_TYPES, found end of file"));
  }
}

TEST_CASE("vtk legacy: malformed POINTS", "[vtk]") {
  const auto with_point = [](const std::string& p) {
    std::string text = kTwoTets;
    text.replace(text.find("1 0 0\n"), 5, p);
    return text;
  };
  SECTION("non-numeric") {
    const ParseError e = error_of(with_point("1 abc 0"));
    CHECK(e.line() == 7);
    CHECK(e.message() == "expected point coordinate, found 'abc'");
  }
  SECTION("nan and infinities") {
    for (const char* bad : {"nan", "inf", "-inf", "NaN", "1e400"}) {
      const ParseError e = error_of(with_point(std::string("1 0 ") + bad));
      CHECK(e.line() == 7);
      CHECK(contains(e.message(), bad));
    }
    CHECK(contains(error_of(with_point("1 0 nan")).message(), "expected finite point coordinate"));
  }
  SECTION("unknown type") {
    std::string text = kTwoTets;
    text.replace(text.find("5 double"), 8, "5 quad");
    const ParseError e = error_of(text);
    CHECK(e.line() == 5);
    CHECK(contains(e.message(), "found 'quad'"));
  }
  SECTION("integer coordinates are fine") {
    std::string text = kTwoTets;
    text.replace(text.find("0.1 0.2 0.30000000000000004"), 27, "3 4 5");
    text.replace(text.find("-1e-300 5e-324 -0"), 17, "-7 8 9");
    text.replace(text.find("5 double"), 8, "5 int");
    const TetMesh m = read(text);
    CHECK(m.points[3] == vsdm::Point3{3.0, 4.0, 5.0});
    CHECK(m.points[4] == vsdm::Point3{-7.0, 8.0, 9.0});
  }
}

TEST_CASE("vtk legacy: malformed CELLS and CELL_TYPES", "[vtk]") {
  const std::string hp = kHeader + kPoints;
  const std::string types = "CELL_TYPES 2\n10\n10\n";
  SECTION("CELLS size larger than the lists") {
    const ParseError e = error_of(hp + "CELLS 2 11\n4 0 1 2 3\n4 0 2 1 4\n" + types);
    CHECK(e.line() == 11);
    CHECK(e.message() == "expected CELLS size 10 (the sum of k + 1 over the cells), found 11");
  }
  SECTION("CELLS size smaller than the lists") {
    const ParseError e = error_of(hp + "CELLS 2 9\n4 0 1 2 3\n4 0 2 1 4\n" + types);
    CHECK(e.line() == 13);
    CHECK(contains(e.message(), "CELLS size 9 is smaller than the cells listed"));
  }
  SECTION("CELL_TYPES count mismatch") {
    const ParseError e = error_of(hp + "CELLS 2 10\n4 0 1 2 3\n4 0 2 1 4\nCELL_TYPES 3\n10\n10\n10\n");
    CHECK(e.line() == 14);
    CHECK(e.message() == "expected CELL_TYPES 2 (one type per cell), found 3");
  }
  SECTION("point index out of range") {
    const ParseError e = error_of(hp + "CELLS 2 10\n4 0 1 2 3\n4 0 2 5 4\n" + types);
    CHECK(e.line() == 13);
    CHECK(e.message() == "expected a point index in [0, 5), found 5");
  }
  SECTION("negative point index") {
    const ParseError e = error_of(hp + "CELLS 2 10\n4 0 1 2 3\n4 0 -1 2 4\n" + types);
    CHECK(e.line() == 13);
    CHECK(e.message() == "expected a point index in [0, 5), found -1");
  }
  SECTION("non-numeric index") {
    const ParseError e = error_of(hp + "CELLS 2 10\n4 0 1 2 3\n4 0 x 2 4\n" + types);
    CHECK(e.line() == 13);
    CHECK(e.message() == "expected a point index, found 'x'");
  }
  SECTION("a hexahedron") {
    const ParseError e =
        error_of(hp + "CELLS 2 14\n4 0 1 2 3\n8 0 1 2 3 4 0 1 2\nCELL_TYPES 2\n10\n12\n");
    CHECK(e.line() == 16);
    CHECK(contains(e.message(), "unsupported 3D cell type 12 (hexahedron)"));
  }
  SECTION("a quadratic tetra and a wedge") {
    CHECK(contains(error_of(hp + "CELLS 1 11\n10 0 1 2 3 4 0 1 2 3 4\nCELL_TYPES 1\n24\n").message(),
                   "24 (quadratic_tetra)"));
    CHECK(contains(error_of(hp + "CELLS 1 7\n6 0 1 2 3 4 0\nCELL_TYPES 1\n13\n").message(),
                   "13 (wedge)"));
  }
  SECTION("a tetra with five points, a triangle with four") {
    const ParseError e = error_of(hp + "CELLS 2 11\n4 0 1 2 3\n5 0 2 1 4 3\n" + types);
    CHECK(e.line() == 16);
    CHECK(e.message() == "cell 1 is a tetra (10) with 5 points; expected 4");
    const ParseError t = error_of(hp + "CELLS 2 10\n4 0 1 2 3\n4 0 2 1 4\nCELL_TYPES 2\n10\n5\n");
    CHECK(t.message() == "cell 1 is a triangle (5) with 4 points; expected 3");
  }
  SECTION("an unknown cell type") {
    const ParseError e = error_of(hp + "CELLS 2 10\n4 0 1 2 3\n4 0 2 1 4\nCELL_TYPES 2\n10\n99\n");
    CHECK(e.line() == 16);
    CHECK(e.message() == "expected a VTK cell type, found 99");
  }
  SECTION("no tetra at all") {
    const ParseError e = error_of(hp + "CELLS 2 8\n3 0 1 2\n3 0 2 4\nCELL_TYPES 2\n5\n5\n");
    CHECK(contains(e.message(), "expected at least one tetra cell"));
  }
  SECTION("CELLS before POINTS") {
    const ParseError e = error_of(kHeader + "CELLS 1 5\n4 0 1 2 3\n" + kPoints);
    CHECK(e.line() == 5);
    CHECK(contains(e.message(), "expected POINTS before CELLS"));
  }
  SECTION("CELL_DATA and POINT_DATA counts") {
    const ParseError c = error_of(hp + kCells + "CELL_DATA 3\n");
    CHECK(c.line() == 17);
    CHECK(c.message() == "expected CELL_DATA 2 (the number of cells), found 3");
    const ParseError p = error_of(hp + kCells + "POINT_DATA 4\n");
    CHECK(p.line() == 17);
    CHECK(p.message() == "expected POINT_DATA 5 (the number of points), found 4");
  }
}

TEST_CASE("vtk legacy: malformed 5.1 offsets", "[vtk]") {
  const std::string hp = kHeader + kPoints;
  const std::string types = "CELL_TYPES 2\n10\n10\n";
  const auto cells = [&](const std::string& offsets, const std::string& conn_count = "8") {
    return hp + "CELLS 3 " + conn_count + "\nOFFSETS vtktypeint64\n" + offsets +
           "\nCONNECTIVITY vtktypeint64\n0 1 2 3 1 2 3 4\n" + types;
  };
  CHECK(read(cells("0 4 8")).tets.size() == 2);
  SECTION("not starting at 0") {
    const ParseError e = error_of(cells("1 4 8"));
    CHECK(e.line() == 13);
    CHECK(e.message() == "expected first offset 0, found 1");
  }
  SECTION("decreasing") {
    CHECK(contains(error_of(cells("0 5 4")).message(), "expected non-decreasing offsets"));
  }
  SECTION("not ending at the connectivity size") {
    CHECK(error_of(cells("0 4 7")).message() ==
          "expected last offset equal to the connectivity size 8, found 7");
  }
  SECTION("fewer connectivity entries than announced") {
    const ParseError e = error_of(cells("0 4 9", "9"));
    CHECK(e.line() == 16);
    CHECK(contains(e.message(), "expected a point index, found 'CELL_TYPES'"));
  }
  SECTION("a real offsets type") {
    std::string text = cells("0 4 8");
    text.replace(text.find("OFFSETS vtktypeint64"), 20, "OFFSETS float");
    CHECK(error_of(text).message() == "expected an integer OFFSETS type, found 'float'");
  }
}

TEST_CASE("vtk legacy: bad label values", "[vtk]") {
  const std::string cells = kHeader + kPoints + kCells;
  SECTION("outside int32") {
    const ParseError e = error_of(cells + "CELL_DATA 2\nSCALARS label long 1\nLOOKUP_TABLE default\n1\n2147483648\n");
    CHECK(e.line() == 21);
    CHECK(contains(e.message(), "int32"));
    CHECK(contains(e.message(), "'2147483648'"));
    // The extremes themselves fit.
    const TetMesh m = read(cells + "CELL_DATA 2\nSCALARS label long 1\n-2147483648 2147483647\n");
    CHECK(m.labels == std::vector<std::int32_t>{std::numeric_limits<std::int32_t>::min(),
                                                std::numeric_limits<std::int32_t>::max()});
  }
  SECTION("an out-of-range array that is not chosen does not matter") {
    const TetMesh m = read(cells + "CELL_DATA 2\nSCALARS ids long 1\n1 99999999999\n"
                                   "SCALARS label int 1\n5 6\n");
    CHECK(m.labels == std::vector<std::int32_t>{5, 6});
  }
  SECTION("a fraction in an integer array") {
    const ParseError e = error_of(cells + "CELL_DATA 2\nSCALARS label int 1\nLOOKUP_TABLE default\n1.5\n2\n");
    CHECK(e.line() == 20);
    CHECK(e.message() == "expected an integer value of SCALARS 'label', found '1.5'");
  }
  SECTION("non-numeric in a skipped array") {
    const ParseError e = error_of(cells + "CELL_DATA 2\nVECTORS v double\n1 2 3\n4 five 6\n");
    CHECK(e.line() == 20);
    CHECK(contains(e.message(), "found 'five'"));
  }
}

TEST_CASE("vtk legacy: lying counts fail fast without allocating", "[vtk]") {
  const auto start = std::chrono::steady_clock::now();
  SECTION("POINTS") {
    const ParseError e = error_of(kHeader + "POINTS 1000000000000 double\n0 0 0\n");
    CHECK(e.line() == 5);
    CHECK(contains(e.message(), "POINTS count 1000000000000 exceeds"));
  }
  SECTION("CELLS") {
    const ParseError e = error_of(kHeader + kPoints + "CELLS 2 4000000000000\n4 0 1 2 3\n");
    CHECK(e.line() == 11);
    CHECK(contains(e.message(), "exceeds"));
    CHECK(contains(error_of(kHeader + kPoints + "CELLS 9223372036854775807 9223372036854775807\n").message(),
                   "exceeds"));
  }
  SECTION("5.1 offsets") {
    CHECK(contains(error_of(kHeader + kPoints + "CELLS 3000000000 9000000000\nOFFSETS vtktypeint64\n0\n").message(),
                   "exceeds"));
  }
  SECTION("FIELD arrays") {
    const ParseError e = error_of(kHeader + "FIELD FieldData 1\nbig 1000000 1000000000000 double\n0\n");
    CHECK(e.line() == 6);
    CHECK(contains(e.message(), "exceeds"));
    CHECK(contains(error_of(kHeader + "FIELD FieldData 99999999999\n").message(), "exceeds"));
    CHECK(contains(error_of(kHeader + "FIELD FieldData 1\nbig 9223372036854775807 9223372036854775807 int\n")
                       .message(),
                   "exceeds"));
  }
  SECTION("COLOR_SCALARS components") {
    CHECK(contains(error_of(kHeader + kPoints + kCells + "CELL_DATA 2\nCOLOR_SCALARS c 9223372036854775807\n")
                       .message(),
                   "exceeds"));
  }
  SECTION("a negative count") {
    const ParseError e = error_of(kHeader + "POINTS -5 double\n");
    CHECK(e.message() == "expected a non-negative POINTS count, found -5");
  }
  const auto seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(seconds < 1.0);
}

namespace {

/// Finite doubles chosen to break a careless writer: shortest round trip
/// matters for every one of them.
std::vector<double> adversarial_doubles(std::size_t random_count, std::uint64_t seed) {
  std::vector<double> v = {0.1,
                           0.2,
                           0.30000000000000004,
                           5e-324,
                           -5e-324,
                           -0.0,
                           0.0,
                           1e300,
                           -1e300,
                           1e-300,
                           2.2250738585072014e-308,  // smallest normal
                           2.2250738585072009e-308,  // largest denormal
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           1.0 / 3.0,
                           123456789012345678.0,
                           9007199254740993.0};
  std::mt19937_64 rng(seed);
  while (v.size() < 17 + random_count) {
    const std::uint64_t bits = rng();
    double x = 0.0;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) v.push_back(x);
  }
  while (v.size() % 3 != 0) v.push_back(-0.0);
  return v;
}

}  // namespace

TEST_CASE("vtk legacy: writer -> reader keeps every bit and label", "[vtk]") {
  const std::vector<double> xs = adversarial_doubles(3000, 20240611);
  TetMesh mesh;
  for (std::size_t i = 0; i < xs.size(); i += 3) mesh.points.push_back({xs[i], xs[i + 1], xs[i + 2]});
  std::mt19937_64 rng(7);
  const std::int32_t nv = static_cast<std::int32_t>(mesh.points.size());
  const std::int32_t extreme[] = {std::numeric_limits<std::int32_t>::min(),
                                  std::numeric_limits<std::int32_t>::max(), 0, -1};
  for (int t = 0; t < 500; ++t) {
    vsdm::Tet tet;
    for (auto& v : tet) v = static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(nv));
    mesh.tets.push_back(tet);
    mesh.labels.push_back(t < 4 ? extreme[t] : static_cast<std::int32_t>(rng()));
  }
  vsdm::MeshFields fields;
  fields.cell_fields.push_back({"my quality", std::vector<double>(mesh.tets.size(), 0.5)});
  fields.cell_fields.back().values[3] = std::numeric_limits<double>::quiet_NaN();
  fields.point_int_fields.push_back({"fixed", std::vector<std::int32_t>(mesh.points.size(), 1)});

  const std::string text = vsdm::write_vtk_legacy_string(mesh, fields);
  CHECK(text.rfind("# vtk DataFile Version 4.2\nvsdm\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " +
                       std::to_string(mesh.points.size()) + " double\n",
                   0) == 0);
  CHECK(contains(text, "\nCELLS 500 2500\n"));
  CHECK(contains(text, "\nCELL_DATA 500\nSCALARS label int 1\nLOOKUP_TABLE default\n-2147483648\n2147483647\n"));
  CHECK(contains(text, "\nSCALARS my_quality double 1\nLOOKUP_TABLE default\n0.5\n"));
  CHECK(contains(text, "\nPOINT_DATA " + std::to_string(mesh.points.size()) + "\nSCALARS fixed int 1\n"));

  ReadInfo info;
  const TetMesh back = read(text, &info);
  CHECK(info.version == "4.2");
  CHECK(has_note(info, "label: cell array SCALARS 'label' (int)"));
  REQUIRE(back.points.size() == mesh.points.size());
  std::size_t bit_mismatches = 0;
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    for (int k = 0; k < 3; ++k) bit_mismatches += !same_bits(back.points[i][k], mesh.points[i][k]);
  CHECK(bit_mismatches == 0);
  CHECK(std::signbit(back.points[1][2]));  // -0.0 at index 5 of the list
  CHECK(back.points[1][0] == 5e-324);
  CHECK(back.tets == mesh.tets);
  CHECK(back.labels == mesh.labels);
}

TEST_CASE("vtk legacy: a cube mesh round trips exactly", "[vtk]") {
  vsdm::CubeMeshOptions o;
  o.n = 5;
  o.jitter = 0.1;
  o.seed = 3;
  o.label = 7;
  const TetMesh mesh = vsdm::make_cube_mesh(o);
  REQUIRE(mesh.tets.size() == 6 * 125);
  const TetMesh back = read(vsdm::write_vtk_legacy_string(mesh));
  CHECK(back.tets == mesh.tets);
  CHECK(back.labels == mesh.labels);
  REQUIRE(back.points.size() == mesh.points.size());
  bool all_same = true;
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    for (int k = 0; k < 3; ++k) all_same = all_same && same_bits(back.points[i][k], mesh.points[i][k]);
  CHECK(all_same);
}

TEST_CASE("vtk legacy writer: field sizes are checked", "[vtk]") {
  vsdm::CubeMeshOptions o;
  o.n = 1;
  const TetMesh mesh = vsdm::make_cube_mesh(o);
  vsdm::MeshFields bad_cell;
  bad_cell.cell_fields.push_back({"q", std::vector<double>(mesh.tets.size() + 1, 0.0)});
  CHECK_THROWS_AS(vsdm::write_vtk_legacy_string(mesh, bad_cell), std::invalid_argument);
  vsdm::MeshFields bad_point;
  bad_point.point_int_fields.push_back({"p", std::vector<std::int32_t>(mesh.points.size() - 1, 0)});
  CHECK_THROWS_AS(vsdm::write_vtk_legacy_string(mesh, bad_point), std::invalid_argument);
  TetMesh no_labels = mesh;
  no_labels.labels.pop_back();
  CHECK_THROWS_AS(vsdm::write_vtk_legacy_string(no_labels), std::invalid_argument);
  CHECK_NOTHROW(vsdm::write_vtk_legacy_string(mesh));
}
