#include "kernel/repair/chords.h"

#include <algorithm>
#include <stdexcept>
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

// A face as its sorted vertex triple (a key that cannot collide, whatever
// the number of vertices), and its hash.
using FaceKey = std::array<std::int32_t, 3>;

FaceKey face_key(FaceKey f) {
  std::sort(f.begin(), f.end());
  return f;
}

struct FaceHash {
  std::size_t operator()(const FaceKey& f) const {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::int32_t v : f) h = (h ^ static_cast<std::uint32_t>(v)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

// Which constrained surfaces each vertex lies on: bit 0 the outer boundary
// (when asked for), bit k + 1 structure k. And the edges and faces of every
// surface, which are never chords or split faces.
struct SurfaceMarks {
  std::vector<std::uint64_t> on;
  std::unordered_set<std::uint64_t> edges;
  std::unordered_set<FaceKey, FaceHash> faces;
  std::vector<std::vector<Triangle>> structure_surfaces;

  SurfaceMarks(const TetMesh& mesh, const MeshTopology& topo, const std::vector<std::vector<std::int32_t>>& structures,
               bool boundary)
      : on(mesh.points.size(), 0) {
    if (structures.size() > 63) throw std::invalid_argument("find_chords: more than 63 structures");
    const auto add = [&](const Triangle& t, std::uint64_t bit) {
      for (int i = 0; i < 3; ++i) edges.insert(edge_key(t[i], t[(i + 1) % 3]));
      faces.insert(face_key(t));
      for (const std::int32_t v : t) on[v] |= bit;
    };
    for (const Triangle& t : topo.boundary_triangles()) add(t, boundary ? 1 : 0);
    for (std::size_t k = 0; k < structures.size(); ++k) {
      structure_surfaces.push_back(label_set_surface(mesh, topo, structures[k]));
      for (const Triangle& t : structure_surfaces.back()) add(t, std::uint64_t{2} << k);
    }
  }
};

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
                   const std::vector<std::vector<std::int32_t>>& structures, bool boundary) {
  Chords out;
  const std::size_t ns = structures.size();
  out.outer.resize(ns);
  out.inner.resize(ns);
  out.four_ims_outside.assign(ns, 0);
  out.four_ims_inside.assign(ns, 0);
  // Edges of any structure's surface or of the boundary are never chords:
  // splitting one would split a surface triangle.
  const SurfaceMarks marks(mesh, topo, structures, boundary);
  for (std::size_t k = 0; k < ns; ++k) {
    const std::vector<std::int32_t>& labels = structures[k];
    const std::uint64_t bit = std::uint64_t{2} << k;
    std::unordered_set<std::uint64_t> seen;
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      const bool inside = in_set(labels, mesh.labels[t]);
      const Tet& q = mesh.tets[t];
      const bool four = std::all_of(q.begin(), q.end(), [&](std::int32_t v) { return (marks.on[v] & bit) != 0; });
      (inside ? out.four_ims_inside : out.four_ims_outside)[k] += four;
      for (const auto& e : kEdges) {
        const std::int32_t a = q[e[0]], b = q[e[1]];
        if (!(marks.on[a] & bit) || !(marks.on[b] & bit)) continue;
        const std::uint64_t key = edge_key(a, b);
        // Not a surface edge: then no face around it separates the
        // structure from the rest, so every tet around it is on this
        // tet's side, and no surface or boundary triangle holds it.
        if (marks.edges.count(key) || !seen.insert(key).second) continue;
        (inside ? out.inner : out.outer)[k].push_back({std::min(a, b), std::max(a, b)});
      }
    }
    std::sort(out.outer[k].begin(), out.outer[k].end());
    std::sort(out.inner[k].begin(), out.inner[k].end());
  }
  // The tets with no free vertex, and, with the boundary, its chords and
  // the bridges: edges on no surface whose ends share no surface.
  std::unordered_set<std::uint64_t> seen;
  for (const Tet& q : mesh.tets) {
    out.no_free_vertex += std::all_of(q.begin(), q.end(), [&](std::int32_t v) { return marks.on[v] != 0; });
    if (!boundary) continue;
    out.four_oms += std::all_of(q.begin(), q.end(), [&](std::int32_t v) { return (marks.on[v] & 1) != 0; });
    for (const auto& e : kEdges) {
      const std::int32_t a = q[e[0]], b = q[e[1]];
      if (!marks.on[a] || !marks.on[b]) continue;
      const std::uint64_t key = edge_key(a, b);
      if (marks.edges.count(key) || !seen.insert(key).second) continue;
      const std::uint64_t common = marks.on[a] & marks.on[b];
      const Edge edge{std::min(a, b), std::max(a, b)};
      if (common & 1) out.boundary.push_back(edge);
      else if (!common) out.bridges.push_back(edge);
    }
  }
  std::sort(out.boundary.begin(), out.boundary.end());
  std::sort(out.bridges.begin(), out.bridges.end());
  return out;
}

