// libFuzzer harness for kernel/repair/prepare.h (vsdm prepare): random
// labelled Kuhn cubes with defects, against the invariants checked with GMP
// rationals and validate_mesh (tests/support/prepare_oracle.h):
//   - prepared: old vertices keep their ids and bits; the same boundary
//     triangles; every tet strictly positive (mpq); the total volume and
//     each label's exactly the input's moved by the reported relabelling;
//     every structure a genus-0 ball strictly inside; every tet with a
//     free vertex unless a split was refused (with ChordSides::Outer, a
//     tet inside a structure may keep four vertices on its surface);
//   - refused: the mesh is left as it was, and the refusal is the one the
//     input calls for: NonPositive exactly when a tet of the unflipped
//     mesh is non-positive (mpq); a structure repair refused over the
//     budget succeeds (or empties a structure) with no budget.
//
// The bytes choose the cube (3 to 5 cells a side), the cells of two
// structures (and of a second outside label) inside it, single tets
// toggled, a jitter of the vertices (above about 0.25 some tets invert), a
// scale and offset of the coordinates, a mirrored or mixed vertex order,
// the budget, the chord sides, whether sharp tips are blunted (phase 4)
// and whether the stubs are kept. With the stubs trimmed, the other tets
// relabelled are exactly those of a run with them kept.
// Missing bytes read as 0.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "fuzz/cube_placement.h"
#include "fuzz/fuzz_bytes.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/repair/prepare.h"
#include "tests/support/exact_oracle.h"
#include "tests/support/prepare_oracle.h"

