#pragma once
// The invariants of vsdm prepare (kernel/repair/prepare.h), checked with
// GMP rationals and the validation's own judgement, for the tests and the
// fuzz harness: the first invariant a prepared mesh breaks, or "".

#include <gmpxx.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "kernel/mesh/topology.h"
#include "kernel/repair/corner_cut.h"
#include "kernel/repair/prepare.h"
#include "kernel/repair/reorient.h"
#include "tests/support/exact_oracle.h"
#include "tests/support/structure_oracle.h"

namespace vsdm::test {

inline std::set<std::array<std::int32_t, 3>> unoriented_boundary(const TetMesh& m) {
  std::set<std::array<std::int32_t, 3>> s;
  for (auto t : MeshTopology::build(m).boundary_triangles()) {
    std::sort(t.begin(), t.end());
    s.insert(t);
  }
  return s;
}

/// in: the mesh given to prepare_mesh (valid, every tet positive or
/// negative after reorientation); out: the mesh it returned with r; sides:
/// the chord sides it was given (ChordSides::Outer leaves a tet inside a
/// structure with four vertices on its surface as it is: kernel/repair/chords.h).
inline std::string prepare_violation(const TetMesh& in, const TetMesh& out, const PrepareResult& r,
                                     const std::vector<std::vector<std::int32_t>>& structures,
                                     ChordSides sides = ChordSides::Both) {
  const std::size_t nv = in.points.size();
  if (out.points.size() < nv || std::memcmp(out.points.data(), in.points.data(), nv * sizeof(Point3)) != 0)
    return "an old vertex moved or vanished";
  const auto label_volumes = [&](const TetMesh& m) {
    std::map<std::int32_t, mpq_class> v;
    for (std::size_t t = 0; t < m.tets.size(); ++t) v[m.labels[t]] += abs(rational_tet_det(m, t));
    return v;
  };
  // The relabelled ids are of the mesh after the corner cuts: the cut is
  // done again here (kernel/repair/corner_cut.h, tested on its own in
  // tests/kernel/repair/corner_cut.cpp) and the relabelling checked against
  // it; the total volume and the boundary still against the input.
  TetMesh cut_mesh;
  if (r.corners_ran && !r.corners.cut.empty()) {
    cut_mesh = in;
    reorient_consistently(cut_mesh);
    CornerCutOptions co;
    co.fraction = r.corners.fraction;
    const CornerCutResult again = cut_corners(cut_mesh, MeshTopology::build(cut_mesh), structures, co);
    if (again.cut != r.corners.cut || again.tets_added != r.corners.tets_added) return "the corner cut is not reproducible";
    const std::size_t nc = cut_mesh.points.size();
    if (out.points.size() < nc || std::memcmp(out.points.data(), cut_mesh.points.data(), nc * sizeof(Point3)) != 0)
      return "a split point of the corner cuts moved or vanished";
    // With every split point on its edge, each tet's parts keep its volume.
    if (r.corners.off_edge == 0 && label_volumes(cut_mesh) != label_volumes(in))
      return "the corner cut changed a label's volume with its points on their edges";
  }
  const TetMesh& before = cut_mesh.tets.empty() ? in : cut_mesh;
  if (out.labels.size() != out.tets.size()) return "labels and tets differ in number";
  if (unoriented_boundary(out) != unoriented_boundary(in)) return "the boundary triangles changed";
  std::set<Tet> old;
  for (Tet q : in.tets) {
    std::sort(q.begin(), q.end());
    old.insert(q);
  }
  for (Tet q : out.tets) {
    if (std::any_of(q.begin(), q.end(), [&](std::int32_t v) { return v >= static_cast<std::int32_t>(nv); })) continue;
    std::sort(q.begin(), q.end());
    if (!old.count(q)) return "a tet without a new vertex is not one of the input's";
  }
  // Volumes: every output tet strictly positive; the total and each label's
  // exactly the input's, moved by the reported relabelling only.
  mpq_class total_in = 0, total_out = 0;
  std::map<std::int32_t, mpq_class> expected = label_volumes(before), got;
  for (std::size_t t = 0; t < in.tets.size(); ++t) total_in += abs(rational_tet_det(in, t));
  std::set<std::int32_t> listed;
  for (const RelabelledTet& x : r.structures.relabelled) {
    if (x.tet < 0 || static_cast<std::size_t>(x.tet) >= before.tets.size() || !listed.insert(x.tet).second)
      return "a relabelled tet id is out of range or listed twice";
    if (before.labels[x.tet] != x.old_label || x.new_label == x.old_label) return "a relabelled tet's old label is wrong";
    const mpq_class v = abs(rational_tet_det(before, static_cast<std::size_t>(x.tet)));
    expected[x.old_label] -= v;
    expected[x.new_label] += v;
  }
  for (std::size_t t = 0; t < out.tets.size(); ++t) {
    const mpq_class v = rational_tet_det(out, t);
    if (sgn(v) <= 0) return "tet " + std::to_string(t) + " of the output is not strictly positive";
    total_out += v;
    got[out.labels[t]] += v;
  }
  if (total_out != total_in) return "the total volume changed";
  for (auto it = expected.begin(); it != expected.end();) it = it->second == 0 ? expected.erase(it) : std::next(it);
  if (got != expected) return "a label's volume changed by more or less than the reported relabelling";
  // Labels of the old tets: as the input's but where reported.
  for (std::size_t t = 0; t < before.tets.size(); ++t)
    if (!listed.count(static_cast<std::int32_t>(t)) && out.labels[t] != before.labels[t])
      return "tet " + std::to_string(t) + " changed label without being reported";
  for (const RelabelledTet& x : r.structures.relabelled)
    if (out.labels[x.tet] != x.new_label) return "tet " + std::to_string(x.tet) + " does not carry its reported label";
  if (!structures_valid(out, structures)) return "a structure is not a genus-0 ball strictly inside";
  if (r.chords_ran && r.chords.refused.empty() && r.chords.refused_tets.empty()) {
    const VertexClasses vc = classify_vertices(out, MeshTopology::build(out), structures);
    for (std::size_t t = 0; t < out.tets.size(); ++t) {
      const Tet& q = out.tets[t];
      if (std::any_of(q.begin(), q.end(), [&](std::int32_t v) { return vc.cls[v] == VertexClass::Inner; })) continue;
      const bool in_structure = std::any_of(structures.begin(), structures.end(), [&](const std::vector<std::int32_t>& s) {
        return std::find(s.begin(), s.end(), out.labels[t]) != s.end();
      });
      if (!(sides == ChordSides::Outer && in_structure)) return "a tet has no free vertex";
    }
  }
  return {};
}

}  // namespace vsdm::test
