#include "mapping/outside_constrained.h"

#include <algorithm>

namespace vsdm {

std::vector<std::size_t> count_outside_constrained_tets(const TetMesh& mesh, const MeshTopology& topo,
                                                        const std::vector<std::vector<std::int32_t>>& structures) {
  std::vector<std::size_t> n(structures.size(), 0);
  std::vector<std::uint8_t> on(mesh.points.size());
  for (std::size_t k = 0; k < structures.size(); ++k) {
    const std::vector<std::int32_t>& labels = structures[k];
    std::fill(on.begin(), on.end(), 0);
    for (const Triangle& t : label_set_surface(mesh, topo, labels))
      for (const std::int32_t v : t) on[v] = 1;
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      if (std::find(labels.begin(), labels.end(), mesh.labels[t]) != labels.end()) continue;
      const Tet& q = mesh.tets[t];
      n[k] += on[q[0]] && on[q[1]] && on[q[2]] && on[q[3]];
    }
  }
  return n;
}

}  // namespace vsdm
