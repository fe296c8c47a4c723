#include "kernel/repair/structure_repair.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "kernel/exact/orientation.h"
#include "kernel/mesh/solid_angle.h"
#include "kernel/mesh/surface_topology.h"
#include "kernel/mesh/union_find.h"
#include "kernel/repair/ball_growth.h"
#include "kernel/repair/stubs.h"
#include "kernel/repair/vertex_cover.h"

namespace vsdm {

const char* to_string(RepairCause c) {
  switch (c) {
    case RepairCause::OuterContact: return "outer_contact";
    case RepairCause::StructureContact: return "structure_contact";
    case RepairCause::Cut: return "cut";
    case RepairCause::Fill: return "fill";
    case RepairCause::SharpTip: return "sharp_tip";
    case RepairCause::Stub: return "stub";
  }
  return "?";
}

namespace {

using Flags = std::vector<std::uint8_t>;
using Ids = std::vector<std::int32_t>;

double tet_volume(const TetMesh& m, std::int32_t t) {
  const Tet& q = m.tets[t];
  return signed_volume_approx(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]);
}

std::string label_text(const std::vector<std::int32_t>& labels) {
  std::string s;
  for (const std::int32_t l : labels) s += (s.empty() ? "" : "+") + std::to_string(l);
  return s;
}

std::string volume_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// Groups of a set's tets (ascending ids, flagged in `in`) connected through
// shared vertices, each ascending, ordered by their smallest tet.
std::vector<Ids> clusters(const TetMesh& mesh, const MeshTopology& topo, const Ids& set, const Flags& in) {
  std::unordered_map<std::int32_t, std::int32_t> local;
  for (std::size_t i = 0; i < set.size(); ++i) local[set[i]] = static_cast<std::int32_t>(i);
  UnionFind uf(set.size());
  for (std::size_t i = 0; i < set.size(); ++i)
    for (const std::int32_t v : mesh.tets[set[i]])
      for (const std::int32_t u : topo.one_ball(v))
        if (in[u]) uf.unite(static_cast<std::int32_t>(i), local.at(u));
  std::vector<Ids> out;
  std::unordered_map<std::int32_t, std::size_t> group;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const std::int32_t r = uf.find(static_cast<std::int32_t>(i));
    const auto [it, fresh] = group.emplace(r, out.size());
    if (fresh) out.emplace_back();
    out[it->second].push_back(set[i]);
  }
  return out;
}

Ids members(const Flags& in) {
  Ids out;
  for (std::size_t t = 0; t < in.size(); ++t)
    if (in[t]) out.push_back(static_cast<std::int32_t>(t));
  return out;
}

// The work of repair_structures: who owns each tet as the phases go.
class Repair {
 public:
  Repair(TetMesh& mesh, const MeshTopology& topo, const std::vector<std::vector<std::int32_t>>& structures,
         const StructureRepairOptions& options)
      : mesh_(mesh), topo_(topo), structures_(structures), opt_(options), counter_(mesh, topo) {
    for (std::size_t k = 0; k < structures.size(); ++k)
      for (const std::int32_t l : structures[k])
        if (!structure_of_label_.emplace(l, static_cast<std::int32_t>(k)).second)
          throw std::invalid_argument("repair_structures: label " + std::to_string(l) + " is in two structures");
    const std::size_t nt = mesh.tets.size();
    owner_.assign(nt, -1);
    cause_.assign(nt, RepairCause::Cut);
    volume_.resize(nt);
    for (std::size_t t = 0; t < nt; ++t) {
      const auto it = structure_of_label_.find(mesh.labels[t]);
      if (it != structure_of_label_.end()) owner_[t] = it->second;
      volume_[t] = tet_volume(mesh, static_cast<std::int32_t>(t));
      max_volume_ = std::max(max_volume_, volume_[t]);
    }
    if (!(max_volume_ > 0)) max_volume_ = 1;  // weights and priorities only
    original_ = owner_;
    boundary_sphere_ = analyze_surface(topo.boundary_triangles()).is_sphere();
  }

  StructureRepairResult run();

