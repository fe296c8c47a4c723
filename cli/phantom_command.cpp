// vsdm phantom: the built-in brain-like phantom (io/organ/phantom.h), meshed with
// CGAL Mesh_3, written, validated and certified like vsdm mesh-image's
// output.
#include <cstdio>

#include "cli/commands.h"
#include "cli/model_output.h"
#include "cli/options.h"
#include "cli/report.h"
#include "io/common/file_util.h"
#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "io/organ/phantom.h"
#include "vsdm_version.h"

namespace vsdm::cli {
int run_phantom(const Args& args) {
  const Options o(args, command_spec("phantom"));
  if (o.positional().size() != 1) throw UsageError{"phantom takes an output mesh file"};
  const std::string& out_path = o.positional()[0];
  PhantomOptions po;
  po.target_tets = static_cast<std::size_t>(o.int_value("size", 5000, 2000, 5000000));
  po.seed = static_cast<std::uint64_t>(o.int_value("seed", 1, 0, INT64_MAX));
  po.cell_size = o.double_value("cell-size", 0.0, 0.5, 100.0);
  const std::size_t max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
  const std::optional<ChordSplitOptions> chords = parse_chords_option(o.value("chords"));  // before any work
  const bool quiet = o.flag("quiet");
  const auto report = o.value("report");
  if (report && *report == out_path) throw UsageError{"--report must name a file other than the output"};
  try {
    format_from_path(out_path);
  } catch (const ParseError& e) {
    throw UsageError{e.what()};
  }

  const Progress progress("phantom", quiet);
  const double h = po.cell_size > 0 ? po.cell_size : phantom_cell_size(po.target_tets);
  progress("meshing the phantom: seed " + std::to_string(po.seed) + ", cell size " + fmt("%.3g", h) + " mm");
  PhantomInfo info;
  TetMesh mesh = make_phantom(po, &info);
  progress("meshed: " + std::to_string(mesh.points.size()) + " vertices, " + std::to_string(mesh.tets.size()) +
           " tets");

  JsonWriter j;
  j.begin_object();
  j.key("tool").value("vsdm");
  j.key("version").value(VSDM_VERSION_STRING);
  j.key("command").value("phantom");
  j.key("phantom").begin_object();
  j.key("seed").value(static_cast<std::uint64_t>(po.seed));
  j.key("target_tets").value(static_cast<std::uint64_t>(po.target_tets));
  j.key("cell_size").value(info.criteria.cell_size);
  j.key("facet_size").value(info.criteria.facet_size);
  j.key("facet_distance").value(info.criteria.facet_distance);
  j.key("facet_angle").value(info.criteria.facet_angle);
  j.key("cell_radius_edge_ratio").value(info.criteria.cell_radius_edge_ratio);
  j.key("labels").begin_object();
  j.key("bulk").value(static_cast<std::int64_t>(kPhantomBulk));
  j.key("left_putamen").value(static_cast<std::int64_t>(kPhantomLeftPutamen));
  j.key("right_putamen").value(static_cast<std::int64_t>(kPhantomRightPutamen));
  j.end_object();
  j.key("seed_components").value(static_cast<std::uint64_t>(info.stats.seed_components));
  j.key("initial_points").value(static_cast<std::uint64_t>(info.stats.initial_points));
  j.key("reordered_tets").value(static_cast<std::uint64_t>(info.stats.reordered));
  j.end_object();

  const std::vector<std::vector<std::int32_t>> structures{{kPhantomLeftPutamen}, {kPhantomRightPutamen}};
  const std::string chord_text = chords ? split_chords_for_output(mesh, structures, *chords, j, progress) : "";
  const ModelOutcome r = finish_model(mesh, out_path, structures, max_ids, j, progress);
  const double total = progress.seconds();
  j.key("timings_ms").begin_object();
  j.key("mesh_init").value(info.stats.init_ms);
  j.key("mesh_refine").value(info.stats.refine_ms);
  j.key("write").value(r.write_ms);
  j.key("validate").value(r.validate_ms);
  j.key("census").value(r.census_ms);
  j.key("total").value(total * 1000);
  j.end_object();
  j.key("peak_rss_mib").value(peak_rss_mib());
  j.key("mappable_to_ball").value(r.exit_code == kOk);
  j.key("verdict").value(r.verdict);
  j.key("exit_code").value(r.exit_code);
  j.end_object();

  std::string text = "vsdm phantom " + out_path + "\n";
  text += "  phantom    brain-like, seed " + std::to_string(po.seed) + "; labels bulk 1, putamen 12 (left) and 51 "
          "(right)\n";
  text += "  meshing    CGAL Mesh_3, cell size " + fmt("%.4g", h) + " mm, facet distance " +
          fmt("%.4g", info.criteria.facet_distance) + " mm (about " + std::to_string(po.target_tets) +
          " tets asked)\n";
  text += chord_text + r.text;
  text += "  time       Mesh_3 " + fmt("%.1f", (info.stats.init_ms + info.stats.refine_ms) / 1000) +
          " s, validate + census " + fmt("%.1f", (r.validate_ms + r.census_ms) / 1000) + " s; total " +
          fmt("%.1f", total) + " s, peak memory " + fmt("%.0f", peak_rss_mib()) + " MB\n";
  text += "  verdict    " + r.verdict + "\n";
  progress("done");
  return emit_model_report("phantom", text, r, quiet, report, j.str());
}

}  // namespace vsdm::cli
