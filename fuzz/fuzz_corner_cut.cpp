// libFuzzer harness for kernel/repair/corner_cut.h: cut_corners on small
// labelled Kuhn cubes, against invariants checked with GMP rationals and
// validate_mesh (independent of CGAL's filtered predicates):
//   - the mesh stays a conforming tet mesh with the same boundary triangles
//     (validate_mesh: every interior face in two tets, the boundary one
//     sphere); old vertices keep their ids and bits; a tet without a new
//     vertex is one of the input's;
//   - every tet is strictly positive (mpq); the total volume is the
//     input's exactly, and each label's too when every split point is on
//     its edge (off_edge == 0);
//   - the contact vertices (boundary vertices of a structure tet) are
//     those of a brute force, and each is cut, refused, or an edge
//     contact (a structure tet there with another boundary vertex), as the
//     brute force says; at a vertex cut every structure tet holding it has
//     three new vertices; at any other its structure tets are unchanged.
//
// The bytes choose the cube (2 to 4 cells a side), a jitter of its
// vertices (above about 0.25 some tets invert: cut_corners requires
// positive tets, so those inputs are skipped), a scale and an offset of
// the coordinates (large offsets round the split points off their edges),
// the fraction, and the label of each tet, by a seeded draw weighted by
// its number of boundary vertices, then single tets set from the bytes
// left. Missing bytes read as 0.

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fuzz/cube_placement.h"
#include "fuzz/fuzz_bytes.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "kernel/mesh/validation.h"
#include "kernel/repair/corner_cut.h"
#include "tests/support/exact_oracle.h"

namespace {

using vsdm::fuzz::Bytes;
using vsdm::Point3;
using vsdm::Tet;
using vsdm::TetMesh;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm corner cut check failed: %s\n", what.c_str());
  __builtin_trap();
}

// Boundary faces (sorted triples), by brute force: faces held by one tet.
std::set<std::array<std::int32_t, 3>> boundary(const TetMesh& m) {
  std::map<std::array<std::int32_t, 3>, int> count;
  for (const Tet& q : m.tets)
    for (int i = 0; i < 4; ++i) {
      std::array<std::int32_t, 3> f{};
      int k = 0;
      for (int j = 0; j < 4; ++j)
        if (j != i) f[k++] = q[j];
      std::sort(f.begin(), f.end());
      ++count[f];
    }
  std::set<std::array<std::int32_t, 3>> out;
  for (const auto& [f, c] : count)
    if (c == 1) out.insert(f);
  return out;
}

bool structure(std::int32_t label) { return label == 12 || label == 51; }

// The sorted structure tets holding v.
std::multiset<Tet> structure_tets_at(const TetMesh& m, std::int32_t v) {
  std::multiset<Tet> out;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    Tet q = m.tets[t];
    if (!structure(m.labels[t]) || std::find(q.begin(), q.end(), v) == q.end()) continue;
    std::sort(q.begin(), q.end());
    out.insert(q);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  const vsdm::CubeMeshOptions o = vsdm::fuzz::read_small_cube(b);
  const vsdm::fuzz::Placement placement = vsdm::fuzz::read_placement(b, 30, 5);
  static const double kFractions[] = {0.25, 0.5, 0.125, 1.0 / 3, 0.999, 1e-8, 1e-300};
  vsdm::CornerCutOptions co;
  co.fraction = kFractions[b.u8() % 7];
  // Label weights: tets with no, one, or more boundary vertices.
  const double p0 = b.u8() / 255.0, p1 = b.u8() / 255.0, p2 = b.u8() / 1024.0;
  std::mt19937_64 rng(b.u8() | (b.u8() << 8));
  TetMesh m = vsdm::make_cube_mesh(o);
  vsdm::fuzz::place(m, placement);
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (sgn(vsdm::test::rational_tet_det(m, t)) <= 0) return 0;  // cut_corners requires positive tets
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& q = m.tets[t];
    const auto on = std::count_if(q.begin(), q.end(), [&](std::int32_t v) { return topo.on_boundary(v); });
    const double p = on == 0 ? p0 : on == 1 ? p1 : p2;
    m.labels[t] = u(rng) < p ? (u(rng) < 0.7 ? 12 : 51) : 1;
  }
  while (!b.done()) {
    const std::size_t t = b.u16() % m.tets.size();
    const int x = b.u8() % 3;
    m.labels[t] = x == 0 ? 1 : x == 1 ? 12 : 51;
  }

  const TetMesh in = m;
  const vsdm::CornerCutResult r = vsdm::cut_corners(m, topo, {{12}, {51}}, co);
  const auto nv0 = static_cast<std::int32_t>(in.points.size());

  if (m.points.size() != in.points.size() + r.vertices_added) fail("vertex count");
  if (m.tets.size() != in.tets.size() + r.tets_added || m.labels.size() != m.tets.size()) fail("tet count");
  if (std::memcmp(m.points.data(), in.points.data(), in.points.size() * sizeof(Point3)) != 0) fail("an old vertex moved");
  if (!vsdm::validate_mesh(m).valid()) fail("the result is not a valid tet mesh");
  if (boundary(m) != boundary(in)) fail("the boundary triangles changed");
  const std::set<Tet> old_tets(in.tets.begin(), in.tets.end());
  mpq_class total_in = 0, total_out = 0;
  for (std::size_t t = 0; t < in.tets.size(); ++t) total_in += vsdm::test::rational_tet_det(in, t);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& q = m.tets[t];
    const mpq_class v = vsdm::test::rational_tet_det(m, t);
    if (sgn(v) <= 0) fail("tet " + std::to_string(t) + " is not strictly positive (rational orientation)");
    total_out += v;
    if (std::none_of(q.begin(), q.end(), [&](std::int32_t w) { return w >= nv0; }) && !old_tets.count(q))
      fail("a tet without a new vertex is not one of the input's");
  }
  if (total_out != total_in) fail("the total volume changed");
  if (r.off_edge == 0 && vsdm::test::rational_label_volumes(m) != vsdm::test::rational_label_volumes(in)) fail("a label's volume changed with every point on its edge");

  // The contact vertices by brute force.
  std::size_t contacts = 0, edges = 0;
  const std::set<std::int32_t> cut(r.cut.begin(), r.cut.end()), refused(r.refused.begin(), r.refused.end());
  if (cut.size() != r.cut.size() || !std::is_sorted(r.cut.begin(), r.cut.end())) fail("cut vertices not ascending");
  for (std::int32_t v = 0; v < nv0; ++v) {
    if (!topo.on_boundary(v)) continue;
    const std::multiset<Tet> at = structure_tets_at(in, v);
    if (at.empty()) continue;
    ++contacts;
    bool edge = false;
    for (const Tet& q : at)
      for (const std::int32_t w : q) edge = edge || (w != v && topo.on_boundary(w));
    edges += edge;
    if (edge && (cut.count(v) || refused.count(v))) fail("a vertex with an edge contact was cut or refused");
    if (!edge && !cut.count(v) && !refused.count(v)) fail("a vertex contact was neither cut nor refused");
    if (cut.count(v)) {
      for (const Tet& q : structure_tets_at(m, v))
        if (std::count_if(q.begin(), q.end(), [&](std::int32_t w) { return w >= nv0; }) != 3)
          fail("a structure tet at a cut vertex is not a corner");
    } else if (structure_tets_at(m, v) != at) {
      fail("the structure tets at a vertex not cut changed");
    }
  }
  if (contacts != r.contact_vertices || edges != r.edge_contacts) fail("contact counts differ from the brute force");
  return 0;
}
