// vsdm check: validate a tet mesh and certify, with exact predicates on the
// doubles of the file, that every tet is strictly positive.
#include <chrono>
#include <cstdio>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/quality_report.h"
#include "cli/report.h"
#include "io/common/file_util.h"
#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "kernel/exact/census.h"
#include "kernel/mesh/topology.h"
#include "kernel/mesh/validation.h"
#include "mapping/metrics/map_quality.h"
#include "kernel/parallel/thread_pool.h"
#include "vsdm_version.h"

namespace vsdm::cli {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string short_hex(const std::string& h) { return h.substr(0, 16); }

std::string labels_text(const std::vector<std::int32_t>& labels) {
  std::string s;
  for (const std::int32_t l : labels) s += (s.empty() ? "" : ",") + std::to_string(l);
  return s;
}

// --quality (and --model): the figures of docs/quality.md, as text and as
// the JSON "quality" member. A model that cannot be read or has other tets
// is reported as an error of the quality section, not of the certificate.
void quality_section(const TetMesh& mesh, const CheckOptions& opt, std::string& text, JsonWriter& j, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  text += "  quality    (figures, not part of the certificate; docs/quality.md)\n";
  j.key("quality");
  if (opt.model_path.empty()) {
    const MeshQuality q = mesh_quality(mesh, 10, opt.threads);
    text += mesh_quality_text(q, opt.max_ids);
    write_mesh_quality_json(j, q, opt.max_ids);
    ms = ms_since(t0);
    return;
  }
  std::string error;
  TetMesh model;
  try {
    model = read_mesh(opt.model_path);
    if (model.tets != mesh.tets)
      error = opt.model_path + " does not have the tets of the mesh checked (a map keeps the model's tets)";
  } catch (const ParseError& e) {
    error = e.what();
  }
  if (!error.empty()) {
    text += "  ERROR      --model: " + error + "\n";
    j.begin_object().key("error").value(error).end_object();
    ms = ms_since(t0);
    return;
  }
  const MeshTopology topo = MeshTopology::build(mesh);
  std::vector<SurfaceInput> surfaces{{"OMS", topo.boundary_triangles()}};
  for (const auto& labels : opt.structures)
    surfaces.push_back({"IMS " + labels_text(labels), label_set_surface(mesh, topo, labels)});
  MapQuality q;
  try {
    q = map_quality(model, mesh, surfaces, {}, 10, opt.threads);
  } catch (const std::invalid_argument& e) {
    text += "  ERROR      --model: " + std::string(e.what()) + "\n";
    j.begin_object().key("error").value(e.what()).end_object();
    ms = ms_since(t0);
    return;
  }
  text += "  model      " + opt.model_path + "\n" + map_quality_text(q, opt.max_ids);
  write_map_quality_json(j, q, opt.max_ids);
  ms = ms_since(t0);
}

}  // namespace

