// vsdm map-surface: mSDM (section 2, steps m1-m4) of a closed genus-0
// surface onto a sphere, an ellipsoid or a mesh, written to a file that is
// then read back and certified (the certificate is about the file).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/report.h"
#include "cli/target_input.h"
#include "io/common/double_format.h"
#include "io/common/file_util.h"
#include "io/json/json_reader.h"
#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "io/common/sha256.h"
#include "io/surface/surface_io.h"
#include "io/common/text_scanner.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/target/mesh_target.h"
#include "mapping/surface/msdm.h"
#include "mapping/target/sphere_target.h"
#include "mapping/certificate/surface_certificate.h"
#include "mapping/pipeline/vsdm_pipeline.h"
#include "vsdm_version.h"

namespace vsdm::cli {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A surface read from a file, and where its vertices came from.
struct ModelInput {
  SurfaceMesh surface;
  std::string format;
  std::vector<std::string> notes;
  std::string sha256;
  std::size_t bytes = 0;
  /// For the boundary of a tet mesh: the tet-mesh id of each surface vertex
  /// (ascending); empty for a surface file.
  std::vector<std::int32_t> tet_vertex;
};

// Reads a surface file, or the boundary of a tet mesh (vertices renumbered
// in ascending order of their tet-mesh ids). ParseError on unreadable input,
// SurfaceInputError when a tet mesh is not a mesh whose boundary can be taken.
ModelInput read_model(const std::string& path) {
  ModelInput m;
  if (is_surface_path(path)) {
    const std::string data = read_file(path);
    m.bytes = data.size();
    m.sha256 = sha256_hex(data);
    SurfaceReadInfo info;
    const std::string e = lower_extension(path);
    m.surface = e == ".off" ? read_off(data, path, &info) : e == ".obj" ? read_obj(data, path, &info)
                                                                         : read_stl(data, path, &info);
    m.format = to_string(info.format);
    m.notes = info.notes;
    return m;
  }
  format_from_path(path);  // ParseError naming the supported extensions
  Sha256 digest;
  for (const std::string& p : mesh_files(path)) {
    const std::string data = read_file(p);
    m.bytes += data.size();
    digest.update(data);
  }
  const auto d = digest.finish();
  static const char* hex = "0123456789abcdef";
  for (const std::uint8_t b : d) {
    m.sha256 += hex[b >> 4];
    m.sha256 += hex[b & 15];
  }
  ReadInfo info;
  const TetMesh mesh = read_mesh(path, &info);
  m.format = std::string(to_string(info.format)) + " " + info.version + " (the tet mesh's boundary)";
  m.notes = info.notes;
  MeshTopology topo;
  try {
    topo = MeshTopology::build(mesh);
  } catch (const std::invalid_argument& e) {
    throw SurfaceInputError(std::string("the tet mesh is invalid: ") + e.what());
  }
  const std::vector<Triangle> boundary = topo.boundary_triangles();
  std::vector<std::int32_t> local(mesh.points.size(), -1);
  for (const Triangle& t : boundary)
    for (const std::int32_t v : t) local[v] = 0;
  for (std::size_t v = 0; v < local.size(); ++v)
    if (local[v] == 0) {
      local[v] = static_cast<std::int32_t>(m.tet_vertex.size());
      m.tet_vertex.push_back(static_cast<std::int32_t>(v));
      m.surface.points.push_back(mesh.points[v]);
    }
  for (const Triangle& t : boundary) m.surface.triangles.push_back({local[t[0]], local[t[1]], local[t[2]]});
  return m;
}

// The target: a JSON description or a mesh file. target_files gets every
// file read, for the report.
std::unique_ptr<TargetSurface> read_target(const std::string& path,
                                           std::vector<std::pair<std::string, std::string>>& target_files) {
  auto mesh_target = [&](const std::string& mesh_path, std::optional<Point3> centre, const std::string& src,
                         std::size_t line) -> std::unique_ptr<TargetSurface> {
    const ModelInput m = read_model(mesh_path);
    target_files.emplace_back(mesh_path, m.sha256);
    try {
      return std::make_unique<MeshTarget>(m.surface.points, m.surface.triangles, centre);
    } catch (const std::invalid_argument& e) {
      throw ParseError(src, line, e.what());
    }
  };
  if (lower_extension(path) != ".json") return mesh_target(path, std::nullopt, path, 0);

  const std::string text = read_file(path);
  target_files.emplace_back(path, sha256_hex(text));
  const JsonValue doc = parse_json(text, path);
  if (!doc.is_object())
    throw ParseError(path, doc.line(), std::string("expected an object describing the target, found ") +
                                           to_string(doc.kind()));
  const std::string& type = json_string(json_member(doc, "type", path), "\"type\"", path);
  try {
    if (type == "sphere" || type == "ellipsoid") {
      const Quadric q = parse_quadric(doc, path);
      if (q.sphere) return std::make_unique<SphereTarget>(q.pose.centre, q.pose.axes[0]);
      return std::make_unique<EllipsoidTarget>(make_ellipsoid_target(q.pose));
    }
    if (type == "mesh") {
      json_only_members(doc, {"type", "path", "center"}, path);
      const JsonValue& p = json_member(doc, "path", path);
      std::string mesh_path = json_string(p, "\"path\"", path);
      // Relative to the description's folder.
      const std::size_t slash = path.rfind('/');
      if (!mesh_path.empty() && mesh_path[0] != '/' && slash != std::string::npos)
        mesh_path = path.substr(0, slash + 1) + mesh_path;
      std::optional<Point3> centre;
      if (const JsonValue* c = doc.find("center")) centre = json_point(*c, "\"center\"", path);
      return mesh_target(mesh_path, centre, path, p.line());
    }
  } catch (const std::invalid_argument& e) {
    throw ParseError(path, doc.line(), e.what());
  }
  throw ParseError(path, json_member(doc, "type", path).line(),
                   "expected \"type\" \"sphere\", \"ellipsoid\" or \"mesh\", found \"" + type + "\"");
}

// Landmarks: JSON [{"vertex": i, "point": [x, y, z]}, ...] or text lines
// "i x y z" ('#' comments). Vertex ids are the model file's (0-based; for a
// tet mesh, its vertex ids).
std::vector<Landmark> read_landmarks(const std::string& path, std::string& sha) {
  const std::string text = read_file(path);
  sha = sha256_hex(text);
  std::vector<Landmark> out;
  std::size_t i = 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n')) ++i;
  if (i < text.size() && (text[i] == '[' || text[i] == '{')) {
    const JsonValue doc = parse_json(text, path);
    if (!doc.is_array())
      throw ParseError(path, doc.line(), std::string("expected an array of landmarks, found ") + to_string(doc.kind()));
    for (const JsonValue& l : doc.items()) {
      if (!l.is_object())
        throw ParseError(path, l.line(), std::string("expected a landmark object {\"vertex\": i, \"point\": [x, y, z]}, found ") +
                                             to_string(l.kind()));
      json_only_members(l, {"vertex", "point"}, path);
      const JsonValue& v = json_member(l, "vertex", path);
      const double id = json_number(v, "\"vertex\"", path);
      if (!(id >= 0.0 && id <= 2147483647.0) || id != static_cast<double>(static_cast<std::int64_t>(id)))
        throw ParseError(path, v.line(), "expected a vertex id (a non-negative integer), found " + format_double(id));
      out.push_back({static_cast<std::int32_t>(id), json_point(json_member(l, "point", path), "\"point\"", path)});
    }
    return out;
  }
  TextScanner s(text, path, '#');
  while (!s.at_end()) {
    Landmark l;
    l.vertex = static_cast<std::int32_t>(s.next_int_in("a landmark's vertex id", 0, INT32_MAX));
    for (int k = 0; k < 3; ++k) l.point[k] = s.next_double_on_line("a landmark coordinate");
    if (!s.at_eol()) s.fail("end of line after 'vertex x y z'", TextScanner::quote(s.peek_token()));
    out.push_back(l);
  }
  return out;
}

void fold_json(JsonWriter& j, const FoldCensus& f, std::size_t max_ids) {
  j.begin_object();
  j.key("exact").value(f.exact);
  j.key("faces").value(static_cast<std::uint64_t>(f.faces));
  j.key("positive").value(static_cast<std::uint64_t>(f.positive));
  j.key("zero").value(static_cast<std::uint64_t>(f.zero));
  j.key("negative").value(static_cast<std::uint64_t>(f.negative));
  j.key("folded").value(static_cast<std::uint64_t>(f.folded()));
  j.key("folded_ids").begin_array();
  for (std::size_t i = 0; i < f.folded_ids.size() && i < max_ids; ++i) j.value(static_cast<std::int64_t>(f.folded_ids[i]));
  j.end_array();
  j.key("folded_ids_truncated").value(f.folded_ids.size() > max_ids);
  j.key("test").value(f.exact ? "orientation(centre, a, b, c) > 0, CGAL Epick (exact on binary64 input)"
                              : "binary64 face normal against the target normal (not exact)");
  j.end_object();
}

void distortion_json(JsonWriter& j, const SurfaceDistortion& d) {
  j.begin_object();
  j.key("r_angle_percent").value(d.r_angle);
  j.key("r_area_percent").value(d.r_area);
  j.key("mean_angle_error_deg").value(d.mean_angle_error_deg);
  j.key("max_angle_error_deg").value(d.max_angle_error_deg);
  j.key("mean_area_error").value(d.mean_area_error);
  j.key("energy_E_s").value(d.energy);
  j.end_object();
}

// Whether b (read back) is w (written) up to a renumbering of the vertices,
// with bit-identical coordinates; identity tells whether the numbering is
// the same (STL renumbers by first appearance).
bool holds_surface(const SurfaceMesh& w, const SurfaceMesh& b, bool& identity) {
  identity = false;
  if (w.triangles.size() != b.triangles.size() || w.points.size() != b.points.size()) return false;
  std::vector<std::int32_t> map(w.points.size(), -1);
  std::vector<std::uint8_t> taken(b.points.size(), 0);
  for (std::size_t f = 0; f < w.triangles.size(); ++f)
    for (int i = 0; i < 3; ++i) {
      const std::int32_t a = w.triangles[f][i], c = b.triangles[f][i];
      if (map[a] < 0) {
        if (taken[c]) return false;
        map[a] = c;
        taken[c] = 1;
      } else if (map[a] != c) {
        return false;
      }
    }
  identity = true;
  for (std::size_t v = 0; v < map.size(); ++v) {
    if (map[v] < 0 || std::memcmp(&w.points[v], &b.points[map[v]], sizeof(Point3)) != 0) return false;
    identity = identity && map[v] == static_cast<std::int32_t>(v);
  }
  return true;
}

std::string stage_line(const StageReport& r) {
  std::string s = r.name + " " + r.title + ": " + fmt("%.2f s", r.seconds) + ", " + std::to_string(r.iterations) +
                  (r.name == "m1"             ? " control points"
                   : r.name == "m3"           ? " FFD steps"
                   : r.name == "m2 embedding" ? " outer faces tried"
                                              : " sweeps") + ", " +
                  std::to_string(r.folds.folded()) + " folded faces (" + (r.folds.exact ? "exact" : "approximate") +
                  "), r_angle " + fmt("%.1f%%", r.distortion.r_angle) + ", r_area " + fmt("%.1f%%", r.distortion.r_area);
  if (r.refused_fold) s += ", " + std::to_string(r.refused_fold) + " moves refused by the foldover test";
  if (r.refused_validator) s += ", " + std::to_string(r.refused_validator) + " refused by the validator";
  if (!r.converged) s += r.name == "m4" ? " (stopped at the sweep limit)" : " (did not converge)";
  return s;
}

}  // namespace