namespace {

using vsdm::fuzz::Bytes;

using vsdm::TetMesh;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nvsdm prepare check failed: %s\n", what.c_str());
  __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  vsdm::CubeMeshOptions o;
  o.n = 3 + b.u8() % 3;
  o.jitter = (b.u8() % 48) / 128.0;
  o.seed = b.u8();
  const vsdm::fuzz::Placement placement = vsdm::fuzz::read_placement(b, 20, 4);
  const int order = b.u8() % 3;  // 0 as made, 1 mirrored, 2 mixed
  static const double kShares[] = {0.01, 0.1, 1.0, 1e9};
  const double share = kShares[b.u8() % 4];
  // The chord sides, and (from the same byte, so that the seed corpus keeps
  // its meaning where the byte is below 3) phase 4, the sharp tips.
  const std::uint8_t chord_byte = b.u8();
  const std::uint8_t chords = chord_byte % 3;
  const bool blunt = (chord_byte / 3) % 2 == 1;
  const bool keep_stubs = (chord_byte / 6) % 2 == 1;
  TetMesh m = vsdm::make_cube_mesh(o);
  const int n = o.n;
  std::vector<std::int32_t> cell_label(static_cast<std::size_t>(n * n * n), 1);
  for (std::int32_t& l : cell_label) {
    const int x = b.u8() % 8;
    l = x < 3 ? 12 : x < 5 ? 51 : x == 5 ? 2 : 1;
  }
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    int c[3];
    for (int a = 0; a < 3; ++a) {
      double s = 0;
      for (const std::int32_t v : m.tets[t]) s += m.points[v][a];
      c[a] = std::clamp(static_cast<int>(std::floor(s / 4 * n)), 0, n - 1);
    }
    m.labels[t] = cell_label[static_cast<std::size_t>((c[0] * n + c[1]) * n + c[2])];
  }
  for (int k = b.u8() % 6; k > 0; --k) {
    const std::size_t t = (b.u8() | (b.u8() << 8)) % m.tets.size();
    m.labels[t] = b.u8() % 2 ? 12 : 1;
  }
  vsdm::fuzz::place(m, placement);
  // The geometric truth, before any flip: does a tet fail to be positive?
  bool non_positive = false;
  for (const vsdm::Tet& q : m.tets)
    non_positive |= sgn(vsdm::test::rational_det(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]])) <= 0;
  if (order == 1)
    for (std::size_t t = 0; t < m.tets.size(); ++t) vsdm::flip_tet(m, t);
  if (order == 2)
    for (std::size_t t = 0; t < m.tets.size(); ++t)
      if (b.u8() % 4 == 0) vsdm::flip_tet(m, t);

  vsdm::PrepareOptions po;
  po.structures = {{12}, {51}};
  po.repair.max_share = share;
  if (blunt) po.repair.blunt_share = 0.1;
  po.repair.trim_stubs = !keep_stubs;
  const vsdm::ChordSides sides = chords == 1 ? vsdm::ChordSides::Outer : vsdm::ChordSides::Both;
  if (chords == 0) po.chords.reset();
  else po.chords = sides;
  const TetMesh input = m;
  const vsdm::PrepareResult r = vsdm::prepare_mesh(m, po);
  if (r.ok()) {
    if (non_positive) fail("a mesh with a non-positive tet was prepared");
    const std::string v = vsdm::test::prepare_violation(input, m, r, po.structures, sides);
    if (!v.empty()) fail(v);
    // The stubs come after phases 1-3 and change none of their choices:
    // without them (and without phase 4, which reads the result) the
    // repair relabels exactly the tets of other causes.
    if (!keep_stubs && !blunt && !r.corners_tried) {
      vsdm::PrepareOptions kept = po;
      kept.repair.trim_stubs = false;
      TetMesh again = input;
      const vsdm::PrepareResult r2 = vsdm::prepare_mesh(again, kept);
      if (!r2.ok()) fail("prepared with the stubs trimmed, refused with them kept: " + r2.reason);
      std::vector<std::int32_t> a, c;
      for (const vsdm::RelabelledTet& x : r.structures.relabelled)
        if (x.cause != vsdm::RepairCause::Stub) a.push_back(x.tet);
      for (const vsdm::RelabelledTet& x : r2.structures.relabelled) {
        if (x.cause == vsdm::RepairCause::Stub) fail("a stub with the stubs kept");
        c.push_back(x.tet);
      }
      if (a != c) fail("the stubs changed the repair of phases 1-3");
    }
    return 0;
  }
  if (m.points != input.points || m.tets != input.tets || m.labels != input.labels) fail("a refusal changed the mesh");
  // Prepare's checks run in the order of PrepareRefusal: a tangled mesh may
  // be refused first for what comes before the geometry (an invalid mesh, a
  // missing label, no consistent order), never for what comes after it.
  const bool refused_before_geometry = r.refusal == vsdm::PrepareRefusal::InvalidMesh ||
                                       r.refusal == vsdm::PrepareRefusal::MissingLabel ||
                                       r.refusal == vsdm::PrepareRefusal::NotOrientable;
  if (r.refusal == vsdm::PrepareRefusal::NonPositive && !non_positive)
    fail("refused as non-positive: yes (" + r.reason + ")");
  if (non_positive && r.refusal != vsdm::PrepareRefusal::NonPositive && !refused_before_geometry)
    fail("refused as non-positive: no (" + r.reason + ")");
  if (r.refusal == vsdm::PrepareRefusal::MissingLabel) {
    const bool has12 = std::count(input.labels.begin(), input.labels.end(), 12) > 0;
    const bool has51 = std::count(input.labels.begin(), input.labels.end(), 51) > 0;
    if (has12 && has51) fail("refused for a missing label that is there");
    return 0;
  }
  if (r.refusal == vsdm::PrepareRefusal::StructureRepair && r.reason.find("budget") != std::string::npos) {
    po.repair.max_share = 1e300;
    TetMesh again = input;
    const vsdm::PrepareResult r2 = vsdm::prepare_mesh(again, po);
    if (!r2.ok() && r2.reason.find("nothing would be left") == std::string::npos)
      fail("refused over the budget, and without a budget: " + r2.reason);
    if (r2.ok()) {
      const std::string v = vsdm::test::prepare_violation(input, again, r2, po.structures, sides);
      if (!v.empty()) fail(v);
    }
    return 0;
  }
  if (r.refusal == vsdm::PrepareRefusal::NotMappable) fail("prepared but not mappable: " + r.reason);
  if (r.refusal == vsdm::PrepareRefusal::InvalidMesh || r.refusal == vsdm::PrepareRefusal::NotABall ||
      r.refusal == vsdm::PrepareRefusal::NotOrientable)
    fail("a Kuhn cube refused as " + std::string(to_string(r.refusal)) + ": " + r.reason);
  return 0;
}
