// Times vsdm::read_mesh (io/mesh/mesh_io.h) on a jittered cube mesh of about a
// million tets written as MEDIT .mesh, VTK legacy .vtk and Gmsh 2.2 .msh:
// best of 3 reads each, from a file in a temporary folder. Every read is
// compared with the written mesh (points bitwise, tets, labels), so a fast
// but lossy reader fails the benchmark instead of winning it.
//
//   bench_io [n [jitter]]   n cells per axis (default 55: 998,250 tets),
//                           jitter in cells (default 0.3, as bench_census)
//
// Exit code 1 on a read error or a mismatch, 2 on a bad argument.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "io/common/file_util.h"
#include "io/mesh/gmsh_writer.h"
#include "io/mesh/medit_writer.h"
#include "io/mesh/mesh_io.h"
#include "io/mesh/vtk_legacy_writer.h"
#include "kernel/generate/cube_mesh.h"

namespace {

using Clock = std::chrono::steady_clock;

// The same mesh as bench_census; jittered coordinates have full 17-digit
// decimals, which is what real meshes cost to parse.
constexpr double kDefaultJitter = 0.3;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool same_mesh(const vsdm::TetMesh& a, const vsdm::TetMesh& b) {
  return a.points.size() == b.points.size() && a.tets == b.tets && a.labels == b.labels &&
         (a.points.empty() ||
          std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(vsdm::Point3)) == 0);
}

// Writes the text, reads it back kRuns times, prints one line. False on a mismatch.
bool bench_format(const std::filesystem::path& dir, const char* extension, const std::string& text,
                  double write_s, const vsdm::TetMesh& mesh) {
  constexpr int kRuns = 3;
  const std::string path = (dir / (std::string("cube") + extension)).string();
  vsdm::write_file_atomic(path, text);
  double best_s = 1e300;
  for (int run = 0; run < kRuns; ++run) {
    const auto t0 = Clock::now();
    const vsdm::TetMesh back = vsdm::read_mesh(path);
    best_s = std::min(best_s, seconds_since(t0));
    if (!same_mesh(mesh, back)) {
      std::fprintf(stderr, "bench_io: %s read back differs from the written mesh\n", extension);
      return false;
    }
  }
  const double mb = static_cast<double>(text.size()) / 1e6;
  std::printf("read %-5s: %.1f MB in %.3f s (%.1f MB/s), best of %d; written in %.3f s\n",
              extension, mb, best_s, mb / best_s, kRuns, write_s);
  std::filesystem::remove(path);
  return true;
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
      std::fprintf(stderr, "bench_io: n must be an integer in [1, 1000], got '%s'\n", argv[1]);
      return 2;
    }
    n = static_cast<int>(v);
  }
  if (argc == 3) {
    char* end = nullptr;
    jitter = std::strtod(argv[2], &end);
    if (end == argv[2] || *end != '\0' || !(jitter >= 0.0 && jitter < 0.5)) {
      std::fprintf(stderr, "bench_io: jitter must be a number in [0, 0.5), got '%s'\n", argv[2]);
      return 2;
    }
  }
  std::filesystem::path dir;
  int status = 0;
  try {
    vsdm::CubeMeshOptions options;
    options.n = n;
    options.jitter = jitter;
    options.seed = 1;
    // Labels vary so that a reader dropping them is caught.
    vsdm::TetMesh mesh = vsdm::make_cube_mesh(options);
    for (std::size_t t = 0; t < mesh.labels.size(); ++t)
      mesh.labels[t] = static_cast<std::int32_t>(1 + t % 7);
    std::printf("mesh: cube n=%d, jitter %g, %zu vertices, %zu tets\n", n, jitter, mesh.num_vertices(),
                mesh.num_tets());

    dir = std::filesystem::temp_directory_path() /
          ("vsdm-bench-io-" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::create_directories(dir);

    struct Format {
      const char* extension;
      std::string (*write)(const vsdm::TetMesh&);
    };
    const Format formats[] = {
        {".mesh", [](const vsdm::TetMesh& m) { return vsdm::write_medit_string(m); }},
        {".vtk", [](const vsdm::TetMesh& m) { return vsdm::write_vtk_legacy_string(m); }},
        {".msh", [](const vsdm::TetMesh& m) { return vsdm::write_gmsh22_string(m); }},
    };
    for (const Format& f : formats) {
      const auto t0 = Clock::now();
      const std::string text = f.write(mesh);
      const double write_s = seconds_since(t0);
      if (!bench_format(dir, f.extension, text, write_s, mesh)) status = 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_io: %s\n", e.what());
    status = 1;
  }
  if (!dir.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  return status;
}
