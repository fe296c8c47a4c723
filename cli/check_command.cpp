// vsdm check: validate a tet mesh and certify, with exact predicates on the
// doubles of the file, that every tet is strictly positive.
#include <chrono>
#include <cstdio>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/report.h"
#include "io/common/file_util.h"
#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "kernel/exact/census.h"
#include "kernel/mesh/validation.h"
#include "vsdm_version.h"

namespace vsdm::cli {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string short_hex(const std::string& h) { return h.substr(0, 16); }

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
    census = exact_census(mesh);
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
  j.key("timings_ms").begin_object();
  j.key("read").value(read_ms);
  j.key("validate").value(val_ms);
  j.key("census").value(census_ms);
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
  char tbuf[128];
  std::snprintf(tbuf, sizeof tbuf, "  time       read %.1f ms, validate %.1f ms, census %.1f ms\n", read_ms, val_ms,
                census_ms);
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
  const Options o(args, {"json", "inner", "max-ids"}, {"require-ball", "quiet"});
  if (o.positional().size() != 1) throw UsageError{"check takes exactly one mesh file"};
  CheckOptions opt;
  for (const std::string& s : o.values("inner")) opt.structures.push_back(parse_label_list("inner", s));
  opt.require_ball = o.flag("require-ball");
  opt.max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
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
