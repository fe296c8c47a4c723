// Tests for io/mesh/tetgen_reader.h and io/mesh/tetgen_writer.h.

#include <catch2/catch.hpp>

#include "tests/io/mesh/read_info_helpers.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/common/parse_error.h"
#include "io/mesh/tetgen_reader.h"
#include "io/mesh/tetgen_writer.h"
#include "kernel/generate/cube_mesh.h"

using Catch::Matchers::Contains;
using vsdm::ParseError;
using vsdm::read_tetgen;

using vsdm::test::has_note;
using vsdm::test::replace;

namespace {

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

vsdm::TetMesh read_pair(const std::string& node, const std::string& ele,
                        vsdm::ReadInfo* info = nullptr) {
  return read_tetgen(node, "m.node", ele, "m.ele", info);
}

ParseError tetgen_error(const std::string& node, const std::string& ele) {
  try {
    read_pair(node, ele);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("read_tetgen accepted:\n" << node << "--\n" << ele);
  throw std::logic_error("unreachable");
}

/// file: "m.node" or "m.ele", the one the error must name.
void require_tetgen_error(const std::string& node, const std::string& ele, const std::string& file,
                          std::size_t line, const std::string& part) {
  REQUIRE_THROWS_AS(read_pair(node, ele), ParseError);
  const ParseError e = tetgen_error(node, ele);
  INFO(e.what());
  CHECK(e.file() == file);
  CHECK(e.line() == line);
  CHECK_THAT(e.message(), Contains(part));
}

// 1-based, no attributes, no markers. Line numbers in the tests refer to these.
const std::string kNode1 =
    "# five points\n"   // 1
    "5 3 0 0\n"         // 2
    "1 0 0 0\n"         // 3
    "2 1 0 0\n"         // 4
    "3 0 1 0\n"         // 5
    "4 0 0 1\n"         // 6
    "5 1 1 1\n";        // 7
const std::string kEle1 =
    "2 4 1\n"           // 1
    "1 1 2 3 4 7\n"     // 2
    "2 2 3 4 5 -3\n";   // 3

}  // namespace

TEST_CASE("tetgen: 1-based with one region attribute", "[tetgen]") {
  vsdm::ReadInfo info;
  const vsdm::TetMesh m = read_pair(kNode1, kEle1, &info);
  CHECK(info.format == vsdm::MeshFormat::TetGen);
  REQUIRE(m.points.size() == 5);
  CHECK(m.points[1] == vsdm::Point3{1.0, 0.0, 0.0});
  CHECK(m.points[4] == vsdm::Point3{1.0, 1.0, 1.0});
  REQUIRE(m.tets.size() == 2);
  CHECK(m.tets[0] == vsdm::Tet{0, 1, 2, 3});
  CHECK(m.tets[1] == vsdm::Tet{1, 2, 3, 4});
  CHECK(m.labels == std::vector<std::int32_t>{7, -3});
  CHECK(info.notes.empty());
}

TEST_CASE("tetgen: 0-based with attributes, markers and comments", "[tetgen]") {
  const std::string node =
      "4 3 2 1  # points, dim, 2 attributes, markers\n"
      "\n"
      "0 0.1 -0.0 1e-300 5.5 -1 1\n"
      "1 1 0 0 0 0 0   # a comment after a point\n"
      "# a whole-line comment\n"
      "2 0 1 0 7 7 -4\n"
      "3 5e-324 1e300 -1e300 1 2 0\n";
  const std::string ele =
      "2 4 3\n"
      "0 0 1 2 3 1.0 0.25 9\n"
      "1 3 2 1 0 -2e0 -0.5 nan\n";
  vsdm::ReadInfo info;
  const vsdm::TetMesh m = read_pair(node, ele, &info);
  REQUIRE(m.points.size() == 4);
  CHECK(m.points[0][0] == 0.1);
  CHECK(bits(m.points[0][1]) == bits(-0.0));
  CHECK(m.points[0][2] == 1e-300);
  CHECK(m.points[3] == vsdm::Point3{5e-324, 1e300, -1e300});
  CHECK(m.tets == std::vector<vsdm::Tet>{{0, 1, 2, 3}, {3, 2, 1, 0}});
  CHECK(m.labels == std::vector<std::int32_t>{1, -2});
  CHECK(has_note(info, "3 tetrahedron attributes: the first (region) is the label"));
}

TEST_CASE("tetgen: no attribute gives label 0, short headers take TetGen defaults", "[tetgen]") {
  vsdm::ReadInfo info;
  const vsdm::TetMesh m =
      read_pair(replace(kNode1, "5 3 0 0", "5"), "2\n1 1 2 3 4\n2 5 4 3 2\n", &info);
  CHECK(m.tets == std::vector<vsdm::Tet>{{0, 1, 2, 3}, {4, 3, 2, 1}});
  CHECK(m.labels == std::vector<std::int32_t>{0, 0});
  CHECK(has_note(info, "no region attribute: all tetrahedra labelled 0"));
  // The .ele indices have their own base: 0-based tets over 1-based points.
  const vsdm::TetMesh z = read_pair(kNode1, "1 4 0\n0 5 1 2 3\n");
  CHECK(z.tets == std::vector<vsdm::Tet>{{4, 0, 1, 2}});
}

TEST_CASE("tetgen: 10-node tets keep their corners", "[tetgen]") {
  std::string node = "10 3 0 0\n";
  for (int i = 0; i < 10; ++i)
    node += std::to_string(i) + " " + std::to_string(i) + " 0.5 " + std::to_string(-i) + "\n";
  vsdm::ReadInfo info;
  const vsdm::TetMesh m = read_pair(node, "1 10 1\n0 3 1 2 0 4 5 6 7 8 9 12\n", &info);
  CHECK(m.points.size() == 10);
  CHECK(m.points[9] == vsdm::Point3{9.0, 0.5, -9.0});
  CHECK(m.tets == std::vector<vsdm::Tet>{{3, 1, 2, 0}});
  CHECK(m.labels == std::vector<std::int32_t>{12});
  CHECK(has_note(info, "10-node tetrahedra"));
  require_tetgen_error(node, "1 10 1\n0 3 1 2 0 4 5 6 7 8 10 12\n", "m.ele", 2,
                       "expected a point index in [0, 9], found '10'");
  require_tetgen_error(node, "1 10 1\n0 3 1 2 0 4 5 6 7 8 9\n", "m.ele", 2,
                       "expected region attribute, found end of line");
  require_tetgen_error(node, "1 6 1\n0 3 1 2 0 4 5 6\n", "m.ele", 1,
                       "expected 4 or 10 nodes per tetrahedron, found '6'");
}

TEST_CASE("tetgen: bad base, gaps and repeated indices", "[tetgen]") {
  require_tetgen_error(replace(replace(replace(replace(replace(kNode1, "1 0 0 0", "2 0 0 0"),
                                                       "2 1 0 0", "3 1 0 0"),
                                               "3 0 1 0", "4 0 1 0"),
                                       "4 0 0 1", "5 0 0 1"),
                               "5 1 1 1", "6 1 1 1"),
                       kEle1, "m.node", 3, "expected first point index 0 or 1, found '2'");
  require_tetgen_error(replace(kNode1, "3 0 1 0", "4 0 1 0"), kEle1, "m.node", 5,
                       "expected point index 3 (indices are consecutive), found '4'");
  require_tetgen_error(replace(kNode1, "3 0 1 0", "2 0 1 0"), kEle1, "m.node", 5,
                       "expected point index 3 (indices are consecutive), found '2'");
  require_tetgen_error(replace(kNode1, "1 0 0 0", "-1 0 0 0"), kEle1, "m.node", 3,
                       "found '-1'");
  require_tetgen_error(kNode1, replace(kEle1, "2 2 3 4 5", "3 2 3 4 5"), "m.ele", 3,
                       "expected tetrahedron index 2 (indices are consecutive), found '3'");
  require_tetgen_error(kNode1, replace(kEle1, "1 1 2 3 4", "7 1 2 3 4"), "m.ele", 2,
                       "expected first tetrahedron index 0 or 1, found '7'");
}

TEST_CASE("tetgen: node references out of range", "[tetgen]") {
  require_tetgen_error(kNode1, replace(kEle1, "1 1 2 3 4", "1 0 2 3 4"), "m.ele", 2,
                       "expected a point index in [1, 5], found '0'");
  require_tetgen_error(kNode1, replace(kEle1, "2 2 3 4 5", "2 2 3 4 6"), "m.ele", 3,
                       "expected a point index in [1, 5], found '6'");
  require_tetgen_error(kNode1, replace(kEle1, "2 2 3 4 5", "2 2 3 -4 5"), "m.ele", 3,
                       "found '-4'");
  require_tetgen_error(kNode1, replace(kEle1, "2 2 3 4 5", "2 2 3 4 99999999999999"), "m.ele",
                       3, "found '99999999999999'");
  // Repeated vertices are the validator's business, not the reader's.
  CHECK(read_pair(kNode1, replace(kEle1, "2 2 3 4 5", "2 2 2 4 5")).tets[1] ==
        vsdm::Tet{1, 1, 3, 4});
}

TEST_CASE("tetgen: region attributes must be int32 integers", "[tetgen]") {
  require_tetgen_error(kNode1, replace(kEle1, "4 7\n", "4 1.5\n"), "m.ele", 2,
                       "expected an integral region attribute in the int32 range, found '1.5'");
  require_tetgen_error(kNode1, replace(kEle1, "4 7\n", "4 3000000000\n"), "m.ele", 2,
                       "found '3000000000'");
  require_tetgen_error(kNode1, replace(kEle1, "4 7\n", "4 -2147483649\n"), "m.ele", 2,
                       "found '-2147483649'");
  require_tetgen_error(kNode1, replace(kEle1, "4 7\n", "4 inf\n"), "m.ele", 2, "found 'inf'");
  require_tetgen_error(kNode1, replace(kEle1, "4 7\n", "4 nan\n"), "m.ele", 2, "found 'nan'");
  require_tetgen_error(kNode1, replace(kEle1, "4 7\n", "4 one\n"), "m.ele", 2, "found 'one'");
  const vsdm::TetMesh m =
      read_pair(kNode1, replace(replace(kEle1, "4 7\n", "4 2147483647.0\n"), "5 -3\n",
                                "5 -2147483648\n"));
  CHECK(m.labels == std::vector<std::int32_t>{2147483647, -2147483648});
  CHECK(read_pair(kNode1, replace(kEle1, "4 7\n", "4 -0.0\n")).labels[0] == 0);
}

TEST_CASE("tetgen: short and long lines, wrong counts", "[tetgen]") {
  require_tetgen_error(kNode1, replace(kEle1, "4 7\n", "4\n"), "m.ele", 2,
                       "expected region attribute, found end of line");
  require_tetgen_error(kNode1, replace(kEle1, "4 7\n", "4 7 8\n"), "m.ele", 2,
                       "expected end of line after the tetrahedron, found '8'");
  require_tetgen_error(kNode1, replace(kEle1, "1 1 2 3 4 7", "1 1 2 3"), "m.ele", 2,
                       "expected point index, found end of line");
  require_tetgen_error(replace(kNode1, "2 1 0 0", "2 1 0"), kEle1, "m.node", 4,
                       "expected z coordinate, found end of line");
  require_tetgen_error(replace(kNode1, "2 1 0 0", "2 1 0 0 0"), kEle1, "m.node", 4,
                       "expected end of line after the point, found '0'");
  require_tetgen_error(replace(kNode1, "5 3 0 0", "5 3 1 0"), kEle1, "m.node", 3,
                       "expected point attribute, found end of line");
  require_tetgen_error(replace(kNode1, "5 3 0 0", "5 3 0 1"), kEle1, "m.node", 3,
                       "expected boundary marker, found end of line");
  require_tetgen_error(replace(kNode1, "5 3 0 0", "5 3 0 2"), kEle1, "m.node", 2,
                       "expected number of boundary markers 0 or 1, found '2'");
  require_tetgen_error(replace(kNode1, "5 3 0 0", "5 2 0 0"), kEle1, "m.node", 2,
                       "expected dimension 3, found '2'");
  require_tetgen_error(replace(kNode1, "5 3 0 0", "5 3 0 0 0"), kEle1, "m.node", 2,
                       "expected end of line after the .node header, found '0'");
  // Too few records: a padding comment keeps the count plausible for check_count.
  const std::string pad = "# padding padding padding padding padding\n";
  require_tetgen_error(replace(kNode1, "5 3 0 0", "6 3 0 0") + pad, kEle1, "m.node", 9,
                       "expected point index, found end of file");
  require_tetgen_error(replace(kNode1, "5 3 0 0", "6 3 0 0"), kEle1, "m.node", 2,
                       "number of points 6 exceeds what the remaining 41 bytes");
  require_tetgen_error(replace(kNode1, "5 3 0 0", "4 3 0 0"), kEle1, "m.node", 7,
                       "expected end of file after 4 points, found '5'");
  require_tetgen_error(kNode1, replace(kEle1, "2 4 1", "3 4 1") + pad, "m.ele", 5,
                       "expected tetrahedron index, found end of file");
  require_tetgen_error(kNode1, replace(kEle1, "2 4 1", "1 4 1"), "m.ele", 3,
                       "expected end of file after 1 tetrahedra, found '2'");
  require_tetgen_error(kNode1, "0 4 1\n", "m.ele", 1,
                       "expected at least one tetrahedron, found '0'");
  require_tetgen_error("0 3 0 0\n", kEle1, "m.node", 1, "expected at least one point, found '0'");
  require_tetgen_error(replace(kNode1, "2 1 0 0", "2 1 x 0"), kEle1, "m.node", 4,
                       "expected y coordinate, found 'x'");
  require_tetgen_error(replace(kNode1, "2 1 0 0", "2 nan 0 0"), kEle1, "m.node", 4,
                       "expected finite x coordinate, found 'nan'");
  require_tetgen_error(replace(kNode1, "2 1 0 0", "2 1 -inf 0"), kEle1, "m.node", 4,
                       "expected finite y coordinate, found '-inf'");
}

TEST_CASE("tetgen: lying counts fail fast", "[tetgen]") {
  require_tetgen_error(replace(kNode1, "5 3 0 0", "1000000000000 3 0 0"), kEle1, "m.node", 2,
                       "number of points 1000000000000 exceeds what the remaining");
  require_tetgen_error(kNode1, replace(kEle1, "2 4 1", "1000000000000 4 1"), "m.ele", 1,
                       "number of tetrahedra 1000000000000 exceeds");
  require_tetgen_error(replace(kNode1, "5 3 0 0", "5 3 1000000000000 0"), kEle1, "m.node", 3,
                       "expected point attribute, found end of line");
  require_tetgen_error(kNode1, replace(kEle1, "2 4 1", "2 4 -1"), "m.ele", 1,
                       "expected number of tetrahedron attributes >= 0, found '-1'");
}

TEST_CASE("tetgen: every truncation of a valid pair is an error", "[tetgen]") {
  REQUIRE_NOTHROW(read_pair(kNode1, kEle1));
  for (std::size_t len = 0; len + 1 < kNode1.size(); ++len) {
    INFO(".node prefix of " << len << " bytes");
    const ParseError e = tetgen_error(kNode1.substr(0, len), kEle1);
    CHECK(e.file() == "m.node");
    CHECK_THAT(e.message(), Contains("expected") || Contains("exceeds"));
  }
  for (std::size_t len = 0; len + 1 < kEle1.size(); ++len) {
    INFO(".ele prefix of " << len << " bytes");
    const std::string cut = kEle1.substr(0, len);
    const ParseError e = tetgen_error(kNode1, cut);
    CHECK(e.file() == "m.ele");
    CHECK_THAT(e.message(), Contains("expected") || Contains("exceeds"));
  }
}

TEST_CASE("tetgen: pair paths", "[tetgen]") {
  std::string node, ele;
  vsdm::tetgen_pair_paths("dir/a.b.node", node, ele);
  CHECK(node == "dir/a.b.node");
  CHECK(ele == "dir/a.b.ele");
  vsdm::tetgen_pair_paths("x.ele", node, ele);
  CHECK(node == "x.node");
  CHECK(ele == "x.ele");
  for (const char* bad : {"x.mesh", "x.node.bak", "node", "x.elem", ""}) {
    REQUIRE_THROWS_AS(vsdm::tetgen_pair_paths(bad, node, ele), ParseError);
    try {
      vsdm::tetgen_pair_paths(bad, node, ele);
    } catch (const ParseError& e) {
      CHECK(e.file() == bad);
      CHECK(e.line() == 0);
      CHECK(e.message() == "expected a .node or .ele file");
    }
  }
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

}  // namespace

TEST_CASE("tetgen writer: round trip is bit-identical", "[tetgen]") {
  vsdm::TetMesh m;
  m.points = {{0.1, 1e-300, 5e-324},
              {-0.0, 1e300, -1e300},
              {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
               std::numeric_limits<double>::min()},
              {1.0 / 3.0, -2.0 / 3.0, 0.0}};
  std::mt19937_64 rng(987654321);
  while (m.points.size() < 500) {
    vsdm::Point3 p;
    for (double& c : p) {
      do {
        const std::uint64_t b = rng();
        std::memcpy(&c, &b, sizeof c);
      } while (!std::isfinite(c));
    }
    m.points.push_back(p);
  }
  std::uniform_int_distribution<std::int32_t> vertex(0, 499);
  std::uniform_int_distribution<std::int32_t> label(std::numeric_limits<std::int32_t>::min(),
                                                    std::numeric_limits<std::int32_t>::max());
  for (int t = 0; t < 400; ++t) {
    m.tets.push_back({vertex(rng), vertex(rng), vertex(rng), vertex(rng)});
    m.labels.push_back(label(rng));
  }
  m.labels[0] = std::numeric_limits<std::int32_t>::min();
  m.labels[1] = std::numeric_limits<std::int32_t>::max();
  std::string node, ele;
  vsdm::write_tetgen_strings(m, node, ele);
  CHECK(node.rfind("500 3 0 0\n1 0.1 1e-300 5e-324\n2 -0 1e+300 -1e+300\n", 0) == 0);
  CHECK(ele.rfind("400 4 1\n1 ", 0) == 0);
  CHECK(ele.find(" -2147483648\n2 ") != std::string::npos);
  vsdm::ReadInfo info;
  const vsdm::TetMesh back = read_pair(node, ele, &info);
  CHECK(info.notes.empty());
  require_same(m, back);
  CHECK(std::signbit(back.points[1][0]));
  CHECK(back.points[0][2] == 5e-324);
}

TEST_CASE("tetgen writer: cube mesh round trip", "[tetgen]") {
  vsdm::CubeMeshOptions opt;
  opt.n = 5;
  opt.jitter = 0.12;
  opt.seed = 3;
  vsdm::TetMesh m = vsdm::make_cube_mesh(opt);
  REQUIRE(m.tets.size() == 6 * 5 * 5 * 5);
  for (std::size_t t = 0; t < m.labels.size(); ++t) m.labels[t] = static_cast<std::int32_t>(t % 7);
  std::string node, ele;
  vsdm::write_tetgen_strings(m, node, ele);
  require_same(m, read_pair(node, ele));
}

TEST_CASE("tetgen writer: exact text and contract checks", "[tetgen]") {
  vsdm::TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}};
  m.labels = {-5};
  std::string node, ele;
  vsdm::write_tetgen_strings(m, node, ele);
  CHECK(node == "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  CHECK(ele == "1 4 1\n1 1 2 3 4 -5\n");
  m.tets[0][3] = 4;
  CHECK_THROWS_AS(vsdm::write_tetgen_strings(m, node, ele), std::invalid_argument);
  m.tets[0][3] = -1;
  CHECK_THROWS_AS(vsdm::write_tetgen_strings(m, node, ele), std::invalid_argument);
  m.tets[0][3] = 3;
  m.labels.clear();
  CHECK_THROWS_AS(vsdm::write_tetgen_strings(m, node, ele), std::invalid_argument);
}
