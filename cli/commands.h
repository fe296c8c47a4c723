#pragma once
// The vsdm subcommands. Each takes its arguments (after the subcommand name)
// and returns the process exit status; nothing below main() exits.

#include <cstdint>
#include <string>
#include <vector>

#include "kernel/exact/census.h"

namespace vsdm::cli {

/// Exit statuses, the same for every subcommand (docs/cli.md).
enum ExitCode : int {
  kOk = 0,             ///< valid mesh, every tet strictly positive (certified)
  kNotCertified = 1,   ///< some tet is inverted or degenerate
  kUsage = 2,          ///< bad command line
  kInvalidMesh = 3,    ///< the mesh is not a valid tet mesh (or not mappable when required)
  kUnreadable = 4,     ///< the input cannot be read or parsed
  kOutputError = 5,    ///< an output file cannot be written
  kInternal = 6,       ///< a bug: an unexpected exception
};

using Args = std::vector<std::string>;

int run_check(const Args& args);
int run_convert(const Args& args);
int run_generate(const Args& args);
int run_demo(const Args& args);
int run_untangle(const Args& args);
int run_map_surface(const Args& args);
int run_map(const Args& args);
int run_mesh_image(const Args& args);
int run_phantom(const Args& args);
int run_split_chords(const Args& args);
int run_prepare(const Args& args);

/// Thrown for a bad command line; main prints it with the usage and exits 2.
struct UsageError {
  std::string message;
};

}  // namespace vsdm::cli

namespace vsdm::cli {

struct CheckOptions {
  std::vector<std::vector<std::int32_t>> structures;  ///< --inner label sets
  bool require_ball = false;                          ///< not mappable -> invalid
  std::size_t max_ids = 20;                           ///< offender ids listed
  /// --quality: mean ratio, inversion margin and the float32 census
  /// (docs/quality.md); with model_path (--model), the map's figures
  /// against that model too (volume and area shares).
  bool quality = false;
  std::string model_path;
  unsigned threads = 0;                               ///< --threads: validation and census (0: every core)
};

struct CheckOutcome {
  int exit_code = kInternal;
  std::string verdict;  ///< one line, starts with CERTIFIED or NOT CERTIFIED
  std::string text;     ///< the human report
  std::string json;     ///< the JSON report
  bool valid = false;   ///< the mesh passed validation
  bool census_ran = false;
  Census census;        ///< the exact census of the file (when census_ran)
  std::string read_error;           ///< why the file cannot be read (exit kUnreadable)
  std::size_t read_error_line = 0;  ///< the line it names (0: the file as a whole)
};

/// Reads, validates and certifies one mesh file (the file, not a copy in
/// memory). Never throws for bad input: that is exit code kUnreadable.
CheckOutcome check_mesh_file(const std::string& path, const CheckOptions& options);
/// The same check of a mesh in memory (the Python module's vsdm.check of
/// arrays): `name` stands for the path in the reports, `sha256` for the
/// digest of the file (docs/python.md says of which bytes).
CheckOutcome check_mesh(const TetMesh& mesh, const std::string& name, const std::string& sha256,
                        const CheckOptions& options);

}  // namespace vsdm::cli
