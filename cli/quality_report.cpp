#include "cli/quality_report.h"

#include "cli/report.h"
#include "kernel/exact/inversion_margin.h"

namespace vsdm::cli {
namespace {

std::string worst_text(const Distribution& d, std::size_t n, const char* what) {
  std::string s;
  for (std::size_t i = 0; i < d.worst.size() && i < n; ++i)
    s += (i ? ", " : "") + std::string(what) + " " + std::to_string(d.worst[i].first) + " " + fmt("%.3g", d.worst[i].second);
  return s;
}

std::string percentile_text(const Distribution& d) {
  std::string s;
  for (const auto& p : d.percentiles) s += (s.empty() ? "" : ", ") + fmt("p%g ", p.first) + fmt("%.3g", p.second);
  return s;
}

std::string below_text(const Distribution& d) {
  std::string s;
  for (const auto& b : d.below) s += (s.empty() ? "" : ", ") + std::to_string(b.second) + " below " + fmt("%.3g", b.first);
  return s;
}

std::string summary_line(const char* name, const Distribution& d, const char* what) {
  if (d.count == 0) return std::string("  ") + name + " (none)\n";
  return std::string("  ") + name + " min " + fmt("%.3g", d.min) + " (" + what + " " + std::to_string(d.min_id) + "), " +
         percentile_text(d) + "; " + below_text(d) + "\n";
}

}  // namespace

void write_distribution_json(JsonWriter& j, const Distribution& d) {
  j.begin_object();
  j.key("count").value(static_cast<std::uint64_t>(d.count));
  if (d.count == 0) {
    j.end_object();
    return;
  }
  j.key("min").value(d.min);
  j.key("min_id").value(static_cast<std::int64_t>(d.min_id));
  j.key("max").value(d.max);
  j.key("mean").value(d.mean);
  j.key("percentiles").begin_array();
  for (const auto& p : d.percentiles) j.begin_object().key("percent").value(p.first).key("value").value(p.second).end_object();
  j.end_array();
  j.key("below").begin_array();
  for (const auto& b : d.below)
    j.begin_object().key("threshold").value(b.first).key("count").value(static_cast<std::uint64_t>(b.second)).end_object();
  j.end_array();
  j.key("histogram").begin_object();
  j.key("edges").begin_array();
  for (const double e : d.edges) j.value(e);
  j.end_array();
  j.key("counts").begin_array();
  for (const std::size_t c : d.histogram) j.value(static_cast<std::uint64_t>(c));
  j.end_array();
  j.key("meaning").value("counts[0] below edges[0], counts[i] in [edges[i-1], edges[i]), the last at or above the last edge");
  j.end_object();
  j.key("worst").begin_array();
  for (const auto& w : d.worst)
    j.begin_object().key("id").value(static_cast<std::int64_t>(w.first)).key("value").value(w.second).end_object();
  j.end_array();
  j.end_object();
}

void write_mesh_quality_json(JsonWriter& j, const MeshQuality& q, std::size_t max_ids) {
  j.begin_object();
  j.key("mean_ratio");
  write_distribution_json(j, q.mean_ratio_summary);
  j.key("inversion_margin");
  write_distribution_json(j, q.margin_summary);
  j.key("float32_unit_roundoff").value(kFloat32UnitRoundoff);
  j.key("below_float32_margin").value(static_cast<std::uint64_t>(q.below_float32_margin));
  j.key("float32").begin_object();
  j.key("certified").value(q.float32.certified());
  j.key("changed_coordinates").value(static_cast<std::uint64_t>(q.float32.changed));
  j.key("overflow_coordinates").value(static_cast<std::uint64_t>(q.float32.overflow));
  j.key("subnormal_coordinates").value(static_cast<std::uint64_t>(q.float32.subnormal));
  j.key("census");
  if (q.float32.census_ran) write_census_json(j, q.float32.census, max_ids);
  else j.null();
  j.end_object();
  j.end_object();
}

void write_map_quality_json(JsonWriter& j, const MapQuality& q, std::size_t max_ids) {
  j.begin_object();
  j.key("mapped");
  write_mesh_quality_json(j, q.mapped, max_ids);
  j.key("model_mean_ratio");
  write_distribution_json(j, q.model_mean_ratio);
  j.key("volume_share_ratio");
  write_distribution_json(j, q.volume_share_summary);
  j.key("surfaces").begin_array();
  for (const SurfaceQuality& s : q.surfaces) {
    j.begin_object().key("name").value(s.name);
    j.key("area_share_ratio");
    write_distribution_json(j, s.area_share_summary);
    j.key("angle_ratio");
    write_distribution_json(j, s.angle_summary);
    j.end_object();
  }
  j.end_array();
  j.key("floors").begin_object();
  j.key("volume_share").value(q.floors.volume_share).key("volume_share_met").value(q.volume_share_ok);
  j.key("area_share").value(q.floors.area_share).key("area_share_met").value(q.area_share_ok);
  j.key("mean_ratio_of_model").value(q.floors.mean_ratio_of_model).key("mean_ratio_met").value(q.mean_ratio_ok);
  j.key("float32_certifies").value(q.float32_ok);
  j.end_object();
  j.key("usable").value(q.usable());
  j.end_object();
}

std::string float32_text(const Float32Census& f) {
  if (!f.census_ran)
    return "  float32    NOT CERTIFIED when rounded to float32: " + std::to_string(f.overflow) +
           " coordinates overflow float32\n";
  const std::size_t bad = f.census.zero + f.census.negative;
  return std::string("  float32    ") + (f.certified() ? "CERTIFIED" : "NOT CERTIFIED") +
         " when every coordinate is rounded to the nearest float32 (exact census of the rounded mesh): " +
         std::to_string(bad) + " non-positive tets, " + std::to_string(f.changed) + " coordinates changed\n";
}

std::string mesh_quality_text(const MeshQuality& q, std::size_t max_ids) {
  std::string t = summary_line("mean ratio", q.mean_ratio_summary, "tet");
  if (!q.mean_ratio_summary.worst.empty())
    t += "             worst: " + worst_text(q.mean_ratio_summary, std::min<std::size_t>(max_ids, 5), "tet") + "\n";
  t += summary_line("margin    ", q.margin_summary, "tet");
  t += "             (certified lower bound on the relative coordinate change that can flip a tet; " +
       std::to_string(q.below_float32_margin) + " tets below float32's 2^-24)\n";
  t += float32_text(q.float32);
  return t;
}

std::string map_quality_text(const MapQuality& q, std::size_t max_ids) {
  std::string t = mesh_quality_text(q.mapped, max_ids);
  t += summary_line("model mean ratio", q.model_mean_ratio, "tet");
  t += summary_line("volume share", q.volume_share_summary, "tet");
  if (!q.volume_share_summary.worst.empty())
    t += "             worst: " + worst_text(q.volume_share_summary, std::min<std::size_t>(max_ids, 5), "tet") + "\n";
  for (const SurfaceQuality& s : q.surfaces) {
    t += summary_line((s.name + " area share").c_str(), s.area_share_summary, "triangle");
    t += summary_line((s.name + " angle ratio").c_str(), s.angle_summary, "triangle");
  }
  for (const std::string& l : q.floor_lines()) t += "  floor      " + l + "\n";
  t += std::string("  usable     ") + (q.usable() ? "yes: every floor met" : "NO: a floor is not met") + "\n";
  return t;
}

}  // namespace vsdm::cli