 private:
  Flags in_structure(std::size_t k) const {
    Flags in(owner_.size(), 0);
    for (std::size_t t = 0; t < owner_.size(); ++t) in[t] = owner_[t] == static_cast<std::int32_t>(k);
    return in;
  }
  // Vertices of the tets of every structure but k.
  Flags other_vertices(std::size_t k) const {
    Flags o(mesh_.points.size(), 0);
    for (std::size_t t = 0; t < owner_.size(); ++t)
      if (owner_[t] >= 0 && owner_[t] != static_cast<std::int32_t>(k))
        for (const std::int32_t v : mesh_.tets[t]) o[v] = 1;
    return o;
  }
  StructureFacts facts(std::size_t k) {
    const Flags in = in_structure(k);
    return counter_(members(in), in, other_vertices(k));
  }
  double priority_of(std::int32_t t, const std::vector<std::int32_t>& depth) const {
    double p = 0;
    for (const std::int32_t v : mesh_.tets[t]) p += std::max(depth[v], 0);
    return p + 0.5 * volume_[t] / max_volume_;  // larger tets first among equals
  }
  // Breadth-first edge distance of every vertex from `sources`, through the
  // tets with through[t] (-1: not reached).
  std::vector<std::int32_t> depth_from(const Ids& sources, const Flags& through) const;
  Flags grow_inside(const Flags& in) const;
  Flags grow_outside(const Flags& in) const;
  Flags local_repair(const Flags& in, const Flags& may_fill, bool fill) const;
  double cost(const Flags& a, const Flags& b) const {
    double c = 0;
    for (std::size_t t = 0; t < a.size(); ++t)
      if (a[t] != b[t]) c += volume_[t];
    return c;
  }

  void outer_contact();
  void structure_contact();
  void topology(std::size_t k);
  std::size_t trim_stubs(std::size_t k);
  std::size_t blunt_tips(std::size_t k);
  std::string budget_hint(const StructureRepairResult& r) const;
  StructureRepairResult finish();
  std::string assign_labels(std::vector<std::int32_t>& labels) const;

  TetMesh& mesh_;
  const MeshTopology& topo_;
  const std::vector<std::vector<std::int32_t>>& structures_;
  const StructureRepairOptions& opt_;
  StructureFactsCounter counter_;
  std::unordered_map<std::int32_t, std::int32_t> structure_of_label_;
  std::vector<std::int32_t> owner_, original_;  // structure index per tet, -1 outside all
  std::vector<RepairCause> cause_;              // why a tet's owner last changed
  std::vector<double> volume_;
  double max_volume_ = 0;
  bool boundary_sphere_ = false;
  std::vector<std::string> notes_;

  void progress(const std::string& line) const {
    if (opt_.progress) opt_.progress(line);
  }
};

std::vector<std::int32_t> Repair::depth_from(const Ids& sources, const Flags& through) const {
  std::vector<std::int32_t> depth(mesh_.points.size(), -1);
  Ids queue;
  for (const std::int32_t v : sources)
    if (depth[v] < 0) {
      depth[v] = 0;
      queue.push_back(v);
    }
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const std::int32_t v = queue[i];
    for (const std::int32_t t : topo_.one_ball(v)) {
      if (!through[t]) continue;
      for (const std::int32_t w : mesh_.tets[t])
        if (depth[w] < 0) {
          depth[w] = depth[v] + 1;
          queue.push_back(w);
        }
    }
  }
  return depth;
}

// The largest ball grown inside the set from its deepest tet (of its
// largest face-connected piece by volume), deepest tets first.
Flags Repair::grow_inside(const Flags& in) const {
  const Ids tets = members(in);
  if (tets.empty()) return in;
  Ids surface;
  Flags seen(mesh_.points.size(), 0);
  for (const std::int32_t t : tets)
    for (int i = 0; i < 4; ++i) {
      const std::int32_t u = topo_.neighbor(static_cast<std::size_t>(t), i);
      if (u >= 0 && in[u]) continue;
      for (const int j : kFaceOpposite[i])
        if (!seen[mesh_.tets[t][j]]) {
          seen[mesh_.tets[t][j]] = 1;
          surface.push_back(mesh_.tets[t][j]);
        }
    }
  const std::vector<std::int32_t> depth = depth_from(surface, in);
  std::vector<double> priority(mesh_.tets.size(), 0);
  for (const std::int32_t t : tets) priority[t] = priority_of(t, depth);
  // Pieces through faces, by volume.
  std::unordered_map<std::int32_t, std::int32_t> local;
  for (std::size_t i = 0; i < tets.size(); ++i) local[tets[i]] = static_cast<std::int32_t>(i);
  UnionFind uf(tets.size());
  for (const std::int32_t t : tets)
    for (int i = 0; i < 4; ++i) {
      const std::int32_t u = topo_.neighbor(static_cast<std::size_t>(t), i);
      if (u >= 0 && in[u]) uf.unite(local[t], local[u]);
    }
  std::unordered_map<std::int32_t, double> piece_volume;
  for (std::size_t i = 0; i < tets.size(); ++i) piece_volume[uf.find(static_cast<std::int32_t>(i))] += volume_[tets[i]];
  std::int32_t best_piece = -1;
  for (const auto& [root, v] : piece_volume)
    if (best_piece < 0 || v > piece_volume[best_piece] || (v == piece_volume[best_piece] && root < best_piece))
      best_piece = root;
  std::int32_t seed = -1;
  for (std::size_t i = 0; i < tets.size(); ++i)
    if (uf.find(static_cast<std::int32_t>(i)) == best_piece && (seed < 0 || priority[tets[i]] > priority[seed]))
      seed = tets[i];
  return grow_ball(mesh_, topo_, in, priority, seed);
}

