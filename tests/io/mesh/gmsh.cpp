// Tests for io/mesh/gmsh_reader.h and io/mesh/gmsh_writer.h.

#include <catch2/catch.hpp>

#include "tests/io/mesh/read_info_helpers.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/mesh/gmsh_reader.h"
#include "io/mesh/gmsh_writer.h"
#include "io/common/parse_error.h"
#include "kernel/generate/cube_mesh.h"

using Catch::Matchers::Contains;
using vsdm::ParseError;
using vsdm::read_gmsh;

using vsdm::test::has_note;
using vsdm::test::replace;

namespace {

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// The ParseError that reading text throws (fails the test when none is).
ParseError gmsh_error(const std::string& text) {
  try {
    read_gmsh(text, "bad.msh");
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("read_gmsh accepted:\n" << text);
  throw std::logic_error("unreachable");
}

void require_gmsh_error(const std::string& text, std::size_t line, const std::string& part) {
  REQUIRE_THROWS_AS(read_gmsh(text, "bad.msh"), ParseError);
  const ParseError e = gmsh_error(text);
  INFO(e.what());
  CHECK(e.file() == "bad.msh");
  CHECK(e.line() == line);
  CHECK_THAT(e.message(), Contains(part));
}

// A minimal valid 2.2 file; the line numbers in the tests below refer to it.
const std::string kSmall22 =
    "$MeshFormat\n"          // 1
    "2.2 0 8\n"              // 2
    "$EndMeshFormat\n"       // 3
    "$Nodes\n"               // 4
    "4\n"                    // 5
    "1 0 0 0\n"              // 6
    "2 1 0 0\n"              // 7
    "3 0 1 0\n"              // 8
    "4 0 0 1\n"              // 9
    "$EndNodes\n"            // 10
    "$Elements\n"            // 11
    "1\n"                    // 12
    "1 4 2 1 1 1 2 3 4\n"    // 13
    "$EndElements\n";        // 14

// A valid 4.1 file: sparse node tags, parametric nodes, points, lines and
// triangles mixed in, a volume with two physical tags and one with none.
const std::string kMixed41 =
    "$MeshFormat\n"                  // 1
    "4.1 0 8\n"                      // 2
    "$EndMeshFormat\n"               // 3
    "$PhysicalNames\n"               // 4
    "2\n"                            // 5
    "3 11 \"inner\"\n"               // 6
    "3 13 \"outer\"\n"               // 7
    "$EndPhysicalNames\n"            // 8
    "$Entities\n"                    // 9
    "1 1 1 2\n"                      // 10
    "1 0 0 0 0\n"                    // 11 point 1
    "1 0 0 0 1 0 0 0 2 1 -1\n"       // 12 curve 1
    "1 0 0 0 1 1 0 1 5 0\n"          // 13 surface 1, physical 5
    "1 0 0 0 1 1 1 2 11 13 1 1\n"    // 14 volume 1, physical 11 and 13
    "2 0 0 0 1 1 1 0 0\n"            // 15 volume 2, no physical tag
    "$EndEntities\n"                 // 16
    "$Nodes\n"                       // 17
    "3 6 3 20\n"                     // 18
    "0 1 0 1\n"                      // 19
    "20\n"                           // 20
    "0 0 0\n"                        // 21
    "2 1 1 2\n"                      // 22 parametric surface nodes
    "3\n"                            // 23
    "7\n"                            // 24
    "1 0 0 0.5 0.25\n"               // 25
    "0 1 0 0.5 0.75\n"               // 26
    "3 1 0 3\n"                      // 27
    "9\n"                            // 28
    "4\n"                            // 29
    "15\n"                           // 30
    "0 0 1\n"                        // 31
    "0.1 0.2 0.3\n"                  // 32
    "1e300 -5e-324 -0.0\n"           // 33
    "$EndNodes\n"                    // 34
    "$Elements\n"                    // 35
    "5 6 1 6\n"                      // 36
    "0 1 15 1\n"                     // 37
    "1 20\n"                         // 38
    "1 1 1 1\n"                      // 39
    "2 20 3\n"                       // 40
    "3 1 4 2\n"                      // 41
    "3 20 3 7 9\n"                   // 42
    "4 3 7 9 4\n"                    // 43
    "3 2 4 1\n"                      // 44
    "5 15 9 7 4\n"                   // 45
    "2 1 2 1\n"                      // 46
    "6 20 3 7\n"                     // 47
    "$EndElements\n";                // 48

}  // namespace

TEST_CASE("gmsh 2.2: sparse tags, mixed elements, several physical tags", "[gmsh]") {
  const std::string text =
      "$MeshFormat\n"
      "2.2 0 8\n"
      "$EndMeshFormat\n"
      "$PhysicalNames\n"
      "2\n"
      "3 7 \"inner\"\n"
      "3 9 \"outer\"\n"
      "$EndPhysicalNames\n"
      "$Nodes\n"
      "6\n"
      "10 0 0 0\n"
      "3 1 0 0\n"
      "7 0 1 0\n"
      "100 0 0 1\n"
      "5 0.1 -0.0 1e-300\n"
      "42 5e-324 -1e300 2.2250738585072014e-308\n"
      "$EndNodes\n"
      "$Elements\n"
      "6\n"
      "1 15 2 0 1 10\n"
      "2 1 2 0 1 10 3\n"
      "3 2 2 2 5 10 3 7\n"
      "4 4 2 7 1 10 3 7 100\n"
      "5 4 4 9 2 1 3 3 7 100 5\n"
      "6 4 2 -2 2 42 5 7 3\n"
      "$EndElements\n"
      "$NodeData\n"
      "1\n"
      "\"temperature\"\n"
      "$EndNodeData\n";
  vsdm::ReadInfo info;
  const vsdm::TetMesh m = read_gmsh(text, "a.msh", &info);
  CHECK(info.format == vsdm::MeshFormat::Gmsh);
  CHECK(info.version == "2.2");
  // Points in order of appearance in $Nodes, not by tag.
  REQUIRE(m.points.size() == 6);
  CHECK(m.points[0] == vsdm::Point3{0.0, 0.0, 0.0});
  CHECK(m.points[1] == vsdm::Point3{1.0, 0.0, 0.0});
  CHECK(m.points[3] == vsdm::Point3{0.0, 0.0, 1.0});
  CHECK(m.points[4][0] == 0.1);
  CHECK(m.points[4][1] == 0.0);
  CHECK(std::signbit(m.points[4][1]));
  CHECK(m.points[4][2] == 1e-300);
  CHECK(m.points[5][0] == 5e-324);
  CHECK(m.points[5][1] == -1e300);
  CHECK(m.points[5][2] == std::numeric_limits<double>::min());
  REQUIRE(m.tets.size() == 3);
  CHECK(m.tets[0] == vsdm::Tet{0, 1, 2, 3});
  CHECK(m.tets[1] == vsdm::Tet{1, 2, 3, 4});
  CHECK(m.tets[2] == vsdm::Tet{5, 4, 2, 1});
  CHECK(m.labels == std::vector<std::int32_t>{7, 9, -2});
  CHECK(has_note(info, "skipped 3 lower-dimensional elements"));
  CHECK(has_note(info, "skipped section $NodeData"));
  CHECK_FALSE(has_note(info, "PhysicalNames"));
}

TEST_CASE("gmsh 2.x: versions 2.0 and 2.1, untagged tets labelled 0", "[gmsh]") {
  for (const std::string v : {"2", "2.0", "2.1"}) {
    const std::string text =
        replace(replace(kSmall22, "2.2 0 8", v + " 0 8"), "1 4 2 1 1 1 2 3 4", "1 4 0 4 3 2 1");
    vsdm::ReadInfo info;
    const vsdm::TetMesh m = read_gmsh(text, "a.msh", &info);
    CHECK(info.version == (v == "2" ? "2.0" : v));
    REQUIRE(m.tets.size() == 1);
    CHECK(m.tets[0] == vsdm::Tet{3, 2, 1, 0});
    CHECK(m.labels == std::vector<std::int32_t>{0});
    CHECK(has_note(info, "1 tetrahedra have no tags: labelled 0"));
  }
}

TEST_CASE("gmsh 2.2: 10-node tets keep their corners", "[gmsh]") {
  std::string nodes;
  for (int i = 1; i <= 10; ++i)
    nodes += std::to_string(i) + " " + std::to_string(i) + " " + std::to_string(2 * i) + " 0.5\n";
  const std::string text = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n10\n" + nodes +
                           "$EndNodes\n$Elements\n1\n1 11 2 6 6 4 3 2 1 5 6 7 8 9 10\n"
                           "$EndElements\n";
  vsdm::ReadInfo info;
  const vsdm::TetMesh m = read_gmsh(text, "a.msh", &info);
  CHECK(m.points.size() == 10);
  REQUIRE(m.tets.size() == 1);
  CHECK(m.tets[0] == vsdm::Tet{3, 2, 1, 0});
  CHECK(m.labels == std::vector<std::int32_t>{6});
  CHECK(m.points[9] == vsdm::Point3{10.0, 20.0, 0.5});
  CHECK(has_note(info, "10-node tetrahedra"));
}

TEST_CASE("gmsh 4.1: entities, parametric nodes, mixed blocks", "[gmsh]") {
  vsdm::ReadInfo info;
  const vsdm::TetMesh m = read_gmsh(kMixed41, "b.msh", &info);
  CHECK(info.format == vsdm::MeshFormat::Gmsh);
  CHECK(info.version == "4.1");
  REQUIRE(m.points.size() == 6);  // tags 20, 3, 7, 9, 4, 15 in that order
  CHECK(m.points[0] == vsdm::Point3{0.0, 0.0, 0.0});
  CHECK(m.points[1] == vsdm::Point3{1.0, 0.0, 0.0});
  CHECK(m.points[2] == vsdm::Point3{0.0, 1.0, 0.0});
  CHECK(m.points[3] == vsdm::Point3{0.0, 0.0, 1.0});
  CHECK(m.points[4] == vsdm::Point3{0.1, 0.2, 0.3});
  CHECK(m.points[5][0] == 1e300);
  CHECK(m.points[5][1] == -5e-324);
  CHECK(bits(m.points[5][2]) == bits(-0.0));
  REQUIRE(m.tets.size() == 3);
  CHECK(m.tets[0] == vsdm::Tet{0, 1, 2, 3});
  CHECK(m.tets[1] == vsdm::Tet{1, 2, 3, 4});
  CHECK(m.tets[2] == vsdm::Tet{5, 3, 2, 4});
  // Volume 1: first physical tag 11; volume 2: no physical tag, entity tag 2.
  CHECK(m.labels == std::vector<std::int32_t>{11, 11, 2});
  CHECK(has_note(info, "volume entity 1 has 2 physical tags"));
  CHECK(has_note(info, "volume entity 2 has no physical tag"));
  CHECK(has_note(info, "skipped 3 lower-dimensional elements (1 points, 1 line elements, "
                       "1 surface elements)"));
}

TEST_CASE("gmsh 4.1: without $Entities the entity tag is the label", "[gmsh]") {
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Nodes\n1 4 1 4\n3 8 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n"
      "$Elements\n1 1 1 1\n3 8 4 1\n1 1 2 3 4\n$EndElements\n"
      "$Periodic\n0\n$EndPeriodic\n";
  vsdm::ReadInfo info;
  const vsdm::TetMesh m = read_gmsh(text, "c.msh", &info);
  CHECK(m.labels == std::vector<std::int32_t>{8});
  CHECK(has_note(info, "no $Entities section"));
  CHECK(has_note(info, "skipped section $Periodic"));
}

TEST_CASE("gmsh: every truncation of a valid file is an error", "[gmsh]") {
  for (const std::string* text : {&kSmall22, &kMixed41}) {
    REQUIRE_NOTHROW(read_gmsh(*text, "ok.msh"));
    // Dropping only the final newline keeps the file valid.
    for (std::size_t len = 0; len + 1 < text->size(); ++len) {
      INFO("prefix of " << len << " bytes");
      REQUIRE_THROWS_AS(read_gmsh(text->substr(0, len), "cut.msh"), ParseError);
    }
  }
  require_gmsh_error(kSmall22.substr(0, kSmall22.find("3 0 1 0")), 5,
                     "number of nodes 4 exceeds what the remaining 17 bytes");
  require_gmsh_error(kMixed41.substr(0, kMixed41.find("1e300 -5e-324")), 33,
                     "expected x coordinate, found end of file");
  require_gmsh_error(kSmall22.substr(0, kSmall22.find("4\n$EndElements")), 13,
                     "expected node tag, found end of file");
  require_gmsh_error(kSmall22.substr(0, kSmall22.find("$Nodes")), 3,
                     "expected at least one tetrahedron, found no $Elements section");
  require_gmsh_error(kSmall22.substr(0, kSmall22.find("$EndElements")), 14,
                     "expected '$EndElements', found end of file");
}

TEST_CASE("gmsh: wrong counts", "[gmsh]") {
  require_gmsh_error(replace(kSmall22, "$Nodes\n4\n", "$Nodes\n5\n"), 10,
                     "expected node tag, found '$EndNodes'");
  require_gmsh_error(replace(kSmall22, "$Nodes\n4\n", "$Nodes\n3\n"), 9,
                     "expected '$EndNodes', found '4'");
  require_gmsh_error(replace(kSmall22, "$Elements\n1\n", "$Elements\n2\n"), 14,
                     "expected element tag, found '$EndElements'");
  require_gmsh_error(replace(kSmall22, "$Elements\n1\n", "$Elements\n0\n"), 13,
                     "expected '$EndElements', found '1'");
  // 4.1: the block sizes must add up to the header's totals.
  require_gmsh_error(replace(kMixed41, "3 6 3 20\n", "3 7 3 20\n"), 34,
                     "expected 7 nodes as the $Nodes header announces, found '6'");
  require_gmsh_error(replace(kMixed41, "3 6 3 20\n", "3 5 3 20\n"), 27,
                     "expected at most 2 more nodes");
  require_gmsh_error(replace(kMixed41, "5 6 1 6\n", "5 7 1 6\n"), 48,
                     "expected 7 elements as the $Elements header announces, found '6'");
  require_gmsh_error(replace(kMixed41, "5 6 1 6\n", "4 6 1 6\n"), 46,
                     "expected '$EndElements', found '2'");
  // The block swallows the next block's header as an element: node tag 2 is unknown.
  require_gmsh_error(replace(kMixed41, "3 1 4 2\n", "3 1 4 3\n"), 44,
                     "expected a node tag defined in $Nodes, found '2'");
  require_gmsh_error(replace(kMixed41, "1 1 1 2\n", "1 1 1 3\n"), 16,
                     "expected entity tag, found '$EndEntities'");
}

TEST_CASE("gmsh: lying counts fail fast", "[gmsh]") {
  require_gmsh_error(replace(kSmall22, "$Nodes\n4\n", "$Nodes\n1000000000000\n"), 5,
                     "number of nodes 1000000000000 exceeds what the remaining");
  require_gmsh_error(replace(kSmall22, "$Elements\n1\n", "$Elements\n1000000000000\n"), 12,
                     "number of elements 1000000000000 exceeds");
  require_gmsh_error(replace(kSmall22, "$Nodes\n4\n", "$Nodes\n-4\n"), 5, "must not be negative");
  require_gmsh_error(replace(kMixed41, "3 6 3 20\n", "3 1000000000000 3 20\n"), 18,
                     "number of nodes 1000000000000 exceeds");
  require_gmsh_error(replace(kMixed41, "3 6 3 20\n", "1000000000000 6 3 20\n"), 18,
                     "number of node blocks 1000000000000 exceeds");
  require_gmsh_error(replace(kMixed41, "5 6 1 6\n", "5 1000000000000 1 6\n"), 36,
                     "number of elements 1000000000000 exceeds");
  require_gmsh_error(replace(kMixed41, "1 1 1 2\n", "1 1 1 1000000000000\n"), 10,
                     "number of volume entities 1000000000000 exceeds");
  require_gmsh_error(replace(kMixed41, "5 6 1 6\n", "5 4000000000000 1 6\n"), 36, "exceeds");
  // A block larger than the header's total is caught before its size is used.
  require_gmsh_error(replace(kMixed41, "3 1 0 3\n", "3 1 0 1000000000000\n"), 27,
                     "expected at most 3 more nodes (the $Nodes header announces 6), found "
                     "'1000000000000'");
  require_gmsh_error(replace(kMixed41, "3 2 4 1\n", "3 2 4 1000000000000\n"), 44,
                     "expected at most 2 more elements");
  // A block within the header's total can still lie about what is left.
  require_gmsh_error(replace(replace(kMixed41, "3 6 3 20\n", "3 30 3 20\n"), "3 1 0 3\n",
                             "3 1 0 27\n"),
                     27, "number of nodes in the block 27 exceeds what the remaining");
}

TEST_CASE("gmsh: non-numeric and non-finite values", "[gmsh]") {
  require_gmsh_error(replace(kSmall22, "2 1 0 0", "2 1 zero 0"), 7,
                     "expected y coordinate, found 'zero'");
  require_gmsh_error(replace(kSmall22, "2 1 0 0", "2 nan 0 0"), 7,
                     "expected finite x coordinate, found 'nan'");
  require_gmsh_error(replace(kSmall22, "2 1 0 0", "2 1 0 inf"), 7,
                     "expected finite z coordinate, found 'inf'");
  require_gmsh_error(replace(kSmall22, "2 1 0 0", "2 1 -inf 0"), 7, "found '-inf'");
  require_gmsh_error(replace(kSmall22, "2 1 0 0", "2 1e999 0 0"), 7,
                     "expected x coordinate, found '1e999'");
  require_gmsh_error(replace(kSmall22, "2 1 0 0", "2.5 1 0 0"), 7,
                     "expected node tag, found '2.5'");
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 4 2 x 1 1 2 3 4"), 13,
                     "expected physical tag, found 'x'");
  require_gmsh_error(replace(kMixed41, "0.1 0.2 0.3", "0.1 NaN 0.3"), 32, "found 'NaN'");
  require_gmsh_error(replace(kMixed41, "1 0 0 0.5 0.25", "1 0 0 0.5 v"), 25,
                     "expected parametric coordinate, found 'v'");
  require_gmsh_error(replace(kSmall22, "2 1 0 0", "2 1 0 0 7"), 7,
                     "expected end of line after the node coordinates, found '7'");
  require_gmsh_error(replace(kSmall22, "$EndNodes\n$Elements", "$EndNodes\nhello\n$Elements"), 11,
                     "expected a section header such as '$Nodes', found 'hello'");
}

