#include "kernel/mesh/topology.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vsdm {
namespace {

// One of the 4 faces of a tet, keyed by its sorted vertex triple. Faces are
// bucketed by their smallest vertex (a counting sort, linear), then each
// bucket, which holds only the faces around one vertex, is sorted.
struct FaceRef {
  std::int32_t mid, hi;
  std::int32_t tet;
  std::int8_t local;
};

}  // namespace

MeshTopology MeshTopology::build(const TetMesh& mesh) {
  const std::size_t nv = mesh.points.size();
  const std::size_t nt = mesh.tets.size();
  if (nt > static_cast<std::size_t>(INT32_MAX / 4))
    throw std::invalid_argument("MeshTopology: too many tets");
  for (std::size_t t = 0; t < nt; ++t)
    for (std::int32_t v : mesh.tets[t])
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw std::invalid_argument("MeshTopology: tet " + std::to_string(t) +
                                    " has vertex index " + std::to_string(v) + " out of range");
  MeshTopology topo;

  // Vertex -> tets, compressed rows (two passes of counting).
  topo.ball_offsets_.assign(nv + 1, 0);
  for (const Tet& t : mesh.tets)
    for (std::int32_t v : t) ++topo.ball_offsets_[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < nv; ++v) topo.ball_offsets_[v + 1] += topo.ball_offsets_[v];
  topo.ball_tets_.resize(4 * nt);
  {
    std::vector<std::int64_t> fill(topo.ball_offsets_.begin(), topo.ball_offsets_.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (std::int32_t v : mesh.tets[t]) {
        // A repeated index in a tet would list the tet twice: list it once.
        auto& pos = fill[static_cast<std::size_t>(v)];
        if (pos > topo.ball_offsets_[v] && topo.ball_tets_[pos - 1] == static_cast<std::int32_t>(t)) continue;
        topo.ball_tets_[pos++] = static_cast<std::int32_t>(t);
      }
    // Compact away the slots left by repeated indices (none in valid meshes).
    std::size_t w = 0;
    std::int64_t start = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      const std::int64_t end = fill[v];
      const std::int64_t begin = start;
      start = topo.ball_offsets_[v + 1];
      topo.ball_offsets_[v] = static_cast<std::int64_t>(w);
      for (std::int64_t i = begin; i < end; ++i) topo.ball_tets_[w++] = topo.ball_tets_[i];
    }
    topo.ball_offsets_[nv] = static_cast<std::int64_t>(w);
    topo.ball_tets_.resize(w);
  }

  // Faces, bucketed by smallest vertex.
  std::vector<std::int64_t> bucket(nv + 1, 0);
  for (const Tet& t : mesh.tets)
    for (int i = 0; i < 4; ++i) {
      const int* f = kFaceOpposite[i];
      const std::int32_t lo = std::min({t[f[0]], t[f[1]], t[f[2]]});
      ++bucket[static_cast<std::size_t>(lo) + 1];
    }
  for (std::size_t v = 0; v < nv; ++v) bucket[v + 1] += bucket[v];
  std::vector<FaceRef> refs(4 * nt);
  {
    std::vector<std::int64_t> fill(bucket.begin(), bucket.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (int i = 0; i < 4; ++i) {
        const int* f = kFaceOpposite[i];
        std::int32_t a = mesh.tets[t][f[0]], b = mesh.tets[t][f[1]], c = mesh.tets[t][f[2]];
        if (a > b) std::swap(a, b);
        if (b > c) std::swap(b, c);
        if (a > b) std::swap(a, b);
        refs[fill[a]++] = FaceRef{b, c, static_cast<std::int32_t>(t), static_cast<std::int8_t>(i)};
      }
  }
  topo.tet_faces_.assign(nt, {-1, -1, -1, -1});
  topo.faces_.reserve(2 * nt + nt / 4);
  for (std::size_t lo = 0; lo < nv; ++lo) {
    FaceRef* first = refs.data() + bucket[lo];
    FaceRef* last = refs.data() + bucket[lo + 1];
    std::sort(first, last, [](const FaceRef& x, const FaceRef& y) {
      return x.mid != y.mid ? x.mid < y.mid : x.hi != y.hi ? x.hi < y.hi : x.tet < y.tet;
    });
    for (FaceRef* g = first; g != last;) {
      FaceRef* e = g + 1;
      while (e != last && e->mid == g->mid && e->hi == g->hi) ++e;
      const auto id = static_cast<std::int32_t>(topo.faces_.size());
      MeshFace face;
      const Tet& t0 = mesh.tets[g->tet];
      const int* f = kFaceOpposite[g->local];
      face.v = {t0[f[0]], t0[f[1]], t0[f[2]]};
      face.tet0 = g->tet;
      face.local0 = g->local;
      if (e - g >= 2) {
        face.tet1 = g[1].tet;
        face.local1 = g[1].local;
      }
      if (e - g > 2) {
        OvershareFace o;
        o.sorted_vertices = {static_cast<std::int32_t>(lo), g->mid, g->hi};
        for (FaceRef* r = g; r != e; ++r) o.tets.push_back(r->tet);
        topo.overshared_.push_back(std::move(o));
      }
      for (FaceRef* r = g; r != e; ++r) topo.tet_faces_[r->tet][r->local] = id;
      topo.faces_.push_back(face);
      g = e;
    }
  }
  topo.on_boundary_.assign(nv, 0);
  for (std::size_t f = 0; f < topo.faces_.size(); ++f)
    if (topo.faces_[f].on_boundary()) {
      topo.boundary_faces_.push_back(static_cast<std::int32_t>(f));
      for (std::int32_t v : topo.faces_[f].v) topo.on_boundary_[v] = 1;
    }
  return topo;
}

std::int32_t MeshTopology::neighbor(std::size_t t, int i) const {
  const MeshFace& f = faces_[tet_faces_[t][i]];
  const auto self = static_cast<std::int32_t>(t);
  if (f.tet0 == self && f.local0 == i) return f.tet1;
  if (f.tet1 == self && f.local1 == i) return f.tet0;
  return -1;  // an extra tet of an overshared face
}

std::vector<Triangle> MeshTopology::boundary_triangles() const {
  std::vector<Triangle> out;
  out.reserve(boundary_faces_.size());
  for (std::int32_t f : boundary_faces_) out.push_back(faces_[f].v);
  return out;
}

std::vector<Triangle> MeshTopology::link_faces(const TetMesh& mesh, std::int32_t v) const {
  std::vector<Triangle> out;
  for (std::int32_t t : one_ball(v)) {
    const Tet& k = mesh.tets[t];
    int i = 0;
    while (i < 4 && k[i] != v) ++i;
    const int* f = kLinkFace[i];
    out.push_back({k[f[0]], k[f[1]], k[f[2]]});
  }
  return out;
}

const char* to_string(VertexClass c) {
  switch (c) {
    case VertexClass::Inner: return "inner";
    case VertexClass::Ims: return "IMS";
    case VertexClass::Oms: return "OMS";
  }
  return "?";
}

std::size_t VertexClasses::count(VertexClass c) const {
  return static_cast<std::size_t>(std::count(cls.begin(), cls.end(), c));
}

namespace {

bool in_set(const std::vector<std::int32_t>& set, std::int32_t label) {
  return std::find(set.begin(), set.end(), label) != set.end();
}

}  // namespace

std::vector<std::int32_t> link_vertices(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v) {
  std::vector<std::int32_t> out;
  for (const std::int32_t t : topo.one_ball(v))
    for (const std::int32_t w : mesh.tets[t])
      if (w != v) out.push_back(w);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Triangle> label_set_surface(const TetMesh& mesh, const MeshTopology& topo,
                                        const std::vector<std::int32_t>& labels) {
  std::vector<Triangle> out;
  for (const MeshFace& f : topo.faces()) {
    const bool in0 = in_set(labels, mesh.labels[f.tet0]);
    const bool in1 = f.tet1 >= 0 && in_set(labels, mesh.labels[f.tet1]);
    if (in0 && !in1) out.push_back(f.v);
    if (in1 && !in0) out.push_back({f.v[0], f.v[2], f.v[1]});  // outwards from tet1
  }
  return out;
}

VertexClasses classify_vertices(const TetMesh& mesh, const MeshTopology& topo,
                                const std::vector<std::vector<std::int32_t>>& structures) {
  VertexClasses vc;
  const std::size_t nv = mesh.points.size();
  vc.cls.assign(nv, VertexClass::Inner);
  vc.structure.assign(nv, -1);
  for (std::size_t k = 0; k < structures.size(); ++k)
    for (const Triangle& tri : label_set_surface(mesh, topo, structures[k]))
      for (std::int32_t v : tri)
        if (vc.structure[v] < 0) {
          vc.structure[v] = static_cast<std::int32_t>(k);
          vc.cls[v] = VertexClass::Ims;
        }
  for (std::size_t v = 0; v < nv; ++v)
    if (topo.on_boundary(static_cast<std::int32_t>(v))) {
      vc.cls[v] = VertexClass::Oms;
      vc.structure[v] = -1;
    }
  return vc;
}

}  // namespace vsdm
