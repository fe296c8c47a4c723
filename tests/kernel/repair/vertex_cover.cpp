// kernel/repair/vertex_cover.h: minimum-weight bipartite vertex covers
// against a brute force over every subset of the left side.
#include "kernel/repair/vertex_cover.h"

#include <random>

#include <catch2/catch.hpp>

namespace {

using Edges = std::vector<std::pair<std::int32_t, std::int32_t>>;

// Choosing the left part S of the cover forces every right neighbour of a
// left node outside S into it; the best S wins.
std::int64_t brute_force(const std::vector<std::int64_t>& lw, const std::vector<std::int64_t>& rw, const Edges& edges) {
  std::int64_t best = -1;
  for (std::uint32_t s = 0; s < (1u << lw.size()); ++s) {
    std::vector<std::uint8_t> right(rw.size(), 0);
    std::int64_t w = 0;
    for (std::size_t i = 0; i < lw.size(); ++i)
      if (s >> i & 1) w += lw[i];
    for (const auto& [i, j] : edges)
      if (!(s >> i & 1)) right[j] = 1;
    for (std::size_t j = 0; j < rw.size(); ++j)
      if (right[j]) w += rw[j];
    if (best < 0 || w < best) best = w;
  }
  return best;
}

}  // namespace

TEST_CASE("a star and a path: the obvious covers", "[vertex_cover]") {
  // One heavy left node against three light right ones: take the three.
  const vsdm::VertexCover a = vsdm::min_weight_vertex_cover({10}, {2, 3, 4}, {{0, 0}, {0, 1}, {0, 2}});
  CHECK(a.weight == 9);
  CHECK(a.left == std::vector<std::uint8_t>{0});
  CHECK(a.right == std::vector<std::uint8_t>{1, 1, 1});
  // A light left node: take it.
  const vsdm::VertexCover b = vsdm::min_weight_vertex_cover({8}, {2, 3, 4}, {{0, 0}, {0, 1}, {0, 2}});
  CHECK(b.weight == 8);
  CHECK(b.left == std::vector<std::uint8_t>{1});
  CHECK(b.right == std::vector<std::uint8_t>{0, 0, 0});
  // No edge: nothing.
  const vsdm::VertexCover c = vsdm::min_weight_vertex_cover({1, 2}, {3}, {});
  CHECK(c.weight == 0);
  CHECK_THROWS_AS(vsdm::min_weight_vertex_cover({1}, {1}, {{0, 1}}), std::invalid_argument);
  CHECK_THROWS_AS(vsdm::min_weight_vertex_cover({-1}, {1}, {{0, 0}}), std::invalid_argument);
}

TEST_CASE("random bipartite graphs: the cover is a cover and as light as the brute force", "[vertex_cover]") {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t nl = 1 + rng() % 10, nr = 1 + rng() % 10;
    std::vector<std::int64_t> lw(nl), rw(nr);
    for (auto& w : lw) w = static_cast<std::int64_t>(rng() % 50);
    for (auto& w : rw) w = static_cast<std::int64_t>(rng() % 50);
    Edges edges;
    const std::size_t ne = rng() % (nl * nr + 1);
    for (std::size_t e = 0; e < ne; ++e)
      edges.push_back({static_cast<std::int32_t>(rng() % nl), static_cast<std::int32_t>(rng() % nr)});
    const vsdm::VertexCover c = vsdm::min_weight_vertex_cover(lw, rw, edges);
    std::int64_t w = 0;
    for (std::size_t i = 0; i < nl; ++i) w += c.left[i] ? lw[i] : 0;
    for (std::size_t j = 0; j < nr; ++j) w += c.right[j] ? rw[j] : 0;
    CHECK(w == c.weight);
    for (const auto& [i, j] : edges) CHECK((c.left[i] || c.right[j]));
    CHECK(c.weight == brute_force(lw, rw, edges));
  }
}
