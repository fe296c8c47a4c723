// Untangling throughput: a Kuhn cube whose interior vertices are jittered
// until several percent of its tets are inverted, boundary fixed, then
// Correction method 1 (mapping/volume/correction.h). Reports the inverted share
// before, the time, rounds, moves, kernel statistics and the result.
//
//   bench_untangle [n [jitter [seed]]]     default 26 0.7 1 (105,456 tets)
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "kernel/exact/census.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/volume/correction.h"

int main(int argc, char** argv) {
  vsdm::CubeMeshOptions o;
  o.n = argc > 1 ? std::atoi(argv[1]) : 26;
  o.jitter = argc > 2 ? std::atof(argv[2]) : 0.7;
  o.seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  vsdm::CorrectionOptions opt;
  opt.fixed.assign(m.points.size(), 0);
  for (std::size_t v = 0; v < m.points.size(); ++v) opt.fixed[v] = topo.on_boundary(static_cast<std::int32_t>(v));
  const vsdm::Census before = vsdm::exact_census(m);
  std::printf("mesh: cube n=%d, jitter %.2f, seed %llu: %zu vertices, %zu tets\n", o.n, o.jitter,
              static_cast<unsigned long long>(o.seed), m.points.size(), m.tets.size());
  std::printf("before: %zu negative, %zu zero (%.2f%% of tets)\n", before.negative, before.zero,
              100.0 * static_cast<double>(before.negative + before.zero) / static_cast<double>(m.tets.size()));
  const vsdm::CorrectionReport r = vsdm::correct_inversions(m, opt);
  const vsdm::KernelStats& k = r.kernel;
  std::printf("untangle: %.3f s, %zu rounds, %zu vertex moves, %zu neighbour moves, %zu least-violating moves, %zu regions, %zu undone\n",
              r.seconds, r.rounds, r.vertex_moves, r.neighbour_moves, r.improving_moves, r.region_moves, r.undone_moves);
  std::printf("kernels: %zu analysed (%zu hint, %zu fast path, %zu exact LP; %zu interior, %zu thin, %zu flat, %zu empty)\n",
              k.calls, k.hint_accepted, k.fast_path, k.exact_lp, k.interior, k.thin, k.flat, k.empty);
  std::printf("after: %zu negative, %zu zero: %s\n", r.after.negative, r.after.zero,
              r.success() ? "every tet positive" : "NOT all positive");
  for (const vsdm::StuckCluster& c : r.stuck)
    std::printf("  stuck cluster: %zu tets, %zu free vertices (%zu empty, %zu flat, %zu thin kernels), %zu all-fixed tets\n",
                c.tets.size(), c.free_vertices, c.kernel_empty, c.kernel_flat, c.kernel_thin, c.tets_all_fixed);
  return r.success() ? 0 : 1;
}
