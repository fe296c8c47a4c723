// libFuzzer harness for kernel/repair/chords.h: find_chords against a brute-force
// count, and split_chords against exact invariants checked with GMP
// rationals (independent of CGAL's filtered predicates):
//   - every tet holding a new vertex is strictly positive (mpq orientation);
//   - every other tet is one of the input's tets; old vertices keep their
//     ids and bits;
//   - per label, the sum of the tets' signed volumes is unchanged exactly (a
//     split replaces tets by others over the same boundary);
//   - every structure's surface and the boundary are the same triangles;
//   - the recount after the splits agrees with the brute force, and no
//     chord or tet of the sides asked for is left unless it was refused;
//     a refused chord is still an edge.
//
// The bytes choose a labelled Kuhn cube (2 to 4 cells a side, each cell
// bulk or one of two structures), a jitter of its vertices (above about
// 0.25 some tets invert: their splits must be refused), a scale and an
// offset of the coordinates (large offsets make midpoints round off their
// edge), and the sides. Missing bytes read as 0.

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "fuzz/cube_placement.h"
#include "fuzz/fuzz_bytes.h"
#include "tests/support/exact_oracle.h"
#include "kernel/repair/chords.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace {

using vsdm::fuzz::Bytes;

using vsdm::Edge;
using vsdm::Point3;
using vsdm::TetMesh;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm chords check failed: %s\n", what.c_str());
  __builtin_trap();
}

using Face = std::array<std::int32_t, 3>;

// Sorted face -> the tets holding it.
std::map<Face, std::vector<std::size_t>> faces_of(const TetMesh& m) {
  std::map<Face, std::vector<std::size_t>> faces;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      Face f{};
      int k = 0;
      for (int j = 0; j < 4; ++j)
        if (j != i) f[k++] = m.tets[t][j];
      std::sort(f.begin(), f.end());
      faces[f].push_back(t);
    }
  return faces;
}

bool in(const std::vector<std::int32_t>& labels, std::int32_t l) {
  return std::find(labels.begin(), labels.end(), l) != labels.end();
}

// The chords of structure k, by brute force over the edges of the tets.
void oracle(const TetMesh& m, const std::map<Face, std::vector<std::size_t>>& faces,
            const std::vector<std::vector<std::int32_t>>& structures, std::size_t k, std::vector<Edge>& outer,
            std::vector<Edge>& inner) {
  std::set<std::int32_t> ims;
  std::set<Edge> surface_edges;
  for (const auto& [f, ts] : faces) {
    bool surface = ts.size() == 1;
    for (std::size_t s = 0; s < structures.size(); ++s) {
      const bool here = ts.size() == 1 ? in(structures[s], m.labels[ts[0]])
                                       : in(structures[s], m.labels[ts[0]]) != in(structures[s], m.labels[ts[1]]);
      surface |= here;
      if (here && s == k) ims.insert(f.begin(), f.end());
    }
    if (surface)
      for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) surface_edges.insert({f[i], f[j]});
  }
  std::set<Edge> o, n;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        Edge e{m.tets[t][i], m.tets[t][j]};
        if (e[0] > e[1]) std::swap(e[0], e[1]);
        if (!ims.count(e[0]) || !ims.count(e[1]) || surface_edges.count(e)) continue;
        (in(structures[k], m.labels[t]) ? n : o).insert(e);
      }
  outer.assign(o.begin(), o.end());
  inner.assign(n.begin(), n.end());
}

void check_counts(const TetMesh& m, const std::vector<std::vector<std::int32_t>>& structures, const vsdm::Chords& c,
                  const char* when) {
  const auto faces = faces_of(m);
  for (std::size_t k = 0; k < structures.size(); ++k) {
    std::vector<Edge> outer, inner;
    oracle(m, faces, structures, k, outer, inner);
    if (c.outer[k] != outer) fail(std::string("outer chords differ from the brute force ") + when);
    if (c.inner[k] != inner) fail(std::string("inner chords differ from the brute force ") + when);
  }
}

