#include "kernel/repair/prepare.h"

#include <algorithm>
#include <chrono>
#include <set>
#include <stdexcept>

#include "kernel/mesh/topology.h"

namespace vsdm {

const char* to_string(PrepareRefusal r) {
  switch (r) {
    case PrepareRefusal::None: return "none";
    case PrepareRefusal::InvalidMesh: return "invalid_mesh";
    case PrepareRefusal::MissingLabel: return "missing_label";
    case PrepareRefusal::NotOrientable: return "not_orientable";
    case PrepareRefusal::NonPositive: return "non_positive";
    case PrepareRefusal::NotABall: return "not_a_ball";
    case PrepareRefusal::StructureRepair: return "structure_repair";
    case PrepareRefusal::NotMappable: return "not_mappable";
  }
  return "?";
}

namespace {

std::string first_error(const MeshValidation& v, const std::string& skip) {
  for (const ValidationIssue& i : v.issues)
    if (i.severity == Severity::Error && i.code != skip) return i.message;
  return {};
}

}  // namespace

PrepareResult prepare_mesh(TetMesh& mesh, const PrepareOptions& options) {
  std::set<std::int32_t> seen;
  for (const auto& s : options.structures) {
    if (s.empty()) throw std::invalid_argument("prepare_mesh: a structure with no label");
    for (const std::int32_t l : s)
      if (!seen.insert(l).second) throw std::invalid_argument("prepare_mesh: label " + std::to_string(l) + " is given twice");
  }
  const auto progress = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  PrepareResult r;
  r.input_vertices = mesh.points.size();
  r.input_tets = mesh.tets.size();
  const auto refuse = [&](PrepareRefusal why, std::string text) {
    r.refusal = why;
    r.reason = std::move(text);
    return r;
  };

  // 1. A valid mesh but for its vertex order, holding every label.
  progress("validating the input");
  const MeshValidation input = validate_mesh(mesh);
  const std::string error = first_error(input, "inconsistent_orientation");
  if (!error.empty()) return refuse(PrepareRefusal::InvalidMesh, "the mesh is not a valid tet mesh: " + error);
  r.order_inconsistent = !input.valid();
  std::set<std::int32_t> present(mesh.labels.begin(), mesh.labels.end());
  for (const auto& s : options.structures)
    for (const std::int32_t l : s)
      if (!present.count(l)) {
        std::string list;
        for (const std::int32_t p : present) list += (list.empty() ? "" : ", ") + std::to_string(p);
        return refuse(PrepareRefusal::MissingLabel,
                      "no tet has label " + std::to_string(l) + " (labels present: " + list + ")");
      }

  // 2. Vertex order.
  TetMesh work = mesh;
  r.input_census = exact_census(work);
  if (r.order_inconsistent || !r.input_census.all_positive()) {
    progress("making the vertex order consistent");
    r.orientation = reorient_consistently(work);
    if (!r.orientation.orientable)
      return refuse(PrepareRefusal::NotOrientable, "no consistent vertex order exists (the complex is not orientable)");
    const Census c = exact_census(work);
    if (!c.all_positive())
      return refuse(PrepareRefusal::NonPositive,
                    std::to_string(c.negative) + " inverted and " + std::to_string(c.zero) +
                        " flat tets are left whatever the vertex order: the geometry is tangled (vsdm untangle "
                        "moves vertices; prepare does not)");
  }

  // 3. One ball: prepare keeps the boundary as it is.
  const MeshValidation shape = r.orientation.reordered ? validate_mesh(work) : input;
  if (shape.tet_components != 1 || !shape.outer.is_sphere())
    return refuse(PrepareRefusal::NotABall,
                  "the mesh is not one ball (" + std::to_string(shape.tet_components) + " components, the boundary " +
                      (shape.outer.is_sphere() ? "a sphere" : "not one sphere: Euler characteristic " +
                                                                  std::to_string(shape.outer.euler())) +
                      "); prepare does not change the outer boundary");

  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  StructureRepairOptions ro = options.repair;
  if (!ro.progress) ro.progress = progress;
  // 4. Structure surfaces (the repair leaves the mesh as it is when refused,
  // so the corner cuts below start from the same topology).
  progress("repairing the structure surfaces");
  auto t0 = Clock::now();
  const MeshTopology topo = MeshTopology::build(work);
  r.structures = repair_structures(work, topo, options.structures, ro);
  r.repair_seconds = since(t0);

  // 4b. Corner cuts, only when the repair was refused: where a structure
  // touches the boundary at a vertex alone, its tets there are cut short of
  // it and the repair, run again, relabels their corners only. Where the
  // repair fits without them the mesh keeps its connectivity, and the
  // structure stays as far from the boundary as its tets were.
  if (!r.structures.applied() && options.corners && !options.structures.empty()) {
    progress("cutting the corners where structures touch the boundary at a vertex");
    t0 = Clock::now();
    TetMesh cut = work;
    r.corners = cut_corners(cut, topo, options.structures, *options.corners);
    r.corners_tried = true;
    r.corners_because = r.structures.refused;
    r.corners_seconds = since(t0);
    if (!r.corners.cut.empty()) {
      progress("repairing the structure surfaces after the corner cuts");
      t0 = Clock::now();
      StructureRepairResult again = repair_structures(cut, MeshTopology::build(cut), options.structures, ro);
      r.repair_seconds += since(t0);
      if (again.applied()) {
        work = std::move(cut);
        r.structures = std::move(again);
        r.corners_ran = true;
      } else {
        const std::size_t n = r.corners.cut.size();
        r.structures.refused += "; with the corners cut at " + std::to_string(n) + (n == 1 ? " vertex" : " vertices") +
                                ", still: " + again.refused;
      }
    }
  }
  if (!r.structures.applied()) return refuse(PrepareRefusal::StructureRepair, r.structures.refused);

  // 5. Chords, with the outer boundary.
  if (options.chords) {
    progress("splitting the chords");
    ChordSplitOptions co;
    co.sides = *options.chords;
    co.boundary = true;
    co.progress = progress;
    t0 = Clock::now();
    r.chords = split_chords(work, options.structures, co);
    r.chords_seconds = since(t0);
    r.chords_ran = true;
  }

  // 6. The result, checked as vsdm map will.
  progress("validating the result");
  ValidationOptions vo;
  vo.structures = options.structures;
  r.output = validate_mesh(work, vo);
  r.output_census = exact_census(work);
  if (!r.output.mappable_to_ball() || !r.output_census.all_positive()) {
    std::string why = r.output.obstacles.empty() ? first_error(r.output, "") : r.output.obstacles.front();
    if (!r.output_census.all_positive()) why = std::to_string(r.output_census.negative + r.output_census.zero) + " non-positive tets";
    return refuse(PrepareRefusal::NotMappable, "the prepared mesh is still not mappable (" + why + "): a bug, please report it");
  }
  mesh = std::move(work);
  return r;
}

}  // namespace vsdm
