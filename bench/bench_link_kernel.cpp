// Star-shapedness and a kernel point per vertex (kernel/link/link_kernel.h), on
// the links of the interior vertices of a mesh: microseconds per vertex for
// the fast path (kernel polytope in binary64 + exact check of its centroid)
// and for the exact fallback (the exact LP), and how often the fallback ran.
//
//   bench_link_kernel [MESH]         a mesh file (e.g. from vsdm mesh-image)
//   bench_link_kernel --cube N J     a Kuhn cube, n = N, jitter J (default 30 0.3)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/link/exact_lp.h"
#include "kernel/link/link_kernel.h"
#include "kernel/mesh/topology.h"

int main(int argc, char** argv) {
  vsdm::TetMesh m;
  std::string name;
  if (argc > 1 && std::strcmp(argv[1], "--cube") != 0) {
    try {
      m = vsdm::read_mesh(argv[1]);
    } catch (const vsdm::ParseError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    name = argv[1];
  } else {
    vsdm::CubeMeshOptions o;
    o.n = argc > 2 ? std::atoi(argv[2]) : 30;
    o.jitter = argc > 3 ? std::atof(argv[3]) : 0.3;
    m = vsdm::make_cube_mesh(o);
    name = "cube n=" + std::to_string(o.n) + " jitter " + std::to_string(o.jitter);
  }
  const vsdm::MeshTopology topo = vsdm::MeshTopology::build(m);
  std::vector<std::int32_t> inner;
  for (std::int32_t v = 0; v < static_cast<std::int32_t>(m.points.size()); ++v)
    if (!topo.on_boundary(v) && !topo.one_ball(v).empty()) inner.push_back(v);
  std::vector<std::vector<vsdm::HalfSpace3>> links;
  std::vector<vsdm::Box3> boxes;
  std::size_t faces = 0;
  for (std::int32_t v : inner) {
    links.push_back(vsdm::link_halfspaces(m, topo, v));
    boxes.push_back(vsdm::link_box(m, topo, v));
    faces += links.back().size();
  }
  std::printf("mesh: %s: %zu vertices, %zu tets, %zu interior vertices, %.1f link faces each\n", name.c_str(),
              m.points.size(), m.tets.size(), inner.size(), static_cast<double>(faces) / static_cast<double>(inner.size()));
  using clock = std::chrono::steady_clock;

  // The whole decision as the untangler runs it (no hint, so the fast path
  // must find a point by itself; the exact LP runs where it fails).
  vsdm::KernelStats st;
  auto t0 = clock::now();
  for (std::size_t i = 0; i < links.size(); ++i) vsdm::analyze_kernel(links[i], boxes[i], {}, &st);
  const double full = std::chrono::duration<double, std::micro>(clock::now() - t0).count();
  std::printf("analyze_kernel: %.2f us per vertex (%zu vertices): %zu by the fast path, %zu exact LP fallbacks "
              "(%.2f%%); %zu interior, %zu thin, %zu flat, %zu empty\n",
              full / static_cast<double>(links.size()), links.size(), st.fast_path, st.exact_lp,
              100.0 * static_cast<double>(st.exact_lp) / static_cast<double>(links.size()), st.interior, st.thin, st.flat,
              st.empty);

  // The exact fallback alone, on every vertex (or the first 5000).
  const std::size_t n_exact = std::min<std::size_t>(links.size(), 5000);
  std::size_t positive = 0;
  t0 = clock::now();
  for (std::size_t i = 0; i < n_exact; ++i) positive += vsdm::exact_kernel_lp(links[i], boxes[i]).t_sign == vsdm::Sign::Positive;
  const double exact = std::chrono::duration<double, std::micro>(clock::now() - t0).count();
  std::printf("exact_kernel_lp: %.1f us per vertex (%zu vertices, %zu with interior)\n", exact / static_cast<double>(n_exact),
              n_exact, positive);

  // Star-shapedness of the current position only (the shortcut of DESIGN:
  // v inside every link half-space iff its ball is positive).
  std::size_t star = 0;
  t0 = clock::now();
  for (std::size_t i = 0; i < links.size(); ++i) star += vsdm::min_side(links[i], m.points[inner[i]]) == vsdm::Sign::Positive;
  const double here = std::chrono::duration<double, std::micro>(clock::now() - t0).count();
  std::printf("min_side at the vertex: %.3f us per vertex (%zu inside their kernel)\n", here / static_cast<double>(links.size()),
              star);
  return 0;
}
