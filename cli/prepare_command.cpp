// vsdm prepare: a labelled tet mesh made anywhere -> a model that vsdm map
// can certify (kernel/repair/prepare.h, docs/prepare.md): the vertex order,
// the structure surfaces by relabelling within a budget, the chords of the
// structures and of the outer boundary. Every change is reported (tet ids,
// labels, volumes); a refusal writes no output. The file written is read
// back, validated and certified like mesh-image's.
#include <chrono>
#include <cstdio>
#include <set>

#include "cli/commands.h"
#include "cli/model_output.h"
#include "cli/options.h"
#include "cli/prepare_job.h"
#include "cli/report.h"
#include "io/common/file_util.h"
#include "io/common/parse_error.h"
#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "kernel/repair/prepare.h"
#include "vsdm_version.h"

namespace vsdm::cli {
namespace {

std::string label_text(const std::vector<std::int32_t>& labels) {
  std::string s;
  for (const std::int32_t l : labels) s += (s.empty() ? "" : "+") + std::to_string(l);
  return s;
}

void facts_json(JsonWriter& j, const StructureFacts& f) {
  j.begin_object();
  j.key("tets").value(static_cast<std::uint64_t>(f.tets));
  j.key("volume").value(f.volume);
  j.key("tet_components").value(static_cast<std::uint64_t>(f.tet_components));
  j.key("surface_components").value(static_cast<std::uint64_t>(f.surface_components));
  j.key("euler").value(f.euler);
  j.key("nonmanifold_edges").value(static_cast<std::uint64_t>(f.nonmanifold_edges));
  j.key("nonmanifold_vertices").value(static_cast<std::uint64_t>(f.nonmanifold_vertices));
  j.key("outer_contact_vertices").value(static_cast<std::uint64_t>(f.outer_contact));
  j.key("structure_contact_vertices").value(static_cast<std::uint64_t>(f.structure_contact));
  j.key("defects").value(static_cast<std::uint64_t>(f.defects));
  j.key("valid").value(f.valid());
  j.end_object();
}

std::string facts_text(const StructureFacts& f) {
  if (f.tets == 0) return "empty";
  std::string s = std::to_string(f.tets) + " tets, " + std::to_string(f.tet_components) + " piece" +
                  (f.tet_components == 1 ? "" : "s") + ", surface of " + std::to_string(f.surface_components) +
                  " component" + (f.surface_components == 1 ? "" : "s") + " (Euler characteristic " +
                  std::to_string(f.euler) + ")";
  if (f.nonmanifold_edges || f.nonmanifold_vertices)
    s += ", " + std::to_string(f.nonmanifold_edges) + " non-manifold edges and " +
         std::to_string(f.nonmanifold_vertices) + " vertices";
  if (f.outer_contact) s += ", " + std::to_string(f.outer_contact) + " vertices on the outer boundary";
  if (f.structure_contact) s += ", " + std::to_string(f.structure_contact) + " vertices shared with other structures";
  return s + (f.valid() ? ": a ball strictly inside" : "");
}

// The structure repairs: facts before and after, the notes, every
// relabelled tet (all in the JSON, the first max_ids on the terminal) and
// the volume moved per label. `proposed`: the repair was refused, so
// nothing listed was applied.
std::string repairs_report(const StructureRepairResult& r, const std::vector<std::vector<std::int32_t>>& structures,
                           bool proposed, std::size_t max_ids, JsonWriter& j) {
  std::string text;
  j.key("structures").begin_array();
  for (std::size_t k = 0; k < structures.size() && k < r.before.size(); ++k) {
    j.begin_object();
    j.key("labels").begin_array();
    for (const std::int32_t l : structures[k]) j.value(static_cast<std::int64_t>(l));
    j.end_array();
    j.key("before");
    facts_json(j, r.before[k]);
    j.key("after");
    if (k < r.after.size() && !proposed) facts_json(j, r.after[k]);
    else j.null();
    j.end_object();
    text += "  structure  " + label_text(structures[k]) + ": " + facts_text(r.before[k]) + "\n";
    if (k < r.after.size() && !proposed && r.after[k].defects != r.before[k].defects)
      text += "             after the repair: " + facts_text(r.after[k]) + "\n";
  }
  j.end_array();
  j.key("repair_notes").begin_array();
  for (const std::string& n : r.notes) {
    j.value(n);
    text += "  repair     " + n + "\n";
  }
  j.end_array();
  j.key("relabelled_applied").value(!proposed);
  j.key("relabelled").begin_array();
  for (const RelabelledTet& x : r.relabelled) {
    j.begin_object();
    j.key("tet").value(static_cast<std::int64_t>(x.tet));
    j.key("old_label").value(static_cast<std::int64_t>(x.old_label));
    j.key("new_label").value(static_cast<std::int64_t>(x.new_label));
    j.key("structure").begin_array();
    for (const std::int32_t l : structures[static_cast<std::size_t>(x.structure)]) j.value(static_cast<std::int64_t>(l));
    j.end_array();
    j.key("cause").value(to_string(x.cause));
    j.key("volume").value(x.volume);
    j.end_object();
  }
  j.end_array();
  j.key("label_volumes").begin_array();
  for (const LabelVolumeChange& v : r.volumes) {
    j.begin_object();
    j.key("label").value(static_cast<std::int64_t>(v.label));
    j.key("before").value(v.before);
    j.key("moved_out").value(v.moved_out);
    j.key("moved_in").value(v.moved_in);
    j.key("after").value(v.after);
    j.key("share").value(v.share());
    j.end_object();
  }
  j.end_array();
  if (!r.relabelled.empty()) {
    text += std::string("  relabel    ") + std::to_string(r.relabelled.size()) + " tets" +
            (proposed ? " would be relabelled (not applied)" : " relabelled") + ":";
    for (std::size_t i = 0; i < r.relabelled.size() && i < max_ids; ++i) {
      const RelabelledTet& x = r.relabelled[i];
      text += std::string(i ? "," : "") + (i % 3 == 0 ? "\n             " : " ") + "tet " + std::to_string(x.tet) +
              " " + std::to_string(x.old_label) + " -> " + std::to_string(x.new_label) + " (" + to_string(x.cause) +
              ", volume " + fmt("%.4g", x.volume) + ")";
    }
    if (r.relabelled.size() > max_ids) text += ", ... (all in the JSON report)";
    text += "\n";
    for (const LabelVolumeChange& v : r.volumes)
      text += "  volume     label " + std::to_string(v.label) + ": " + fmt("%.6g", v.before) + " -> " +
              fmt("%.6g", v.after) + " (out " + fmt("%.4g", v.moved_out) + ", in " + fmt("%.4g", v.moved_in) +
              ": " + fmt("%.3g", 100 * v.share()) + " % of its volume moved)\n";
  }
  return text;
}

// The corner cuts (kernel/repair/corner_cut.h), tried because the repair
// without them was refused (`because`): a line, and the JSON object.
std::string corners_report(const CornerCutResult& c, bool kept, const std::string& because, double ms,
                           JsonWriter& j) {
  const auto ids = [&](const std::vector<std::int32_t>& v) {
    j.begin_array();
    for (const std::int32_t x : v) j.value(static_cast<std::int64_t>(x));
    j.end_array();
  };
  j.key("corners").begin_object();
  j.key("kept").value(kept);
  j.key("because").value(because);
  j.key("contact_vertices").value(static_cast<std::uint64_t>(c.contact_vertices));
  j.key("edge_contacts").value(static_cast<std::uint64_t>(c.edge_contacts));
  j.key("cut").value(static_cast<std::uint64_t>(c.cut.size()));
  j.key("cut_vertices");
  ids(c.cut);
  j.key("refused_vertices");
  ids(c.refused);
  j.key("structure_tets").value(static_cast<std::uint64_t>(c.structure_tets));
  j.key("vertices_added").value(static_cast<std::uint64_t>(c.vertices_added));
  j.key("tets_added").value(static_cast<std::uint64_t>(c.tets_added));
  j.key("off_edge").value(static_cast<std::uint64_t>(c.off_edge));
  j.key("tets_volume").value(c.tets_volume);
  j.key("corners_volume").value(c.corners_volume);
  j.key("milliseconds").value(ms);
  j.end_object();
  std::string text = "  corners    the repair was refused (" + because + "); " + std::to_string(c.contact_vertices) +
                     " boundary vertices in structure tets: " + std::to_string(c.cut.size()) + " cut (" +
                     std::to_string(c.structure_tets) +
                     " structure tets, volume " + fmt("%.4g", c.tets_volume) + ", their corners " +
                     fmt("%.4g", c.corners_volume) + "; " + std::to_string(c.vertices_added) + " vertices and " +
                     std::to_string(c.tets_added) + " tets added)";
  if (c.edge_contacts) text += ", " + std::to_string(c.edge_contacts) + " touching along an edge or a face (left as they are)";
  if (!c.refused.empty()) {
    text += ", " + std::to_string(c.refused.size()) + " refused (a new tet would not be positive): vertices";
    for (std::size_t i = 0; i < c.refused.size() && i < 20; ++i) text += " " + std::to_string(c.refused[i]);
    if (c.refused.size() > 20) text += " ...";
  }
  if (!c.cut.empty()) text += kept ? "; the repair again, on the cut mesh:" : "; not kept: the repair is refused with them too";
  return text + "\n";
}

}  // namespace

PrepareJob prepare_job(const Options& o) {
  if (o.positional().size() != 2) throw UsageError{"prepare takes an input and an output mesh file"};
  PrepareJob job;
  job.in = o.positional()[0];
  job.out = o.positional()[1];
  PrepareOptions& po = job.options;
  std::set<std::int32_t> seen;
  for (const std::string& s : o.values("inner")) {
    po.structures.push_back(parse_label_list("inner", s));
    for (const std::int32_t l : po.structures.back())
      if (!seen.insert(l).second) throw UsageError{"label " + std::to_string(l) + " is given to --inner twice"};
  }
  job.chords = o.value("chords").value_or("both");
  if (job.chords == "none") po.chords.reset();
  else po.chords = parse_chord_sides(job.chords);
  po.repair.max_share = o.double_value("max-relabel-share", po.repair.max_share, 0.0, 1.0);
  if (o.flag("no-corner-cut")) po.corners.reset();
  else po.corners->fraction = o.double_value("corner-fraction", po.corners->fraction, 0.0, 1.0);
  if (po.corners && !(po.corners->fraction > 0 && po.corners->fraction < 1))
    throw UsageError{"--corner-fraction must lie strictly between 0 and 1"};
  if (o.flag("blunt-tips") && o.flag("keep-tips")) throw UsageError{"--blunt-tips and --keep-tips contradict each other"};
  po.repair.blunt_share = o.flag("keep-tips") ? 0.0 : ValidationOptions{}.sharp_share;
  po.repair.trim_stubs = !o.flag("keep-stubs");
  job.quiet = o.flag("quiet");
  job.max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
  job.report = o.value("report");
  check_mesh_paths(job.in, job.out, job.report);
  return job;
}

PrepareOutcome run_prepare_job(const PrepareJob& job) {
  const std::string& in = job.in;
  const std::string& out = job.out;
  const std::string& chords = job.chords;
  const std::size_t max_ids = job.max_ids;
  PrepareOptions po = job.options;
  const Progress progress("prepare", job.quiet);
  po.progress = [&](const std::string& s) { progress(s); };
  PrepareOutcome outcome;
  JsonWriter j;
  j.begin_object();
  j.key("tool").value("vsdm");
  j.key("version").value(VSDM_VERSION_STRING);
  j.key("command").value("prepare");
  j.key("options").begin_object();
  j.key("structures").begin_array();
  for (const auto& s : po.structures) {
    j.begin_array();
    for (const std::int32_t l : s) j.value(static_cast<std::int64_t>(l));
    j.end_array();
  }
  j.end_array();
  j.key("max_relabel_share").value(po.repair.max_share);
  j.key("blunt_share").value(po.repair.blunt_share);
  j.key("trim_stubs").value(po.repair.trim_stubs);
  j.key("chords").value(chords);
  j.key("corner_cut").value(po.corners.has_value());
  if (po.corners) j.key("corner_fraction").value(po.corners->fraction);
  else j.key("corner_fraction").null();
  j.end_object();
  std::string text = "vsdm prepare " + in + " " + out + "\n";
  const auto finish = [&](const ModelOutcome& r) {
    text += r.text + "  time       " + fmt("%.1f", progress.seconds()) + " s, peak memory " + fmt("%.0f", peak_rss_mib()) +
            " MB\n  verdict    " + r.verdict + "\n";
    j.key("seconds").value(progress.seconds());
    j.key("peak_rss_mib").value(peak_rss_mib());
    j.key("verdict").value(r.verdict);
    j.key("exit_code").value(r.exit_code);
    j.end_object();
    outcome.exit_code = r.exit_code;
    outcome.verdict = r.verdict;
    outcome.text = text;
    outcome.json = j.str();
    return outcome;
  };
  const auto refuse = [&](int code, const std::string& verdict, const char* why) {
    ModelOutcome r;
    r.exit_code = code;
    r.verdict = "NOT WRITTEN: " + verdict;
    j.key("refusal").begin_object().key("code").value(why).key("reason").value(verdict).end_object();
    return finish(r);
  };

  progress("reading " + in);
  TetMesh mesh;
  std::string digest;
  try {
    mesh = read_mesh_with_digest(in, digest);
  } catch (const ParseError& e) {
    outcome.read_error = e.what();
    outcome.read_error_line = e.line();
    return refuse(kUnreadable, e.what(), "unreadable");
  }
  j.key("input").begin_object().key("path").value(in).key("sha256").value(digest);
  j.key("vertices").value(static_cast<std::uint64_t>(mesh.points.size()));
  j.key("tets").value(static_cast<std::uint64_t>(mesh.tets.size()));
  j.end_object();
  text += "  input      " + in + ": " + std::to_string(mesh.points.size()) + " vertices, " +
          std::to_string(mesh.tets.size()) + " tets, sha256 " + digest.substr(0, 16) + "...\n";

  const PrepareResult r = prepare_mesh(mesh, po);
  if (r.refusal != PrepareRefusal::InvalidMesh && r.refusal != PrepareRefusal::MissingLabel) {
    const std::size_t n = r.input_tets;
    std::string order = "consistent and positive: nothing to do";
    if (r.orientation.reordered == n && n > 0) order = "mirrored: every tet's vertices 2 and 3 swapped";
    else if (r.orientation.reordered > 0)
      order = std::string(r.order_inconsistent ? "mixed" : "mostly negative") + ": " +
              std::to_string(r.orientation.reordered) + " tets' vertices 2 and 3 swapped";
    text += "  order      " + order + "\n";
    j.key("orientation").begin_object();
    j.key("inconsistent").value(r.order_inconsistent);
    j.key("mirrored").value(r.input_census.mirrored());
    j.key("input_negative").value(static_cast<std::uint64_t>(r.input_census.negative));
    j.key("input_zero").value(static_cast<std::uint64_t>(r.input_census.zero));
    j.key("reordered").value(static_cast<std::uint64_t>(r.orientation.reordered));
    j.end_object();
  }
  if (r.corners_tried) text += corners_report(r.corners, r.corners_ran, r.corners_because, 1000 * r.corners_seconds, j);
  else j.key("corners").null();
  if (!r.structures.before.empty() || r.refusal == PrepareRefusal::None) {
    text += repairs_report(r.structures, po.structures, !r.ok(), max_ids, j);
    text += "  repairs    " + fmt("%.2f", r.repair_seconds) + " s\n";
  }
  if (!r.ok()) return refuse(kInvalidMesh, in + ": " + r.reason, to_string(r.refusal));
  ChordSplitOptions co;
  co.sides = po.chords.value_or(ChordSides::Both);
  co.boundary = true;
  if (r.chords_ran) text += chord_report(r.chords, po.structures, co, 1000 * r.chords_seconds, j);
  else j.key("chords").null();
  return finish(finish_model(mesh, out, po.structures, max_ids, j, progress));
}

int run_prepare(const Args& args) {
  const PrepareJob job = prepare_job(Options(args, command_spec("prepare")));
  const PrepareOutcome r = run_prepare_job(job);
  ModelOutcome m;
  m.exit_code = r.exit_code;
  m.verdict = r.verdict;
  return emit_model_report("prepare", r.text, m, job.quiet, job.report, r.json);
}

}  // namespace vsdm::cli
