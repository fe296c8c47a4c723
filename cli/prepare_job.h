#pragma once
// What vsdm prepare and the Python module's vsdm.prepare (docs/python.md)
// share, so that both run the same job and say the same: the job read from
// the command line (the module passes its keyword arguments as these
// options, so both check them alike, with the same messages), and the job
// itself, which returns its reports instead of printing them.
// Implemented in prepare_command.cpp.

#include <cstddef>
#include <optional>
#include <string>

#include "cli/options.h"
#include "kernel/repair/prepare.h"

namespace vsdm::cli {

struct PrepareJob {
  std::string in, out;                ///< the input and output mesh files
  PrepareOptions options;             ///< --inner, --max-relabel-share, --chords (progress: the job's)
  std::string chords = "both";        ///< --chords as given (the report's options.chords)
  std::size_t max_ids = 20;           ///< --max-ids: relabelled tets listed on the terminal
  bool quiet = false;                 ///< --quiet: no progress lines, the verdict only
  std::optional<std::string> report;  ///< --report
};

/// The job of `vsdm prepare IN OUT [options]`; UsageError for a bad command
/// line (a label given twice, a value out of range, an output or report
/// over the input).
PrepareJob prepare_job(const Options& o);

struct PrepareOutcome {
  int exit_code = 6;                ///< vsdm prepare's exit status (docs/prepare.md)
  std::string verdict;              ///< one line: MAPPABLE ..., NOT WRITTEN: ...
  std::string text;                 ///< the terminal report
  std::string json;                 ///< the JSON report
  std::string read_error;           ///< why IN cannot be read (exit 4)
  std::size_t read_error_line = 0;  ///< the line it names (0: the file as a whole)
};

/// Runs the job: progress lines on stderr unless job.quiet; OUT written
/// (then read back and certified) only when no step refused
/// (docs/prepare.md). Prints nothing else and writes no report: the caller
/// does (run_prepare prints as the tool does).
PrepareOutcome run_prepare_job(const PrepareJob& job);

}  // namespace vsdm::cli