TEST_CASE("gmsh: node references and tags", "[gmsh]") {
  require_gmsh_error(replace(kSmall22, "1 1 2 3 4\n", "1 1 2 3 5\n"), 13,
                     "expected a node tag defined in $Nodes, found '5'");
  require_gmsh_error(replace(kSmall22, "1 1 2 3 4\n", "1 1 2 3 0\n"), 13, "found '0'");
  require_gmsh_error(replace(kSmall22, "1 1 2 3 4\n", "1 1 2 3 -1\n"), 13, "found '-1'");
  require_gmsh_error(replace(kSmall22, "3 0 1 0", "0 0 1 0"), 8, "expected node tag >= 1");
  require_gmsh_error(replace(kSmall22, "3 0 1 0", "1 0 1 0"), 8,
                     "expected distinct node tags, found tag 1 again (first on line 6)");
  // The sparse (sorted) index: tags far apart.
  const std::string sparse = replace(replace(kSmall22, "3 0 1 0", "3000000000000 0 1 0"),
                                     "1 1 2 3 4\n", "1 1 2 3000000000000 4\n");
  CHECK(read_gmsh(sparse, "s.msh").tets[0] == vsdm::Tet{0, 1, 2, 3});
  require_gmsh_error(replace(sparse, "4 0 0 1", "3000000000000 0 0 1"), 9,
                     "found tag 3000000000000 again (first on line 8)");
  require_gmsh_error(replace(sparse, "1 1 2 3000000000000 4\n", "1 1 2 3 4\n"), 13,
                     "expected a node tag defined in $Nodes, found '3'");
  // The dense index with holes: tags 2, 4, 6, 8.
  std::string holes = kSmall22;
  for (const char* from : {"4 0 0 1", "3 0 1 0", "2 1 0 0", "1 0 0 0"}) {
    const int t = from[0] - '0';
    holes = replace(holes, from, std::to_string(2 * t) + std::string(from + 1));
  }
  holes = replace(holes, "1 1 2 3 4\n", "1 8 6 4 2\n");
  CHECK(read_gmsh(holes, "h.msh").tets[0] == vsdm::Tet{3, 2, 1, 0});
  require_gmsh_error(replace(holes, "1 8 6 4 2\n", "1 8 6 4 3\n"), 13, "found '3'");
  require_gmsh_error(replace(holes, "1 8 6 4 2\n", "1 8 6 4 9\n"), 13, "found '9'");
  require_gmsh_error(replace(holes, "1 8 6 4 2\n", "1 8 6 4 1\n"), 13, "found '1'");
  // Lower-dimensional elements are checked too.
  require_gmsh_error(replace(kSmall22, "$Elements\n1\n", "$Elements\n2\n1 2 0 1 2 7\n"), 13,
                     "expected a node tag defined in $Nodes, found '7'");
  require_gmsh_error(replace(kMixed41, "6 20 3 7\n", "6 20 3 8\n"), 47, "found '8'");
}

