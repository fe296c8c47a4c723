// kernel/repair/structure_facts.h: the repairs' own facts of a structure
// against validate_mesh's report of it (another code path), on random
// label sets with every kind of defect.
#include "kernel/repair/structure_facts.h"

#include <random>

#include <catch2/catch.hpp>

#include "kernel/mesh/validation.h"
#include "tests/support/labelled_cube.h"

TEST_CASE("structure facts agree with validate_mesh on random structures", "[structure_facts]") {
  std::mt19937_64 rng(31);
  std::size_t invalid = 0, valid = 0, nonmanifold = 0, touching = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::uniform_int_distribution<int> pick(0, 9);
    const int threshold = 1 + trial % 6;
    // Every third trial two clean blocks (valid); the others random cells
    // with single tets added (pieces, pinches, contact).
    const bool blocks = trial % 3 == 0;
    vsdm::TetMesh m = vsdm::test::labelled_cube(5, [&](int i, int j, int k) {
      if (blocks) return j >= 1 && j <= 3 && k >= 1 && k <= 3 ? (i == 1 ? 12 : i == 3 ? 51 : 1) : 1;
      const int x = pick(rng);
      return x < threshold ? 12 : x == threshold ? 51 : 1;
    });
    if (!blocks)
      for (int s = 0; s < 3; ++s) m.labels[rng() % m.tets.size()] = 12;
    const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
    const std::vector<std::vector<std::int32_t>> structures{{12}, {51}};
    vsdm::ValidationOptions vo;
    vo.structures = structures;
    const vsdm::MeshValidation v = vsdm::validate_mesh(m, vo);
    for (std::size_t k = 0; k < structures.size(); ++k) {
      const vsdm::StructureFacts f = vsdm::structure_facts(m, topo, structures, k);
      const vsdm::StructureReport& s = v.structures[k];
      CHECK(f.tets == s.tets);
      if (s.tets == 0) {
        CHECK(!f.valid());
        continue;
      }
      CHECK(f.tet_components == s.tet_components);
      CHECK(f.surface_components == s.surface.components.size());
      CHECK(f.euler == s.surface.euler());
      CHECK(f.nonmanifold_edges == s.surface.nonmanifold_edges);
      CHECK(f.nonmanifold_vertices == s.surface.nonmanifold_vertices);
      CHECK((f.outer_contact > 0) == s.touches_outer);
      CHECK((f.structure_contact > 0) == !s.touches.empty());
      const bool ok = s.tet_components == 1 && s.surface.is_sphere() && !s.touches_outer && s.touches.empty();
      CHECK(f.valid() == ok);
      CHECK((f.defects == 0) == ok);
      (ok ? valid : invalid) += 1;
      nonmanifold += f.nonmanifold_edges + f.nonmanifold_vertices > 0;
      touching += f.structure_contact > 0;
    }
  }
  CHECK(valid > 0);
  CHECK(invalid > 0);
  CHECK(nonmanifold > 0);
  CHECK(touching > 0);
}
