#pragma once
// The committed fixtures of tests/io/mesh/fixtures/: files written by Gmsh,
// meshio and VTK (make_fixtures.py regenerates them), each with the content
// an independent reader found in it (NAME.expected: points as C99 hex
// floats, so exact binary64; tets as 0-based indices and a label).

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "io/common/file_util.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm::test {

inline std::string mesh_fixture_path(const std::string& name) {
  return std::string(VSDM_SOURCE_DIR) + "/tests/io/mesh/fixtures/" + name;
}

inline std::string mesh_fixture_bytes(const std::string& name) { return read_file(mesh_fixture_path(name)); }

/// The expected mesh of fixture `name` (its NAME.expected file).
inline TetMesh expected_fixture_mesh(const std::string& name) {
  std::ifstream in(mesh_fixture_path(name + ".expected"));
  REQUIRE(in.good());
  std::string line, word;
  std::getline(in, line);  // the comment naming the reader
  std::size_t n = 0;
  in >> word >> n;
  REQUIRE(word == "points");
  TetMesh m;
  for (std::size_t i = 0; i < n; ++i) {
    Point3 p;
    for (double& x : p) {
      std::string hex;
      in >> hex;
      char* end = nullptr;
      x = std::strtod(hex.c_str(), &end);  // C99 hex floats are exact
      REQUIRE(end == hex.c_str() + hex.size());
    }
    m.points.push_back(p);
  }
  in >> word >> n;
  REQUIRE(word == "tets");
  for (std::size_t i = 0; i < n; ++i) {
    Tet t;
    std::int32_t label = 0;
    in >> t[0] >> t[1] >> t[2] >> t[3] >> label;
    m.tets.push_back(t);
    m.labels.push_back(label);
  }
  REQUIRE(in.good());
  return m;
}

/// got and want hold the same points bit for bit, the same tets and labels.
inline void require_same_mesh(const TetMesh& got, const TetMesh& want) {
  REQUIRE(got.points.size() == want.points.size());
  CHECK(std::memcmp(got.points.data(), want.points.data(), got.points.size() * sizeof(Point3)) == 0);
  CHECK(got.tets == want.tets);
  CHECK(got.labels == want.labels);
}

}  // namespace vsdm::test
