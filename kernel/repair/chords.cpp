#include "kernel/repair/chords.h"

#include <algorithm>
#include <unordered_set>

#include "kernel/exact/orientation.h"

namespace vsdm {

namespace {

// The six edges of a tet, as local vertex pairs.
constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

bool in_set(const std::vector<std::int32_t>& labels, std::int32_t l) {
  return std::find(labels.begin(), labels.end(), l) != labels.end();
}

}  // namespace

std::size_t Chords::total_outer() const {
  std::size_t n = 0;
  for (const auto& c : outer) n += c.size();
  return n;
}

std::size_t Chords::total_inner() const {
  std::size_t n = 0;
  for (const auto& c : inner) n += c.size();
  return n;
}

Chords find_chords(const TetMesh& mesh, const MeshTopology& topo,
                   const std::vector<std::vector<std::int32_t>>& structures) {
  Chords out;
  const std::size_t ns = structures.size();
  out.outer.resize(ns);
  out.inner.resize(ns);
  out.four_ims_outside.assign(ns, 0);
  out.four_ims_inside.assign(ns, 0);
  // Edges of any structure's surface or of the boundary are never chords:
  // splitting one would split a surface triangle.
  std::unordered_set<std::uint64_t> surface_edges;
  const auto add_edges = [&](const Triangle& t) {
    for (int i = 0; i < 3; ++i) surface_edges.insert(edge_key(t[i], t[(i + 1) % 3]));
  };
  for (const Triangle& t : topo.boundary_triangles()) add_edges(t);
  std::vector<std::vector<Triangle>> surfaces(ns);
  for (std::size_t k = 0; k < ns; ++k) {
    surfaces[k] = label_set_surface(mesh, topo, structures[k]);
    for (const Triangle& t : surfaces[k]) add_edges(t);
  }
  std::vector<std::uint8_t> on(mesh.points.size());
  for (std::size_t k = 0; k < ns; ++k) {
    const std::vector<std::int32_t>& labels = structures[k];
    std::fill(on.begin(), on.end(), 0);
    for (const Triangle& t : surfaces[k])
      for (const std::int32_t v : t) on[v] = 1;
    std::unordered_set<std::uint64_t> seen;
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      const bool inside = in_set(labels, mesh.labels[t]);
      const Tet& q = mesh.tets[t];
      const bool four = on[q[0]] && on[q[1]] && on[q[2]] && on[q[3]];
      (inside ? out.four_ims_inside : out.four_ims_outside)[k] += four;
      for (const auto& e : kEdges) {
        const std::int32_t a = q[e[0]], b = q[e[1]];
        if (!on[a] || !on[b]) continue;
        const std::uint64_t key = edge_key(a, b);
        // Not a surface edge: then no face around it separates the
        // structure from the rest, so every tet around it is on this
        // tet's side, and no surface or boundary triangle holds it.
        if (surface_edges.count(key) || !seen.insert(key).second) continue;
        (inside ? out.inner : out.outer)[k].push_back({std::min(a, b), std::max(a, b)});
      }
    }
    std::sort(out.outer[k].begin(), out.outer[k].end());
    std::sort(out.inner[k].begin(), out.inner[k].end());
  }
  return out;
}

namespace {

// Splits of the simplex `simplex` (an edge or a face) at a new vertex,
// over a mesh whose vertex -> tets lists are kept up to date.
class Splitter {
 public:
  explicit Splitter(TetMesh& mesh) : mesh_(mesh), around_(mesh.points.size()) {
    for (std::size_t t = 0; t < mesh.tets.size(); ++t)
      for (const std::int32_t v : mesh.tets[t]) around_[v].push_back(static_cast<std::int32_t>(t));
  }

  /// The tets holding every vertex of simplex.
  std::vector<std::int32_t> ring(const std::vector<std::int32_t>& simplex) const {
    std::vector<std::int32_t> out;
    for (const std::int32_t t : around_[simplex[0]]) {
      const Tet& q = mesh_.tets[t];
      if (std::all_of(simplex.begin() + 1, simplex.end(),
                      [&](std::int32_t v) { return std::find(q.begin(), q.end(), v) != q.end(); }))
        out.push_back(t);
    }
    return out;
  }

  /// Inserts p on the simplex: each tet around it becomes one tet per
  /// simplex vertex, with that vertex replaced by the new one. Nothing
  /// changes, and false is returned, when a new tet would not be strictly
  /// positive (or no tet holds the simplex). tets_added counts the new ids.
  bool split(const std::vector<std::int32_t>& simplex, const Point3& p, std::size_t& tets_added) {
    const std::vector<std::int32_t> tets = ring(simplex);
    if (tets.empty()) return false;
    const auto m = static_cast<std::int32_t>(mesh_.points.size());
    const auto at = [&](std::int32_t v) -> const Point3& { return v == m ? p : mesh_.points[v]; };
    std::vector<Tet> parts;
    for (const std::int32_t t : tets)
      for (const std::int32_t s : simplex) {
        Tet q = mesh_.tets[t];
        std::replace(q.begin(), q.end(), s, m);
        if (orientation(at(q[0]), at(q[1]), at(q[2]), at(q[3])) != Sign::Positive) return false;
        parts.push_back(q);
      }
    mesh_.points.push_back(p);
    around_.emplace_back();
    std::size_t i = 0;
    for (const std::int32_t t : tets) {
      // The first part keeps the tet's id: it left simplex[0] for m.
      auto& first = around_[simplex[0]];
      first.erase(std::find(first.begin(), first.end(), t));
      around_[m].push_back(t);
      mesh_.tets[t] = parts[i++];
      for (std::size_t j = 1; j < simplex.size(); ++j) {
        const auto n = static_cast<std::int32_t>(mesh_.tets.size());
        mesh_.tets.push_back(parts[i++]);
        mesh_.labels.push_back(mesh_.labels[t]);
        for (const std::int32_t v : mesh_.tets.back()) around_[v].push_back(n);
        ++tets_added;
      }
    }
    return true;
  }

