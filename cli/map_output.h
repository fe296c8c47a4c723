#pragma once
// The report of vsdm map: the stage table, the paper's Table 1, the
// certificate, as terminal text and as JSON, and the per-tet fields of the
// .vtu. Implemented in map_output.cpp.

#include <string>
#include <utility>
#include <vector>

#include "io/mesh/mesh_io.h"
#include "mapping/certificate/map_certificate.h"
#include "mapping/metrics/map_quality.h"
#include "mapping/pipeline/vsdm_pipeline.h"

namespace vsdm::cli {

/// One run of vsdm map, as the report needs it.
struct MapRun {
  std::string model_path, target_path, out_path;
  std::string model_sha256, model_format, out_sha256;
  std::vector<std::pair<std::string, std::string>> target_files;  ///< path, SHA-256
  std::vector<std::string> target_notes;
  VolumeTargetSpec spec;
  VsdmOptions options;
  std::size_t max_ids = 20;
  VolumeMapCertificate certificate;  ///< of the file read back
  /// What was certified, for the reports: vsdm map certifies the file read
  /// back, the Python module the arrays it returns.
  std::string certified_what = "the file read back";
  bool same_connectivity = false;    ///< the file has the model's tets, labels and vertex count
  MapQuality quality;                ///< of the file read back, against the model (docs/quality.md)
  std::string vtu_path;              ///< --vtu, when written (Float64 points)
  bool certified = false;
  double read_seconds = 0, write_seconds = 0, certify_seconds = 0, seconds = 0, peak_mib = 0;
  /// One line starting with CERTIFIED or NOT CERTIFIED.
  std::string verdict() const;
};

/// The terminal report: inputs, alignment, one line per step, Table 1,
/// the certificate and the verdict.
std::string map_text(const MapRun& run, const VsdmResult& result);
/// The JSON report (tool, version, inputs with SHA-256, options, seed,
/// stages, Table 1, certificate, output SHA-256, verdict, exit code).
std::string map_json(const MapRun& run, const VsdmResult& result, int exit_code);
/// Per-tet e_angle, e_vol (after v8), label, mean_ratio, volume_share and
/// inversion_margin, per-vertex class.
MeshFields map_fields(const VsdmResult& result, const MapQuality& quality);

}  // namespace vsdm::cli