// The ball of the outside of a structure grown from the cone over the
// boundary through every tet not in `in`, farthest from it first. What it
// leaves, with `in`, is a ball.
Flags Repair::grow_outside(const Flags& in) const {
  Flags out(in.size());
  for (std::size_t t = 0; t < in.size(); ++t) out[t] = !in[t];
  Ids sources;
  for (std::size_t t = 0; t < in.size(); ++t)
    if (in[t])
      for (const std::int32_t v : mesh_.tets[t]) sources.push_back(v);
  const std::vector<std::int32_t> depth = depth_from(sources, out);
  std::vector<double> priority(mesh_.tets.size(), 0);
  for (std::size_t t = 0; t < in.size(); ++t)
    if (out[t]) priority[t] = priority_of(static_cast<std::int32_t>(t), depth);
  return grow_ball(mesh_, topo_, out, priority, -1);
}

// Pinches one vertex at a time: around each vertex of the structure whose
// tets (or, with fill, whose outside tets) fall into two or more fans
// (connected through faces at the vertex), all fans but the heaviest
// change side. At a self-contact of a putamen along an edge this takes
// the lighter side's tets at each end of the edge, which may be different
// sides: lighter than a ball grown from one side, which takes one side at
// both. Outside tets that may not join (may_fill[t] == 0) keep a fan out.
Flags Repair::local_repair(const Flags& in, const Flags& may_fill, bool fill) const {
  Flags cur = in;
  Ids fan;
  std::vector<std::int32_t> component;
  for (int pass = 0; pass < 4; ++pass) {
    bool changed = false;
    Flags seen(mesh_.points.size(), 0);
    for (const std::int32_t t : members(cur)) {
      for (const std::int32_t v : mesh_.tets[t]) {
        if (seen[v]) continue;
        seen[v] = 1;
        // The side's tets around v and their fans.
        fan.clear();
        for (const std::int32_t u : topo_.one_ball(v))
          if ((cur[u] != 0) != fill) fan.push_back(u);
        if (fan.size() < 2) continue;
        UnionFind uf(fan.size());
        for (std::size_t i = 0; i < fan.size(); ++i)
          for (int f = 0; f < 4; ++f) {
            if (mesh_.tets[fan[i]][f] == v) continue;  // the face opposite v does not hold v
            const std::int32_t u = topo_.neighbor(static_cast<std::size_t>(fan[i]), f);
            const auto it = std::find(fan.begin(), fan.end(), u);
            if (u >= 0 && it != fan.end()) uf.unite(static_cast<std::int32_t>(i), static_cast<std::int32_t>(it - fan.begin()));
          }
        std::map<std::int32_t, double> weight;
        std::map<std::int32_t, bool> movable;
        for (std::size_t i = 0; i < fan.size(); ++i) {
          const std::int32_t r = uf.find(static_cast<std::int32_t>(i));
          weight[r] += volume_[fan[i]];
          movable.emplace(r, true);
          if (fill && !may_fill[fan[i]]) movable[r] = false;
        }
        if (weight.size() < 2) continue;
        std::int32_t keep = -1;
        for (const auto& [r, w] : weight)
          if (keep < 0 || !movable[r] || (movable[keep] && w > weight[keep])) keep = r;
        for (std::size_t i = 0; i < fan.size(); ++i) {
          const std::int32_t r = uf.find(static_cast<std::int32_t>(i));
          if (r == keep || !movable[r]) continue;
          cur[fan[i]] = fill ? 1 : 0;
          changed = true;
        }
      }
    }
    if (!changed) break;
  }
  return cur;
}

void Repair::outer_contact() {
  std::vector<std::size_t> count(structures_.size(), 0);
  for (std::size_t t = 0; t < owner_.size(); ++t) {
    if (owner_[t] < 0) continue;
    const Tet& q = mesh_.tets[t];
    if (std::none_of(q.begin(), q.end(), [&](std::int32_t v) { return topo_.on_boundary(v); })) continue;
    ++count[owner_[t]];
    owner_[t] = -1;
    cause_[t] = RepairCause::OuterContact;
  }
  for (std::size_t k = 0; k < structures_.size(); ++k)
    if (count[k])
      notes_.push_back("structure " + label_text(structures_[k]) + ": " + std::to_string(count[k]) +
                       " tets with a vertex on the outer boundary leave it");
}