TEST_CASE("gmsh: header, versions and sections", "[gmsh]") {
  // File type 1 is binary (tests/io/mesh/gmsh_binary.cpp): an ASCII body
  // fails its byte-order check.
  require_gmsh_error(replace(kSmall22, "2.2 0 8", "2.2 1 8"), 0,
                     "at byte 20: expected the binary integer 1 (the byte-order check of a binary .msh file)");
  require_gmsh_error(replace(kMixed41, "4.1 0 8", "4.1 1 8"), 0, "the byte-order check");
  require_gmsh_error(replace(kSmall22, "2.2 0 8", "2.2 2 8"), 2,
                     "expected file type (0 ASCII, 1 binary) in [0, 1], found '2'");
  for (const char* v : {"3.0", "4.0", "4", "1.0", "4.2", "x"})
    require_gmsh_error(replace(kSmall22, "2.2 0 8", std::string(v) + " 0 8"), 2,
                       "expected format version 2.0, 2.1, 2.2 or 4.1, found '" + std::string(v) +
                           "'");
  require_gmsh_error("", 1, "expected '$MeshFormat', found end of file");
  require_gmsh_error(kSmall22.substr(kSmall22.find("$Nodes")), 1,
                     "expected '$MeshFormat', found '$Nodes'");
  require_gmsh_error(replace(kSmall22, "2.2 0 8", "2.2 0"), 2, "expected data size");
  require_gmsh_error(kSmall22 + "$Nodes\n0\n$EndNodes\n", 15,
                     "expected one $Nodes section, found a second one");
  const std::string body = kSmall22.substr(kSmall22.find("$Nodes"));
  const std::string nodes = body.substr(0, body.find("$Elements"));
  const std::string elements = body.substr(body.find("$Elements"));
  require_gmsh_error(kSmall22.substr(0, kSmall22.find("$Nodes")) + elements + nodes, 4,
                     "expected $Nodes before $Elements, found '$Elements'");
  require_gmsh_error(kSmall22 + "$NodeData\n1\n2\n", 18,
                     "expected '$EndNodeData', found end of file");
  require_gmsh_error(kSmall22 + "$EndNodes\n", 15, "section header");
  // 4.1: $Entities comes before $Elements, once, with distinct volume tags.
  const std::string entities =
      kMixed41.substr(kMixed41.find("$Entities"),
                      kMixed41.find("$Nodes") - kMixed41.find("$Entities"));
  require_gmsh_error(replace(kMixed41, entities, "") + entities, 41,
                     "expected $Entities before $Elements");
  require_gmsh_error(replace(kMixed41, "2 0 0 0 1 1 1 0 0\n", "1 0 0 0 1 1 1 0 0\n"), 15,
                     "expected distinct volume entity tags, found tag 1 again (first on line 14)");
}