std::vector<Face> surface(const TetMesh& m, const std::vector<std::int32_t>& labels) {
  std::vector<Face> s = vsdm::label_set_surface(m, vsdm::MeshTopology::build(m), labels);
  for (Face& f : s) std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  std::sort(s.begin(), s.end());
  return s;
}


}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  const vsdm::CubeMeshOptions o = vsdm::fuzz::read_small_cube(b);
  const vsdm::ChordSides sides = b.u8() % 2 ? vsdm::ChordSides::Both : vsdm::ChordSides::Outer;
  const vsdm::fuzz::Placement placement = vsdm::fuzz::read_placement(b, 30, 5);
  TetMesh m = vsdm::make_cube_mesh(o);
  std::vector<std::int32_t> cell_label(static_cast<std::size_t>(o.n * o.n * o.n));
  for (std::int32_t& l : cell_label) {
    const int x = b.u8() % 4;
    l = x < 2 ? 1 : x == 2 ? 12 : 51;
  }
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    // The cell of a tet: the floor of its centroid (before the jitter, the
    // cells of a Kuhn cube are 6 consecutive tets, but the centroid is what
    // make_cube_mesh documents).
    int c[3];
    for (int a = 0; a < 3; ++a) {
      double s = 0;
      for (const std::int32_t v : m.tets[t]) s += m.points[v][a];
      c[a] = std::clamp(static_cast<int>(std::floor(s / 4 * o.n)), 0, o.n - 1);
    }
    m.labels[t] = cell_label[static_cast<std::size_t>((c[0] * o.n + c[1]) * o.n + c[2])];
  }
  vsdm::fuzz::place(m, placement);

  const std::vector<std::vector<std::int32_t>> structures{{12}, {51}};
  const vsdm::Chords found = vsdm::find_chords(m, vsdm::MeshTopology::build(m), structures);
  check_counts(m, structures, found, "in the input");

  TetMesh s = m;
  const vsdm::ChordSplitResult r = vsdm::split_chords(s, structures, sides);
  if (r.before.outer != found.outer || r.before.inner != found.inner) fail("before differs from find_chords");
  if (s.points.size() != m.points.size() + r.vertices_added) fail("vertex count");
  if (r.vertices_added != r.split + r.faces_split + r.tets_split) fail("vertices added != splits");
  if (s.tets.size() != m.tets.size() + r.tets_added || s.labels.size() != s.tets.size()) fail("tet count");
  for (std::size_t v = 0; v < m.points.size(); ++v)
    for (int a = 0; a < 3; ++a)
      if (std::memcmp(&s.points[v][a], &m.points[v][a], sizeof(double)) != 0) fail("an old vertex moved");

  const std::set<vsdm::Tet> old_tets(m.tets.begin(), m.tets.end());
  const auto nv0 = static_cast<std::int32_t>(m.points.size());
  for (const vsdm::Tet& q : s.tets) {
    const bool fresh = std::any_of(q.begin(), q.end(), [&](std::int32_t v) { return v >= nv0; });
    if (!fresh) {
      if (!old_tets.count(q)) fail("a tet without a new vertex is not one of the input's");
    } else if (sgn(vsdm::test::rational_det(s.points[q[0]], s.points[q[1]], s.points[q[2]], s.points[q[3]])) <= 0) {
      fail("a new tet is not strictly positive (rational orientation)");
    }
  }
  if (vsdm::test::rational_label_volumes(s) != vsdm::test::rational_label_volumes(m)) fail("a label's rational volume changed");
  for (const auto& st : structures)
    if (surface(s, st) != surface(m, st)) fail("a structure's surface changed");
  if (surface(s, {1, 12, 51}) != surface(m, {1, 12, 51})) fail("the boundary changed");

  check_counts(s, structures, r.after, "after the splits");
  for (const Edge& e : r.refused) {
    bool edge = false;
    for (const vsdm::Tet& q : s.tets)
      edge |= std::count(q.begin(), q.end(), e[0]) && std::count(q.begin(), q.end(), e[1]);
    if (!edge) fail("a refused chord is not an edge any more");
  }
  if (r.refused.empty()) {
    if (r.after.total_outer() != 0) fail("outer chords left without a refusal");
    if (sides == vsdm::ChordSides::Both && r.after.total_inner() != 0) fail("inner chords left without a refusal");
  }
  if (r.refused.empty() && r.refused_tets.empty()) {
    for (std::size_t k = 0; k < structures.size(); ++k) {
      if (r.after.four_ims_outside[k] != 0) fail("a tet outside with four IMS vertices is left without a refusal");
      if (sides == vsdm::ChordSides::Both && r.after.four_ims_inside[k] != 0)
        fail("a tet inside with four IMS vertices is left without a refusal");
    }
  }
  return 0;
}
