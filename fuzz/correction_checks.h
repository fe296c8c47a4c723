#pragma once
// Shared by the correction harnesses (fuzz_surface_correction,
// fuzz_correction_budget): the input bytes (fuzz_bytes.h), and the
// rational count of non-positive tets (GMP, tests/support/exact_oracle.h),
// independent of CGAL's filtered predicates.

#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_bytes.h"
#include "kernel/mesh/tet_mesh.h"
#include "tests/support/exact_oracle.h"

namespace vsdm::fuzz {

/// Tets whose rational orientation is not strictly positive.
inline std::size_t rational_non_positive(const TetMesh& m) {
  std::size_t n = 0;
  for (const Tet& q : m.tets)
    n += test::rational_orientation(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]) != Sign::Positive;
  return n;
}

}  // namespace vsdm::fuzz