namespace {

// Splits of a simplex (an edge, a face or a tet) at a new vertex, over a
// mesh whose vertex -> tets lists are kept up to date.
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

  /// Inserts the first acceptable point of `candidates` on the simplex:
  /// each tet around it becomes one tet per simplex vertex, with that
  /// vertex replaced by the new one. A point is acceptable when every new
  /// tet is strictly positive and, if the tets around carry different
  /// labels, each tet's parts keep its volume exactly: the point lies on
  /// the plane of every part's face through the tet's other vertices (the
  /// identity V(q) = sum over i of V(q with q_i moved to p) leaves the
  /// terms of the vertices outside the simplex, each then exactly zero).
  /// Nothing changes, and false is returned, when no candidate is
  /// acceptable. tets_added counts the new ids.
  bool split(const std::vector<std::int32_t>& simplex, const std::vector<Point3>& candidates, std::size_t& tets_added) {
    const std::vector<std::int32_t> tets = ring(simplex);
    if (tets.empty()) return false;
    const bool one_label = std::all_of(tets.begin(), tets.end(),
                                       [&](std::int32_t t) { return mesh_.labels[t] == mesh_.labels[tets[0]]; });
    const auto m = static_cast<std::int32_t>(mesh_.points.size());
    std::vector<Tet> parts;
    for (const Point3& p : candidates) {
      const auto at = [&](std::int32_t v) -> const Point3& { return v == m ? p : mesh_.points[v]; };
      const auto sign_with = [&](Tet q, std::int32_t s) {
        std::replace(q.begin(), q.end(), s, m);
        return orientation(at(q[0]), at(q[1]), at(q[2]), at(q[3]));
      };
      parts.clear();
      bool ok = true;
      for (std::size_t i = 0; i < tets.size() && ok; ++i) {
        const Tet& q = mesh_.tets[tets[i]];
        for (const std::int32_t s : simplex) {
          Tet part = q;
          std::replace(part.begin(), part.end(), s, m);
          ok = ok && sign_with(q, s) == Sign::Positive;
          parts.push_back(part);
        }
        if (!one_label)
          for (const std::int32_t x : q)
            if (std::find(simplex.begin(), simplex.end(), x) == simplex.end()) ok = ok && sign_with(q, x) == Sign::Zero;
      }
      if (ok) {
        apply(simplex, tets, parts, p, tets_added);
        return true;
      }
    }
    return false;
  }

 private:
  void apply(const std::vector<std::int32_t>& simplex, const std::vector<std::int32_t>& tets,
             const std::vector<Tet>& parts, const Point3& p, std::size_t& tets_added) {
    const auto m = static_cast<std::int32_t>(mesh_.points.size());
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
  }

  TetMesh& mesh_;
  std::vector<std::vector<std::int32_t>> around_;
};

double area2_approx(const Point3& a, const Point3& b, const Point3& c) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
  return x * x + y * y + z * z;
}

// Points of an edge to split it at: the midpoint (first: what the meshers'
// splits have always used), then the points at 1/4 and 3/4.
std::vector<Point3> edge_candidates(const Point3& a, const Point3& b) {
  std::vector<Point3> out;
  out.push_back({0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])});
  for (const double s : {0.25, 0.75}) out.push_back({a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])});
  return out;
}

// Points of a simplex with weights w (summing to 1), rounded.
Point3 combination(const TetMesh& mesh, const std::vector<std::int32_t>& simplex, const std::vector<double>& w) {
  Point3 c{0, 0, 0};
  for (std::size_t i = 0; i < simplex.size(); ++i)
    for (int a = 0; a < 3; ++a) c[a] += w[i] * mesh.points[simplex[i]][a];
  return c;
}

// A face: its centroid, then the points weighting one corner 1/2.
std::vector<Point3> face_candidates(const TetMesh& mesh, const std::vector<std::int32_t>& f) {
  std::vector<Point3> out;
  Point3 c{0, 0, 0};
  for (const std::int32_t v : f)
    for (int a = 0; a < 3; ++a) c[a] += mesh.points[v][a];
  for (int a = 0; a < 3; ++a) c[a] /= 3;
  out.push_back(c);
  for (int i = 0; i < 3; ++i) {
    std::vector<double> w(3, 0.25);
    w[i] = 0.5;
    out.push_back(combination(mesh, f, w));
  }
  return out;
}

}  // namespace

