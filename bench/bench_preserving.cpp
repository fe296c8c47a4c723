// The preserving map of steps v4/v8 (mapping/volume/preserving_map.h,
// Eqs. 7-10) alone, from the states the pipeline hands it: the model is
// mapped once by run_vsdm (defaults, onto the unit sphere holding an
// automatic ellipsoid per structure label), the positions after v3 and
// after v7 are kept, and then v4 (OMS fixed, from after v3) and v8 (OMS and
// IMS fixed, from after v7) run again with each search and thread count
// asked for, every run from the same state. Prints the seconds, trials,
// E_v and the Table 1 figures r_angle / r_vol after each run, so that a
// change to the search can be judged on the same start (the whole pipeline
// mixes in v5-v7, whose result depends on where v4 left the vertices).
//
//   bench_preserving MODEL [--inner L]... [--sweeps N] [--threads T]... [--search gradient|pattern]...
//                    [--attempts N] [--states DIR]
//
// Defaults: no inner structure, 12 sweeps, threads 1, both searches, the
// pipeline's 3 attempts of v5-v7. --states DIR keeps the aligned model and
// the two start states in DIR (aligned.mesh, after_v3.mesh, after_v7.mesh,
// exact round trip) and reads them from there when they exist, so that a
// large model is mapped once. Exit 1 when a run leaves a non-positive tet,
// 2 on bad arguments.

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/mesh/mesh_io.h"
#include "kernel/exact/census.h"
#include "kernel/mesh/topology.h"
#include "mapping/metrics/volume_distortion.h"
#include "mapping/pipeline/vsdm_pipeline.h"
#include "mapping/volume/preserving_map.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU seconds of the process so far, every thread (the wall clock says
// little on a shared machine).
double cpu_seconds() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_preserving MODEL [--inner L]... [--sweeps N] [--threads T]... "
               "[--search gradient|pattern]...\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string model_path = argv[1];
  std::vector<std::int32_t> inner;
  std::size_t sweeps = 12, attempts = 3;
  std::string states;
  std::vector<unsigned> threads;
  std::vector<vsdm::PreservingSearch> searches;



  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    const char* v = argv[++i];
    if (a == "--inner") inner.push_back(std::atoi(v));
    else if (a == "--sweeps") sweeps = std::strtoul(v, nullptr, 10);
    else if (a == "--threads") threads.push_back(static_cast<unsigned>(std::strtoul(v, nullptr, 10)));
    else if (a == "--attempts") attempts = std::strtoul(v, nullptr, 10);
    else if (a == "--states") states = v;
    else if (a == "--search" && std::strcmp(v, "gradient") == 0) searches.push_back(vsdm::PreservingSearch::Gradient);
    else if (a == "--search" && std::strcmp(v, "pattern") == 0) searches.push_back(vsdm::PreservingSearch::Pattern);
    else return usage();
  }
  if (threads.empty()) threads.push_back(1);



  if (searches.empty()) searches = {vsdm::PreservingSearch::Pattern, vsdm::PreservingSearch::Gradient};

  const vsdm::TetMesh model = vsdm::read_mesh(model_path);
  vsdm::VolumeTargetSpec target;
  target.outer.axes = {1, 1, 1};
  for (const std::int32_t l : inner) {
    vsdm::InnerTargetSpec s;
    s.labels = {l};
    target.inner.push_back(s);
  }
  vsdm::TetMesh after_v3, after_v7, aligned;
  const std::string saved = states.empty() ? std::string() : states + "/after_v7.mesh";
  if (!saved.empty() && std::filesystem::exists(saved)) {
    aligned = vsdm::read_mesh(states + "/aligned.mesh");
    after_v3 = vsdm::read_mesh(states + "/after_v3.mesh");
    after_v7 = vsdm::read_mesh(saved);
    std::printf("model %s: %zu vertices, %zu tets; states read from %s\n", model_path.c_str(), model.points.size(),
                model.tets.size(), states.c_str());
  } else {
    vsdm::VsdmOptions options;
    options.preserving_search = vsdm::PreservingSearch::Pattern;
    options.inner_attempts = attempts;
    options.on_stage = [&](const vsdm::VsdmStage& st, const vsdm::TetMesh& m) {
      if (st.name == "v3") after_v3 = m;
      if (st.name == "v7") after_v7 = m;  // the last v7 is the one v8 starts from
    };
    auto t0 = std::chrono::steady_clock::now();
    const vsdm::VsdmResult r = vsdm::run_vsdm(model, target, options);
    std::printf("model %s: %zu vertices, %zu tets; pipeline %.1f s on %u threads\n", model_path.c_str(),
                model.points.size(), model.tets.size(), seconds_since(t0), r.threads);
    if (target.inner.empty()) after_v7 = r.mapped;  // no v5-v7: v8 starts where v4 ended
    aligned = model;
    for (vsdm::Point3& p : aligned.points) p = r.alignment.apply(p);
    if (!states.empty()) {
      std::filesystem::create_directories(states);
      vsdm::write_mesh(states + "/aligned.mesh", aligned);
      vsdm::write_mesh(states + "/after_v3.mesh", after_v3);
      vsdm::write_mesh(saved, after_v7);
    }
  }
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(model);
  std::vector<std::vector<std::int32_t>> structures;
  for (const vsdm::InnerTargetSpec& in : target.inner) structures.push_back(in.labels);
  const vsdm::VertexClasses classes = vsdm::classify_vertices(model, topo, structures);
  std::vector<std::uint8_t> oms(model.points.size(), 0), constrained(model.points.size(), 0);
  for (std::size_t v = 0; v < model.points.size(); ++v) {
    oms[v] = classes.cls[v] == vsdm::VertexClass::Oms;
    constrained[v] = classes.cls[v] != vsdm::VertexClass::Inner;
  }

  std::printf("%-4s %-8s %7s %8s %8s %9s %10s %9s %9s %10s %10s %10s\n", "step", "search", "threads", "seconds", "cpu s", "moves", "trials",
              "E_v", "-> E_v", "r_angle %", "r_vol %", "min vol");
  bool all_positive = true;
  for (const char* step : {"v4", "v8"}) {
    const bool v4 = std::strcmp(step, "v4") == 0;
    const vsdm::TetMesh& start = v4 ? after_v3 : after_v7;
    const vsdm::VolumeDistortion before = vsdm::volume_distortion(aligned, start, 0);
    std::printf("%-4s %-8s %7s %8s %8s %9s %10s %9s %9s %10.2f %10.2f\n", step, "(start)", "", "", "", "", "", "", "",
                before.r_angle,
                before.r_vol);
    for (const vsdm::PreservingSearch search : searches)
      for (const unsigned t : threads) {
        vsdm::TetMesh m = start;
        vsdm::PreservingOptions po;
        po.fixed = v4 ? oms : constrained;
        po.seed = vsdm::VsdmOptions().seed + (v4 ? 4 : 8);
        po.max_sweeps = sweeps;
        po.search = search;
        po.threads = t;
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        const vsdm::PreservingReport pr = vsdm::preserve_angles_volumes(m, aligned, topo, po);
        const double s = seconds_since(t0), cpu = cpu_seconds() - c0;
        const vsdm::VolumeDistortion after = vsdm::volume_distortion(aligned, m, 0);
        const vsdm::Census c = vsdm::exact_census(m);
        all_positive = all_positive && c.all_positive();
        std::printf("%-4s %-8s %7u %8.2f %8.2f %9zu %10zu %9.5f %9.5f %10.2f %10.2f %10.3g%s\n", step,
                    search == vsdm::PreservingSearch::Gradient ? "gradient" : "pattern", pr.threads, s, cpu, pr.moves, pr.trials,
                    pr.energy_before, pr.energy_after, after.r_angle, after.r_vol, c.min_abs_volume,
                    c.all_positive() ? "" : "  NOT ALL POSITIVE");
      }
  }
  return all_positive ? 0 : 1;
}
