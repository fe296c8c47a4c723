// vsdm untangle: Correction method 1 (section 3.1) on any tet mesh whose
// fixed vertices are where they should be; the output file is certified
// by an exact census of what was written.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/report.h"
#include "io/common/file_util.h"
#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "kernel/exact/census.h"
#include "kernel/mesh/topology.h"
#include "kernel/mesh/validation.h"
#include "mapping/volume/correction.h"
#include "vsdm_version.h"

namespace vsdm::cli {
namespace {

// --fix boundary | interfaces | labels:L1,L2 | none (repeatable, united).
std::vector<std::uint8_t> fixed_set(const TetMesh& mesh, const MeshTopology& topo,
                                    const std::vector<std::string>& specs, std::string& description) {
  std::vector<std::uint8_t> fixed(mesh.points.size(), 0);
  const std::vector<std::string> use = specs.empty() ? std::vector<std::string>{"boundary"} : specs;
  for (const std::string& s : use) {
    if (!description.empty()) description += " + ";
    description += s;
    if (s == "none") continue;
    if (s == "boundary") {
      for (std::size_t v = 0; v < fixed.size(); ++v) fixed[v] |= topo.on_boundary(static_cast<std::int32_t>(v));
    } else if (s == "interfaces") {
      for (const MeshFace& f : topo.faces())
        if (f.tet1 >= 0 && mesh.labels[f.tet0] != mesh.labels[f.tet1])
          for (std::int32_t v : f.v) fixed[v] = 1;
    } else if (s.rfind("labels:", 0) == 0) {
      const std::vector<std::int32_t> labels = parse_label_list("fix labels:", s.substr(7));
      for (std::size_t t = 0; t < mesh.tets.size(); ++t)
        if (std::find(labels.begin(), labels.end(), mesh.labels[t]) != labels.end())
          for (std::int32_t v : mesh.tets[t]) fixed[v] = 1;
    } else {
      throw UsageError{"--fix expects boundary, interfaces, labels:L1,L2 or none, found '" + s + "'"};
    }
  }
  return fixed;
}

}  // namespace

int run_untangle(const Args& args) {
  const Options o(args, command_spec("untangle"));
  if (o.positional().size() != 2) throw UsageError{"untangle takes an input and an output mesh file"};
  const std::string& in = o.positional()[0];
  const std::string& out = o.positional()[1];
  const bool quiet = o.flag("quiet");
  const std::size_t max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
  const std::vector<std::string> in_files = mesh_files(in), out_files = mesh_files(out);
  for (const std::string& s : o.values("fix"))  // the syntax, before any work
    if (s != "none" && s != "boundary" && s != "interfaces" && s.rfind("labels:", 0) != 0)
      throw UsageError{"--fix expects boundary, interfaces, labels:L1,L2 or none, found '" + s + "'"};
    else if (s.rfind("labels:", 0) == 0)
      parse_label_list("fix labels:", s.substr(7));
  const auto report_path = o.value("report");
  for (const std::string& a : in_files) {
    for (const std::string& b : out_files)
      if (a == b || same_file(a, b)) throw UsageError{"the output " + b + " would overwrite the input"};
    if (report_path && (*report_path == a || same_file(*report_path, a)))
      throw UsageError{"--report would overwrite the input " + a};
  }
  const auto t0 = std::chrono::steady_clock::now();

  TetMesh mesh;
  std::string in_digest;
  try {
    mesh = read_mesh_with_digest(in, in_digest);
  } catch (const ParseError& e) {
    std::fprintf(stderr, "vsdm untangle: %s\n", e.what());
    return kUnreadable;
  }
  const MeshValidation val = validate_mesh(mesh);
  if (!val.valid()) {
    std::fprintf(stderr, "vsdm untangle: %s is not a valid tet mesh:\n", in.c_str());
    for (const ValidationIssue& i : val.issues)
      if (i.severity == Severity::Error) std::fprintf(stderr, "  %s\n", i.message.c_str());
    return kInvalidMesh;
  }
  const Census before = exact_census(mesh);
  if (before.mirrored()) {
    std::fprintf(stderr,
                 "vsdm untangle: every tet of %s is negative: the mesh is consistently mirrored, not tangled; "
                 "run vsdm convert --reorient first\n",
                 in.c_str());
    return kInvalidMesh;
  }
  const MeshTopology topo = MeshTopology::build(mesh);
  std::string fix_desc;
  CorrectionOptions copt;
  copt.fixed = fixed_set(mesh, topo, o.values("fix"), fix_desc);
  copt.max_rounds = static_cast<std::size_t>(o.int_value("max-rounds", 200, 1, 100000));
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (!quiet) {
    copt.progress = [tty](const CorrectionProgress& p) {
      std::fprintf(stderr, tty ? "\r  round %zu: %zu non-positive tets left, %zu moves      " : "  round %zu: %zu non-positive tets left, %zu moves\n",
                   p.round, p.non_positive, p.moves);
      std::fflush(stderr);
    };
  }
  std::size_t nfixed = 0;
  for (std::uint8_t f : copt.fixed) nfixed += f;
  const TetMesh input = mesh;
  if (!quiet)
    std::printf("vsdm untangle %s -> %s\n  mesh       %zu vertices (%zu fixed: %s), %zu tets\n  before     %zu positive, %zu zero, %zu negative\n",
                in.c_str(), out.c_str(), mesh.points.size(), nfixed, fix_desc.c_str(), mesh.tets.size(), before.positive,
                before.zero, before.negative);
  const CorrectionReport rep = correct_inversions(mesh, copt);
  if (!quiet && tty && rep.rounds > 0) std::fputc('\n', stderr);

  // Write, read back, and certify the file as written.
  try {
    write_mesh(out, mesh);
  } catch (const ParseError& e) {
    throw UsageError{e.what()};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsdm untangle: %s\n", e.what());
    return kOutputError;
  }
  TetMesh written;
  std::string out_digest;
  try {
    written = read_mesh_with_digest(out, out_digest);
  } catch (const ParseError& e) {
    std::fprintf(stderr, "vsdm untangle: reading back %s failed: %s\n", out.c_str(), e.what());
    return kInternal;
  }
  const Census after = exact_census(written);
  std::size_t fixed_changed = 0;
  for (std::size_t v = 0; v < input.points.size(); ++v)
    if (copt.fixed[v] && std::memcmp(&input.points[v], &written.points[v], sizeof(Point3)) != 0) ++fixed_changed;
  const bool same_connectivity = written.tets == input.tets && written.labels == input.labels &&
                                 written.points.size() == input.points.size();
  const bool certified = after.all_positive() && fixed_changed == 0 && same_connectivity;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::string verdict;
  if (certified) {
    verdict = "CERTIFIED: all " + std::to_string(after.total()) + " tets of " + out +
              " strictly positive by exact predicates; fixed vertices bit-identical";
  } else if (!after.all_positive()) {
    verdict = "NOT CERTIFIED: " + std::to_string(after.negative) + " inverted and " + std::to_string(after.zero) +
              " degenerate tets remain in " + out;
  } else {
    verdict = "NOT CERTIFIED: the written file differs from the input beyond free vertex positions (a bug)";
  }
  if (!quiet) {
    std::printf("  after      %zu positive, %zu zero, %zu negative (exact census of the file written)\n", after.positive,
                after.zero, after.negative);
    std::printf("  work       %zu rounds, %zu vertex moves, %zu neighbour moves, %zu least-violating, %zu regions, %.3f s\n",
                rep.rounds, rep.vertex_moves, rep.neighbour_moves, rep.improving_moves, rep.region_moves, rep.seconds);
    std::printf("  kernels    %zu analysed: %zu fast path, %zu binary64 LP, %zu exact LP; %zu interior, %zu without a "
                "certified point; exact outcomes %zu thin, %zu flat, %zu empty; work %.3g M units (%s)\n",
                rep.kernel.calls, rep.kernel.fast_path + rep.kernel.hint_accepted, rep.kernel.approx_lp,
                rep.kernel.exact_lp, rep.kernel.interior, rep.kernel.no_point, rep.kernel.thin, rep.kernel.flat,
                rep.kernel.empty, static_cast<double>(rep.work) / 1e6, to_string(rep.stop));
    for (const StuckCluster& c : rep.stuck)
      std::printf("  stuck      %zu tets (first %d): %zu free vertices (%zu empty, %zu flat, %zu thin kernels), %zu tets with "
                  "4 fixed vertices\n",
                  c.tets.size(), c.tets.front(), c.free_vertices, c.kernel_empty, c.kernel_flat, c.kernel_thin,
                  c.tets_all_fixed);
    if (!rep.stuck.empty())
      std::printf("             why: %s\n",
                  "no free vertex of these tets has a star-shaped link, and relaxing their neighbourhoods did not help; "
                  "tets whose four vertices are fixed cannot be corrected by moving free vertices");
    std::printf("  verdict    %s\n", verdict.c_str());
  } else {
    std::printf("%s\n", verdict.c_str());
  }

  if (report_path) {
    JsonWriter j;
    j.begin_object();
    j.key("tool").value("vsdm");
    j.key("version").value(VSDM_VERSION_STRING);
    j.key("command").value("untangle");
    j.key("input").begin_object().key("path").value(in).key("sha256").value(in_digest).end_object();
    j.key("output").begin_object().key("path").value(out).key("sha256").value(out_digest).end_object();
    j.key("fixed").begin_object().key("spec").value(fix_desc).key("vertices").value(static_cast<std::uint64_t>(nfixed));
    j.key("changed").value(static_cast<std::uint64_t>(fixed_changed)).end_object();
    j.key("census_before");
    write_census_json(j, before, max_ids);
    j.key("census_after");
    write_census_json(j, after, max_ids);
    j.key("rounds").value(static_cast<std::uint64_t>(rep.rounds));
    j.key("moves").begin_object();
    j.key("vertex").value(static_cast<std::uint64_t>(rep.vertex_moves));
    j.key("neighbour").value(static_cast<std::uint64_t>(rep.neighbour_moves));
    j.key("least_violating").value(static_cast<std::uint64_t>(rep.improving_moves));
    j.key("region").value(static_cast<std::uint64_t>(rep.region_moves));
    j.key("undone").value(static_cast<std::uint64_t>(rep.undone_moves));
    j.end_object();
    j.key("kernels").begin_object();
    j.key("analysed").value(static_cast<std::uint64_t>(rep.kernel.calls));
    j.key("fast_path").value(static_cast<std::uint64_t>(rep.kernel.fast_path + rep.kernel.hint_accepted));
    j.key("approx_lp").value(static_cast<std::uint64_t>(rep.kernel.approx_lp));
    j.key("exact_lp").value(static_cast<std::uint64_t>(rep.kernel.exact_lp));
    j.key("no_point").value(static_cast<std::uint64_t>(rep.kernel.no_point));
    j.key("work").value(static_cast<std::uint64_t>(rep.work));
    j.key("stop").value(to_string(rep.stop));
    j.key("interior").value(static_cast<std::uint64_t>(rep.kernel.interior));
    j.key("thin").value(static_cast<std::uint64_t>(rep.kernel.thin));
    j.key("flat").value(static_cast<std::uint64_t>(rep.kernel.flat));
    j.key("empty").value(static_cast<std::uint64_t>(rep.kernel.empty));
    j.key("cached").value(static_cast<std::uint64_t>(rep.cached_kernels));
    j.end_object();
    j.key("stuck").begin_array();
    for (const StuckCluster& c : rep.stuck) {
      j.begin_object();
      j.key("tets").begin_array();
      for (std::size_t i = 0; i < c.tets.size() && i < max_ids; ++i) j.value(static_cast<std::int64_t>(c.tets[i]));
      j.end_array();
      j.key("size").value(static_cast<std::uint64_t>(c.tets.size()));
      j.key("free_vertices").value(static_cast<std::uint64_t>(c.free_vertices));
      j.key("kernel_empty").value(static_cast<std::uint64_t>(c.kernel_empty));
      j.key("kernel_flat").value(static_cast<std::uint64_t>(c.kernel_flat));
      j.key("kernel_thin").value(static_cast<std::uint64_t>(c.kernel_thin));
      j.key("tets_all_fixed").value(static_cast<std::uint64_t>(c.tets_all_fixed));
      j.end_object();
    }
    j.end_array();
    j.key("seconds").value(seconds);
    j.key("certified").value(certified);
    j.key("verdict").value(verdict);
    j.key("exit_code").value(certified ? kOk : kNotCertified);
    j.end_object();
    try {
      write_file_atomic(*report_path, j.str() + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vsdm untangle: %s\n", e.what());
      return kOutputError;
    }
  }
  return certified ? kOk : kNotCertified;
}

}  // namespace vsdm::cli
