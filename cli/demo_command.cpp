// vsdm demo, the README's main job: the mission end to end on built-in
// input, in a temporary folder. It makes the brain-like phantom (two
// putamina, labels 12 and 51), writes a target volume (the unit sphere with
// two automatic ellipsoids), runs vsdm map on it with a JSON report and a
// .vtu, and prints the stage table, the paper's Table 1 and the
// certificate of the file written. The demo's exit status is vsdm map's:
// 0 only when the output certifies.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "cli/commands.h"
#include "cli/options.h"
#include "io/common/file_util.h"

namespace vsdm::cli {

int run_demo(const Args& args) {
  namespace fs = std::filesystem;
  const Options o(args, command_spec("demo"));
  if (!o.positional().empty()) throw UsageError{"demo takes no positional argument"};
  const std::string size = std::to_string(o.int_value("size", 5000, 2000, 5000000));
  const std::string seed = std::to_string(o.int_value("seed", 1, 0, INT64_MAX));
  std::string dir;
  const bool keep = o.value("keep").has_value();
  if (keep) {
    dir = *o.value("keep");
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
      std::fprintf(stderr, "vsdm demo: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
      return kOutputError;
    }
  } else {
    std::string tmpl = (fs::temp_directory_path() / "vsdm-demo-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) {
      std::fprintf(stderr, "vsdm demo: cannot create a temporary folder\n");
      return kOutputError;
    }
    dir = tmpl;
  }
  const std::string model = dir + "/phantom.mesh", target = dir + "/target.json", out = dir + "/mapped.mesh";
  std::printf("vsdm demo: in %s\n  1. vsdm phantom %s --size %s\n", dir.c_str(), model.c_str(), size.c_str());
  std::fflush(stdout);
  int code = run_phantom({model, "--size", size, "--quiet"});
  if (code == kOk) {
    write_file_atomic(target,
                      "{\n  \"outer\": {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
                      "  \"inner\": [{\"label\": 12, \"shape\": \"auto\"}, {\"label\": 51, \"shape\": \"auto\"}]\n}\n");
    std::printf("  2. the target volume %s: the unit sphere holding two automatic ellipsoids\n"
                "  3. vsdm map %s --target %s -o %s --report %s/report.json --vtu %s/mapped.vtu --seed %s\n\n",
                target.c_str(), model.c_str(), target.c_str(), out.c_str(), dir.c_str(), dir.c_str(), seed.c_str());
    std::fflush(stdout);
    code = run_map({model, "--target", target, "-o", out, "--report", dir + "/report.json", "--vtu",
                    dir + "/mapped.vtu", "--seed", seed});
  }
  std::printf("\n%s (exit %d)\n", code == kOk ? "demo passed: the map is certified" : "DEMO FAILED", code);
  if (keep) {
    std::printf("kept %s: phantom.mesh, target.json, mapped.mesh, mapped.vtu, report.json\n", dir.c_str());
  } else {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  return code;
}

}  // namespace vsdm::cli
