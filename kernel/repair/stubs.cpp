#include "kernel/repair/stubs.h"

#include <stdexcept>

namespace vsdm {

StubTrim trim_stubs(const TetMesh& mesh, const MeshTopology& topo, std::int32_t k,
                    const std::vector<std::int32_t>& original, std::vector<std::int32_t>& owner,
                    const std::function<bool()>& still_valid) {
  const std::size_t nt = mesh.tets.size();
  if (owner.size() != nt || original.size() != nt)
    throw std::invalid_argument("trim_stubs: owner and original need one entry per tet");
  StubTrim r;
  std::vector<std::int32_t> queue;
  for (std::size_t t = 0; t < nt; ++t)
    if (original[t] == k && owner[t] != k) queue.push_back(static_cast<std::int32_t>(t));
  if (queue.empty()) return r;
  // How many tets of k hold each vertex.
  std::vector<std::int32_t> holders(mesh.points.size(), 0);
  for (std::size_t t = 0; t < nt; ++t)
    if (owner[t] == k)
      for (const std::int32_t v : mesh.tets[t]) ++holders[v];
  for (std::size_t i = 0; i < queue.size(); ++i) {
    for (int f = 0; f < 4; ++f) {
      const std::int32_t u = topo.neighbor(static_cast<std::size_t>(queue[i]), f);
      if (u < 0 || owner[u] != k || original[u] != k) continue;
      int held = 0, face = -1;
      for (int g = 0; g < 4; ++g) {
        const std::int32_t w = topo.neighbor(static_cast<std::size_t>(u), g);
        if (w >= 0 && owner[w] == k) {
          ++held;
          face = g;
        }
      }
      if (held != 1) continue;
      // Local vertex `face` is opposite the face u hangs by: the apex.
      const std::int32_t apex = mesh.tets[u][face];
      owner[u] = -1;
      if (holders[apex] > 1) {
        ++r.checked;
        if (!still_valid()) {
          owner[u] = k;
          continue;
        }
      }
      for (const std::int32_t v : mesh.tets[u]) --holders[v];
      r.tets.push_back(u);
      queue.push_back(u);
    }
  }
  return r;
}

}  // namespace vsdm
