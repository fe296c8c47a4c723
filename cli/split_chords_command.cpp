// vsdm split-chords: removes the chords of internal structures (and, with
// --boundary, of the outer boundary; kernel/repair/chords.h) from a labelled
// tet mesh made elsewhere, by edge splits: the chord step of vsdm prepare
// alone. vsdm mesh-image and vsdm phantom split the structures' chords by
// default. The file written is validated and certified like theirs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>

#include "cli/commands.h"
#include "cli/model_output.h"
#include "cli/options.h"
#include "cli/report.h"
#include "io/common/file_util.h"
#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "kernel/exact/census.h"
#include "kernel/repair/chords.h"
#include "kernel/mesh/validation.h"
#include "vsdm_version.h"

namespace vsdm::cli {

ChordSides parse_chord_sides(const std::string& s) {
  if (s == "both") return ChordSides::Both;
  if (s == "outer") return ChordSides::Outer;
  throw UsageError{"--chords expects both, outer or none, found '" + s + "'"};
}

std::optional<ChordSplitOptions> parse_chords_option(const std::optional<std::string>& value) {
  if (value && *value == "none") return std::nullopt;
  ChordSplitOptions options;
  options.sides = parse_chord_sides(value.value_or("both"));
  options.boundary = true;
  return options;
}

std::string chord_report(const ChordSplitResult& r, const std::vector<std::vector<std::int32_t>>& structures,
                         const ChordSplitOptions& options, double ms, JsonWriter& j) {
  const char* which = options.sides == ChordSides::Both ? "inner and outer" : "outer";
  const auto counts = [](const Chords& c, std::size_t k) {
    return std::to_string(c.outer[k].size()) + " outer chords (" + std::to_string(c.four_ims_outside[k]) +
           " tets outside with four IMS vertices), " + std::to_string(c.inner[k].size()) + " inner (" +
           std::to_string(c.four_ims_inside[k]) + " inside)";
  };
  const auto boundary_counts = [](const Chords& c) {
    return std::to_string(c.boundary.size()) + " chords, " + std::to_string(c.bridges.size()) +
           " bridges between surfaces, " + std::to_string(c.four_oms) + " tets with four OMS vertices; " +
           std::to_string(c.no_free_vertex) + " tets without a free vertex";
  };
  std::string text;
  j.key("chords").begin_object();
  j.key("sides").value(options.sides == ChordSides::Both ? "both" : "outer");
  j.key("boundary").value(options.boundary);
  j.key("structures").begin_array();
  for (std::size_t k = 0; k < structures.size(); ++k) {
    const std::int32_t label = structures[k].front();
    text += "  chords     structure " + std::to_string(label) + ": " + counts(r.before, k) + "\n" +
            "             after the splits: " + counts(r.after, k) + "\n";
    j.begin_object();
    j.key("label").value(static_cast<std::int64_t>(label));
    for (const auto& [name, c] : {std::pair<const char*, const Chords*>{"before", &r.before}, {"after", &r.after}}) {
      j.key(name).begin_object();
      j.key("outer_chords").value(static_cast<std::uint64_t>(c->outer[k].size()));
      j.key("inner_chords").value(static_cast<std::uint64_t>(c->inner[k].size()));
      j.key("four_ims_tets_outside").value(static_cast<std::uint64_t>(c->four_ims_outside[k]));
      j.key("four_ims_tets_inside").value(static_cast<std::uint64_t>(c->four_ims_inside[k]));
      j.end_object();
    }
    j.end_object();
  }
  j.end_array();
  if (options.boundary) {
    text += "  chords     outer boundary: " + boundary_counts(r.before) + "\n" +
            "             after the splits: " + boundary_counts(r.after) + "\n";
    for (const auto& [name, c] : {std::pair<const char*, const Chords*>{"boundary_before", &r.before}, {"boundary_after", &r.after}}) {
      j.key(name).begin_object();
      j.key("boundary_chords").value(static_cast<std::uint64_t>(c->boundary.size()));
      j.key("bridges").value(static_cast<std::uint64_t>(c->bridges.size()));
      j.key("four_oms_tets").value(static_cast<std::uint64_t>(c->four_oms));
      j.key("tets_without_free_vertex").value(static_cast<std::uint64_t>(c->no_free_vertex));
      j.end_object();
    }
  }
  j.key("chords_split").value(static_cast<std::uint64_t>(r.split));
  j.key("faces_split").value(static_cast<std::uint64_t>(r.faces_split));
  j.key("tets_split").value(static_cast<std::uint64_t>(r.tets_split));
  j.key("vertices_added").value(static_cast<std::uint64_t>(r.vertices_added));
  j.key("tets_added").value(static_cast<std::uint64_t>(r.tets_added));
  j.key("refused_chords").begin_array();
  for (const auto& [a, b] : r.refused)
    j.begin_array().value(static_cast<std::int64_t>(a)).value(static_cast<std::int64_t>(b)).end_array();
  j.end_array();
  j.key("refused_tets").begin_array();
  for (const std::int32_t t : r.refused_tets) j.value(static_cast<std::int64_t>(t));
  j.end_array();
  j.key("ms").value(ms);
  j.end_object();
  text += "  chords     " + std::to_string(r.split) + " " + which + (options.boundary ? " chords and bridges" : " chords") +
          " split at their midpoints, " + std::to_string(r.faces_split) + " faces of tets " +
          (options.boundary ? "without a free vertex" : "with four IMS vertices") + " at their centroids" +
          (r.tets_split ? ", " + std::to_string(r.tets_split) + " tets at their centroids" : std::string()) + ": " +
          std::to_string(r.vertices_added) + " vertices and " + std::to_string(r.tets_added) + " tets added, " +
          fmt("%.2f", ms / 1000) + " s\n";
  if (!r.refused.empty() || !r.refused_tets.empty())
    text += "  warning    " + std::to_string(r.refused.size()) + " chords and " +
            std::to_string(r.refused_tets.size()) +
            " tets not split (no candidate point made every new tet positive, or lay exactly on a simplex whose tets "
            "carry two labels): vsdm map may fail there\n";
  return text;
}

std::string split_chords_for_output(TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures,
                                    const ChordSplitOptions& options, JsonWriter& j, const Progress& progress) {
  const char* which = options.sides == ChordSides::Both ? "inner and outer" : "outer";
  progress(std::string("splitting the ") + which + " chords of " + std::to_string(structures.size()) + " structures" +
           (options.boundary ? " and of the outer boundary" : ""));
  const auto t0 = std::chrono::steady_clock::now();
  ChordSplitOptions o = options;
  if (!o.progress) o.progress = [&](const std::string& s) { progress("  " + s); };
  const ChordSplitResult r = split_chords(mesh, structures, o);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return chord_report(r, structures, options, ms, j);
}


void check_mesh_paths(const std::string& in, const std::string& out, const std::optional<std::string>& report) {
  for (const std::string& a : mesh_files(in)) {
    for (const std::string& b : mesh_files(out))
      if (a == b || same_file(a, b)) throw UsageError{"the output " + b + " would overwrite the input"};
    if (report && (*report == a || same_file(*report, a))) throw UsageError{"--report would overwrite the input " + a};
  }
  if (report && *report == out) throw UsageError{"--report must name a file other than the output"};
  try {
    format_from_path(out);
  } catch (const ParseError& e) {
    throw UsageError{e.what()};
  }
}

int run_split_chords(const Args& args) {
  const Options o(args, command_spec("split-chords"));
  if (o.positional().size() != 2) throw UsageError{"split-chords takes an input and an output mesh file"};
  const std::string& in = o.positional()[0];
  const std::string& out = o.positional()[1];
  std::vector<std::vector<std::int32_t>> structures;
  for (const std::string& s : o.values("inner")) structures.push_back(parse_label_list("inner", s));
  if (structures.empty()) throw UsageError{"split-chords needs --inner LABELS for each internal structure"};
  ChordSplitOptions chord_options;
  chord_options.sides = parse_chord_sides(o.value("chords").value_or("both"));
  chord_options.boundary = o.flag("boundary");
  const bool quiet = o.flag("quiet");
  const std::size_t max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
  const auto report = o.value("report");
  check_mesh_paths(in, out, report);

  const Progress progress("split-chords", quiet);
  JsonWriter j;
  j.begin_object();
  j.key("tool").value("vsdm");
  j.key("version").value(VSDM_VERSION_STRING);
  j.key("command").value("split-chords");
  std::string text = "vsdm split-chords " + in + " " + out + "\n";
  const auto fail = [&](int code, const std::string& verdict) {
    ModelOutcome r;
    r.exit_code = code;
    r.verdict = verdict;
    j.key("verdict").value(verdict);
    j.key("exit_code").value(code);
    j.end_object();
    return emit_model_report("split-chords", text + "  verdict    " + verdict + "\n", r, quiet, report, j.str());
  };

  progress("reading " + in);
  TetMesh mesh;
  std::string digest;
  try {
    mesh = read_mesh_with_digest(in, digest);
  } catch (const ParseError& e) {
    return fail(kUnreadable, std::string("NOT WRITTEN: ") + e.what());
  }
  j.key("input").begin_object().key("path").value(in).key("sha256").value(digest).end_object();
  text += "  input      " + in + ": " + std::to_string(mesh.points.size()) + " vertices, " +
          std::to_string(mesh.tets.size()) + " tets, sha256 " + digest.substr(0, 16) + "...\n";
  const MeshValidation val = validate_mesh(mesh);
  if (!val.valid())
    return fail(kInvalidMesh, "NOT WRITTEN: " + in + " is not a valid tet mesh: " + val.issues.front().message);
  const std::set<std::int32_t> present(mesh.labels.begin(), mesh.labels.end());
  for (const auto& s : structures)
    for (const std::int32_t l : s)
      if (!present.count(l)) {
        std::string list;
        for (const std::int32_t p : present) list += (list.empty() ? "" : ", ") + std::to_string(p);
        return fail(kInvalidMesh, "NOT WRITTEN: no tet of " + in + " has label " + std::to_string(l) +
                                      " (labels present: " + list + ")");
      }
  const Census before = exact_census(mesh);
  if (!before.all_positive())
    return fail(kInvalidMesh, "NOT WRITTEN: " + in + " has " + std::to_string(before.negative + before.zero) +
                                  " non-positive tets; the splits need a positive mesh (run vsdm untangle first)");

  text += split_chords_for_output(mesh, structures, chord_options, j, progress);
  const ModelOutcome r = finish_model(mesh, out, structures, max_ids, j, progress);
  text += r.text + "  verdict    " + r.verdict + "\n";
  j.key("verdict").value(r.verdict);
  j.key("exit_code").value(r.exit_code);
  j.end_object();
  return emit_model_report("split-chords", text, r, quiet, report, j.str());
}

}  // namespace vsdm::cli