int run_map_surface(const Args& args) {
  const Options o(args, command_spec("map-surface"));
  if (o.positional().size() != 3) throw UsageError{"map-surface takes a model, a target and an output file"};
  const std::string& model_path = o.positional()[0];
  const std::string& target_path = o.positional()[1];
  const std::string& out_path = o.positional()[2];
  if (!is_surface_path(out_path)) throw UsageError{"the output must be a surface file (.off, .obj, .stl): " + out_path};
  const auto report_path = o.value("report");
  const auto landmarks_path = o.value("landmarks");
  std::vector<std::string> inputs{model_path, target_path};
  if (landmarks_path) inputs.push_back(*landmarks_path);
  for (const std::string& in : inputs) {
    if (in == out_path || same_file(in, out_path)) throw UsageError{"the output " + out_path + " would overwrite the input " + in};
    if (report_path && (in == *report_path || same_file(in, *report_path)))
      throw UsageError{"--report would overwrite the input " + in};
  }
  if (report_path && *report_path == out_path) throw UsageError{"--report and the output are the same file"};

  MsdmOptions opt;
  opt.seed = static_cast<std::uint64_t>(o.int_value("seed", 1, 0, INT64_MAX));
  opt.m4.mu_s = o.double_value("mu-s", opt.m4.mu_s, 0.0, 1.0);
  opt.m4.psi_s = o.double_value("psi-s", 0.0, 0.0, 1e300);
  opt.m1.iterations_per_vertex = o.double_value("m1-iterations", opt.m1.iterations_per_vertex, 0.0, 1e4);
  opt.m2.max_sweeps = static_cast<std::size_t>(o.int_value("m2-max-sweeps", static_cast<std::int64_t>(opt.m2.max_sweeps), 0, 100000000));
  opt.m4.max_sweeps = static_cast<std::size_t>(o.int_value("m4-sweeps", static_cast<std::int64_t>(opt.m4.max_sweeps), 0, 100000));
  opt.run_m4 = !o.flag("no-m4");
  opt.m4.threads = static_cast<unsigned>(o.int_value("threads", 0, 0, 256));
  const auto max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
  const bool quiet = o.flag("quiet");

  JsonWriter j;
  j.begin_object();
  j.key("tool").value("vsdm");
  j.key("version").value(VSDM_VERSION_STRING);
  j.key("command").value("map-surface");
  std::string text = "vsdm map-surface " + model_path + " " + target_path + " " + out_path + "\n";
  int exit_code = kInternal;
  std::string verdict;

  // Ends the report: verdict, exit code, the JSON file, the terminal output.
  auto finish = [&](int code, const std::string& v) {
    exit_code = code;
    verdict = v;
    j.key("certified").value(code == kOk);
    j.key("verdict").value(v);
    j.key("exit_code").value(code);
    j.end_object();
    text += "  verdict    " + v + "\n";
    if (!quiet) std::fputs(text.c_str(), stdout);
    else std::printf("%s\n", v.c_str());
    if (code != kOk && code != kNotCertified) std::fprintf(stderr, "vsdm map-surface: %s\n", v.c_str());
    if (report_path) {
      try {
        write_file_atomic(*report_path, j.str() + "\n");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "vsdm map-surface: %s\n", e.what());
        return static_cast<int>(kOutputError);
      }
    }
    return exit_code;
  };
  auto progress = [&](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "vsdm map-surface: %s\n", line.c_str());
  };

  // Inputs.
  const auto t_read = std::chrono::steady_clock::now();
  ModelInput model;
  std::unique_ptr<TargetSurface> target;
  std::vector<std::pair<std::string, std::string>> target_files;
  std::vector<Landmark> landmarks;
  std::string landmarks_sha;
  j.key("input").begin_object();
  try {
    model = read_model(model_path);
    j.key("model").begin_object();
    j.key("path").value(model_path);
    j.key("bytes").value(static_cast<std::uint64_t>(model.bytes));
    j.key("sha256").value(model.sha256);
    j.key("format").value(model.format);
    j.key("vertices").value(static_cast<std::uint64_t>(model.surface.points.size()));
    j.key("triangles").value(static_cast<std::uint64_t>(model.surface.triangles.size()));
    j.key("notes").begin_array();
    for (const std::string& n : model.notes) j.value(n);
    j.end_array();
    j.end_object();
    text += "  model      " + model.format + ", " + std::to_string(model.surface.points.size()) + " vertices, " +
            std::to_string(model.surface.triangles.size()) + " triangles, sha256 " + model.sha256.substr(0, 16) + "...\n";
    for (const std::string& n : model.notes) text += "  note       " + n + "\n";
    target = read_target(target_path, target_files);
    j.key("target").begin_object();
    j.key("path").value(target_path);
    j.key("kind").value(target->kind());
    j.key("description").value(target->describe());
    j.key("size").value(target->size());
    j.key("star_shaped").value(target->star_centre().has_value());
    j.key("files").begin_array();
    for (const auto& f : target_files) {
      j.begin_object();
      j.key("path").value(f.first);
      j.key("sha256").value(f.second);
      j.end_object();
    }
    j.end_array();
    j.end_object();
    text += "  target     " + target->describe() + "\n";
    if (landmarks_path) {
      landmarks = read_landmarks(*landmarks_path, landmarks_sha);
      // A tet mesh's vertex ids -> surface ids.
      if (!model.tet_vertex.empty())
        for (Landmark& l : landmarks) {
          const auto it = std::lower_bound(model.tet_vertex.begin(), model.tet_vertex.end(), l.vertex);
          if (it == model.tet_vertex.end() || *it != l.vertex)
            throw ParseError(*landmarks_path, 0,
                             "expected landmark vertices on the tet mesh's boundary, found vertex " +
                                 std::to_string(l.vertex) + " (not on the boundary)");
          l.vertex = static_cast<std::int32_t>(it - model.tet_vertex.begin());
        }
      j.key("landmarks").begin_object();
      j.key("path").value(*landmarks_path);
      j.key("sha256").value(landmarks_sha);
      j.key("count").value(static_cast<std::uint64_t>(landmarks.size()));
      j.end_object();
      text += "  landmarks  " + std::to_string(landmarks.size()) + " from " + *landmarks_path + "\n";
    }
  } catch (const ParseError& e) {
    j.key("error").value(e.what());
    j.end_object();
    return finish(kUnreadable, std::string("NOT CERTIFIED: the input cannot be read: ") + e.what());
  } catch (const SurfaceInputError& e) {
    j.key("error").value(e.what());
    j.end_object();
    return finish(kInvalidMesh, "NOT CERTIFIED: " + model_path + ": " + e.what());
  }
  j.end_object();
  const double read_ms = ms_since(t_read);

  // The mapping.
  j.key("options").begin_object();
  j.key("seed").value(opt.seed);
  j.key("m1_iterations_per_vertex").value(opt.m1.iterations_per_vertex);
  j.key("m2_max_sweeps").value(static_cast<std::uint64_t>(opt.m2.max_sweeps));
  j.key("m4").value(opt.run_m4);
  j.key("m4_max_sweeps").value(static_cast<std::uint64_t>(opt.m4.max_sweeps));
  j.key("mu_s").value(opt.m4.mu_s);
  j.end_object();
  opt.on_stage = [&](const StageReport& r) { progress(stage_line(r)); };
  MsdmConstraints constraints;
  constraints.landmarks = landmarks;
  MsdmResult result;
  bool inward = false;
  const auto t_map = std::chrono::steady_clock::now();
  try {
    inward = check_genus0_surface(model.surface.points, model.surface.triangles);
    text += std::string("  surface    closed genus-0 surface, triangles oriented ") + (inward ? "inwards" : "outwards") +
            "\n";
    result = run_msdm(model.surface.points, model.surface.triangles, *target, constraints, opt);
  } catch (const SurfaceInputError& e) {
    j.key("error").value(e.what());
    return finish(kInvalidMesh, "NOT CERTIFIED: " + model_path + ": " + e.what());
  }
  const double map_ms = ms_since(t_map);
  j.key("psi_s").value(result.psi_s);
  j.key("reversed_orientation").value(result.reversed_orientation);
  j.key("stages").begin_array();
  for (const StageReport& r : result.stages) {
    j.begin_object();
    j.key("name").value(r.name);
    j.key("title").value(r.title);
    j.key("seconds").value(r.seconds);
    j.key("iterations").value(static_cast<std::uint64_t>(r.iterations));
    j.key("moves").value(static_cast<std::uint64_t>(r.moves));
    j.key("refused_by_foldover_test").value(static_cast<std::uint64_t>(r.refused_fold));
    j.key("refused_by_validator").value(static_cast<std::uint64_t>(r.refused_validator));
    j.key("converged").value(r.converged);
    j.key("folds");
    fold_json(j, r.folds, max_ids);
    j.key("distortion");
    distortion_json(j, r.distortion);
    j.key("max_distance_to_target_relative").value(r.max_distance);
    j.key("landmark_max_error_relative").value(r.landmark_max_error);
    j.key("notes").begin_array();
    for (const std::string& n : r.notes) j.value(n);
    j.end_array();
    j.end_object();
    text += "  " + stage_line(r) + "\n";
  }
  j.end_array();
  if (!result.fold_free) text += "  failure    " + result.failure + "\n";

  // Write, read back, certify what was read.
  const SurfaceMesh mapped{result.points, model.surface.triangles};
  const auto t_cert = std::chrono::steady_clock::now();
  std::string out_sha;
  SurfaceMesh back;
  try {
    write_surface(out_path, mapped);
    const std::string data = read_file(out_path);
    out_sha = sha256_hex(data);
    SurfaceReadInfo info;
    const std::string e = lower_extension(out_path);
    back = e == ".off" ? read_off(data, out_path, &info) : e == ".obj" ? read_obj(data, out_path, &info)
                                                                        : read_stl(data, out_path, &info);
  } catch (const std::exception& e) {
    j.key("output").begin_object();
    j.key("path").value(out_path);
    j.key("error").value(e.what());
    j.end_object();
    return finish(kOutputError, std::string("NOT CERTIFIED: the output cannot be written or read back: ") + e.what());
  }
  bool identity = true;
  const bool same_surface = holds_surface(mapped, back, identity);
  const SurfaceCertificate cert = certify_surface_map(back.points, back.triangles, *target, inward);
  const double cert_ms = ms_since(t_cert);
  j.key("output").begin_object();
  j.key("path").value(out_path);
  j.key("sha256").value(out_sha);
  j.key("holds_the_mapped_surface").value(same_surface);
  j.key("keeps_model_vertex_order").value(same_surface && identity);
  j.end_object();
  j.key("certificate").begin_object();
  j.key("of").value("the file read back");
  j.key("genus0").value(cert.genus0);
  j.key("max_distance_to_target").value(cert.max_distance);
  j.key("farthest_vertex").value(static_cast<std::int64_t>(cert.farthest_vertex));
  j.key("tolerance").value(cert.tolerance);
  j.key("on_target").value(cert.on_target);
  j.key("exact").value(cert.exact);
  if (cert.exact) {
    j.key("centre").begin_array().value(cert.centre[0]).value(cert.centre[1]).value(cert.centre[2]).end_array();
    j.key("faces_positive").value(static_cast<std::uint64_t>(cert.star.faces.positive));
    j.key("faces_zero").value(static_cast<std::uint64_t>(cert.star.faces.zero));
    j.key("faces_negative").value(static_cast<std::uint64_t>(cert.star.faces.negative));
    j.key("ray_through").begin_array().value(cert.star.ray_through[0]).value(cert.star.ray_through[1]).value(cert.star.ray_through[2]).end_array();
    j.key("rays_tried").value(static_cast<std::uint64_t>(cert.star.rays_tried));
    j.key("ray_crossings").value(static_cast<std::uint64_t>(cert.star.crossings));
    j.key("radial_map").value(to_string(cert.star.verdict));
  } else {
    j.key("approximate_folds");
    fold_json(j, cert.approximate_folds, max_ids);
  }
  j.end_object();
  j.key("timings_ms").begin_object();
  j.key("read").value(read_ms);
  j.key("map").value(map_ms);
  j.key("write_and_certify").value(cert_ms);
  j.end_object();
  text += "  output     " + out_path + ", sha256 " + out_sha.substr(0, 16) + "...\n";
  text += "  time       " + fmt("read %.1f ms", read_ms) + fmt(", map %.1f ms", map_ms) +
          fmt(", write and certify %.1f ms", cert_ms) + "\n";
  if (same_surface && !identity)
    text += "  note       STL numbers vertices by first appearance: the file holds the mapped surface with its "
            "vertices in another order\n";
  if (!same_surface)
    return finish(kNotCertified, "NOT CERTIFIED: the file read back does not hold the mapped surface (an STL file "
                                 "welds vertices with equal coordinates)");
  if (cert.certified() && !result.fold_free)
    return finish(kInternal, "NOT CERTIFIED: internal inconsistency: the stages report folds, the certificate none");
  return finish(cert.certified() ? kOk : kNotCertified, cert.verdict());
}

}  // namespace vsdm::cli
