// Times vSDM (mapping/pipeline/vsdm_pipeline.h, steps v1-v8) end to end on the
// built-in phantom as `vsdm phantom` writes it (Mesh_3, then the chord
// splits of kernel/repair/chords.h), mapped onto the unit sphere holding two
// automatic ellipsoids: the seconds and the exact census after every step,
// the paper's Table 1, the whole time and the peak memory. The issue's
// target at paper scale (about 150k vertices, 900k tets) is 5 minutes and
// 4 GiB on the 2-core machine.
//
//   bench_vsdm [tets [seed]]   about this many tets (default 900000), phantom seed (1)
//
// Exit code 1 when a tet is left non-positive, 2 on a bad argument.

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/organ/phantom.h"
#include "kernel/repair/chords.h"
#include "mapping/pipeline/vsdm_pipeline.h"

namespace {

double peak_mib() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  vsdm::PhantomOptions po;
  po.target_tets = 900000;
  if (argc > 1) po.target_tets = std::strtoul(argv[1], nullptr, 10);
  if (argc > 2) po.seed = std::strtoull(argv[2], nullptr, 10);
  if (po.target_tets < 2000 || po.target_tets > 5000000) {
    std::fprintf(stderr, "usage: bench_vsdm [tets (2000..5000000) [seed]]\n");
    return 2;
  }
  auto t0 = std::chrono::steady_clock::now();
  vsdm::TetMesh model = vsdm::make_phantom(po);
  const double mesh_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const std::vector<std::vector<std::int32_t>> structures{{vsdm::kPhantomLeftPutamen}, {vsdm::kPhantomRightPutamen}};
  const vsdm::ChordSplitResult cs = vsdm::split_chords(model, structures, vsdm::ChordSides::Both);
  const double split_s = seconds_since(t0);
  std::printf("phantom: seed %llu, %zu vertices, %zu tets (Mesh_3 %.1f s; %zu chords and %zu faces split, %.2f s)\n",
              static_cast<unsigned long long>(po.seed), model.points.size(), model.tets.size(), mesh_s, cs.split,
              cs.faces_split, split_s);

  vsdm::VolumeTargetSpec target;
  target.sphere = true;
  target.outer.centre = {0, 0, 0};
  target.outer.axes = {1, 1, 1};
  for (const auto& s : structures) {
    vsdm::InnerTargetSpec in;
    in.labels = s;
    target.inner.push_back(in);
  }
  const vsdm::VsdmOptions options;  // the defaults of vsdm map
  t0 = std::chrono::steady_clock::now();
  const vsdm::VsdmResult r = vsdm::run_vsdm(model, target, options);
  const double map_s = seconds_since(t0);

  std::printf("%-6s %12s %9s\n", "step", "non-positive", "seconds");
  for (const vsdm::VsdmStage& st : r.stages)
    std::printf("%-6s %12zu %9.2f\n", st.name.c_str(), st.census.zero + st.census.negative, st.seconds);
  std::printf("Table 1: IT %zu; e_d", r.table.inverted);
  for (const vsdm::SurfaceDistance& d : r.table.e_d) std::printf(" %.4g", d.e_d);
  std::printf(" (model units); r_angle %.1f -> %.1f %%, r_vol %.1f -> %.1f %%\n", r.table.before_v8.r_angle,
              r.table.after_v8.r_angle, r.table.before_v8.r_vol, r.table.after_v8.r_vol);
  std::printf("vsdm: %.1f s, peak memory %.0f MiB (target: 300 s, 4096 MiB at paper scale)\n", map_s, peak_mib());
  return r.all_positive ? 0 : 1;
}
