#include "kernel/mesh/validation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "kernel/mesh/solid_angle.h"
#include "kernel/mesh/topology.h"
#include "kernel/mesh/union_find.h"
#include "kernel/parallel/thread_pool.h"

namespace vsdm {
namespace {

// Collects offending ids for one issue kind.
class IssueBuilder {
 public:
  IssueBuilder(Severity sev, std::string code, std::string what, std::size_t max_ids)
      : sev_(sev), code_(std::move(code)), what_(std::move(what)), max_ids_(max_ids) {}
  void add(std::int64_t id) {
    ++count_;
    if (ids_.size() < max_ids_) ids_.push_back(id);
  }
  void flush(std::vector<ValidationIssue>& out, const std::string& unit) {
    if (count_ == 0) return;
    ValidationIssue i;
    i.severity = sev_;
    i.code = code_;
    i.count = count_;
    i.ids = ids_;
    i.message = std::to_string(count_) + " " + what_ + " (" + unit + " ";
    for (std::size_t k = 0; k < ids_.size(); ++k) i.message += (k ? ", " : "") + std::to_string(ids_[k]);
    if (count_ > ids_.size()) i.message += ", ...";
    i.message += ")";
    out.push_back(std::move(i));
  }

 private:
  Severity sev_;
  std::string code_, what_;
  std::size_t max_ids_;
  std::size_t count_ = 0;
  std::vector<std::int64_t> ids_;
};

std::string label_set_name(const std::vector<std::int32_t>& labels) {
  std::string s;
  for (std::size_t i = 0; i < labels.size(); ++i) s += (i ? "+" : "") + std::to_string(labels[i]);
  return s;
}

}  // namespace

bool MeshValidation::valid() const { return error_count() == 0; }

std::size_t MeshValidation::error_count() const {
  return static_cast<std::size_t>(std::count_if(issues.begin(), issues.end(),
                                                [](const ValidationIssue& i) { return i.severity == Severity::Error; }));
}

MeshValidation validate_mesh(const TetMesh& mesh, const ValidationOptions& opt, MeshTopology* topology) {
  MeshValidation r;
  const std::size_t nv = mesh.points.size(), nt = mesh.tets.size();
  r.vertices = nv;
  r.tets = nt;

  // Array-level checks.
  if (nt == 0) r.issues.push_back({Severity::Error, "no_tets", 0, {}, "the mesh has no tetrahedron"});
  if (mesh.labels.size() != nt)
    r.issues.push_back({Severity::Error, "label_count", mesh.labels.size(), {},
                        std::to_string(mesh.labels.size()) + " labels for " + std::to_string(nt) + " tets"});
  if (nv > static_cast<std::size_t>(INT32_MAX))
    r.issues.push_back({Severity::Error, "too_many_vertices", nv, {}, "more than 2^31-1 vertices"});
  IssueBuilder nonfinite(Severity::Error, "non_finite_coordinate", "vertices with a NaN or infinite coordinate", opt.max_ids);
  for (std::size_t v = 0; v < nv; ++v)
    if (!std::isfinite(mesh.points[v][0]) || !std::isfinite(mesh.points[v][1]) || !std::isfinite(mesh.points[v][2]))
      nonfinite.add(static_cast<std::int64_t>(v));
  nonfinite.flush(r.issues, "vertices");
  IssueBuilder out_of_range(Severity::Error, "index_out_of_range", "tets with a vertex index out of range", opt.max_ids);
  IssueBuilder repeated(Severity::Error, "repeated_index", "tets that repeat a vertex", opt.max_ids);
  for (std::size_t t = 0; t < nt; ++t) {
    const Tet& k = mesh.tets[t];
    bool bad = false;
    for (std::int32_t v : k) bad |= v < 0 || static_cast<std::size_t>(v) >= nv;
    if (bad) {
      out_of_range.add(static_cast<std::int64_t>(t));
      continue;
    }
    if (k[0] == k[1] || k[0] == k[2] || k[0] == k[3] || k[1] == k[2] || k[1] == k[3] || k[2] == k[3])
      repeated.add(static_cast<std::int64_t>(t));
  }
  out_of_range.flush(r.issues, "tets");
  repeated.flush(r.issues, "tets");
  if (mesh.labels.size() == nt) {
    std::map<std::int32_t, std::size_t> counts;
    for (std::int32_t l : mesh.labels) ++counts[l];
    r.label_counts.assign(counts.begin(), counts.end());
  }
  if (!r.valid() || nt == 0) {
    r.obstacles.push_back("the mesh is invalid; topology was not analysed");
    return r;
  }

  // Topology.
  MeshTopology built = MeshTopology::build(mesh);
  const MeshTopology& topo = built;
  r.has_topology = true;
  r.faces = topo.faces().size();
  r.boundary_faces = topo.boundary_faces().size();

  IssueBuilder unused(Severity::Warning, "unused_vertex", "vertices used by no tet", opt.max_ids);
  for (std::size_t v = 0; v < nv; ++v) {
    if (topo.one_ball(static_cast<std::int32_t>(v)).empty()) unused.add(static_cast<std::int64_t>(v));
    else ++r.used_vertices;
  }
  unused.flush(r.issues, "vertices");

  // Faces in three or more tets, and duplicate tets (two tets on one face
  // with the same opposite vertex hold the same four vertices).
  IssueBuilder overshared(Severity::Error, "non_manifold_face", "faces shared by three or more tets", opt.max_ids);
  for (const OvershareFace& o : topo.overshared_faces()) overshared.add(o.tets.front());
  overshared.flush(r.issues, "first tets");
  IssueBuilder duplicate(Severity::Error, "duplicate_tet", "tets with the same four vertices as an earlier tet", opt.max_ids);
  {
    std::vector<std::uint8_t> is_dup(nt, 0);
    for (const MeshFace& f : topo.faces())
      if (f.tet1 >= 0 && mesh.tets[f.tet0][f.local0] == mesh.tets[f.tet1][f.local1])
        is_dup[std::max(f.tet0, f.tet1)] = 1;
    for (const OvershareFace& o : topo.overshared_faces())
      for (std::size_t i = 0; i < o.tets.size(); ++i)
        for (std::size_t j = i + 1; j < o.tets.size(); ++j) {
          Tet a = mesh.tets[o.tets[i]], b = mesh.tets[o.tets[j]];
          std::sort(a.begin(), a.end());
          std::sort(b.begin(), b.end());
          if (a == b) is_dup[std::max(o.tets[i], o.tets[j])] = 1;
        }
    for (std::size_t t = 0; t < nt; ++t)
      if (is_dup[t]) duplicate.add(static_cast<std::int64_t>(t));
  }
  duplicate.flush(r.issues, "tets");

  // Combinatorial orientation: the two tets of an interior face must
  // traverse it in opposite directions. A file whose tets are listed in a
  // mixed order is bad input (vsdm convert --reorient repairs it); the
  // geometric signs are the census's business, not this check's.
  IssueBuilder mixed(Severity::Error, "inconsistent_orientation",
                     "interior faces traversed the same way by both of their tets (the tets' vertex order is mixed)",
                     opt.max_ids);
  for (const MeshFace& f : topo.faces()) {
    if (f.tet1 < 0) continue;
    const Tet& k = mesh.tets[f.tet1];
    const int* o = kFaceOpposite[f.local1];
    const Triangle out1{k[o[0]], k[o[1]], k[o[2]]};  // outwards from tet1
    // Consistent iff out1 is a rotation of the reversed face (v0, v2, v1).
    const Triangle rev{f.v[0], f.v[2], f.v[1]};
    bool consistent = false;
    for (int r = 0; r < 3; ++r)
      consistent |= out1[0] == rev[r] && out1[1] == rev[(r + 1) % 3] && out1[2] == rev[(r + 2) % 3];
    if (!consistent) mixed.add(f.tet1);
  }
  mixed.flush(r.issues, "tets");

  // Vertex links: the link of an interior vertex must be a sphere (one
  // component, Euler characteristic 2), of a boundary vertex a disk (one
  // component, Euler characteristic 1). chi(link) = #neighbours - #faces
  // through v + #tets around v; components through the faces through v.
  {
    std::vector<std::int32_t> faces_through(nv, 0);
    for (const MeshFace& f : topo.faces())
      for (std::int32_t v : f.v) ++faces_through[v];
    IssueBuilder nonmanifold_v(Severity::Error, "non_manifold_vertex",
                               "vertices whose link is not a sphere (inside) or a disk (on the boundary)", opt.max_ids);
    // Each vertex's link on its own: chunks of vertices on the pool, their
    // counts and offenders joined in vertex order.
    struct Part {
      std::size_t edge_ends = 0;
      std::vector<std::int64_t> bad;
    };
    const std::size_t grain = 4096;
    std::vector<Part> parts(ThreadPool::chunk_count(nv, grain));
    ThreadPool pool(opt.threads);
    pool.for_chunks(nv, grain, [&](std::size_t begin, std::size_t end) {
      Part& part = parts[begin / grain];
      std::vector<std::int32_t> nb, local;
      for (std::size_t v = begin; v < end; ++v) {
        const IdRange ball = topo.one_ball(static_cast<std::int32_t>(v));
        if (ball.empty()) continue;
        nb.clear();
        for (std::int32_t t : ball)
          for (std::int32_t w : mesh.tets[t])
            if (w != static_cast<std::int32_t>(v)) nb.push_back(w);
        std::sort(nb.begin(), nb.end());
        nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
        part.edge_ends += nb.size();
        const std::int64_t chi = static_cast<std::int64_t>(nb.size()) - faces_through[v] +
                                 static_cast<std::int64_t>(ball.size());
        // Components of the ball through faces containing v.
        local.assign(ball.begin(), ball.end());
        std::size_t components = ball.size();
        UnionFind uf(ball.size());
        for (std::size_t i = 0; i < ball.size(); ++i) {
          const std::int32_t t = ball.begin()[i];
          for (int li = 0; li < 4; ++li) {
            if (mesh.tets[t][li] == static_cast<std::int32_t>(v)) continue;  // face opposite v
            const std::int32_t u = topo.neighbor(static_cast<std::size_t>(t), li);
            if (u < 0) continue;
            const auto it = std::lower_bound(local.begin(), local.end(), u);
            if (it != local.end() && *it == u &&
                uf.unite(static_cast<std::int32_t>(i), static_cast<std::int32_t>(it - local.begin())))
              --components;
          }
        }
        const bool boundary = topo.on_boundary(static_cast<std::int32_t>(v));
        if (components != 1 || chi != (boundary ? 1 : 2)) part.bad.push_back(static_cast<std::int64_t>(v));
      }
    });
    std::size_t edge_ends = 0;
    for (const Part& part : parts) {
      edge_ends += part.edge_ends;
      for (const std::int64_t v : part.bad) nonmanifold_v.add(v);
    }
    r.edges = edge_ends / 2;
    nonmanifold_v.flush(r.issues, "vertices");
  }

  // Connected components of tets through faces.
  {
    UnionFind uf(nt);
    std::size_t comps = nt;
    for (const MeshFace& f : topo.faces())
      if (f.tet1 >= 0 && uf.unite(f.tet0, f.tet1)) --comps;
    for (const OvershareFace& o : topo.overshared_faces())
      for (std::int32_t t : o.tets)
        if (uf.unite(o.tets.front(), t)) --comps;
    r.tet_components = comps;
  }
  r.outer = analyze_surface(topo.boundary_triangles());
  if (r.tet_components != 1)
    r.obstacles.push_back("the mesh has " + std::to_string(r.tet_components) + " connected components (a ball needs 1)");
  if (r.outer.components.size() != 1)
    r.obstacles.push_back("the boundary has " + std::to_string(r.outer.components.size()) +
                          " components (a ball needs 1: cavities or separate parts)");
  for (std::size_t c = 0; c < r.outer.components.size(); ++c) {
    const SurfaceComponent& sc = r.outer.components[c];
    if (!sc.is_sphere())
      r.obstacles.push_back("boundary component " + std::to_string(c) + " is not a sphere (Euler characteristic " +
                            std::to_string(sc.euler) + (sc.genus >= 0 ? ", genus " + std::to_string(sc.genus) : std::string()) +
                            (sc.closed ? "" : ", open") + (sc.manifold ? "" : ", non-manifold") + ")");
  }

  // Internal structures.
  std::vector<std::vector<std::uint8_t>> on_surface;
  for (std::size_t k = 0; k < opt.structures.size(); ++k) {
    StructureReport s;
    s.labels = opt.structures[k];
    const std::string name = "structure " + label_set_name(s.labels);
    std::vector<std::uint8_t> in(nt, 0);
    for (std::size_t t = 0; t < nt; ++t)
      if (std::find(s.labels.begin(), s.labels.end(), mesh.labels[t]) != s.labels.end()) {
        in[t] = 1;
        ++s.tets;
      }
    if (s.tets == 0) {
      r.issues.push_back({Severity::Error, "missing_label", 0, {},
                          name + ": no tet has " + (s.labels.size() > 1 ? "these labels" : "this label")});
      r.obstacles.push_back(name + " is empty");
      on_surface.emplace_back(nv, 0);
      r.structures.push_back(std::move(s));
      continue;
    }
    UnionFind uf(nt);
    std::size_t comps = s.tets;
    for (const MeshFace& f : topo.faces())
      if (f.tet1 >= 0 && in[f.tet0] && in[f.tet1] && uf.unite(f.tet0, f.tet1)) --comps;
    s.tet_components = comps;
    const std::vector<Triangle> surf = label_set_surface(mesh, topo, s.labels);
    s.surface = analyze_surface(surf);
    std::vector<std::uint8_t> mark(nv, 0);
    for (const Triangle& tri : surf)
      for (std::int32_t v : tri) mark[v] = 1;
    IssueBuilder sharp(Severity::Warning, "sharp_structure_vertex",
                       "surface vertices of " + name + " where it is sharp (its tets fill less than " +
                           std::to_string(static_cast<int>(std::lround(100 * opt.sharp_share))) +
                           " % of the sphere around them; mapped onto a convex inner target, the tets outside "
                           "such a tip are squeezed)",
                       opt.max_ids);
    const std::vector<double> shares = solid_angle_shares_approx(mesh, in);
    for (std::size_t v = 0; v < nv; ++v)
      if (mark[v]) {
        ++s.surface_vertices;
        if (topo.on_boundary(static_cast<std::int32_t>(v))) s.touches_outer = true;
        const double share = shares[v];
        if (share < s.sharpest_share) s.sharpest_share = share, s.sharpest_vertex = static_cast<std::int32_t>(v);
        if (share < opt.sharp_share) {
          ++s.sharp_vertices;
          s.sharp_ids.push_back(static_cast<std::int32_t>(v));
          sharp.add(static_cast<std::int64_t>(v));
        }
      }
    sharp.flush(r.issues, "vertices");
    for (std::size_t j = 0; j < on_surface.size(); ++j)
      for (std::size_t v = 0; v < nv; ++v)
        if (mark[v] && on_surface[j][v]) {
          s.touches.push_back(j);
          r.structures[j].touches.push_back(k);
          r.obstacles.push_back(name + " touches structure " + label_set_name(r.structures[j].labels));
          break;
        }
    if (s.tet_components != 1)
      r.obstacles.push_back(name + " has " + std::to_string(s.tet_components) + " components (needs 1)");
    if (!s.surface.is_sphere())
      r.obstacles.push_back(name + ": its surface is not one closed genus-0 surface (Euler characteristic " +
                            std::to_string(s.surface.euler()) + ", " + std::to_string(s.surface.components.size()) +
                            " components)");
    if (s.touches_outer) r.obstacles.push_back(name + " touches the outer surface (an IMS must lie strictly inside)");
    on_surface.push_back(std::move(mark));
    r.structures.push_back(std::move(s));
  }
  if (topology) *topology = std::move(built);
  return r;
}

}  // namespace vsdm
