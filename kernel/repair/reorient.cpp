#include "kernel/repair/reorient.h"

#include <stdexcept>
#include <vector>

#include "kernel/exact/orientation.h"
#include "kernel/mesh/topology.h"

namespace vsdm {
namespace {

// Whether tets t and u (sharing face f) traverse it in opposite directions.
bool consistent_across(const TetMesh& m, const MeshFace& f) {
  const Tet& k = m.tets[f.tet1];
  const int* o = kFaceOpposite[f.local1];
  const Triangle out1{k[o[0]], k[o[1]], k[o[2]]};
  const Triangle rev{f.v[0], f.v[2], f.v[1]};
  for (int r = 0; r < 3; ++r)
    if (out1[0] == rev[r] && out1[1] == rev[(r + 1) % 3] && out1[2] == rev[(r + 2) % 3]) return true;
  return false;
}

}  // namespace

ReorientResult reorient_consistently(TetMesh& mesh) {
  const MeshTopology topo = MeshTopology::build(mesh);
  if (!topo.overshared_faces().empty())
    throw std::invalid_argument("reorient_consistently: the mesh has faces in three or more tets");
  const std::size_t nt = mesh.tets.size();
  ReorientResult res;
  // flip[t]: whether t must swap to agree with its component's root. Found
  // by a breadth-first walk over interior faces; a contradiction means the
  // complex is not orientable.
  std::vector<std::int8_t> flip(nt, -1);
  std::vector<std::int32_t> component(nt, -1), queue;
  std::vector<std::int64_t> balance;  // per component: positive minus negative tets after the flips
  for (std::size_t seed = 0; seed < nt; ++seed) {
    if (flip[seed] >= 0) continue;
    const auto c = static_cast<std::int32_t>(res.components++);
    flip[seed] = 0;
    component[seed] = c;
    queue.assign(1, static_cast<std::int32_t>(seed));
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const std::int32_t t = queue[qi];
      for (int i = 0; i < 4; ++i) {
        const MeshFace& f = topo.faces()[topo.tet_face(static_cast<std::size_t>(t), i)];
        if (f.tet1 < 0) continue;
        const std::int32_t u = f.tet0 == t ? f.tet1 : f.tet0;
        // u must flip iff the pair is inconsistent as stored, relative to t's flip.
        const std::int8_t want = static_cast<std::int8_t>(flip[t] ^ (consistent_across(mesh, f) ? 0 : 1));
        if (flip[u] < 0) {
          flip[u] = want;
          component[u] = c;
          queue.push_back(u);
        } else if (flip[u] != want) {
          res.orientable = false;
        }
      }
    }
  }
  if (!res.orientable) return res;
  balance.assign(res.components, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    Sign s = tet_orientation(mesh, t);
    if (flip[t]) s = opposite(s);
    balance[component[t]] += static_cast<int>(s);
  }
  for (std::size_t t = 0; t < nt; ++t) {
    const bool swap = (flip[t] != 0) != (balance[component[t]] < 0);
    if (swap) {
      std::swap(mesh.tets[t][2], mesh.tets[t][3]);
      ++res.reordered;
    }
  }
  return res;
}

}  // namespace vsdm