void Repair::structure_contact() {
  const std::size_t ns = structures_.size();
  const auto vertex_flags = [&](std::size_t k) {
    Flags f(mesh_.points.size(), 0);
    for (std::size_t t = 0; t < owner_.size(); ++t)
      if (owner_[t] == static_cast<std::int32_t>(k))
        for (const std::int32_t v : mesh_.tets[t]) f[v] = 1;
    return f;
  };
  for (std::size_t a = 0; a < ns; ++a)
    for (std::size_t b = a + 1; b < ns; ++b) {
      const Flags va = vertex_flags(a), vb = vertex_flags(b);
      Ids contact;
      for (std::size_t v = 0; v < va.size(); ++v)
        if (va[v] && vb[v]) contact.push_back(static_cast<std::int32_t>(v));
      if (contact.empty()) continue;
      // Left: tets of a at a shared vertex; right: those of b. Every pair
      // around a shared vertex is an edge: one of its tets must leave.
      std::unordered_map<std::int32_t, std::int32_t> left, right;
      Ids left_tets, right_tets;
      std::vector<std::pair<std::int32_t, std::int32_t>> edges;
      for (const std::int32_t v : contact) {
        Ids la, lb;
        for (const std::int32_t t : topo_.one_ball(v)) {
          if (owner_[t] == static_cast<std::int32_t>(a)) {
            const auto [it, fresh] = left.emplace(t, static_cast<std::int32_t>(left_tets.size()));
            if (fresh) left_tets.push_back(t);
            la.push_back(it->second);
          } else if (owner_[t] == static_cast<std::int32_t>(b)) {
            const auto [it, fresh] = right.emplace(t, static_cast<std::int32_t>(right_tets.size()));
            if (fresh) right_tets.push_back(t);
            lb.push_back(it->second);
          }
        }
        for (const std::int32_t i : la)
          for (const std::int32_t j : lb) edges.push_back({i, j});
      }
      // Integer weights for an exact flow: the volume on a 2^40 scale (less
      // for huge contacts, so that the total stays below 2^61), plus one so
      // that among equal volumes fewer tets win.
      const double scale =
          std::min(1099511627776.0, 2305843009213693952.0 / static_cast<double>(left_tets.size() + right_tets.size() + 1));
      const auto weight = [&](std::int32_t t) {
        return static_cast<std::int64_t>(std::llround(volume_[t] / max_volume_ * scale)) + 1;
      };
      std::vector<std::int64_t> lw, rw;
      for (const std::int32_t t : left_tets) lw.push_back(weight(t));
      for (const std::int32_t t : right_tets) rw.push_back(weight(t));
      const VertexCover cover = min_weight_vertex_cover(lw, rw, edges);
      std::size_t na = 0, nb = 0;
      for (std::size_t i = 0; i < left_tets.size(); ++i)
        if (cover.left[i]) {
          owner_[left_tets[i]] = -1;
          cause_[left_tets[i]] = RepairCause::StructureContact;
          ++na;
        }
      for (std::size_t j = 0; j < right_tets.size(); ++j)
        if (cover.right[j]) {
          owner_[right_tets[j]] = -1;
          cause_[right_tets[j]] = RepairCause::StructureContact;
          ++nb;
        }
      notes_.push_back("structures " + label_text(structures_[a]) + " and " + label_text(structures_[b]) + " share " +
                       std::to_string(contact.size()) + " vertices: " + std::to_string(na) + " tets leave " +
                       label_text(structures_[a]) + " and " + std::to_string(nb) + " leave " +
                       label_text(structures_[b]) + " (the least volume that parts them)");
    }
}

