// Tests for io/mesh/gmsh_binary_reader.h (through read_gmsh): files Gmsh 4.8
// and meshio wrote (tests/io/mesh/fixtures/, with what meshio found in them),
// both byte orders, and bad binary input.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <cstring>
#include <string>
#include <vector>

#include "io/common/parse_error.h"
#include "io/mesh/gmsh_reader.h"
#include "io/mesh/mesh_io.h"
#include "tests/io/mesh/fixture_meshes.h"
#include "tests/io/mesh/read_info_helpers.h"

using Catch::Matchers::Contains;
using vsdm::ParseError;
using vsdm::read_gmsh;
using vsdm::TetMesh;
using vsdm::test::has_note;
using vsdm::test::require_same_mesh;

namespace {

std::string gmsh_error(const std::string& bytes) {
  try {
    read_gmsh(bytes, "bad.msh");
  } catch (const ParseError& e) {
    CHECK(e.file() == "bad.msh");
    return e.what();
  }
  FAIL("read_gmsh accepted the file");
  return {};
}

// A binary file written word by word, in either byte order.
class Binary {
 public:
  explicit Binary(bool big_endian, int size_bytes = 8) : be_(big_endian), ss_(size_bytes) {}
  Binary& text(const std::string& t) {
    s_ += t;
    return *this;
  }
  Binary& i32(std::int32_t v) { return word(static_cast<std::uint32_t>(v), 4); }
  Binary& size(std::uint64_t v) { return word(v, static_cast<std::size_t>(ss_)); }
  Binary& f64(double x) {
    std::uint64_t w;
    std::memcpy(&w, &x, sizeof w);
    return word(w, 8);
  }
  const std::string& str() const { return s_; }

 private:
  Binary& word(std::uint64_t w, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) s_ += static_cast<char>((w >> (8 * (be_ ? n - 1 - i : i))) & 0xff);
    return *this;
  }
  std::string s_;
  bool be_;
  int ss_;
};

// A 2.2 binary file: 5 nodes, one triangle block (physical 3), a tet block of
// 2 tets (physical 7, geometrical 1), in the given byte order.
std::string file22(bool be, std::int32_t tet_type = 4, std::int32_t last_node = 5, const std::string& nodes_count = "5") {
  Binary b(be);
  b.text("$MeshFormat\n2.2 1 8\n").i32(1).text("\n$EndMeshFormat\n$Nodes\n" + nodes_count + "\n");
  const double xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.2, 0.3}};
  for (int i = 0; i < 5; ++i) b.i32(i + 1).f64(xyz[i][0]).f64(xyz[i][1]).f64(xyz[i][2]);
  b.text("\n$EndNodes\n$Elements\n3\n");
  b.i32(2).i32(1).i32(2).i32(1).i32(3).i32(1).i32(1).i32(2).i32(3);                    // triangle
  b.i32(tet_type).i32(2).i32(2);                                                         // 2 tets
  b.i32(2).i32(7).i32(1).i32(1).i32(2).i32(3).i32(4);
  b.i32(3).i32(7).i32(1).i32(2).i32(3).i32(4).i32(last_node);
  b.text("\n$EndElements\n");
  return b.str();
}

// A 4.1 binary file: one volume entity (tag 2, physical 12), 5 nodes, 2 tets.
std::string file41(bool be, int ss = 8, std::uint64_t nodes_announced = 5, std::int32_t tet_type = 4) {
  Binary b(be, ss);
  b.text("$MeshFormat\n4.1 1 " + std::to_string(ss) + "\n").i32(1).text("\n$EndMeshFormat\n$Entities\n");
  b.size(0).size(0).size(0).size(1);
  b.i32(2);
  for (int k = 0; k < 6; ++k) b.f64(k < 3 ? 0.0 : 1.0);
  b.size(1).i32(12).size(0);
  b.text("\n$EndEntities\n$Nodes\n");
  b.size(1).size(nodes_announced).size(1).size(5);
  b.i32(3).i32(2).i32(0).size(5);
  for (int i = 1; i <= 5; ++i) b.size(static_cast<std::uint64_t>(i));
  const double xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.2, 0.3}};
  for (const auto& p : xyz) b.f64(p[0]).f64(p[1]).f64(p[2]);
  b.text("\n$EndNodes\n$Elements\n");
  b.size(1).size(2).size(1).size(2);
  b.i32(3).i32(2).i32(tet_type).size(2);
  b.size(1).size(1).size(2).size(3).size(4);
  b.size(2).size(2).size(3).size(4).size(5);
  b.text("\n$EndElements\n");
  return b.str();
}

}  // namespace

