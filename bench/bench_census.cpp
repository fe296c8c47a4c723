// Times the exact census (kernel/exact/census.h) on a jittered cube mesh of about a
// million tets: best of 5 runs, one thread. The jitter makes some tets invert,
// so the census also fills its list of offending ids.
//
//   bench_census [n [jitter]]   n cells per axis (default 55: 998,250 tets),
//                               jitter in cells (default 0.3)
//
// Exit code 1 when the runs disagree with each other (the census must be
// deterministic), 2 on a bad argument.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "kernel/exact/census.h"
#include "kernel/generate/cube_mesh.h"

namespace {

// Measured on n = 55, seed 1: jitter 0.2 inverts no tet of the Kuhn cube
// (cube_mesh.h's "above about 0.15" is optimistic), 0.25 inverts 23 and 0.3
// inverts 526, so 0.3 is the smallest round value that exercises the
// negative path noticeably.
constexpr double kDefaultJitter = 0.3;

bool same_census(const vsdm::Census& a, const vsdm::Census& b) {
  return a.positive == b.positive && a.zero == b.zero && a.negative == b.negative &&
         a.zero_ids == b.zero_ids && a.negative_ids == b.negative_ids;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 55;
  double jitter = kDefaultJitter;
  if (argc > 3) {
    std::fprintf(stderr, "usage: %s [n [jitter]]\n", argv[0]);
    return 2;
  }
  if (argc >= 2) {
    char* end = nullptr;
    const long v = std::strtol(argv[1], &end, 10);
    if (end == argv[1] || *end != '\0' || v < 1 || v > 1000) {
      std::fprintf(stderr, "bench_census: n must be an integer in [1, 1000], got '%s'\n", argv[1]);
      return 2;
    }
    n = static_cast<int>(v);
  }
  if (argc == 3) {
    char* end = nullptr;
    jitter = std::strtod(argv[2], &end);
    if (end == argv[2] || *end != '\0' || !(jitter >= 0.0 && jitter < 0.5)) {
      std::fprintf(stderr, "bench_census: jitter must be a number in [0, 0.5), got '%s'\n", argv[2]);
      return 2;
    }
  }
  try {
    vsdm::CubeMeshOptions options;
    options.n = n;
    options.jitter = jitter;
    options.seed = 1;
    const vsdm::TetMesh mesh = vsdm::make_cube_mesh(options);
    std::printf("mesh: cube n=%d, jitter %g, %zu vertices, %zu tets\n", n, jitter, mesh.num_vertices(),
                mesh.num_tets());

    constexpr int kRuns = 5;
    using Clock = std::chrono::steady_clock;
    double best_s = 1e300;
    vsdm::Census first;
    for (int run = 0; run < kRuns; ++run) {
      const auto t0 = Clock::now();
      vsdm::Census c = vsdm::exact_census(mesh);
      const auto t1 = Clock::now();
      best_s = std::min(best_s, std::chrono::duration<double>(t1 - t0).count());
      if (run == 0) {
        first = std::move(c);
      } else if (!same_census(first, c)) {
        std::fprintf(stderr, "bench_census: run %d disagrees with run 0\n", run);
        return 1;
      }
    }
    const double tets = static_cast<double>(mesh.num_tets());
    std::printf("census: %zu tets in %.1f ms (%.1f Mtets/s), best of %d\n", mesh.num_tets(),
                best_s * 1e3, tets / best_s / 1e6, kRuns);
    std::printf("counts: %zu positive, %zu zero, %zu negative\n", first.positive, first.zero,
                first.negative);
    if (first.total() != mesh.num_tets()) {
      std::fprintf(stderr, "bench_census: census counted %zu of %zu tets\n", first.total(),
                   mesh.num_tets());
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_census: %s\n", e.what());
    return 1;
  }
  return 0;
}
