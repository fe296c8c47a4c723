// vsdm map: the vSDM pipeline (section 3 of the paper, steps v1-v8) from a
// labelled tet mesh onto a target volume; the output is written, read back
// and certified (mapping/certificate/map_certificate.h): the certificate is about the
// file.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/map_job.h"
#include "cli/map_output.h"
#include "cli/model_output.h"
#include "cli/options.h"
#include "cli/report.h"
#include "cli/target_input.h"
#include "io/common/double_format.h"
#include "io/common/file_util.h"
#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "kernel/mesh/topology.h"
#include "mapping/certificate/map_certificate.h"
#include "mapping/metrics/map_quality.h"
#include "mapping/pipeline/vsdm_pipeline.h"
#include "vsdm_version.h"

namespace vsdm::cli {
namespace {

// Progress on stderr: a line that updates in place on a terminal, plain
// lines (one per step and per stage message) otherwise.
class StageProgress {
 public:
  explicit StageProgress(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0), t0_(Clock::now()) {}
  ~StageProgress() { end_line(); }

  void operator()(const std::string& step, double fraction, const std::string& text) {
    if (quiet_) return;
    const double t = std::chrono::duration<double>(Clock::now() - t0_).count();
    if (tty_) {
      std::string bar;
      if (fraction >= 0) {
        const int n = static_cast<int>(std::lround(std::min(1.0, fraction) * 20));
        bar = "[" + std::string(n, '#') + std::string(20 - n, '.') + "] ";
      }
      std::string line = fmt("vsdm map: %6.1f s ", t) + step + " " + bar + text;
      if (line.size() > 110) line = line.substr(0, 107) + "...";
      std::fprintf(stderr, "\r%-110s", line.c_str());
      if (fraction >= 1.0) std::fputc('\n', stderr);
      open_ = fraction < 1.0;
    } else {
      std::fprintf(stderr, "vsdm map: %6.1f s %s %s\n", t, step.c_str(), text.c_str());
    }
    std::fflush(stderr);
  }
  void end_line() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_, tty_, open_ = false;
  Clock::time_point t0_;
};

}  // namespace

int run_map(const Args& args) {
  const Options o(args, command_spec("map"));
  if (o.positional().size() != 1) throw UsageError{"map takes one model (a labelled tet mesh)"};
  const std::string& model_path = o.positional()[0];
  const auto target_path = o.value("target");
  const auto out_opt = o.value("output");
  if (!target_path) throw UsageError{"map needs --target T.json or --target TARGET.mesh"};
  if (!out_opt) throw UsageError{"map needs -o OUT (a tet mesh file)"};
  const std::string& out_path = *out_opt;
  const auto report_path = o.value("report");
  const auto vtu_path = o.value("vtu");
  if (vtu_path && lower_extension(*vtu_path) != ".vtu") throw UsageError{"--vtu expects a .vtu file, found " + *vtu_path};
  std::vector<std::string> inputs = mesh_files(model_path);
  if (lower_extension(*target_path) == ".json") inputs.push_back(*target_path);
  else for (const std::string& f : mesh_files(*target_path)) inputs.push_back(f);
  std::vector<std::string> outputs = mesh_files(out_path);
  if (report_path) outputs.push_back(*report_path);
  if (vtu_path) outputs.push_back(*vtu_path);
  for (std::size_t a = 0; a < outputs.size(); ++a) {
    for (const std::string& in : inputs)
      if (outputs[a] == in || same_file(outputs[a], in)) throw UsageError{"the output " + outputs[a] + " would overwrite the input " + in};
    for (std::size_t b = a + 1; b < outputs.size(); ++b)
      if (outputs[a] == outputs[b]) throw UsageError{"two outputs are the same file: " + outputs[a]};
  }

  const MapSettings settings = map_settings(o);
  VsdmOptions opt = settings.pipeline;
  const std::size_t max_ids = settings.max_ids;
  const bool quiet = settings.quiet;
  StageProgress progress(quiet);
  opt.progress = [&](const std::string& s, double f, const std::string& t) { progress(s, f, t); };
  const auto t0 = std::chrono::steady_clock::now();

  MapRun run;
  run.model_path = model_path;
  run.target_path = *target_path;
  run.out_path = out_path;
  run.options = opt;
  run.max_ids = max_ids;

  // Inputs.
  TetMesh model;
  VolumeTargetSpec spec;
  const auto t_read = std::chrono::steady_clock::now();
  try {
    model = read_mesh_with_digest(model_path, run.model_sha256, &run.model_format);
    spec = read_volume_target(*target_path, run.target_files, run.target_notes);
  } catch (const ParseError& e) {
    progress.end_line();
    std::fprintf(stderr, "vsdm map: %s\n", e.what());
    return kUnreadable;
  }
  run.spec = spec;
  run.read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_read).count();

  // The pipeline.
  VsdmResult result;
  try {
    result = run_vsdm(model, spec, opt);
  } catch (const VsdmInputError& e) {
    progress.end_line();
    std::fprintf(stderr, "vsdm map: %s: %s\n", model_path.c_str(), e.what());
    return kInvalidMesh;
  }
  progress.end_line();

  // Write, read back, certify what was read.
  const auto t_write = std::chrono::steady_clock::now();
  try {
    write_mesh(out_path, result.mapped);
  } catch (const ParseError& e) {
    throw UsageError{e.what()};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsdm map: %s\n", e.what());
    return kOutputError;
  }
  TetMesh written;
  try {
    written = read_mesh_with_digest(out_path, run.out_sha256);
  } catch (const ParseError& e) {
    std::fprintf(stderr, "vsdm map: reading back %s failed: %s\n", out_path.c_str(), e.what());
    return kInternal;
  }
  run.write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_write).count();
  certify_map(model, written, result, run);
  if (run.certificate.certified() && !result.all_positive) {
    std::fprintf(stderr, "vsdm map: internal inconsistency: the pipeline reports non-positive tets, the file none\n");
    return kInternal;
  }

  if (vtu_path) {
    run.vtu_path = *vtu_path;
    try {
      write_mesh(*vtu_path, written, map_fields(result, run.quality));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vsdm map: %s\n", e.what());
      return kOutputError;
    }
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.peak_mib = peak_rss_mib();

  const std::string text = map_text(run, result);
  if (!quiet) std::fputs(text.c_str(), stdout);
  else std::printf("%s\n", run.verdict().c_str());
  const int code = run.certified ? kOk : kNotCertified;
  if (report_path) {
    try {
      write_file_atomic(*report_path, map_json(run, result, code) + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vsdm map: %s\n", e.what());
      return kOutputError;
    }
  }
  return code;
}

}  // namespace vsdm::cli