TEST_CASE("gmsh binary: the files Gmsh and meshio wrote read as meshio reads them, bit for bit", "[gmsh][binary]") {
  const char* const files[] = {"gmsh22_bin.msh",        "gmsh41_bin.msh",        "gmsh22_bin_be.msh",
                               "gmsh41_bin_be.msh",     "meshio_gmsh22_bin.msh", "meshio_gmsh41_bin.msh",
                               "gmsh22_ascii.msh",      "gmsh41_ascii.msh"};
  for (const char* f : files) {
    INFO(f);
    vsdm::ReadInfo info;
    const TetMesh m = vsdm::read_mesh(vsdm::test::mesh_fixture_path(f), &info);
    require_same_mesh(m, vsdm::test::expected_fixture_mesh(f));
    const std::string name = f;
    if (name.find("_bin") != std::string::npos)
      CHECK(has_note(info, name.find("_be") != std::string::npos ? "binary, big endian" : "binary, little endian"));
    CHECK(info.version == (name.find("22") != std::string::npos ? "2.2" : "4.1"));
  }
  // Gmsh's binary and ASCII files of one mesh: the same tets and labels;
  // the ASCII file's 16 significant digits are within an ulp or so.
  const TetMesh bin = read_gmsh(vsdm::test::mesh_fixture_bytes("gmsh41_bin.msh"), "b.msh");
  const TetMesh text = read_gmsh(vsdm::test::mesh_fixture_bytes("gmsh41_ascii.msh"), "a.msh");
  CHECK(bin.tets == text.tets);
  CHECK(bin.labels == text.labels);
  for (std::size_t i = 0; i < bin.points.size(); ++i)
    for (int k = 0; k < 3; ++k) CHECK(std::abs(bin.points[i][k] - text.points[i][k]) <= 1e-15 * std::max(1.0, std::abs(bin.points[i][k])));
  CHECK(std::count(bin.labels.begin(), bin.labels.end(), 7) == 24);
  CHECK(std::count(bin.labels.begin(), bin.labels.end(), 12) == 24);
  vsdm::ReadInfo info;
  read_gmsh(vsdm::test::mesh_fixture_bytes("gmsh22_bin.msh"), "b.msh", &info);
  CHECK(has_note(info, "skipped 4 lower-dimensional elements (4 surface elements)"));
}

TEST_CASE("gmsh binary: both byte orders and both size_t widths", "[gmsh][binary]") {
  for (const bool be : {false, true}) {
    INFO("big endian " << be);
    vsdm::ReadInfo info;
    const TetMesh m = read_gmsh(file22(be), "t.msh", &info);
    REQUIRE(m.tets.size() == 2);
    CHECK(m.tets[1] == vsdm::Tet{1, 2, 3, 4});
    CHECK(m.labels == std::vector<std::int32_t>{7, 7});
    CHECK(m.points[4] == vsdm::Point3{0.1, 0.2, 0.3});
    CHECK(has_note(info, "skipped 1 lower-dimensional elements (1 surface elements)"));
    for (const int ss : {4, 8}) {
      const TetMesh m4 = read_gmsh(file41(be, ss), "t.msh");
      CHECK(m4.tets == m.tets);
      CHECK(m4.labels == std::vector<std::int32_t>{12, 12});
      CHECK(m4.points == m.points);
    }
  }
}

TEST_CASE("gmsh binary: bad input gets an error naming the byte", "[gmsh][binary]") {
  CHECK_THAT(gmsh_error(file22(false, 5)), Contains("found element type 5 (8-node hexahedron)"));
  CHECK_THAT(gmsh_error(file41(true, 8, 5, 6)), Contains("found element type 6 (6-node prism)"));
  CHECK_THAT(gmsh_error(file22(false, 4, 9)), Contains("expected a node tag defined in $Nodes, found '9'"));
  CHECK_THAT(gmsh_error(file22(false, 4, 5, "1000000000")),
             Contains("number of nodes 1000000000 exceeds what the remaining"));
  CHECK_THAT(gmsh_error(file41(false, 8, 6)), Contains("6 nodes announced by the $Nodes header, 5 found"));
  CHECK_THAT(gmsh_error(file41(false, 8, 1u << 30)), Contains("number of nodes 1073741824 exceeds"));
  // The byte-order check.
  std::string swapped = file22(false);
  swapped[20] = 2;
  CHECK_THAT(gmsh_error(swapped), Contains("bad.msh: at byte 20: expected the binary integer 1"));
  std::string d4 = file22(false);
  d4.replace(d4.find("2.2 1 8"), 7, "2.2 1 4");
  CHECK_THAT(gmsh_error(d4), Contains("bad.msh:2: expected data size 8"));
  std::string d2 = file41(false);
  d2.replace(d2.find("4.1 1 8"), 7, "4.1 1 2");
  CHECK_THAT(gmsh_error(d2), Contains("bad.msh:2: expected data size 4 or 8"));
  // NaN coordinates.
  std::string nan = file22(false);
  const double q = std::numeric_limits<double>::quiet_NaN();
  const std::size_t first_x = nan.find("$Nodes\n5\n") + 9 + 4;
  std::memcpy(&nan[first_x], &q, 8);
  CHECK_THAT(gmsh_error(nan), Contains("at byte " + std::to_string(first_x) + ": expected a finite coordinate, found NaN"));
  // Every truncation of a real binary file is an error, never a crash.
  for (const char* f : {"gmsh22_bin.msh", "gmsh41_bin.msh", "gmsh41_bin_be.msh"}) {
    const std::string good = vsdm::test::mesh_fixture_bytes(f);
    std::size_t errors = 0;
    for (std::size_t n = 0; n < good.size() - 1; ++n) {
      try {
        read_gmsh(good.substr(0, n), "cut.msh");
      } catch (const ParseError&) {
        ++errors;
      }
    }
    INFO(f);
    // A cut just before the final newline still holds the whole mesh.
    CHECK(errors == good.size() - 1);
  }
}
