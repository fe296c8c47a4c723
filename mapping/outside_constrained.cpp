#include "mapping/outside_constrained.h"

#include <algorithm>

#include "kernel/topology.h"

namespace vsdm {
namespace {

struct StructureSurface {
  std::vector<std::uint8_t> on;   // vertex on the structure's surface
  std::vector<std::int32_t> labels;
  bool inside(std::int32_t label) const { return std::find(labels.begin(), labels.end(), label) != labels.end(); }
};

std::vector<StructureSurface> surfaces(const TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures) {
  const MeshTopology topo = MeshTopology::build(mesh);
  std::vector<StructureSurface> out;
  for (const auto& labels : structures) {
    StructureSurface s;
    s.labels = labels;
    s.on.assign(mesh.points.size(), 0);
    for (const Triangle& t : label_set_surface(mesh, topo, labels))
      for (const std::int32_t v : t) s.on[v] = 1;
    out.push_back(std::move(s));
  }
  return out;
}

bool bad(const TetMesh& mesh, std::size_t t, const StructureSurface& s) {
  if (s.inside(mesh.labels[t])) return false;
  for (const std::int32_t v : mesh.tets[t])
    if (!s.on[v]) return false;
  return true;
}

}  // namespace

std::vector<std::size_t> count_outside_constrained_tets(const TetMesh& mesh,
                                                        const std::vector<std::vector<std::int32_t>>& structures) {
  const std::vector<StructureSurface> ss = surfaces(mesh, structures);
  std::vector<std::size_t> n(ss.size(), 0);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (std::size_t k = 0; k < ss.size(); ++k) n[k] += bad(mesh, t, ss[k]);
  return n;
}

}  // namespace vsdm