ChordSplitResult split_chords(TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures,
                              const ChordSplitOptions& options) {
  ChordSplitResult r;
  const bool both = options.sides == ChordSides::Both;
  const auto progress = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  progress("finding the chords");
  r.before = find_chords(mesh, MeshTopology::build(mesh), structures, options.boundary);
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
    if (both) add(r.before.inner[k]);
  }
  add(r.before.boundary);
  add(r.before.bridges);
  progress("splitting " + std::to_string(todo.size()) + " chords at their midpoints");
  for (const auto& [a, b] : todo) {
    if (splitter.split({a, b}, edge_candidates(mesh.points[a], mesh.points[b]), r.tets_added))
      ++r.split;
    else
      r.refused.push_back({a, b});
  }
  std::sort(r.refused.begin(), r.refused.end());

  // 2. Tets still without a free vertex: no chord is left, so every edge
  // is a surface edge; one face at least is not a surface face (unless the
  // tet is a whole structure: then it is split at an inner point).
  progress("a free vertex for every tet left without one");
  const MeshTopology topo = MeshTopology::build(mesh);
  const std::size_t nv = mesh.points.size();
  const SurfaceMarks marks(mesh, topo, structures, options.boundary);
  const std::size_t nt = mesh.tets.size();
  const auto on = [&](std::int32_t v) { return v < static_cast<std::int32_t>(nv) ? marks.on[v] : 0; };
  for (std::size_t t = 0; t < nt; ++t) {
    const Tet q = mesh.tets[t];  // the current tet with this id
    // Without the boundary, a tet with four IMS vertices of one structure
    // (outside it, with ChordSides::Outer), as vsdm mesh-image has always
    // split them; with it, every tet with four constrained vertices (in no
    // structure, with ChordSides::Outer).
    bool wanted = false;
    if (options.boundary) {
      wanted = std::all_of(q.begin(), q.end(), [&](std::int32_t v) { return on(v) != 0; });
      for (std::size_t k = 0; k < structures.size() && wanted && !both; ++k)
        wanted = !in_set(structures[k], mesh.labels[t]);
    } else {
      for (std::size_t k = 0; k < structures.size() && !wanted; ++k) {
        const std::uint64_t bit = std::uint64_t{2} << k;
        wanted = std::all_of(q.begin(), q.end(), [&](std::int32_t v) { return (on(v) & bit) != 0; }) &&
                 (both || !in_set(structures[k], mesh.labels[t]));
      }
    }
    if (!wanted) continue;
    std::vector<std::pair<double, int>> faces;
    for (int i = 0; i < 4; ++i) {
      const std::array<std::int32_t, 3> f{q[kFaceOpposite[i][0]], q[kFaceOpposite[i][1]], q[kFaceOpposite[i][2]]};
      if (marks.faces.count(face_key(f))) continue;
      faces.push_back({-area2_approx(mesh.points[f[0]], mesh.points[f[1]], mesh.points[f[2]]), i});
    }
    std::sort(faces.begin(), faces.end());
    bool done = false;
    for (const auto& [area, i] : faces) {
      const std::vector<std::int32_t> f{q[kFaceOpposite[i][0]], q[kFaceOpposite[i][1]], q[kFaceOpposite[i][2]]};
      if ((done = splitter.split(f, face_candidates(mesh, f), r.tets_added))) break;
    }
    if (done) {
      ++r.faces_split;
    } else {
      const std::vector<std::int32_t> whole(q.begin(), q.end());
      if ((done = splitter.split(whole, {combination(mesh, whole, {0.25, 0.25, 0.25, 0.25})}, r.tets_added)))
        ++r.tets_split;
    }
    if (!done) r.refused_tets.push_back(static_cast<std::int32_t>(t));
  }
  r.vertices_added = r.split + r.faces_split + r.tets_split;
  progress("counting the chords left");
  r.after = find_chords(mesh, MeshTopology::build(mesh), structures, options.boundary);
  return r;
}

ChordSplitResult split_chords(TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures,
                              ChordSides sides) {
  ChordSplitOptions o;
  o.sides = sides;
  return split_chords(mesh, structures, o);
}

}  // namespace vsdm