void Repair::topology(std::size_t k) {
  const Flags in = in_structure(k);
  const Ids tets = members(in);
  const Flags other = other_vertices(k);
  const StructureFacts before = counter_(tets, in, other);
  if (before.valid() || tets.empty()) return;
  const std::string name = "structure " + label_text(structures_[k]);
  progress(name + ": " + std::to_string(before.defects) + " defects: growing balls inside and outside");

  // The cut: what a ball grown inside cannot take.
  const Flags cut_ball = grow_inside(in);
  Ids cut;
  for (const std::int32_t t : tets)
    if (!cut_ball[t]) cut.push_back(t);
  Flags cut_in(in.size(), 0);
  for (const std::int32_t t : cut) cut_in[t] = 1;

  // The fill: what a ball of the outside cannot take. Tets of other
  // structures, and tets touching the boundary or another structure, must
  // stay outside: a piece holding one is not used.
  std::vector<Ids> fill_pieces;
  bool fill_whole = boundary_sphere_;
  if (boundary_sphere_) {
    const Flags outside_ball = grow_outside(in);
    Ids fill;
    Flags fill_in(in.size(), 0);
    for (std::size_t t = 0; t < in.size(); ++t)
      if (!in[t] && !outside_ball[t]) {
        fill.push_back(static_cast<std::int32_t>(t));
        fill_in[t] = 1;
      }
    for (Ids& piece : clusters(mesh_, topo_, fill, fill_in)) {
      const bool usable = std::all_of(piece.begin(), piece.end(), [&](std::int32_t t) {
        if (owner_[t] >= 0) return false;
        const Tet& q = mesh_.tets[t];
        return std::none_of(q.begin(), q.end(), [&](std::int32_t v) { return topo_.on_boundary(v) || other[v]; });
      });
      if (usable) fill_pieces.push_back(std::move(piece));
      else fill_whole = false;
    }
  }

  // The results to compare: structure minus the cut, structure plus the
  // fill, and the pieces of both kept one by one where they lower the
  // count of defects.
  struct Piece {
    double cost;
    bool fill;
    Ids tets;
  };
  std::vector<Piece> pieces;
  for (Ids& p : clusters(mesh_, topo_, cut, cut_in)) {
    double c = 0;
    for (const std::int32_t t : p) c += volume_[t];
    pieces.push_back({c, false, std::move(p)});
  }
  Flags pure_fill = in;
  for (const Ids& p : fill_pieces) {
    double c = 0;
    for (const std::int32_t t : p) {
      c += volume_[t];
      pure_fill[t] = 1;
    }
    pieces.push_back({c, true, p});
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& x, const Piece& y) {
    return x.cost != y.cost ? x.cost < y.cost : x.tets.front() < y.tets.front();
  });
  if (pieces.size() > opt_.max_pieces) pieces.resize(opt_.max_pieces);
  progress(name + ": trying " + std::to_string(pieces.size()) + " pieces of the cut and the fill");

  Ids universe = tets;
  for (const Ids& p : fill_pieces) universe.insert(universe.end(), p.begin(), p.end());
  std::sort(universe.begin(), universe.end());
  Flags mixed = in;
  const auto facts_of = [&](const Flags& f) {
    Ids set;
    for (const std::int32_t t : universe)
      if (f[t]) set.push_back(t);
    return counter_(set, f, other);
  };
  std::size_t defects = before.defects;
  std::vector<std::uint8_t> used(pieces.size(), 0);
  for (bool progress = true; progress && defects > 0;) {
    progress = false;
    for (std::size_t i = 0; i < pieces.size() && defects > 0; ++i) {
      if (used[i]) continue;
      for (const std::int32_t t : pieces[i].tets) mixed[t] = pieces[i].fill;
      const std::size_t d = facts_of(mixed).defects;
      if (d < defects) {
        defects = d;
        used[i] = 1;
        progress = true;
      } else {
        for (const std::int32_t t : pieces[i].tets) mixed[t] = !pieces[i].fill;
      }
    }
  }
  if (defects > 0) mixed = grow_inside(mixed);

  struct Result {
    const char* name;
    Flags in;
    double cost;
    std::size_t changed;
  };
  std::vector<Result> results;
  const auto consider = [&](const char* what, Flags f) {
    if (!facts_of(f).valid()) return;
    std::size_t changed = 0;
    for (std::size_t t = 0; t < f.size(); ++t) changed += f[t] != in[t];
    const double c = cost(f, in);
    results.push_back({what, std::move(f), c, changed});
  };
  consider("the cut", cut_ball);
  if (fill_whole) consider("the fill", pure_fill);
  consider("the mixed repair", mixed);
  // Pinches vertex by vertex, then a ball grown inside for what is left.
  Flags may_fill(in.size(), 0);
  for (std::size_t t = 0; t < in.size(); ++t) {
    const Tet& q = mesh_.tets[t];
    may_fill[t] = owner_[t] < 0 &&
                  std::none_of(q.begin(), q.end(), [&](std::int32_t v) { return topo_.on_boundary(v) || other[v]; });
  }
  for (const bool fill : {false, true}) {
    Flags local = local_repair(in, may_fill, fill);
    if (local == in) continue;
    Ids set = members(local);
    if (!counter_(set, local, other).valid()) local = grow_inside(local);
    set = members(local);
    if (counter_(set, local, other).valid())
      results.push_back({fill ? "the local fill" : "the local cut", local, cost(local, in), 0});
  }
  for (Result& x : results)
    if (x.changed == 0)
      for (std::size_t t = 0; t < x.in.size(); ++t) x.changed += x.in[t] != in[t];
  const auto count = [](std::size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  std::string found = count(before.tet_components, "piece", "pieces") + ", " +
                      count(before.surface_components, "surface component", "surface components") +
                      ", Euler characteristic " + std::to_string(before.euler) + ", " +
                      count(before.nonmanifold_edges, "non-manifold edge", "non-manifold edges") + " and " +
                      count(before.nonmanifold_vertices, "non-manifold vertex", "non-manifold vertices");
  if (results.empty()) {
    notes_.push_back(name + ": " + found + "; no repair found");
    return;
  }
  const auto best = std::min_element(results.begin(), results.end(), [](const Result& x, const Result& y) {
    return x.cost != y.cost ? x.cost < y.cost : x.changed < y.changed;
  });
  std::string compared;
  for (const Result& r : results)
    compared += std::string(compared.empty() ? "" : ", ") + r.name + " " + std::to_string(r.changed) + " tets (volume " +
                volume_text(r.cost) + ")";
  notes_.push_back(name + ": " + found + "; " + compared + ": kept " + best->name);
  for (std::size_t t = 0; t < in.size(); ++t) {
    if (best->in[t] == in[t]) continue;
    owner_[t] = best->in[t] ? static_cast<std::int32_t>(k) : -1;
    cause_[t] = best->in[t] ? RepairCause::Fill : RepairCause::Cut;
  }
}

