#include "kernel/repair/vertex_cover.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace vsdm {
namespace {

// Dinic's maximum flow over an adjacency list of paired arcs (arc a and
// a ^ 1 are each other's reverse).
class MaxFlow {
 public:
  explicit MaxFlow(std::size_t nodes) : first_(nodes, -1), level_(nodes), next_arc_(nodes) {}

  void add(std::int32_t from, std::int32_t to, std::int64_t capacity) {
    arcs_.push_back({to, first_[from], capacity});
    first_[from] = static_cast<std::int32_t>(arcs_.size() - 1);
    arcs_.push_back({from, first_[to], 0});
    first_[to] = static_cast<std::int32_t>(arcs_.size() - 1);
  }

  std::int64_t run(std::int32_t s, std::int32_t t) {
    std::int64_t flow = 0;
    while (levels(s, t)) {
      for (std::size_t v = 0; v < first_.size(); ++v) next_arc_[v] = first_[v];
      for (std::int64_t f; (f = push(s, t, std::numeric_limits<std::int64_t>::max())) > 0;) flow += f;
    }
    return flow;
  }

  /// After run: whether v is reachable from s in the residual graph.
  std::vector<std::uint8_t> reachable(std::int32_t s) const {
    std::vector<std::uint8_t> seen(first_.size(), 0);
    std::vector<std::int32_t> stack{s};
    seen[s] = 1;
    while (!stack.empty()) {
      const std::int32_t v = stack.back();
      stack.pop_back();
      for (std::int32_t a = first_[v]; a >= 0; a = arcs_[a].next)
        if (arcs_[a].capacity > 0 && !seen[arcs_[a].to]) {
          seen[arcs_[a].to] = 1;
          stack.push_back(arcs_[a].to);
        }
    }
    return seen;
  }

 private:
  struct Arc {
    std::int32_t to, next;
    std::int64_t capacity;
  };

  bool levels(std::int32_t s, std::int32_t t) {
    std::fill(level_.begin(), level_.end(), -1);
    std::vector<std::int32_t> queue{s};
    level_[s] = 0;
    for (std::size_t i = 0; i < queue.size(); ++i)
      for (std::int32_t a = first_[queue[i]]; a >= 0; a = arcs_[a].next)
        if (arcs_[a].capacity > 0 && level_[arcs_[a].to] < 0) {
          level_[arcs_[a].to] = level_[queue[i]] + 1;
          queue.push_back(arcs_[a].to);
        }
    return level_[t] >= 0;
  }

  // One augmenting path of the level graph, depth first with the
  // current-arc pointers (the recursion is as deep as the sink's level).
  std::int64_t push(std::int32_t v, std::int32_t t, std::int64_t limit) {
    if (v == t) return limit;
    for (std::int32_t& a = next_arc_[v]; a >= 0; a = arcs_[a].next) {
      Arc& arc = arcs_[a];
      if (arc.capacity <= 0 || level_[arc.to] != level_[v] + 1) continue;
      const std::int64_t f = push(arc.to, t, std::min(limit, arc.capacity));
      if (f > 0) {
        arc.capacity -= f;
        arcs_[a ^ 1].capacity += f;
        return f;
      }
    }
    return 0;
  }

  std::vector<Arc> arcs_;
  std::vector<std::int32_t> first_, level_, next_arc_;
};

}  // namespace

VertexCover min_weight_vertex_cover(const std::vector<std::int64_t>& left_weight,
                                    const std::vector<std::int64_t>& right_weight,
                                    const std::vector<std::pair<std::int32_t, std::int32_t>>& edges) {
  const auto nl = static_cast<std::int32_t>(left_weight.size());
  const auto nr = static_cast<std::int32_t>(right_weight.size());
  std::int64_t total = 0;
  for (const auto* w : {&left_weight, &right_weight})
    for (const std::int64_t x : *w) {
      if (x < 0) throw std::invalid_argument("min_weight_vertex_cover: a negative weight");
      if (x > (std::int64_t{1} << 62) - total) throw std::invalid_argument("min_weight_vertex_cover: weights too large");
      total += x;
    }
  const std::int32_t s = nl + nr, t = s + 1;
  MaxFlow flow(static_cast<std::size_t>(nl + nr + 2));
  for (std::int32_t i = 0; i < nl; ++i) flow.add(s, i, left_weight[i]);
  for (std::int32_t j = 0; j < nr; ++j) flow.add(nl + j, t, right_weight[j]);
  // "Unbounded": more than every weight together, so no edge is ever cut.
  for (const auto& [i, j] : edges) {
    if (i < 0 || i >= nl || j < 0 || j >= nr) throw std::invalid_argument("min_weight_vertex_cover: an edge out of range");
    flow.add(i, nl + j, total + 1);
  }
  VertexCover c;
  c.weight = flow.run(s, t);
  const std::vector<std::uint8_t> seen = flow.reachable(s);
  c.left.assign(left_weight.size(), 0);
  c.right.assign(right_weight.size(), 0);
  for (std::int32_t i = 0; i < nl; ++i) c.left[i] = !seen[i];
  for (std::int32_t j = 0; j < nr; ++j) c.right[j] = seen[nl + j];
  return c;
}

}  // namespace vsdm
