#include "kernel/repair/structure_facts.h"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "kernel/exact/orientation.h"
#include "kernel/mesh/surface_topology.h"
#include "kernel/mesh/union_find.h"

namespace vsdm {

bool StructureFacts::valid() const { return tets > 0 && defects == 0; }

StructureFactsCounter::StructureFactsCounter(const TetMesh& mesh, const MeshTopology& topo)
    : mesh_(mesh), topo_(topo), local_tet_(mesh.tets.size(), -1), local_vertex_(mesh.points.size(), -1) {}

StructureFacts StructureFactsCounter::operator()(const std::vector<std::int32_t>& tets, const std::vector<std::uint8_t>& in,
                                                 const std::vector<std::uint8_t>& other_vertex) {
  StructureFacts f;
  f.tets = tets.size();
  if (tets.empty()) {
    f.defects = std::numeric_limits<std::size_t>::max() / 4;
    return f;
  }
  for (std::size_t i = 0; i < tets.size(); ++i) local_tet_[tets[i]] = static_cast<std::int32_t>(i);
  UnionFind uf(tets.size());
  std::size_t components = tets.size();
  std::vector<Triangle> tris;  // the surface, in local vertex ids
  std::vector<std::int32_t> verts;
  for (const std::int32_t t : tets) {
    const Tet& q = mesh_.tets[t];
    f.volume += signed_volume_approx(mesh_.points[q[0]], mesh_.points[q[1]], mesh_.points[q[2]], mesh_.points[q[3]]);
    for (const std::int32_t v : q)
      if (local_vertex_[v] < 0) {
        local_vertex_[v] = static_cast<std::int32_t>(verts.size());
        verts.push_back(v);
        f.outer_contact += topo_.on_boundary(v);
        f.structure_contact += other_vertex[v] != 0;
      }
    for (int i = 0; i < 4; ++i) {
      const std::int32_t u = topo_.neighbor(static_cast<std::size_t>(t), i);
      if (u >= 0 && in[u]) {
        components -= uf.unite(local_tet_[t], local_tet_[u]);
        continue;
      }
      const int* o = kFaceOpposite[i];
      tris.push_back({local_vertex_[q[o[0]]], local_vertex_[q[o[1]]], local_vertex_[q[o[2]]]});
    }
  }
  // Reset the scratch maps: the next call costs its own set only.
  for (const std::int32_t t : tets) local_tet_[t] = -1;
  for (const std::int32_t v : verts) local_vertex_[v] = -1;
  const SurfaceTopology s = analyze_surface(tris);
  f.tet_components = components;
  f.surface_components = s.components.size();
  f.euler = s.euler();
  f.nonmanifold_edges = s.nonmanifold_edges;
  f.nonmanifold_vertices = s.nonmanifold_vertices;
  std::size_t d = s.nonmanifold_edges + s.nonmanifold_vertices + s.boundary_edges + s.misoriented_edges +
                  (components - 1) + (s.components.empty() ? 1 : s.components.size() - 1) + f.outer_contact +
                  f.structure_contact;
  for (const SurfaceComponent& c : s.components) d += static_cast<std::size_t>(std::llabs(2 - c.euler));
  f.defects = d;
  return f;
}

StructureFacts structure_facts(const TetMesh& mesh, const MeshTopology& topo,
                               const std::vector<std::vector<std::int32_t>>& structures, std::size_t k) {
  const auto in_set = [&](std::size_t s, std::int32_t l) {
    return std::find(structures[s].begin(), structures[s].end(), l) != structures[s].end();
  };
  std::vector<std::uint8_t> in(mesh.tets.size(), 0), other(mesh.points.size(), 0);
  std::vector<std::int32_t> tets;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    if (in_set(k, mesh.labels[t])) {
      in[t] = 1;
      tets.push_back(static_cast<std::int32_t>(t));
      continue;
    }
    for (std::size_t s = 0; s < structures.size(); ++s)
      if (s != k && in_set(s, mesh.labels[t]))
        for (const std::int32_t v : mesh.tets[t]) other[v] = 1;
  }
  StructureFactsCounter counter(mesh, topo);
  return counter(tets, in, other);
}

}  // namespace vsdm