// The new labels: a tet that left its structure takes the most common label
// of its face neighbours outside every structure (ties: the smaller), from
// the untouched tets inwards; one that joined a structure takes the most
// common label of the structure among its face neighbours. Empty, or why
// no label could be found.
std::string Repair::assign_labels(std::vector<std::int32_t>& labels) const {
  const std::size_t nt = owner_.size();
  labels = mesh_.labels;
  Flags resolved(nt, 0);
  Ids pending;
  std::map<std::int32_t, std::size_t> outside_count;
  for (std::size_t t = 0; t < nt; ++t) {
    if (owner_[t] < 0 && original_[t] < 0) {
      resolved[t] = 1;
      ++outside_count[labels[t]];
    } else if (owner_[t] < 0) {
      pending.push_back(static_cast<std::int32_t>(t));
    }
  }
  const auto majority = [&](std::int32_t t, const auto& accept) {
    std::map<std::int32_t, int> votes;
    for (int i = 0; i < 4; ++i) {
      const std::int32_t u = topo_.neighbor(static_cast<std::size_t>(t), i);
      if (u >= 0 && accept(u)) ++votes[labels[u]];
    }
    std::int32_t best = 0;
    int n = 0;
    for (const auto& [l, c] : votes)
      if (c > n) best = l, n = c;
    return std::pair<bool, std::int32_t>{n > 0, best};
  };
  for (bool progress = true; progress;) {
    progress = false;
    Ids next;
    Ids decided;
    std::vector<std::int32_t> chosen;
    for (const std::int32_t t : pending) {
      const auto [ok, l] = majority(t, [&](std::int32_t u) { return resolved[u] != 0; });
      if (ok) {
        decided.push_back(t);
        chosen.push_back(l);
      } else {
        next.push_back(t);
      }
    }
    // A round decides from the tets resolved before it, whatever the order.
    for (std::size_t i = 0; i < decided.size(); ++i) {
      labels[decided[i]] = chosen[i];
      resolved[decided[i]] = 1;
    }
    progress = !decided.empty();
    pending.swap(next);
  }
  if (!pending.empty()) {
    if (outside_count.empty())
      return "no tet lies outside every structure, so the " + std::to_string(pending.size()) +
             " tets a repair takes out of a structure have no label to take";
    std::int32_t common = outside_count.begin()->first;
    for (const auto& [l, c] : outside_count)
      if (c > outside_count[common]) common = l;
    for (const std::int32_t t : pending) labels[t] = common;
  }
  for (std::size_t t = 0; t < nt; ++t) {
    if (owner_[t] < 0 || owner_[t] == original_[t]) continue;
    const std::int32_t k = owner_[t];
    const auto [ok, l] = majority(static_cast<std::int32_t>(t), [&](std::int32_t u) { return owner_[u] == k && original_[u] == k; });
    labels[t] = ok ? l : structures_[k].front();
  }
  return {};
}

// Phase 3's stubs (stubs.h) of structure k: how many left.
std::size_t Repair::trim_stubs(std::size_t k) {
  const StubTrim st = vsdm::trim_stubs(mesh_, topo_, static_cast<std::int32_t>(k), original_, owner_,
                                       [&] { return facts(k).valid(); });
  double volume = 0;
  for (const std::int32_t t : st.tets) {
    cause_[t] = RepairCause::Stub;
    volume += volume_[t];
  }
  if (!st.tets.empty())
    notes_.push_back("structure " + label_text(structures_[k]) + ": " + std::to_string(st.tets.size()) +
                     " tets left hanging by one face where tets left it (stubs, volume " + volume_text(volume) +
                     ") leave it too" +
                     (st.checked ? " (" + std::to_string(st.checked) + " checked against its facts)" : ""));
  return st.tets.size();
}

