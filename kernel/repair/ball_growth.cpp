#include "kernel/repair/ball_growth.h"

#include <algorithm>
#include <queue>

namespace vsdm {

BallRegion::BallRegion(const TetMesh& mesh, const MeshTopology& topo, bool with_cone)
    : mesh_(mesh), topo_(topo), cone_(with_cone), in_(mesh.tets.size(), 0), vertex_count_(mesh.points.size(), 0) {}

bool BallRegion::vertex_in(std::int32_t v) const { return vertex_count_[v] > 0 || (cone_ && topo_.on_boundary(v)); }

bool BallRegion::edge_in(std::int32_t u, std::int32_t w) const {
  if (vertex_count_[u] == 0 && !(cone_ && topo_.on_boundary(u))) return false;
  const bool boundary_edge_possible = cone_ && topo_.on_boundary(u) && topo_.on_boundary(w);
  for (const std::int32_t t : topo_.one_ball(u)) {
    const Tet& q = mesh_.tets[t];
    if (std::find(q.begin(), q.end(), w) == q.end()) continue;
    if (in_[t]) return true;
    if (boundary_edge_possible)
      // A boundary face of t through u and w: the edge lies on the boundary,
      // in the cone.
      for (int i = 0; i < 4; ++i)
        if (q[i] != u && q[i] != w && topo_.neighbor(static_cast<std::size_t>(t), i) < 0) return true;
  }
  return false;
}

bool BallRegion::face_in(std::int32_t t, int i) const {
  const std::int32_t u = topo_.neighbor(static_cast<std::size_t>(t), i);
  return u < 0 ? cone_ : in_[u] != 0;
}

bool BallRegion::simple(std::int32_t t) const {
  if (size_ == 0 && !cone_) return true;
  int faces = 0, first = -1, second = -1;
  for (int i = 0; i < 4; ++i)
    if (face_in(t, i)) {
      (faces == 0 ? first : second) = i;
      ++faces;
    }
  const Tet& q = mesh_.tets[t];
  switch (faces) {
    case 1: return !vertex_in(q[first]);
    case 2: return !edge_in(q[first], q[second]);
    case 3: return true;
    default: return false;
  }
}

void BallRegion::add(std::int32_t t) {
  if (in_[t]) return;
  in_[t] = 1;
  ++size_;
  for (const std::int32_t v : mesh_.tets[t]) ++vertex_count_[v];
}

std::vector<std::uint8_t> grow_ball(const TetMesh& mesh, const MeshTopology& topo,
                                    const std::vector<std::uint8_t>& allowed, const std::vector<double>& priority,
                                    std::int32_t seed) {
  BallRegion region(mesh, topo, seed < 0);
  using Entry = std::pair<double, std::int32_t>;  // (priority, -id): the largest first
  std::priority_queue<Entry> queue;
  std::vector<std::uint8_t> queued(mesh.tets.size(), 0);
  const auto offer = [&](std::int32_t t) {
    if (t < 0 || !allowed[t] || region.contains(t) || queued[t]) return;
    queued[t] = 1;
    queue.push({priority[t], -t});
  };
  if (seed >= 0) {
    offer(seed);
  } else {
    for (const std::int32_t f : topo.boundary_faces()) offer(topo.faces()[f].tet0);
  }
  while (!queue.empty()) {
    const std::int32_t t = -queue.top().second;
    queue.pop();
    queued[t] = 0;
    if (region.contains(t) || !region.simple(t)) continue;  // a later face neighbour offers it again
    region.add(t);
    for (int i = 0; i < 4; ++i) offer(topo.neighbor(static_cast<std::size_t>(t), i));
  }
  std::vector<std::uint8_t> out(mesh.tets.size(), 0);
  for (std::size_t t = 0; t < out.size(); ++t) out[t] = region.contains(static_cast<std::int32_t>(t));
  return out;
}

}  // namespace vsdm