TEST_CASE("gmsh: elements that are not tetrahedra", "[gmsh]") {
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 5 2 1 1 1 2 3 4 1 2 3 4"), 13,
                     "expected tetrahedra (element type 4 or 11), found element type 5 "
                     "(8-node hexahedron)");
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 6 2 1 1 1 2 3 4 1 2"), 13,
                     "element type 6 (6-node prism)");
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 7 2 1 1 1 2 3 4 1"), 13,
                     "element type 7 (5-node pyramid)");
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 200 2 1 1 1 2 3 4"), 13,
                     "expected a known Gmsh element type, found element type '200'");
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 2 2 1 1 1 2 3"), 14,
                     "expected at least one tetrahedron, found none (1 lower-dimensional "
                     "elements skipped)");
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 4 2 3000000000 1 1 2 3 4"), 13,
                     "expected physical tag in [-2147483648, 2147483647], found '3000000000'");
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 4 2 1 1 1 2 3"), 13,
                     "expected node tag, found end of line");
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 4 -1 1 2 3 4"), 13,
                     "expected number of tags in");
  // 4.1: the block's entity must be a known volume, its type of its dimension.
  require_gmsh_error(replace(kMixed41, "3 2 4 1\n", "3 5 4 1\n"), 44,
                     "expected a volume entity defined in $Entities, found entity tag '5'");
  require_gmsh_error(replace(kMixed41, "3 2 4 1\n", "2 2 4 1\n"), 44,
                     "expected an element type of dimension 2, found element type 4");
  require_gmsh_error(replace(kMixed41, "3 2 4 1\n", "3 2 5 1\n"), 44, "8-node hexahedron");
  require_gmsh_error(replace(kMixed41, "2 1 1 2\n", "2 1 2 2\n"), 22,
                     "expected parametric flag in [0, 1], found '2'");
  require_gmsh_error(replace(kMixed41, "2 1 1 2\n", "4 1 1 2\n"), 22,
                     "expected entity dimension in [0, 3], found '4'");
  require_gmsh_error(replace(kMixed41, "1 0 0 0 1 1 1 2 11 13 1 1\n", "1 0 0 0 1 1 1 2 11\n"), 14,
                     "expected physical tag, found end of line");
  require_gmsh_error(replace(kMixed41, "1 0 0 0 1 1 1 2 11 13 1 1\n", "1 0 0 0 1 1 1 2 11 13 1\n"),
                     14, "expected bounding entity tag, found end of line");
}

