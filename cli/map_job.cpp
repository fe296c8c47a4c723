#include "cli/map_job.h"

#include <chrono>
#include <cstdint>
#include <memory>

#include "kernel/mesh/topology.h"
#include "mapping/certificate/map_certificate.h"
#include "mapping/metrics/map_quality.h"

namespace vsdm::cli {

namespace {

// The options of vsdm map that name its files; the others are its settings.
bool names_a_file(const std::string& key) {
  return key == "target" || key == "output" || key == "report" || key == "vtu";
}

std::vector<std::string> setting_keys(bool flags) {
  std::vector<std::string> keys;
  for (const OptionSpec& o : command_spec("map").options)
    if (!names_a_file(o.name) && (o.value == nullptr) == flags) keys.push_back(o.name);
  return keys;
}

}  // namespace

const std::vector<std::string>& map_setting_values() {
  static const std::vector<std::string> keys = setting_keys(false);
  return keys;
}

const std::vector<std::string>& map_setting_flags() {
  static const std::vector<std::string> keys = setting_keys(true);
  return keys;
}

MapSettings map_settings(const Options& o) {
  MapSettings s;
  VsdmOptions& opt = s.pipeline;
  opt.seed = static_cast<std::uint64_t>(o.int_value("seed", 1, 0, INT64_MAX));
  opt.threads = static_cast<unsigned>(o.int_value("threads", 0, 0, 256));
  opt.mu_v = o.double_value("mu-v", 0.5, 0.0, 1.0);
  opt.fill = o.double_value("fill", opt.fill, 0.05, 1.0);
  opt.preserving_sweeps =
      static_cast<std::size_t>(o.int_value("sweeps", static_cast<std::int64_t>(opt.preserving_sweeps), 0, 100000));
  opt.inner_margin = o.double_value("inner-margin", opt.inner_margin, 0.0, 0.5);
  opt.inner_shell_fit = !o.flag("no-shell-fit");
  opt.side_check = !o.flag("no-side-check");
  opt.global_untangle = !o.flag("no-untangle");
  opt.inner_attempts = static_cast<std::size_t>(
      o.int_value("inner-attempts", static_cast<std::int64_t>(opt.inner_attempts), 1, 100));
  opt.final_corrections = static_cast<std::size_t>(
      o.int_value("final-corrections", static_cast<std::int64_t>(opt.final_corrections), 0, 100));
  opt.quality_passes = static_cast<std::size_t>(
      o.int_value("quality-passes", static_cast<std::int64_t>(opt.quality_passes), 0, 100000));
  opt.quality_goal = o.double_value("quality-goal", opt.quality_goal, 1.0, 1000.0);
  if (const auto search = o.value("search")) {
    if (*search == "gradient") opt.preserving_search = PreservingSearch::Gradient;
    else if (*search == "pattern") opt.preserving_search = PreservingSearch::Pattern;
    else throw UsageError{"--search expects gradient or pattern, found " + *search};
  }
  s.max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
  s.quiet = o.flag("quiet");
  return s;
}

void certify_map(const TetMesh& model, const TetMesh& mapped, const VsdmResult& result, MapRun& run) {
  run.same_connectivity = mapped.tets == model.tets && mapped.labels == model.labels &&
                          mapped.points.size() == model.points.size();
  const auto t0 = std::chrono::steady_clock::now();
  const MeshTopology topo = MeshTopology::build(mapped);
  const std::unique_ptr<TargetSurface> outer = make_outer_target(run.spec);
  std::vector<EllipsoidTarget> inner_targets;
  for (const EllipsoidPose& p : result.inner_targets) inner_targets.push_back(make_ellipsoid_target(p));
  std::vector<InnerStructure> structures;
  for (std::size_t k = 0; k < inner_targets.size(); ++k)
    structures.push_back({run.spec.inner[k].labels, label_set_surface(mapped, topo, run.spec.inner[k].labels),
                          &inner_targets[k]});
  run.certificate = certify_volume_map(mapped, topo, *outer, structures);
  run.certify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.certified = run.certificate.certified() && run.same_connectivity;

  // Quality against the model (docs/quality.md): figures, not part of the
  // certificate.
  std::vector<SurfaceInput> surfaces{{"OMS", topo.boundary_triangles()}};
  for (std::size_t k = 0; k < structures.size(); ++k)
    surfaces.push_back({"IMS " + std::to_string(k + 1), structures[k].triangles});
  if (run.same_connectivity) run.quality = map_quality(model, mapped, surfaces, QualityFloors{}, 10, result.threads);
}

}  // namespace vsdm::cli
