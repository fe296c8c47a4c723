#pragma once
// What vsdm map and the Python module's vsdm.map (docs/python.md) share, so
// that both run the same job and say the same: the settings of a run, read
// as command-line options (the module passes its keyword arguments as these
// options, so both check them alike, with the same messages), and the
// certificate of a mapped mesh. Implemented in map_job.cpp.

#include <string>
#include <vector>

#include "cli/map_output.h"
#include "cli/options.h"
#include "kernel/mesh/tet_mesh.h"
#include "mapping/pipeline/vsdm_pipeline.h"

namespace vsdm::cli {

/// The options of a run besides its files (--seed, --threads, --mu-v,
/// --quality-passes, --search, ..., --quiet): those of vsdm map's spec
/// (cli/command_specs.cpp) but --target, --output, --report and --vtu.
const std::vector<std::string>& map_setting_values();
const std::vector<std::string>& map_setting_flags();

struct MapSettings {
  VsdmOptions pipeline;     ///< everything but progress and on_stage
  std::size_t max_ids = 20; ///< offender ids listed in the reports
  bool quiet = false;       ///< no progress lines, the verdict only
};

/// The settings, with vsdm map's defaults and ranges (docs/cli.md);
/// UsageError naming the option and its range otherwise.
MapSettings map_settings(const Options& o);

/// Certifies `mapped` as the map of `model` onto the target volume of
/// run.spec with the inner targets the pipeline placed: the exact census of
/// every tet, every surface vertex on its target, the boundary and each
/// structure mapped bijectively, each structure inside its own target and
/// outside the others (mapping/certificate/map_certificate.h). Certify what
/// the user gets: vsdm map passes the file it read back, the Python module
/// the doubles it returns. Fills run.certificate, run.same_connectivity,
/// run.certified and run.certify_seconds, then run.quality (the map's
/// quality figures against the model, docs/quality.md).
void certify_map(const TetMesh& model, const TetMesh& mapped, const VsdmResult& result, MapRun& run);

}  // namespace vsdm::cli