// Phase 4: per round, the surface vertices of structure k where its tets
// fill less than blunt_share of the sphere (the solid angles of its tets
// there, summed), and every tet of k at them leaves k; a round that leaves
// k other than one ball (facts) is undone, and the phase stops there.
std::size_t Repair::blunt_tips(std::size_t k) {
  constexpr std::size_t kBluntRounds = 4;
  const std::int32_t kk = static_cast<std::int32_t>(k);
  const std::size_t nv = mesh_.points.size();
  std::size_t taken = 0, rounds = 0, first = 0, left = 0;
  double sharpest = 0.5;
  bool undone = false;
  for (;; ++rounds) {
    const Flags in = in_structure(k);
    const std::vector<double> shares = solid_angle_shares_approx(mesh_, in);
    Flags inside(nv, 0), outside(nv, 0);
    for (std::size_t t = 0; t < owner_.size(); ++t)
      for (const std::int32_t v : mesh_.tets[t]) (in[t] ? inside : outside)[v] = 1;
    Flags sharp(nv, 0);
    std::size_t count = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      const double share = shares[v];
      if (inside[v] && (outside[v] || topo_.on_boundary(static_cast<std::int32_t>(v))) && share < opt_.blunt_share) {
        sharp[v] = 1;
        ++count;
        if (rounds == 0) sharpest = std::min(sharpest, share);
      }
    }
    if (rounds == 0) first = count;
    if (count == 0) break;
    if (rounds == kBluntRounds) {
      left = count;
      break;
    }
    Ids take;
    for (std::size_t t = 0; t < owner_.size(); ++t)
      if (owner_[t] == kk && std::any_of(mesh_.tets[t].begin(), mesh_.tets[t].end(), [&](std::int32_t v) { return sharp[v]; }))
        take.push_back(static_cast<std::int32_t>(t));
    for (const std::int32_t t : take) owner_[t] = -1;
    if (!facts(k).valid()) {
      for (const std::int32_t t : take) owner_[t] = kk;
      undone = true;
      left = count;
      break;
    }
    for (const std::int32_t t : take) cause_[t] = RepairCause::SharpTip;
    taken += take.size();
  }
  if (first == 0) return 0;
  notes_.push_back("structure " + label_text(structures_[k]) + ": " + std::to_string(first) +
                   " sharp surface vertices (the sharpest filled " + volume_text(100 * sharpest) +
                   " % of the sphere by its tets): " + std::to_string(taken) + " tets at them left it in " +
                   std::to_string(rounds) + " rounds" +
                   (undone ? "; the next round would have broken it and was undone, " + std::to_string(left) +
                                 " sharp vertices left"
                           : left ? "; " + std::to_string(left) + " sharp vertices left after the last round" : ""));
  return taken;
}

// For a repair refused over the budget: the budget that would allow it
// ("; a budget of S (--max-relabel-share) would let them leave"), or
// nothing when no budget would (a label moved whole, or another reason).
std::string Repair::budget_hint(const StructureRepairResult& r) const {
  double needed = 0;
  for (const LabelVolumeChange& v : r.volumes) needed = std::max(needed, v.share());
  if (needed <= opt_.max_share || needed > 1) return {};
  return "; a budget of " + volume_text(std::ceil(needed * 100) / 100) + " (--max-relabel-share) would let them leave";
}

StructureRepairResult Repair::run() {
  std::vector<StructureFacts> before;
  const std::size_t ns = structures_.size();
  for (std::size_t k = 0; k < ns; ++k) before.push_back(facts(k));
  const bool all_valid = std::all_of(before.begin(), before.end(), [](const StructureFacts& f) { return f.valid(); });
  // Phases 1-3's owners and notes, for the repair without the stubs (a
  // cause only counts where the owner changed, so the causes need no copy).
  std::size_t stubs = 0, notes_unstubbed = 0;
  std::vector<std::int32_t> owner_unstubbed;
  if (!all_valid) {
    progress("structures touching the boundary or each other");
    outer_contact();
    structure_contact();
    for (std::size_t k = 0; k < ns; ++k) topology(k);
    if (opt_.trim_stubs) {
      owner_unstubbed = owner_;
      notes_unstubbed = notes_.size();
      progress("stubs left where tets left the structures");
      for (std::size_t k = 0; k < ns; ++k) stubs += trim_stubs(k);
    }
  }
  // Phase 4 on the owners so far; the owners and notes before it are kept
  // for the repair without the tips.
  std::size_t tips = 0, notes_untipped = 0;
  std::vector<std::int32_t> owner_untipped;
  const auto sharp_tips = [&] {
    tips = 0;
    if (opt_.blunt_share <= 0) return;
    owner_untipped = owner_;
    notes_untipped = notes_.size();
    progress("sharp tips of the structures");
    for (std::size_t k = 0; k < ns; ++k) tips += blunt_tips(k);
  };
  sharp_tips();
  StructureRepairResult r = finish();
  if (stubs > 0 && !r.applied()) {
    // Without the stubs the repair may be within the budget: it is the
    // repair of phases 1-3 alone, the stubs kept.
    owner_ = std::move(owner_unstubbed);
    notes_.resize(notes_unstubbed);
    notes_.push_back("the " + std::to_string(stubs) + " stub tets stay: with them, " + r.refused + budget_hint(r));
    sharp_tips();
    r = finish();
  }
  if (tips > 0 && !r.applied()) {
    // Likewise the tips: a structure sharp at a few vertices maps worse
    // than one whose tips were blunted, but it maps; a repair refused for
    // them would leave the mesh unprepared.
    owner_ = std::move(owner_untipped);
    notes_.resize(notes_untipped);
    notes_.push_back("the " + std::to_string(tips) + " tets at sharp tips stay: with them, " + r.refused +
                     budget_hint(r));
    r = finish();
  }
  r.before = std::move(before);
  return r;
}