// The check of a file (given == nullptr) or of a mesh in memory that
// `path` names and `given_sha256` digests (check_mesh).
static CheckOutcome check(const std::string& path, const TetMesh* given, const std::string& given_sha256,
                          const CheckOptions& opt) {
  CheckOutcome out;
  JsonWriter j;
  j.begin_object();
  j.key("tool").value("vsdm");
  j.key("version").value(VSDM_VERSION_STRING);
  j.key("command").value("check");

  // The digests are of the bytes read; the mesh is parsed from those bytes.
  std::size_t bytes = 0;
  TetMesh mesh;
  ReadInfo info;
  info.want_sha256 = true;
  const auto t_read = std::chrono::steady_clock::now();
  std::string read_error;
  if (given) {
    mesh = *given;
    info.files.push_back({path, 0, given_sha256});
  } else {
    try {
      mesh = read_mesh(path, &info);
    } catch (const ParseError& e) {
      read_error = e.what();
      out.read_error_line = e.line();
    }
  }
  out.read_error = read_error;
  std::vector<std::pair<std::string, std::string>> files;  // path, sha256
  for (const ReadInfo::File& f : info.files) {
    bytes += f.bytes;
    files.emplace_back(f.path, f.sha256);
  }
  const double read_ms = ms_since(t_read);

  j.key("input").begin_object();
  j.key("path").value(path);
  j.key("bytes").value(static_cast<std::uint64_t>(bytes));
  j.key("files").begin_array();
  for (const auto& f : files) {
    j.begin_object();
    j.key("path").value(f.first);
    j.key("sha256").value(f.second);
    j.end_object();
  }
  j.end_array();
  if (given) {
    j.key("format").value("arrays");
    j.key("format_version").value("");
    j.key("notes").begin_array().end_array();
  } else if (read_error.empty()) {
    j.key("format").value(to_string(info.format));
    j.key("format_version").value(info.version);
    j.key("notes").begin_array();
    for (const std::string& n : info.notes) j.value(n);
    j.end_array();
  } else {
    j.key("error").value(read_error);
  }
  j.end_object();

  std::string text = "vsdm check " + path + "\n";
  if (!read_error.empty()) {
    out.exit_code = kUnreadable;
    out.verdict = "NOT CERTIFIED: the input cannot be read: " + read_error;
    text += "  ERROR      " + read_error + "\n";
    j.key("verdict").value(out.verdict);
    j.key("certified").value(false);
    j.key("exit_code").value(out.exit_code);
    j.end_object();
    out.text = text + "  verdict    " + out.verdict + "\n";
    out.json = j.str();
    return out;
  }
  if (given)
    text += "  input      arrays in memory, sha256 " + short_hex(given_sha256) + "...\n";
  else
    text += "  input      " + std::string(to_string(info.format)) + " " + info.version + ", " + std::to_string(bytes) +
            " bytes, sha256 " + short_hex(files.front().second) + "...\n";
  for (const std::string& n : info.notes) text += "  note       " + n + "\n";

  ValidationOptions vo;
  vo.structures = opt.structures;
  vo.max_ids = opt.max_ids;
  vo.threads = opt.threads;
  const auto t_val = std::chrono::steady_clock::now();
  const MeshValidation val = validate_mesh(mesh, vo);
  const double val_ms = ms_since(t_val);
  text += validation_text(val);

  // The census needs valid indices and finite coordinates; it runs on any
  // mesh that has them, valid or not, so its figures are always reported.
  bool census_ran = false;
  Census census;
  double census_ms = 0;
  bool indices_ok = true;
  for (const ValidationIssue& i : val.issues)
    if (i.code == "index_out_of_range" || i.code == "non_finite_coordinate" || i.code == "label_count")
      indices_ok = false;
  if (indices_ok) {
    const auto t_c = std::chrono::steady_clock::now();
    ThreadPool pool(opt.threads);
    census = exact_census(mesh, pool);
    census_ms = ms_since(t_c);
    census_ran = true;
    text += census_text(census, opt.max_ids);
  } else {
    text += "  census     not run: indices out of range or non-finite coordinates\n";
  }

  j.key("validation");
  write_validation_json(j, val);
  j.key("topology");
  write_topology_json(j, val);
  j.key("census");
  if (census_ran) write_census_json(j, census, opt.max_ids);
  else j.null();
  // Quality needs what the census needs, and a valid mesh for the surfaces.
  double quality_ms = 0;
  if (opt.quality) {
    if (census_ran && val.valid()) {
      quality_section(mesh, opt, text, j, quality_ms);
    } else {
      text += "  quality    not computed: the mesh is not valid\n";
      j.key("quality").null();
    }
  }
  j.key("timings_ms").begin_object();
  j.key("read").value(read_ms);
  j.key("validate").value(val_ms);
  j.key("census").value(census_ms);
  if (opt.quality) j.key("quality").value(quality_ms);
  j.end_object();

  const bool invalid = !val.valid() || (opt.require_ball && !val.mappable_to_ball());
  if (invalid) {
    out.exit_code = kInvalidMesh;
    out.verdict = !val.valid() ? "NOT CERTIFIED: invalid mesh (" + std::to_string(val.error_count()) + " error" +
                                     (val.error_count() == 1 ? "" : "s") + ")"
                               : "NOT CERTIFIED: not mappable to a ball (--require-ball)";
  } else if (!census.all_positive()) {
    out.exit_code = kNotCertified;
    out.verdict = "NOT CERTIFIED: " + std::to_string(census.negative) + " inverted and " +
                  std::to_string(census.zero) + " degenerate tet" + (census.zero == 1 ? "" : "s") +
                  (census.mirrored() ? " (consistently mirrored)" : "");
  } else {
    out.exit_code = kOk;
    out.verdict = "CERTIFIED: all " + std::to_string(census.total()) +
                  " tets strictly positive by exact predicates; the mesh is valid";
  }
  out.valid = val.valid();
  out.census_ran = census_ran;
  out.census = census;
  j.key("certified").value(out.exit_code == kOk);
  j.key("verdict").value(out.verdict);
  j.key("exit_code").value(out.exit_code);
  j.end_object();
  char tbuf[160];
  std::snprintf(tbuf, sizeof tbuf, "  time       read %.1f ms, validate %.1f ms, census %.1f ms%s\n", read_ms, val_ms,
                census_ms, opt.quality ? (", quality " + fmt("%.1f ms", quality_ms)).c_str() : "");
  out.text = text + tbuf + "  verdict    " + out.verdict + "\n";
  out.json = j.str();
  return out;
}

CheckOutcome check_mesh_file(const std::string& path, const CheckOptions& options) {
  return check(path, nullptr, "", options);
}

CheckOutcome check_mesh(const TetMesh& mesh, const std::string& name, const std::string& sha256,
                        const CheckOptions& options) {
  return check(name, &mesh, sha256, options);
}

int run_check(const Args& args) {
  const Options o(args, command_spec("check"));
  if (o.positional().size() != 1) throw UsageError{"check takes exactly one mesh file"};
  CheckOptions opt;
  for (const std::string& s : o.values("inner")) opt.structures.push_back(parse_label_list("inner", s));
  opt.require_ball = o.flag("require-ball");
  opt.max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
  opt.quality = o.flag("quality");
  if (const auto m = o.value("model")) {
    if (!opt.quality) throw UsageError{"--model needs --quality (it compares the mesh's quality with the model's)"};
    opt.model_path = *m;
  }
  opt.threads = static_cast<unsigned>(o.int_value("threads", 0, 0, 256));
  const std::string& path = o.positional()[0];
  const auto json_path = o.value("json");
  if (json_path && same_file(*json_path, path)) throw UsageError{"--json would overwrite the input " + path};

  const CheckOutcome r = check_mesh_file(path, opt);
  if (!o.flag("quiet")) std::fputs(r.text.c_str(), stdout);
  else std::printf("%s\n", r.verdict.c_str());
  if (json_path) {
    try {
      write_file_atomic(*json_path, r.json + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vsdm check: %s\n", e.what());
      return kOutputError;
    }
  }
  if (r.exit_code == kUnreadable) std::fprintf(stderr, "vsdm check: %s\n", r.verdict.c_str());
  return r.exit_code;
}

}  // namespace vsdm::cli