 private:
  TetMesh& mesh_;
  std::vector<std::vector<std::int32_t>> around_;
};

std::uint64_t face_key(std::array<std::int32_t, 3> f, std::size_t nv) {
  std::sort(f.begin(), f.end());
  return (static_cast<std::uint64_t>(f[0]) * nv + static_cast<std::uint64_t>(f[1])) * nv +
         static_cast<std::uint64_t>(f[2]);
}

double area2_approx(const Point3& a, const Point3& b, const Point3& c) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
  return x * x + y * y + z * z;
}

}  // namespace

ChordSplitResult split_chords(TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures,
                              ChordSides sides) {
  ChordSplitResult r;
  r.before = find_chords(mesh, MeshTopology::build(mesh), structures);
  Splitter splitter(mesh);

  // 1. Chords, at their midpoints. Where structures touch, one edge can be
  // a chord of two of them: it is split once.
  std::vector<Edge> todo;
  std::unordered_set<std::uint64_t> listed;
  const auto add = [&](const std::vector<Edge>& chords) {
    for (const Edge& e : chords)
      if (listed.insert(edge_key(e[0], e[1])).second) todo.push_back(e);
  };
  for (std::size_t k = 0; k < structures.size(); ++k) {
    add(r.before.outer[k]);
    if (sides == ChordSides::Both) add(r.before.inner[k]);
  }
  for (const auto& [a, b] : todo) {
    const Point3& pa = mesh.points[a];
    const Point3& pb = mesh.points[b];
    const Point3 pm{0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2])};
    if (splitter.split({a, b}, pm, r.tets_added))
      ++r.split;
    else
      r.refused.push_back({a, b});
  }

  // 2. Tets still holding four IMS vertices of one structure: no chord, so
  // every edge is a surface edge; one face at least is not a surface face
  // (unless the structure is that one tet).
  const MeshTopology topo = MeshTopology::build(mesh);
  const std::size_t nv = mesh.points.size();
  std::unordered_set<std::uint64_t> surface_faces;
  for (const Triangle& t : topo.boundary_triangles()) surface_faces.insert(face_key(t, nv));
  std::vector<std::vector<std::uint8_t>> on(structures.size(), std::vector<std::uint8_t>(nv, 0));
  for (std::size_t k = 0; k < structures.size(); ++k)
    for (const Triangle& t : label_set_surface(mesh, topo, structures[k])) {
      surface_faces.insert(face_key(t, nv));
      for (const std::int32_t v : t) on[k][v] = 1;
    }
  const std::size_t nt = mesh.tets.size();
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t k = 0; k < structures.size(); ++k) {
      const Tet q = mesh.tets[t];  // the current tet with this id
      if (!std::all_of(q.begin(), q.end(),
                       [&](std::int32_t v) { return v < static_cast<std::int32_t>(nv) && on[k][v]; }))
        continue;
      if (sides == ChordSides::Outer && in_set(structures[k], mesh.labels[t])) continue;
      int best = -1;
      double best_area = -1;
      for (int i = 0; i < 4; ++i) {
        const std::array<std::int32_t, 3> f{q[kFaceOpposite[i][0]], q[kFaceOpposite[i][1]], q[kFaceOpposite[i][2]]};
        if (surface_faces.count(face_key(f, nv))) continue;
        const double area = area2_approx(mesh.points[f[0]], mesh.points[f[1]], mesh.points[f[2]]);
        if (area > best_area) best = i, best_area = area;
      }
      bool done = false;
      if (best >= 0) {
        const std::vector<std::int32_t> f{q[kFaceOpposite[best][0]], q[kFaceOpposite[best][1]],
                                          q[kFaceOpposite[best][2]]};
        Point3 c{0, 0, 0};
        for (const std::int32_t v : f)
          for (int a = 0; a < 3; ++a) c[a] += mesh.points[v][a];
        for (int a = 0; a < 3; ++a) c[a] /= 3;
        done = splitter.split(f, c, r.tets_added);
      }
      if (done)
        ++r.faces_split;
      else
        r.refused_tets.push_back(static_cast<std::int32_t>(t));
      break;
    }
  r.vertices_added = r.split + r.faces_split;
  r.after = find_chords(mesh, MeshTopology::build(mesh), structures);
  return r;
}

}  // namespace vsdm
