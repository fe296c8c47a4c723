#include "kernel/repair/corner_cut.h"

#include <algorithm>
#include <stdexcept>

#include "kernel/exact/orientation.h"

namespace vsdm {

namespace {

bool in_structure(const std::vector<std::vector<std::int32_t>>& structures, std::int32_t label) {
  for (const auto& s : structures)
    if (std::find(s.begin(), s.end(), label) != s.end()) return true;
  return false;
}

bool holds(const Tet& q, std::int32_t v) { return std::find(q.begin(), q.end(), v) != q.end(); }

// What the cut at one vertex makes of one tet around it: its part at the
// vertex (which keeps the tet's id) and the parts cut off, one per split
// edge of the tet, in split order.
struct CutTet {
  std::int32_t tet = -1;
  Tet at_vertex{};
  std::vector<Tet> parts;
  std::vector<std::int32_t> far;  ///< the old vertices the tet lost to split points
};

}  // namespace

CornerCutResult cut_corners(TetMesh& mesh, const MeshTopology& topo,
                            const std::vector<std::vector<std::int32_t>>& structures,
                            const CornerCutOptions& options) {
  const double s = options.fraction;
  if (!(s > 0 && s < 1)) throw std::invalid_argument("cut_corners: the fraction must lie in (0, 1)");
  CornerCutResult r;
  r.fraction = s;
  const auto nv0 = static_cast<std::int32_t>(mesh.points.size());
  // New vertices lie inside: only old ones can be on the boundary.
  const auto on_boundary = [&](std::int32_t v) { return v < nv0 && topo.on_boundary(v); };
  // vertex -> tets, kept up to date as tets are cut.
  std::vector<std::vector<std::int32_t>> around(mesh.points.size());
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (const std::int32_t v : mesh.tets[t]) around[v].push_back(static_cast<std::int32_t>(t));

  for (std::int32_t v = 0; v < nv0; ++v) {
    if (!topo.on_boundary(v)) continue;
    std::vector<std::int32_t> far;
    bool edge_contact = false;
    for (const std::int32_t t : around[v]) {
      if (!in_structure(structures, mesh.labels[t])) continue;
      for (const std::int32_t w : mesh.tets[t]) {
        if (w == v) continue;
        edge_contact = edge_contact || on_boundary(w);
        far.push_back(w);
      }
    }
    if (far.empty()) continue;
    ++r.contact_vertices;
    if (edge_contact) {
      ++r.edge_contacts;
      continue;
    }
    std::sort(far.begin(), far.end());
    far.erase(std::unique(far.begin(), far.end()), far.end());

    // The split points, appended in ascending order of the far end.
    const auto first_new = static_cast<std::int32_t>(mesh.points.size());
    std::vector<Point3> split(far.size());
    const Point3& pv = mesh.points[v];
    for (std::size_t i = 0; i < far.size(); ++i) {
      const Point3& pa = mesh.points[far[i]];
      for (int c = 0; c < 3; ++c) split[i][c] = pv[c] + s * (pa[c] - pv[c]);
    }
    const auto at = [&](std::int32_t w) -> const Point3& {
      return w >= first_new ? split[static_cast<std::size_t>(w - first_new)] : mesh.points[w];
    };
    const auto positive = [&](const Tet& q) { return orientation(at(q[0]), at(q[1]), at(q[2]), at(q[3])) == Sign::Positive; };

    // The edge splits one after the other: each tet around v holding the far
    // end a loses, from its part at v, the part with v moved to p_a.
    std::vector<CutTet> cuts;
    bool ok = true;
    for (const std::int32_t t : around[v]) {
      CutTet c;
      c.tet = t;
      c.at_vertex = mesh.tets[t];
      for (std::size_t i = 0; i < far.size(); ++i) {
        if (!holds(c.at_vertex, far[i])) continue;
        const std::int32_t p = first_new + static_cast<std::int32_t>(i);
        Tet part = c.at_vertex;
        std::replace(part.begin(), part.end(), v, p);
        c.parts.push_back(part);
        std::replace(c.at_vertex.begin(), c.at_vertex.end(), far[i], p);
        c.far.push_back(far[i]);
      }
      if (c.parts.empty()) continue;
      ok = ok && positive(c.at_vertex) && std::all_of(c.parts.begin(), c.parts.end(), positive);
      cuts.push_back(std::move(c));
    }
    if (!ok) {
      r.refused.push_back(v);
      continue;
    }

    // Information: the split points off their edge's line (exact: p_a in
    // the planes of two faces at va of a positive tet around it).
    for (std::size_t i = 0; i < far.size(); ++i)
      for (const std::int32_t t : around[v]) {
        const Tet& q = mesh.tets[t];
        if (!holds(q, far[i])) continue;
        std::vector<std::int32_t> others;
        for (const std::int32_t w : q)
          if (w != v && w != far[i]) others.push_back(w);
        const Point3& pa = mesh.points[far[i]];
        r.off_edge += orientation(pv, pa, mesh.points[others[0]], split[i]) != Sign::Zero ||
                      orientation(pv, pa, mesh.points[others[1]], split[i]) != Sign::Zero;
        break;
      }

    // Apply.
    for (const Point3& p : split) mesh.points.push_back(p);
    around.resize(mesh.points.size());
    r.vertices_added += split.size();
    r.cut.push_back(v);
    for (const CutTet& c : cuts) {
      const Tet old = mesh.tets[c.tet];
      if (in_structure(structures, mesh.labels[c.tet])) {
        ++r.structure_tets;
        r.tets_volume += signed_volume_approx(at(old[0]), at(old[1]), at(old[2]), at(old[3]));
        r.corners_volume += signed_volume_approx(at(c.at_vertex[0]), at(c.at_vertex[1]), at(c.at_vertex[2]),
                                                 at(c.at_vertex[3]));
      }
      for (const std::int32_t a : c.far) {
        auto& list = around[a];
        list.erase(std::find(list.begin(), list.end(), c.tet));
      }
      mesh.tets[c.tet] = c.at_vertex;
      for (const std::int32_t w : c.at_vertex)
        if (w >= first_new) around[w].push_back(c.tet);
      for (const Tet& part : c.parts) {
        const auto n = static_cast<std::int32_t>(mesh.tets.size());
        mesh.tets.push_back(part);
        mesh.labels.push_back(mesh.labels[c.tet]);
        for (const std::int32_t w : part) around[w].push_back(n);
        ++r.tets_added;
      }
    }
  }
  return r;
}

}  // namespace vsdm