namespace {

void require_same(const vsdm::TetMesh& a, const vsdm::TetMesh& b) {
  REQUIRE(a.points.size() == b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      INFO("point " << i << " coordinate " << k);
      REQUIRE(bits(a.points[i][k]) == bits(b.points[i][k]));
    }
  REQUIRE(a.tets == b.tets);
  REQUIRE(a.labels == b.labels);
}

/// Points with hard decimal values and random finite bit patterns, random
/// tets and labels over the whole int32 range.
vsdm::TetMesh awkward_mesh(std::uint64_t seed) {
  vsdm::TetMesh m;
  const double specials[] = {0.1,
                             1e-300,
                             5e-324,
                             -0.0,
                             0.0,
                             1e300,
                             -1e300,
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::lowest(),
                             std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::denorm_min() * 12345,
                             1.0 / 3.0,
                             123456789012345678.0};
  for (std::size_t i = 0; i + 2 < std::size(specials); ++i)
    m.points.push_back({specials[i], specials[i + 1], specials[i + 2]});
  std::mt19937_64 rng(seed);
  while (m.points.size() < 400) {
    vsdm::Point3 p;
    for (double& c : p) {
      do {
        const std::uint64_t b = rng();
        std::memcpy(&c, &b, sizeof c);
      } while (!std::isfinite(c));
    }
    m.points.push_back(p);
  }
  std::uniform_int_distribution<std::int32_t> vertex(0, static_cast<std::int32_t>(m.points.size()) - 1);
  std::uniform_int_distribution<std::int32_t> label(std::numeric_limits<std::int32_t>::min(),
                                                    std::numeric_limits<std::int32_t>::max());
  for (int t = 0; t < 300; ++t) {
    m.tets.push_back({vertex(rng), vertex(rng), vertex(rng), vertex(rng)});
    m.labels.push_back(label(rng));
  }
  m.labels[0] = std::numeric_limits<std::int32_t>::min();
  m.labels[1] = std::numeric_limits<std::int32_t>::max();
  m.labels[2] = 0;
  return m;
}

}  // namespace

