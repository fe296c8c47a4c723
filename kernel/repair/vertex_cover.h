#pragma once
// The minimum-weight vertex cover of a bipartite graph, by König's theorem:
// a maximum flow from a source through the left nodes (capacity: weight),
// the edges (unbounded) and the right nodes (capacity: weight) to a sink;
// the cover is the left nodes the source cannot reach in the residual
// graph and the right nodes it can (a minimum cut). vsdm prepare uses it to
// part two structures that share vertices (structure_repair.h): every pair
// of their tets around a shared vertex needs one of the two relabelled.

#include <cstdint>
#include <utility>
#include <vector>

namespace vsdm {

struct VertexCover {
  std::vector<std::uint8_t> left, right;  ///< 1: in the cover
  std::int64_t weight = 0;                ///< the cover's total weight (= the maximum flow)
};

/// left_weight[i], right_weight[j] >= 0; edges (i, j) between them (repeats
/// allowed). Dinic's algorithm, O(V^2 E) at worst, much less on these
/// graphs. Weights must sum to less than 2^62 (std::invalid_argument).
VertexCover min_weight_vertex_cover(const std::vector<std::int64_t>& left_weight,
                                    const std::vector<std::int64_t>& right_weight,
                                    const std::vector<std::pair<std::int32_t, std::int32_t>>& edges);

}  // namespace vsdm
