#include "cli/map_output.h"

#include <cstdio>

#include "cli/quality_report.h"
#include "cli/report.h"
#include "cli/target_input.h"
#include "io/json/json_writer.h"
#include "vsdm_version.h"

namespace vsdm::cli {
namespace {

std::string labels_text(const std::vector<std::int32_t>& labels) {
  std::string s;
  for (const std::int32_t l : labels) s += (s.empty() ? "" : ",") + std::to_string(l);
  return s;
}

std::size_t non_positive(const Census& c) { return c.zero + c.negative; }

// IT before v8: the state v8 started from.
std::size_t it_before_v8(const VsdmResult& r) {
  for (std::size_t i = 1; i < r.stages.size(); ++i)
    if (r.stages[i].name == "v8") return non_positive(r.stages[i - 1].census);
  return 0;
}

bool ran_v9(const VsdmResult& r) {
  for (const VsdmStage& s : r.stages)
    if (s.name == "v9") return true;
  return false;
}

void fold_json(JsonWriter& j, const FoldCensus& f) {
  j.begin_object();
  j.key("faces").value(static_cast<std::uint64_t>(f.faces));
  j.key("folded").value(static_cast<std::uint64_t>(f.folded()));
  j.key("exact").value(f.exact);
  j.end_object();
}

void pose_json(JsonWriter& j, const EllipsoidPose& p) {
  j.begin_object();
  j.key("center").begin_array().value(p.centre[0]).value(p.centre[1]).value(p.centre[2]).end_array();
  j.key("axes").begin_array().value(p.axes[0]).value(p.axes[1]).value(p.axes[2]).end_array();
  // The surface-mapping convention: R with the axes' directions as columns.
  j.key("rotation").begin_array();
  for (int i = 0; i < 3; ++i) j.begin_array().value(p.rotation[0][i]).value(p.rotation[1][i]).value(p.rotation[2][i]).end_array();
  j.end_array();
  j.end_object();
}

void distortion_json(JsonWriter& j, const VolumeDistortion& d) {
  j.begin_object();
  j.key("r_angle_percent").value(d.r_angle);
  j.key("r_vol_percent").value(d.r_vol);
  j.key("mean_e_angle_rad").value(d.mean_e_angle);
  j.key("mean_e_vol").value(d.mean_e_vol);
  j.key("angle_threshold_rad").value(d.angle_threshold);
  j.key("vol_threshold").value(d.vol_threshold);
  j.end_object();
}

}  // namespace

std::string MapRun::verdict() const {
  const Census& c = certificate.census;
  if (certified)
    return "CERTIFIED: all " + std::to_string(c.total()) + " tets of " + out_path +
           " strictly positive by exact predicates; OMS on the OTS and each IMS on its ITS; boundary and IMS maps "
           "bijective; each IMS inside its own inner target and outside the others";
  std::string why;
  if (!same_connectivity) why = "the file written does not hold the model's tets and labels (a bug)";
  else {
    const std::vector<std::string> v = certificate.verdict();
    why = v.size() > 1 ? v[1] : (v.empty() ? std::string("?") : v[0]);
  }
  return "NOT CERTIFIED: " + out_path + ": " + why;
}

std::string map_text(const MapRun& run, const VsdmResult& r) {
  std::string t = "vsdm map " + run.model_path + " --target " + run.target_path + " -o " + run.out_path + "\n";
  t += "  model      " + run.model_format + ", " + std::to_string(r.mapped.points.size()) + " vertices, " +
       std::to_string(r.mapped.tets.size()) + " tets, sha256 " + run.model_sha256.substr(0, 16) + "...\n";
  std::size_t counts[3] = {0, 0, 0};
  for (const std::int32_t c : r.vertex_class) ++counts[c];
  t += "  classes    " + std::to_string(counts[2]) + " OMS, " + std::to_string(counts[1]) + " IMS, " +
       std::to_string(counts[0]) + " inner vertices\n";
  Quadric outer{run.spec.sphere, run.spec.outer};
  t += "  target     outer " + describe(outer) + "\n";
  for (std::size_t k = 0; k < run.spec.inner.size(); ++k) {
    const InnerTargetSpec& in = run.spec.inner[k];
    t += "             inner " + std::to_string(k + 1) + " (labels " + labels_text(in.labels) + "): " +
         (in.automatic ? "auto" : "given") +
         (k < r.inner_targets.size() ? " -> " + describe(Quadric{false, r.inner_targets[k]}) : std::string()) + "\n";
  }
  for (const std::string& n : run.target_notes) t += "  note       " + n + "\n";
  t += "  align      x -> " + fmt("%.6g", r.alignment.scale) + " (x - " + point_text(r.alignment.from) + ") + " +
       point_text(r.alignment.to) + "\n";
  t += "  seed       " + std::to_string(run.options.seed) + ", mu_v " + fmt("%.3g", run.options.mu_v) + ", " +
       std::to_string(r.threads) + (r.threads == 1 ? " thread" : " threads") + "\n";
  t += "\n  step  non-positive  constrained  OMS folded  IMS folded  min q    min rho  rho<.01   time      cpu        what\n";
  for (const VsdmStage& s : r.stages) {
    std::size_t ims = 0;
    for (const FoldCensus& f : s.ims_folds) ims += f.folded();
    char line[256];
    std::snprintf(line, sizeof line, "  %-5s %12zu %12zu %11s %11s  %-8.2g %-8.2g %7zu %7.2f s %7.2f s   %s\n",
                  s.name.c_str(), non_positive(s.census), s.constrained_non_positive,
                  s.has_oms_folds ? std::to_string(s.oms_folds.folded()).c_str() : "-",
                  s.ims_folds.empty() ? "-" : std::to_string(ims).c_str(), s.min_mean_ratio, s.min_volume_share,
                  s.volume_share_below_floor, s.seconds, s.cpu_seconds, s.title.c_str());
    t += line;
    for (const std::string& n : s.notes) t += "                " + n + "\n";
  }
  // Table 1.
  t += "\n  Table 1 (the paper's): IT, e_d per IMS (Eq. 11, in the model's units), r_angle and r_vol\n";
  std::string head = "             IT";
  for (std::size_t k = 0; k < r.table.e_d.size(); ++k) head += fmt("   e_d IMS%-4.0f", static_cast<double>(k + 1));
  t += head + "   r_angle [%]   r_vol [%]\n";
  auto row = [&](const char* name, std::size_t it, const VolumeDistortion& d) {
    std::string s = std::string("  ") + name + fmt("%6.0f", static_cast<double>(it));
    for (const SurfaceDistance& e : r.table.e_d) s += fmt("   %10.4g", e.e_d);
    s += fmt("   %11.1f", d.r_angle) + fmt("   %9.1f", d.r_vol) + "\n";
    return s;
  };
  t += row("before v8", it_before_v8(r), r.table.before_v8);
  t += row("after v8 ", r.table.inverted, r.table.after_v8);
  if (ran_v9(r)) t += row("after v9 ", r.table.inverted, r.table.final_figures);
  t += std::string("  (e_d is the result's") + (ran_v9(r) ? ", after v9, which slides IMS vertices along their ITS" : "") +
       "; v8 fixes the IMS vertices; the paper: IT 0, r_angle 66.2 -> 78.1 %, r_vol 63.2 -> 75.7 %)\n";
  for (std::size_t k = 0; k < r.table.e_d.size(); ++k) {
    const SurfaceDistance& e = r.table.e_d[k];
    t += "  e_d IMS" + std::to_string(k + 1) + "   " + fmt("%.4g", e.model_to_target) + " (IMS -> ITS, " +
         std::to_string(e.vertices) + " vertices), " + fmt("%.4g", e.target_to_model) + " (ITS -> IMS, " +
         std::to_string(e.samples) + " samples)\n";
  }
  // Certificate.
  t += "\n  output     " + run.out_path + ", sha256 " + run.out_sha256.substr(0, 16) + "...\n";
  t += "  certificate (of " + run.certified_what + ", " + fmt("%.2f s", run.certify_seconds) + ")\n";
  t += census_text(run.certificate.census, run.max_ids);
  const SurfaceCertificate& b = run.certificate.boundary;
  t += "  OMS        largest distance to the OTS " + fmt("%.3g", b.max_distance) + " (tolerance " +
       fmt("%.3g", b.tolerance) + "); " + b.verdict() + "\n";
  for (std::size_t k = 0; k < run.certificate.inner.size(); ++k) {
    const InnerCheck& c = run.certificate.inner[k];
    t += "  IMS" + std::to_string(k + 1) + "       largest distance to its ITS " + fmt("%.3g", c.surface.max_distance) +
         ", largest level in its target " + fmt("%.12g", c.max_level) + (c.inside_own ? " (inside)" : " (NOT inside)") +
         (c.outside_others ? ", outside the others" : ", NOT shown outside the others") + "; " + c.surface.verdict() + "\n";
  }
  if (!run.same_connectivity) t += "  connectivity  the file's tets or labels differ from the model's (a bug)\n";
  t += "\n  quality of the file read back against the model (figures, not part of the certificate; docs/quality.md)\n";
  t += map_quality_text(run.quality, run.max_ids);
  if (!run.vtu_path.empty())
    t += "  vtu        " + run.vtu_path + ": Float64 points (the doubles certified); a float32 copy " +
         (run.quality.mapped.float32.certified() ? "would still certify" : "would NOT certify (see float32 above)") + "\n";
  double steps = 0, censuses = 0;
  for (const VsdmStage& s : r.stages) {
    steps += s.seconds;
    censuses += s.census_seconds;
  }
  t += "  time       " + fmt("%.1f s", run.seconds) + " on " + std::to_string(r.threads) + " threads: read " +
       fmt("%.2f s", run.read_seconds) + ", check " + fmt("%.2f s", r.check_seconds) + ", steps " + fmt("%.2f s", steps) +
       " (censuses after them " + fmt("%.2f s", censuses) + "), write and read back " + fmt("%.2f s", run.write_seconds) +
       ", certify " + fmt("%.2f s", run.certify_seconds) + "; peak memory " + fmt("%.0f MB", run.peak_mib) + "\n";
  if (!run.certified && !r.failure.empty()) t += "  why        " + r.failure + "\n";
  t += "  verdict    " + run.verdict() + "\n";
  return t;
}

std::string map_json(const MapRun& run, const VsdmResult& r, int exit_code) {
  JsonWriter j;
  j.begin_object();
  j.key("tool").value("vsdm");
  j.key("version").value(VSDM_VERSION_STRING);
  j.key("command").value("map");
  j.key("input").begin_object();
  j.key("model").begin_object().key("path").value(run.model_path).key("sha256").value(run.model_sha256);
  j.key("format").value(run.model_format).key("vertices").value(static_cast<std::uint64_t>(r.mapped.points.size()));
  j.key("tets").value(static_cast<std::uint64_t>(r.mapped.tets.size())).end_object();
  j.key("target").begin_object().key("path").value(run.target_path);
  j.key("files").begin_array();
  for (const auto& f : run.target_files) j.begin_object().key("path").value(f.first).key("sha256").value(f.second).end_object();
  j.end_array();
  j.key("notes").begin_array();
  for (const std::string& n : run.target_notes) j.value(n);
  j.end_array();
  j.key("outer").begin_object().key("type").value(run.spec.sphere ? "sphere" : "ellipsoid").key("shape");
  pose_json(j, run.spec.outer);
  j.end_object();
  j.end_object();
  j.end_object();
  j.key("options").begin_object();
  j.key("seed").value(run.options.seed);
  j.key("mu_v").value(run.options.mu_v);
  j.key("fill").value(run.options.fill);
  j.key("inner_margin").value(run.options.inner_margin);
  j.key("inner_shell_fit").value(run.options.inner_shell_fit);
  j.key("side_check").value(run.options.side_check);
  j.key("global_untangle").value(run.options.global_untangle);
  j.key("preserving_sweeps").value(static_cast<std::uint64_t>(run.options.preserving_sweeps));
  j.key("inner_attempts").value(static_cast<std::uint64_t>(run.options.inner_attempts));
  j.key("final_corrections").value(static_cast<std::uint64_t>(run.options.final_corrections));
  j.key("threads").value(static_cast<std::uint64_t>(r.threads));  // used
  j.key("threads_requested").value(static_cast<std::uint64_t>(run.options.threads));  // 0: every core
  j.key("quality_passes").value(static_cast<std::uint64_t>(run.options.quality_passes));
  j.key("quality_goal").value(run.options.quality_goal);
  j.end_object();
  j.key("chords").begin_array();  // of the model (kernel/repair/chords.h)
  for (std::size_t k = 0; k < r.chords.outer.size(); ++k) {
    j.begin_object();
    j.key("outer_chords").value(static_cast<std::uint64_t>(r.chords.outer[k].size()));
    j.key("inner_chords").value(static_cast<std::uint64_t>(r.chords.inner[k].size()));
    j.key("four_ims_tets_outside").value(static_cast<std::uint64_t>(r.chords.four_ims_outside[k]));
    j.key("four_ims_tets_inside").value(static_cast<std::uint64_t>(r.chords.four_ims_inside[k]));
    j.end_object();
  }
  j.end_array();
  j.key("boundary_chords").begin_object();  // of the outer boundary; vsdm prepare splits them
  j.key("boundary_chords").value(static_cast<std::uint64_t>(r.chords.boundary.size()));
  j.key("bridges").value(static_cast<std::uint64_t>(r.chords.bridges.size()));
  j.key("four_oms_tets").value(static_cast<std::uint64_t>(r.chords.four_oms));
  j.key("tets_without_free_vertex").value(static_cast<std::uint64_t>(r.chords.no_free_vertex));
  j.end_object();
  j.key("alignment").begin_object();
  j.key("scale").value(r.alignment.scale);
  j.key("from").begin_array().value(r.alignment.from[0]).value(r.alignment.from[1]).value(r.alignment.from[2]).end_array();
  j.key("to").begin_array().value(r.alignment.to[0]).value(r.alignment.to[1]).value(r.alignment.to[2]).end_array();
  j.key("meaning").value("x_target = scale * (x_model - from) + to");
  j.end_object();
  j.key("inner_targets").begin_array();
  for (std::size_t k = 0; k < r.inner_targets.size(); ++k) {
    j.begin_object();
    j.key("labels").begin_array();
    for (const std::int32_t l : run.spec.inner[k].labels) j.value(static_cast<std::int64_t>(l));
    j.end_array();
    j.key("automatic").value(run.spec.inner[k].automatic);
    j.key("ellipsoid");
    pose_json(j, r.inner_targets[k]);
    j.end_object();
  }
  j.end_array();
  j.key("placement_notes").begin_array();
  for (const std::string& n : r.placement_notes) j.value(n);
  j.end_array();
  j.key("stages").begin_array();
  for (const VsdmStage& s : r.stages) {
    j.begin_object();
    j.key("name").value(s.name);
    j.key("title").value(s.title);
    j.key("seconds").value(s.seconds);
    j.key("census_seconds").value(s.census_seconds);
    j.key("cpu_seconds").value(s.cpu_seconds);
    j.key("moves").value(static_cast<std::uint64_t>(s.moves));
    j.key("census");
    write_census_json(j, s.census, run.max_ids);
    j.key("constrained_non_positive").value(static_cast<std::uint64_t>(s.constrained_non_positive));
    j.key("min_mean_ratio").value(s.min_mean_ratio);
    j.key("min_volume_share_ratio").value(s.min_volume_share);
    j.key("volume_share_below_0.01").value(static_cast<std::uint64_t>(s.volume_share_below_floor));
    if (s.has_oms_folds) {
      j.key("oms_folds");
      fold_json(j, s.oms_folds);
    }
    j.key("ims_folds").begin_array();
    for (const FoldCensus& f : s.ims_folds) fold_json(j, f);
    j.end_array();
    j.key("msdm").begin_array();
    for (const StageReport& m : s.msdm) {
      j.begin_object().key("name").value(m.name).key("seconds").value(m.seconds);
      j.key("moves").value(static_cast<std::uint64_t>(m.moves));
      j.key("refused_by_validator").value(static_cast<std::uint64_t>(m.refused_validator));
      j.key("folded").value(static_cast<std::uint64_t>(m.folds.folded())).end_object();
    }
    j.end_array();
    j.key("notes").begin_array();
    for (const std::string& n : s.notes) j.value(n);
    j.end_array();
    j.end_object();
  }
  j.end_array();
  j.key("table1").begin_object();
  j.key("it_before_v8").value(static_cast<std::uint64_t>(it_before_v8(r)));
  j.key("it_after_v8").value(static_cast<std::uint64_t>(r.table.inverted));
  j.key("e_d_model_units").begin_array();
  for (const SurfaceDistance& e : r.table.e_d) {
    j.begin_object().key("e_d").value(e.e_d).key("ims_to_its_mean").value(e.model_to_target);
    j.key("its_to_ims_mean").value(e.target_to_model).key("ims_to_its_max").value(e.max_model_to_target);
    j.key("its_to_ims_max").value(e.max_target_to_model).key("vertices").value(static_cast<std::uint64_t>(e.vertices));
    j.key("samples").value(static_cast<std::uint64_t>(e.samples)).end_object();
  }
  j.end_array();
  j.key("before_v8");
  distortion_json(j, r.table.before_v8);
  j.key("after_v8");
  distortion_json(j, r.table.after_v8);
  j.key("final");  // after v9 when it ran (not in the paper), else after v8
  distortion_json(j, r.table.final_figures);
  j.end_object();
  j.key("output").begin_object().key("path").value(run.out_path).key("sha256").value(run.out_sha256);
  j.key("same_connectivity").value(run.same_connectivity).end_object();
  j.key("certificate").begin_object();
  j.key("of").value(run.certified_what);
  j.key("census");
  write_census_json(j, run.certificate.census, run.max_ids);
  const SurfaceCertificate& b = run.certificate.boundary;
  j.key("oms").begin_object().key("max_distance").value(b.max_distance).key("tolerance").value(b.tolerance);
  j.key("on_target").value(b.on_target).key("certified").value(b.certified()).key("verdict").value(b.verdict()).end_object();
  j.key("ims").begin_array();
  for (const InnerCheck& c : run.certificate.inner) {
    j.begin_object().key("max_distance").value(c.surface.max_distance).key("tolerance").value(c.surface.tolerance);
    j.key("on_target").value(c.surface.on_target).key("radial_bijection").value(c.surface.certified());
    j.key("max_level").value(c.max_level).key("inside_own").value(c.inside_own);
    j.key("outside_others").value(c.outside_others).key("verdict").value(c.surface.verdict()).end_object();
  }
  j.end_array();
  j.key("lines").begin_array();
  for (const std::string& l : run.certificate.verdict()) j.value(l);
  j.end_array();
  j.end_object();
  j.key("quality");
  write_map_quality_json(j, run.quality, run.max_ids);
  if (!run.vtu_path.empty()) {
    j.key("vtu").begin_object().key("path").value(run.vtu_path).key("points").value("Float64");
    j.key("float32_copy_certifies").value(run.quality.mapped.float32.certified()).end_object();
  }
  j.key("seconds").value(run.seconds);
  j.key("read_seconds").value(run.read_seconds);
  j.key("check_seconds").value(r.check_seconds);
  j.key("write_seconds").value(run.write_seconds);
  j.key("certify_seconds").value(run.certify_seconds);
  j.key("peak_rss_mib").value(run.peak_mib);
  j.key("certified").value(run.certified);
  j.key("verdict").value(run.verdict());
  // Why it did not certify (the text report's "why" line; empty when it did).
  j.key("why").value(!run.certified ? r.failure : std::string());
  j.key("exit_code").value(exit_code);
  j.end_object();
  return j.str();
}

MeshFields map_fields(const VsdmResult& r, const MapQuality& q) {
  MeshFields f;
  f.cell_fields.push_back({"e_angle", r.table.final_figures.e_angle});
  f.cell_fields.push_back({"e_vol", r.table.final_figures.e_vol});
  std::vector<double> label(r.mapped.labels.begin(), r.mapped.labels.end());
  f.cell_fields.push_back({"label", label});
  f.cell_fields.push_back({"mean_ratio", q.mapped.mean_ratio});
  f.cell_fields.push_back({"volume_share", q.volume_share});
  f.cell_fields.push_back({"inversion_margin", q.mapped.margin});
  f.point_int_fields.push_back({"class", r.vertex_class});
  return f;
}

}  // namespace vsdm::cli
