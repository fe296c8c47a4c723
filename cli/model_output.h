#pragma once
// What vsdm mesh-image and vsdm phantom share: progress lines on stderr and
// the end of the job, which writes the model, certifies the file and says
// whether it is mappable to a ball. Implemented in mesh_image_command.cpp.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/json/json_writer.h"
#include "kernel/repair/chords.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm::cli {

/// "vsdm <command>: [  12.3 s,  812 MB] <stage>" on stderr (time since the
/// start, peak resident memory so far); silent when quiet.
class Progress {
 public:
  Progress(std::string command, bool quiet);
  void operator()(const std::string& stage) const;
  double seconds() const;

 private:
  std::string command_;
  bool quiet_;
  std::chrono::steady_clock::time_point start_;
};

/// Peak resident memory of this process so far, in MiB.
double peak_rss_mib();

struct ModelOutcome {
  int exit_code = 6;
  std::string verdict;
  std::string text;  ///< human lines (output, mesh, topology, ..., census)
  double write_ms = 0, validate_ms = 0, census_ms = 0;
};

/// The end of both commands: the exact census of the mesh in memory (a
/// negative or flat tet here is a bug: nothing is written, exit 1), then an
/// atomic write to path, then the file is read back (every readable format)
/// and validated with the structures, and the census runs on the doubles
/// read. Adds "output", "validation", "topology" and "census" members to j.
/// Exit 0: valid, certified and mappable to a ball; 3: written but not
/// mappable (the obstacles are listed); 5: cannot be written.
ModelOutcome finish_model(const TetMesh& mesh, const std::string& path,
                          const std::vector<std::vector<std::int32_t>>& structures, std::size_t max_ids,
                          JsonWriter& j, const Progress& progress);

/// Prints the report (or only the verdict when quiet), writes the JSON
/// report atomically when asked, and returns the exit code (kOutputError
/// when the report cannot be written). command names the command in messages.
int emit_model_report(const char* command, const std::string& text, const ModelOutcome& r, bool quiet,
                      const std::optional<std::string>& report, const std::string& json);

/// UsageError when the output mesh or the report would overwrite the input
/// mesh (any of its files), the report is the output, or the output's
/// format is unknown. Implemented in split_chords_command.cpp.
void check_mesh_paths(const std::string& in, const std::string& out, const std::optional<std::string>& report);

/// --chords both|outer (UsageError otherwise; "none" is the caller's).
ChordSides parse_chord_sides(const std::string& s);
/// --chords of mesh-image and phantom: both (the default), outer, or none
/// (nullopt: no splits). Both and outer split the outer boundary's chords
/// too (as vsdm prepare does): a tet with four boundary vertices has no free
/// vertex and goes flat on the sphere.
std::optional<ChordSplitOptions> parse_chords_option(const std::optional<std::string>& value);

/// Splits the chords of the structures (kernel/repair/chords.h) before a
/// mesh is written: the report lines ("  chords     ...") and a "chords"
/// member of j. Implemented in split_chords_command.cpp.
std::string split_chords_for_output(TetMesh& mesh, const std::vector<std::vector<std::int32_t>>& structures,
                                    const ChordSplitOptions& options, JsonWriter& j, const Progress& progress);
/// The report lines and the "chords" member of j for splits already made
/// (ms: their time).
std::string chord_report(const ChordSplitResult& r, const std::vector<std::vector<std::int32_t>>& structures,
                         const ChordSplitOptions& options, double ms, JsonWriter& j);

}  // namespace vsdm::cli