// The labels from the owners, the volumes moved, and the checks that every
// structure comes out valid within the budget (else nothing changes).
StructureRepairResult Repair::finish() {
  StructureRepairResult r;
  const std::size_t ns = structures_.size();
  std::vector<std::int32_t> labels;
  r.refused = assign_labels(labels);
  r.notes = notes_;

  std::map<std::int32_t, LabelVolumeChange> volumes;
  for (std::size_t t = 0; t < owner_.size(); ++t) {
    if (labels[t] == mesh_.labels[t]) continue;
    RelabelledTet x;
    x.tet = static_cast<std::int32_t>(t);
    x.old_label = mesh_.labels[t];
    x.new_label = labels[t];
    x.structure = owner_[t] >= 0 ? owner_[t] : original_[t];
    x.cause = cause_[t];
    x.volume = volume_[t];
    r.relabelled.push_back(x);
    volumes[x.old_label].moved_out += x.volume;
    volumes[x.new_label].moved_in += x.volume;
  }
  for (std::size_t t = 0; t < owner_.size(); ++t) {
    const auto it = volumes.find(mesh_.labels[t]);
    if (it != volumes.end()) it->second.before += volume_[t];
  }
  for (auto& [l, v] : volumes) {
    v.label = l;
    v.after = v.before - v.moved_out + v.moved_in;
    r.volumes.push_back(v);
  }

  // Every structure must come out valid, within the budget.
  const std::vector<std::int32_t> old_labels = mesh_.labels;
  mesh_.labels = labels;
  for (std::size_t k = 0; k < ns; ++k) r.after.push_back(structure_facts(mesh_, topo_, structures_, k));
  std::string why = r.refused;
  for (std::size_t k = 0; k < ns && why.empty(); ++k)
    if (!r.after[k].valid())
      why = "structure " + label_text(structures_[k]) + " could not be repaired by relabelling (" +
            (r.after[k].tets == 0 ? std::string("nothing would be left of it")
                                  : std::to_string(r.after[k].defects) + " defects left") +
            ")";
  std::vector<const LabelVolumeChange*> over;
  for (const LabelVolumeChange& v : r.volumes)
    if (v.share() > opt_.max_share) over.push_back(&v);
  std::stable_sort(over.begin(), over.end(),
                   [](const LabelVolumeChange* x, const LabelVolumeChange* y) { return x->share() > y->share(); });
  if (why.empty() && !over.empty()) {
    why = "the repair would relabel ";
    for (std::size_t i = 0; i < over.size(); ++i) {
      const auto it = structure_of_label_.find(over[i]->label);
      why += std::string(i == 0 ? "" : i + 1 == over.size() ? " and " : ", ") + volume_text(100 * over[i]->share()) +
             " % of the volume of label " + std::to_string(over[i]->label) +
             (it != structure_of_label_.end() ? " (structure " + label_text(structures_[it->second]) + ")" : "");
    }
    why += ", more than the budget of " + volume_text(100 * opt_.max_share) + " % of a label's volume";
  }
  if (!why.empty()) {
    mesh_.labels = old_labels;
    r.refused = why;
  }
  return r;
}

}  // namespace

StructureRepairResult repair_structures(TetMesh& mesh, const MeshTopology& topo,
                                        const std::vector<std::vector<std::int32_t>>& structures,
                                        const StructureRepairOptions& options) {
  Repair repair(mesh, topo, structures, options);
  return repair.run();
}

}  // namespace vsdm
