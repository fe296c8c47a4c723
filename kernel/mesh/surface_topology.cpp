#include "kernel/mesh/surface_topology.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "kernel/mesh/union_find.h"

namespace vsdm {
namespace {

// A directed half-edge of a triangle: (lo, hi) key plus its direction.
struct HalfEdge {
  std::uint64_t key;   // lo << 32 | hi
  std::int32_t face;
  bool forward;        // traversed lo -> hi
};

}  // namespace

SurfaceTopology analyze_surface(const std::vector<Triangle>& tris) {
  SurfaceTopology s;
  const std::size_t nf = tris.size();
  s.faces = nf;
  std::int32_t max_v = -1;
  for (const Triangle& t : tris)
    for (std::int32_t v : t) {
      if (v < 0) throw std::invalid_argument("analyze_surface: negative vertex id");
      max_v = std::max(max_v, v);
    }
  const std::size_t nv_all = static_cast<std::size_t>(max_v + 1);

  // Edges: sort the half-edges by key.
  std::vector<HalfEdge> he;
  he.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const std::int32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
      const std::uint32_t lo = static_cast<std::uint32_t>(std::min(a, b));
      const std::uint32_t hi = static_cast<std::uint32_t>(std::max(a, b));
      he.push_back({(std::uint64_t(lo) << 32) | hi, static_cast<std::int32_t>(f), a < b});
    }
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });

  UnionFind uf(nf);
  struct EdgeGroup { std::size_t first, count; };
  std::vector<EdgeGroup> groups;
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i + 1;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    groups.push_back({i, j - i});
    i = j;
  }
  s.edges = groups.size();

  // Vertex -> triangles. Faces sharing a vertex are connected (two spheres
  // pinched at a vertex are one, non-manifold, component).
  std::vector<std::int64_t> off(nv_all + 1, 0);
  for (const Triangle& t : tris)
    for (std::int32_t v : t) ++off[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < nv_all; ++v) off[v + 1] += off[v];
  std::vector<std::int32_t> vt(static_cast<std::size_t>(off[nv_all]));
  {
    std::vector<std::int64_t> fill(off.begin(), off.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
      for (std::int32_t v : tris[f]) vt[fill[v]++] = static_cast<std::int32_t>(f);
  }
  for (std::size_t v = 0; v < nv_all; ++v)
    for (std::int64_t i = off[v] + 1; i < off[v + 1]; ++i) uf.unite(vt[off[v]], vt[i]);

  // Components, numbered by their smallest face.
  s.component_of_face.assign(nf, -1);
  std::vector<std::int32_t> comp_of_root(nf, -1);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::int32_t r = uf.find(static_cast<std::int32_t>(f));
    if (comp_of_root[r] < 0) {
      comp_of_root[r] = static_cast<std::int32_t>(s.components.size());
      SurfaceComponent c;
      c.first_face = static_cast<std::int32_t>(f);
      c.closed = c.manifold = c.oriented = true;
      s.components.push_back(c);
    }
    s.component_of_face[f] = comp_of_root[r];
    ++s.components[comp_of_root[r]].faces;
  }
  for (const EdgeGroup& g : groups) {
    SurfaceComponent& c = s.components[s.component_of_face[he[g.first].face]];
    ++c.edges;
    if (g.count == 1) {
      ++s.boundary_edges;
      c.closed = false;
    } else if (g.count > 2) {
      ++s.nonmanifold_edges;
      c.manifold = false;
    } else if (he[g.first].forward == he[g.first + 1].forward) {
      ++s.misoriented_edges;
      c.oriented = false;
    }
  }

  // Vertices: count per component, and find non-manifold vertices (the
  // triangles around a vertex must form one edge-connected fan).
  std::vector<std::int32_t> local;  // scratch: fan union-find over one vertex's faces
  std::vector<std::pair<std::int32_t, std::int32_t>> spokes;  // (other vertex, local face)
  for (std::size_t v = 0; v < nv_all; ++v) {
    const std::int64_t b = off[v], e = off[v + 1];
    if (b == e) continue;
    ++s.vertices;
    SurfaceComponent& c = s.components[s.component_of_face[vt[b]]];
    ++c.vertices;
    // Fans: two faces around v are joined when they share an edge (v, w),
    // found by sorting the (w, face) spokes.
    const std::size_t n = static_cast<std::size_t>(e - b);
    local.resize(n);
    std::iota(local.begin(), local.end(), 0);
    const auto find = [&](std::int32_t x) {
      while (local[x] != x) x = local[x] = local[local[x]];
      return x;
    };
    spokes.clear();
    for (std::size_t i = 0; i < n; ++i)
      for (std::int32_t w : tris[vt[b + i]])
        if (w != static_cast<std::int32_t>(v)) spokes.push_back({w, static_cast<std::int32_t>(i)});
    std::sort(spokes.begin(), spokes.end());
    for (std::size_t k = 1; k < spokes.size(); ++k)
      if (spokes[k].first == spokes[k - 1].first) {
        const std::int32_t ri = find(spokes[k].second), rj = find(spokes[k - 1].second);
        if (ri != rj) local[std::max(ri, rj)] = std::min(ri, rj);
      }
    std::size_t fans = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (find(static_cast<std::int32_t>(i)) == static_cast<std::int32_t>(i)) ++fans;
    if (fans > 1) {
      ++s.nonmanifold_vertices;
      c.manifold = false;
    }
  }
  for (SurfaceComponent& c : s.components) {
    c.euler = static_cast<std::int64_t>(c.vertices) - static_cast<std::int64_t>(c.edges) +
              static_cast<std::int64_t>(c.faces);
    if (c.closed && c.manifold && c.oriented && (2 - c.euler) % 2 == 0) c.genus = (2 - c.euler) / 2;
  }
  return s;
}

}  // namespace vsdm
