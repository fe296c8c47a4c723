#include "cli/report.h"

#include <cstdio>

#include "io/common/double_format.h"

namespace vsdm::cli {
namespace {

void id_array(JsonWriter& j, const std::vector<std::int32_t>& ids, std::size_t max_ids) {
  j.begin_array();
  for (std::size_t i = 0; i < ids.size() && i < max_ids; ++i) j.value(static_cast<std::int64_t>(ids[i]));
  j.end_array();
}

std::string id_list(const std::vector<std::int32_t>& ids, std::size_t max_ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < max_ids; ++i) s += (i ? " " : "") + std::to_string(ids[i]);
  if (ids.size() > max_ids) s += " ... (" + std::to_string(ids.size() - max_ids) + " more)";
  return s;
}

void surface_json(JsonWriter& j, const SurfaceTopology& s) {
  j.begin_object();
  j.key("vertices").value(static_cast<std::uint64_t>(s.vertices));
  j.key("edges").value(static_cast<std::uint64_t>(s.edges));
  j.key("faces").value(static_cast<std::uint64_t>(s.faces));
  j.key("euler").value(s.euler());
  j.key("boundary_edges").value(static_cast<std::uint64_t>(s.boundary_edges));
  j.key("nonmanifold_edges").value(static_cast<std::uint64_t>(s.nonmanifold_edges));
  j.key("nonmanifold_vertices").value(static_cast<std::uint64_t>(s.nonmanifold_vertices));
  j.key("misoriented_edges").value(static_cast<std::uint64_t>(s.misoriented_edges));
  j.key("is_sphere").value(s.is_sphere());
  j.key("components").begin_array();
  for (const SurfaceComponent& c : s.components) {
    j.begin_object();
    j.key("vertices").value(static_cast<std::uint64_t>(c.vertices));
    j.key("edges").value(static_cast<std::uint64_t>(c.edges));
    j.key("faces").value(static_cast<std::uint64_t>(c.faces));
    j.key("euler").value(c.euler);
    j.key("closed").value(c.closed);
    j.key("manifold").value(c.manifold);
    j.key("oriented").value(c.oriented);
    if (c.genus >= 0) j.key("genus").value(c.genus);
    else j.key("genus").null();
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

std::string surface_text(const SurfaceTopology& s) {
  std::string out;
  for (std::size_t i = 0; i < s.components.size(); ++i) {
    const SurfaceComponent& c = s.components[i];
    char buf[256];
    std::snprintf(buf, sizeof buf, "%sV %zu E %zu F %zu, Euler %lld", i ? "; " : "", c.vertices, c.edges, c.faces,
                  static_cast<long long>(c.euler));
    out += buf;
    if (c.genus >= 0) out += ", genus " + std::to_string(c.genus) + (c.genus == 0 ? " (sphere)" : "");
    if (!c.closed) out += ", open";
    if (!c.manifold) out += ", non-manifold";
    if (!c.oriented) out += ", inconsistently oriented";
  }
  return out;
}

}  // namespace

void write_census_json(JsonWriter& j, const Census& c, std::size_t max_ids) {
  j.begin_object();
  j.key("positive").value(static_cast<std::uint64_t>(c.positive));
  j.key("zero").value(static_cast<std::uint64_t>(c.zero));
  j.key("negative").value(static_cast<std::uint64_t>(c.negative));
  j.key("total").value(static_cast<std::uint64_t>(c.total()));
  j.key("all_positive").value(c.all_positive());
  j.key("mirrored").value(c.mirrored());
  j.key("negative_ids");
  id_array(j, c.negative_ids, max_ids);
  j.key("negative_ids_truncated").value(c.negative_ids.size() > max_ids);
  j.key("zero_ids");
  id_array(j, c.zero_ids, max_ids);
  j.key("zero_ids_truncated").value(c.zero_ids.size() > max_ids);
  j.key("min_abs_volume_tet").value(static_cast<std::int64_t>(c.min_abs_volume_tet));
  j.key("min_abs_volume_approx").value(c.min_abs_volume);
  j.key("predicate").value("CGAL Epick orientation_3 (filtered, exact on binary64 input)");
  j.end_object();
}

void write_validation_json(JsonWriter& j, const MeshValidation& v) {
  j.begin_object();
  j.key("valid").value(v.valid());
  j.key("errors").value(static_cast<std::uint64_t>(v.error_count()));
  j.key("issues").begin_array();
  for (const ValidationIssue& i : v.issues) {
    j.begin_object();
    j.key("severity").value(i.severity == Severity::Error ? "error" : "warning");
    j.key("code").value(i.code);
    j.key("count").value(static_cast<std::uint64_t>(i.count));
    j.key("ids").begin_array();
    for (std::int64_t id : i.ids) j.value(id);
    j.end_array();
    j.key("message").value(i.message);
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

void write_topology_json(JsonWriter& j, const MeshValidation& v) {
  j.begin_object();
  j.key("analysed").value(v.has_topology);
  j.key("vertices").value(static_cast<std::uint64_t>(v.vertices));
  j.key("used_vertices").value(static_cast<std::uint64_t>(v.used_vertices));
  j.key("tets").value(static_cast<std::uint64_t>(v.tets));
  j.key("labels").begin_array();
  for (const auto& lc : v.label_counts) {
    j.begin_object();
    j.key("label").value(static_cast<std::int64_t>(lc.first));
    j.key("tets").value(static_cast<std::uint64_t>(lc.second));
    j.end_object();
  }
  j.end_array();
  if (v.has_topology) {
    j.key("faces").value(static_cast<std::uint64_t>(v.faces));
    j.key("edges").value(static_cast<std::uint64_t>(v.edges));
    j.key("boundary_faces").value(static_cast<std::uint64_t>(v.boundary_faces));
    j.key("components").value(static_cast<std::uint64_t>(v.tet_components));
    j.key("outer_surface");
    surface_json(j, v.outer);
    j.key("structures").begin_array();
    for (const StructureReport& s : v.structures) {
      j.begin_object();
      j.key("labels").begin_array();
      for (std::int32_t l : s.labels) j.value(static_cast<std::int64_t>(l));
      j.end_array();
      j.key("tets").value(static_cast<std::uint64_t>(s.tets));
      j.key("components").value(static_cast<std::uint64_t>(s.tet_components));
      j.key("surface_vertices").value(static_cast<std::uint64_t>(s.surface_vertices));
      j.key("touches_outer").value(s.touches_outer);
      j.key("sharp_vertices").value(static_cast<std::uint64_t>(s.sharp_vertices));
      j.key("sharpest_share").value(s.sharpest_share);
      j.key("sharpest_vertex").value(static_cast<std::int64_t>(s.sharpest_vertex));
      j.key("surface");
      surface_json(j, s.surface);
      j.end_object();
    }
    j.end_array();
  }
  j.key("mappable_to_ball").value(v.mappable_to_ball());
  j.key("obstacles").begin_array();
  for (const std::string& o : v.obstacles) j.value(o);
  j.end_array();
  j.end_object();
}

std::string census_text(const Census& c, std::size_t max_ids) {
  std::string out = "  census     " + std::to_string(c.positive) + " positive, " + std::to_string(c.zero) +
                    " zero, " + std::to_string(c.negative) + " negative (exact predicates)\n";
  if (c.mirrored()) out += "             every tet is negative: the mesh is consistently mirrored (vsdm convert --reorient fixes it)\n";
  else if (!c.negative_ids.empty()) out += "             negative: " + id_list(c.negative_ids, max_ids) + "\n";
  if (!c.zero_ids.empty()) out += "             zero:     " + id_list(c.zero_ids, max_ids) + "\n";
  if (c.min_abs_volume_tet >= 0)
    out += "             smallest |volume| " + format_double(c.min_abs_volume) + " (tet " +
           std::to_string(c.min_abs_volume_tet) + ", binary64, for information)\n";
  return out;
}

std::string validation_text(const MeshValidation& v) {
  std::string out;
  std::string labels;
  for (std::size_t i = 0; i < v.label_counts.size(); ++i) {
    if (i == 8) {
      labels += ", ... (" + std::to_string(v.label_counts.size()) + " labels)";
      break;
    }
    labels += (i ? ", " : "") + std::to_string(v.label_counts[i].first) + " (" +
              std::to_string(v.label_counts[i].second) + ")";
  }
  out += "  mesh       " + std::to_string(v.vertices) + " vertices, " + std::to_string(v.tets) + " tets; labels " +
         labels + "\n";
  for (const ValidationIssue& i : v.issues)
    out += std::string(i.severity == Severity::Error ? "  ERROR      " : "  warning    ") + i.message + "\n";
  if (v.has_topology) {
    out += "  topology   " + std::to_string(v.tet_components) + " component" + (v.tet_components == 1 ? "" : "s") +
           ", " + std::to_string(v.faces) + " faces (" + std::to_string(v.boundary_faces) + " on the boundary), " +
           std::to_string(v.edges) + " edges\n";
    out += "  boundary   " + std::to_string(v.outer.components.size()) + " surface" +
           (v.outer.components.size() == 1 ? "" : "s") + ": " + surface_text(v.outer) + "\n";
    for (const StructureReport& s : v.structures) {
      std::string name;
      for (std::size_t i = 0; i < s.labels.size(); ++i) name += (i ? "+" : "") + std::to_string(s.labels[i]);
      out += "  structure  " + name + ": " + std::to_string(s.tets) + " tets, " + std::to_string(s.surface_vertices) +
             " IMS vertices; surface " + surface_text(s.surface) +
             (s.touches_outer ? "; touches the outer surface" : "") +
             (s.sharp_vertices ? "; " + std::to_string(s.sharp_vertices) + " sharp vertices (the sharpest, " +
                                     std::to_string(s.sharpest_vertex) + ", filled " +
                                     fmt("%.3g", 100 * s.sharpest_share) + " % of the sphere by its tets)"
                               : std::string()) +
             "\n";
    }
  }
  out += std::string("  ball       ") + (v.mappable_to_ball() ? "mappable to a ball" : "not mappable to a ball") + "\n";
  for (const std::string& o : v.obstacles) out += "             - " + o + "\n";
  return out;
}

std::string digest_of(const ReadInfo& info) {
  std::string all;
  for (const ReadInfo::File& f : info.files) all += (all.empty() ? "" : " ") + f.sha256;
  return all;
}

TetMesh read_mesh_with_digest(const std::string& path, std::string& digest, std::string* format) {
  ReadInfo info;
  info.want_sha256 = true;
  TetMesh m = read_mesh(path, &info);
  digest = digest_of(info);
  if (format) *format = std::string(to_string(info.format)) + " " + info.version;
  return m;
}

std::string fmt(const char* format, double x) {
  char buf[128];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

}  // namespace vsdm::cli