TEST_CASE("gmsh 2.2 writer: round trip is bit-identical", "[gmsh]") {
  const vsdm::TetMesh m = awkward_mesh(20240601);
  const std::string text = vsdm::write_gmsh22_string(m);
  CHECK(text.rfind("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n400\n1 0.1 1e-300 5e-324\n", 0) ==
        0);
  CHECK(text.find("\n1 4 2 -2147483648 -2147483648 ") != std::string::npos);
  vsdm::ReadInfo info;
  const vsdm::TetMesh back = read_gmsh(text, "rt.msh", &info);
  CHECK(info.version == "2.2");
  CHECK(info.notes.empty());
  require_same(m, back);
  CHECK(std::signbit(back.points[1][2]));  // the -0.0 of point 1
  CHECK(back.points[0][2] == 5e-324);
}

TEST_CASE("gmsh 2.2 writer: cube mesh round trip", "[gmsh]") {
  vsdm::CubeMeshOptions opt;
  opt.n = 6;
  opt.jitter = 0.1;
  opt.seed = 7;
  vsdm::TetMesh m = vsdm::make_cube_mesh(opt);
  REQUIRE(m.tets.size() == 6 * 6 * 6 * 6);
  for (std::size_t t = 0; t < m.labels.size(); ++t) m.labels[t] = static_cast<std::int32_t>(t % 5) - 2;
  require_same(m, read_gmsh(vsdm::write_gmsh22_string(m), "cube.msh"));
}

