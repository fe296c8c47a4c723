#pragma once
// The exact census: the sign of every tet of a mesh, by exact predicates on
// the stored doubles, in one pass. It runs after every pipeline stage and is
// what "certified" means in this project.

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

class ThreadPool;

struct Census {
  std::size_t positive = 0;
  std::size_t zero = 0;       ///< degenerate (flat) tets: never "not inverted"
  std::size_t negative = 0;
  std::vector<std::int32_t> zero_ids;      ///< every degenerate tet, ascending
  std::vector<std::int32_t> negative_ids;  ///< every inverted tet, ascending
  /// The tet with the smallest |signed volume| in binary64 (information
  /// only; -1 for an empty mesh) and that approximate volume.
  std::int32_t min_abs_volume_tet = -1;
  double min_abs_volume = 0.0;

  std::size_t total() const { return positive + zero + negative; }
  /// Every tet strictly positive (and at least one tet).
  bool all_positive() const { return total() > 0 && positive == total(); }
  /// Every tet strictly negative: a consistently mirrored mesh, fixable by
  /// swapping two vertices of every tet.
  bool mirrored() const { return total() > 0 && negative == total(); }
};

/// Exact census of all tets. Every index must be in range (validate first);
/// std::invalid_argument otherwise, and for non-finite coordinates.
Census exact_census(const TetMesh& mesh);

/// The same census with the tets split over the pool's threads: the same
/// result, field for field, for any number of threads.
Census exact_census(const TetMesh& mesh, ThreadPool& pool);

/// Exact census of the listed tets only (for the tets touched by a move).
Census exact_census(const TetMesh& mesh, const std::vector<std::int32_t>& tet_ids);

}  // namespace vsdm
