// io/mesh/mesh_io.h: every readable format round-trips every other one through
// files, coordinates bit for bit and labels exactly.
#include "io/mesh/mesh_io.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "tests/support/temp_dir.h"

#include "io/common/parse_error.h"
#include "kernel/generate/cube_mesh.h"

namespace fs = std::filesystem;

using vsdm::test::TempDir;

namespace {

vsdm::TetMesh adversarial_mesh() {
  vsdm::CubeMeshOptions o;
  o.n = 3;
  o.jitter = 0.3;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  std::mt19937_64 rng(99);
  const double specials[] = {0.1, -0.0, 5e-324, -5e-324, 1e300, -1e-300,
                             std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                             0.30000000000000004, 1.0 / 3.0};
  std::size_t k = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v)
    for (double& x : m.points[v]) {
      if (k < std::size(specials)) {
        x = specials[k++];
      } else if (v % 3 == 0) {
        do {
          const std::uint64_t b = rng();
          std::memcpy(&x, &b, sizeof x);
        } while (!std::isfinite(x));
      }
    }
  for (auto& l : m.labels) l = static_cast<std::int32_t>(rng() % 2000) - 1000;
  m.labels[0] = std::numeric_limits<std::int32_t>::min();
  m.labels[1] = std::numeric_limits<std::int32_t>::max();
  return m;
}

void require_same(const vsdm::TetMesh& a, const vsdm::TetMesh& b) {
  REQUIRE(a.points.size() == b.points.size());
  REQUIRE(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(vsdm::Point3)) == 0);
  REQUIRE(a.tets == b.tets);
  REQUIRE(a.labels == b.labels);
}

}  // namespace

TEST_CASE("each format round-trips through a file", "[round_trip]") {
  TempDir d;
  const vsdm::TetMesh m = adversarial_mesh();
  for (const char* ext : {".mesh", ".vtk", ".vtu", ".msh", ".node", ".ele"}) {
    INFO(ext);
    const std::string p = d.path + "/m" + ext;
    vsdm::write_mesh(p, m);
    vsdm::ReadInfo info;
    const vsdm::TetMesh back = vsdm::read_mesh(p, &info);
    CHECK(info.format == vsdm::format_from_path(p));
    require_same(m, back);
  }
}

TEST_CASE("a chain through every format returns the same mesh", "[round_trip]") {
  TempDir d;
  const vsdm::TetMesh m = adversarial_mesh();
  vsdm::TetMesh cur = m;
  for (const char* ext : {".vtk", ".vtu", ".msh", ".node", ".mesh", ".vtu", ".vtk", ".mesh"}) {
    const std::string p = d.path + "/chain" + ext;
    vsdm::write_mesh(p, cur);
    cur = vsdm::read_mesh(p);
  }
  require_same(m, cur);
}

TEST_CASE("dispatch names the format or refuses the extension", "[round_trip]") {
  CHECK(vsdm::format_from_path("a/b.MESH") == vsdm::MeshFormat::Medit);
  CHECK(vsdm::format_from_path("x.vtu") == vsdm::MeshFormat::Vtu);
  CHECK(vsdm::format_from_path("x.ele") == vsdm::MeshFormat::TetGen);
  try {
    vsdm::format_from_path("brain.stl");
    FAIL("no throw");
  } catch (const vsdm::ParseError& e) {
    CHECK(std::string(e.what()).find("brain.stl: unknown mesh format '.stl'") == 0);
  }
  CHECK_THROWS_AS(vsdm::read_mesh("/nonexistent/x.vtu"), vsdm::ParseError);
}