TEST_CASE("gmsh 2.2 writer: rejects an inconsistent mesh", "[gmsh]") {
  vsdm::TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 4}};
  m.labels = {1};
  CHECK_THROWS_AS(vsdm::write_gmsh22_string(m), std::invalid_argument);
  m.tets = {{0, 1, 2, 3}};
  m.labels = {};
  CHECK_THROWS_AS(vsdm::write_gmsh22_string(m), std::invalid_argument);
  m.labels = {1};
  CHECK(vsdm::write_gmsh22_string(m) ==
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
        "$EndNodes\n$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n");
}

TEST_CASE("gmsh 2.x: physical tag 0 (no physical group) takes the elementary tag, as 4.1 does", "[gmsh]") {
  // Gmsh writes physical 0 and the elementary entity when a volume is in no
  // physical group (a mesh saved without physical groups).
  vsdm::ReadInfo info;
  const vsdm::TetMesh m = read_gmsh(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 4 2 0 9 1 2 3 4"), "e.msh", &info);
  CHECK(m.labels == std::vector<std::int32_t>{9});
  CHECK(has_note(info, "1 tetrahedra have physical tag 0 (in no physical group): labelled by their elementary tag"));
  // Physical 0 alone, or physical and elementary 0: label 0, no such note.
  vsdm::ReadInfo alone;
  CHECK(read_gmsh(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 4 1 0 1 2 3 4"), "a.msh", &alone).labels ==
        std::vector<std::int32_t>{0});
  CHECK_FALSE(has_note(alone, "physical tag 0"));
  require_gmsh_error(replace(kSmall22, "1 4 2 1 1 1 2 3 4", "1 4 2 0 3000000000 1 2 3 4"), 13,
                     "expected elementary tag in the int32 range, found '3000000000'");
}
