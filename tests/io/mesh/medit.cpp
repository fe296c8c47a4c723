// io/mesh/medit_reader.h, io/mesh/medit_writer.h: valid files, each kind of malformed
// file with the expected error, and bit-exact round trips.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "io/mesh/medit_reader.h"
#include "io/mesh/medit_writer.h"
#include "io/common/parse_error.h"
#include "kernel/generate/cube_mesh.h"

using vsdm::ParseError;
using vsdm::TetMesh;

namespace {

const char* kValid =
    "MeshVersionFormatted 2\n"
    "# a comment\n"
    "Dimension 3\n"
    "Vertices\n5\n"
    "0 0 0 1\n1 0 0 1\n0 1 0 0\n0 0 1 0\n0.1 0.2 -0.30000000000000004 3\n"
    "Triangles\n2\n1 2 3 4\n1 2 4 4\n"
    "Tetrahedra\n2\n"
    "1 2 3 4 12\n2 3 4 5 -7\n"
    "Corners\n1\n1\n"
    "End\n";

// Runs the reader and returns the ParseError it must throw.
ParseError error_of(const std::string& text) {
  try {
    vsdm::read_medit(text, "bad.mesh");
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("no ParseError for:\n" << text);
  return ParseError("", 0, "");
}

std::string with_tets(const std::string& tets) {
  return "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n" + tets;
}

}  // namespace

TEST_CASE("MEDIT: a valid file with triangles and corners", "[medit]") {
  vsdm::ReadInfo info;
  const TetMesh m = vsdm::read_medit(kValid, "ok.mesh", &info);
  REQUIRE(m.points.size() == 5);
  REQUIRE(m.tets.size() == 2);
  CHECK(m.points[4][0] == 0.1);
  CHECK(m.points[4][2] == -0.30000000000000004);
  CHECK(m.tets[0] == vsdm::Tet{0, 1, 2, 3});
  CHECK(m.tets[1] == vsdm::Tet{1, 2, 3, 4});
  CHECK(m.labels == std::vector<std::int32_t>{12, -7});
  CHECK(info.version == "2");
  CHECK(info.format == vsdm::MeshFormat::Medit);
  CHECK(info.notes.size() == 2);  // triangles and corners read past
}

TEST_CASE("MEDIT: version 1, lower-case keywords, no End", "[medit]") {
  const TetMesh m = vsdm::read_medit(
      "meshversionformatted 1\ndimension\n3\nvertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
      "tetrahedra\n1\n1 2 3 4 0",
      "v1.mesh");
  CHECK(m.tets.size() == 1);
  CHECK(m.labels[0] == 0);
}

TEST_CASE("MEDIT: malformed files give file:line: expected ..., found ...", "[medit]") {
  struct Case {
    std::string text;
    std::size_t line;
    std::string contains;
  };
  const std::vector<Case> cases = {
      {"", 1, "expected 'MeshVersionFormatted', found end of file"},
      {"MeshVersion 2\n", 1, "expected 'MeshVersionFormatted', found 'MeshVersion'"},
      {"MeshVersionFormatted 7\n", 1, "expected MeshVersionFormatted 1 or 2, found 7"},
      {"MeshVersionFormatted 2\nDimension 2\n", 2, "expected Dimension 3, found 2"},
      {"MeshVersionFormatted 2\nVertices\n0\n", 2, "expected 'Dimension 3' before the first section"},
      {"MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n1 0 zero 0\n", 6, "expected z coordinate, found 'zero'"},
      {"MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n1 0 nan 0\n", 6, "expected finite z coordinate, found 'nan'"},
      {"MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n1 inf 0 0\n", 6, "expected finite y coordinate, found 'inf'"},
      {"MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n", 4, "exceeds what the remaining"},
      {"MeshVersionFormatted 2\nDimension 3\nVertices\n1000000000000\n0 0 0 0\n", 4, "expected vertex count in [0, 2147483647]"},
      {"MeshVersionFormatted 2\nDimension 3\nVertices\n2000000000\n0 0 0 0\n", 4, "vertex count 2000000000 exceeds"},
      {"MeshVersionFormatted 2\nDimension 3\nTetrahedra\n0\n", 3, "expected a Vertices section before Tetrahedra"},
      {with_tets("1\n1 2 3 5 0\n"), 11, "expected vertex index (1-based) in [1, 4], found '5'"},
      {with_tets("1\n0 1 2 3 0\n"), 11, "expected vertex index (1-based) in [1, 4], found '0'"},
      {with_tets("1\n1 2 3 -1 0\n"), 11, "found '-1'"},
      {with_tets("1\n1 2 3 4 3000000000\n"), 11, "expected tetrahedron ref in [-2147483648, 2147483647]"},
      {with_tets("2\n1 2 3 4 0\n"), 10, "tetrahedron count 2 exceeds"},
      {with_tets("2\n1 2 3 4 0\n1 2 3 4 0 1 2 3 4 0\n"), 12, "expected a MEDIT section keyword"},
      {with_tets("1\n1 2 3 4 0\nHexahedra\n1\n1 2 3 4 1 2 3 4 0\n"), 13, "Hexahedra are not supported"},
      {with_tets("1\n1 2 3 4 0\nSolAtVertices\n1\n"), 12, "expected a MEDIT section keyword"},
      {"MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nEnd\n", 9,
       "expected a Tetrahedra section, found end of file"},
      {with_tets("0\n"), 10, "the Tetrahedra section is empty"},
      {with_tets("1\n1 2 3 4 0\nVertices\n0\n"), 12, "a second Vertices section"},
      {with_tets("1\n1 2 3 4 0\nTetrahedra\n0\n"), 12, "a second Tetrahedra section"},
  };
  for (const Case& c : cases) {
    const ParseError e = error_of(c.text);
    INFO(e.what());
    CHECK(e.file() == "bad.mesh");
    CHECK(e.line() == c.line);
    CHECK(std::string(e.what()).find(c.contains) != std::string::npos);
  }
}

TEST_CASE("MEDIT: truncation at every byte fails cleanly or parses a prefix", "[medit]") {
  // Cutting the valid file anywhere must give a ParseError or, where the cut
  // falls after the last tet, the same mesh: never a crash or another mesh.
  const std::string full = kValid;
  const TetMesh ref = vsdm::read_medit(full, "ok.mesh");
  int errors = 0;
  for (std::size_t n = 0; n < full.size(); ++n) {
    try {
      const TetMesh m = vsdm::read_medit(full.substr(0, n), "cut.mesh");
      CHECK(m.tets == ref.tets);
      CHECK(m.points == ref.points);
    } catch (const ParseError&) {
      ++errors;
    }
  }
  CHECK(errors > static_cast<int>(full.size()) / 2);
}

TEST_CASE("MEDIT: write then read is bit-exact", "[medit]") {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  o.jitter = 0.3;
  TetMesh m = vsdm::make_cube_mesh(o);
  std::mt19937_64 rng(3);
  for (std::size_t i = 0; i < m.labels.size(); ++i) m.labels[i] = static_cast<std::int32_t>(rng());
  m.points[0] = {0.1, -0.0, 5e-324};
  m.points[1] = {1e300, -1e-300, std::numeric_limits<double>::max()};
  for (std::size_t v = 2; v < 20; ++v)
    for (double& x : m.points[v]) {
      do {
        const std::uint64_t b = rng();
        std::memcpy(&x, &b, sizeof x);
      } while (!std::isfinite(x));
    }
  const std::string text = vsdm::write_medit_string(m);
  CHECK(text.rfind("MeshVersionFormatted 2", 0) == 0);
  const TetMesh back = vsdm::read_medit(text, "rt.mesh");
  REQUIRE(back.points.size() == m.points.size());
  CHECK(std::memcmp(back.points.data(), m.points.data(), m.points.size() * sizeof(vsdm::Point3)) == 0);
  CHECK(std::signbit(back.points[0][1]));
  CHECK(back.tets == m.tets);
  CHECK(back.labels == m.labels);
}
