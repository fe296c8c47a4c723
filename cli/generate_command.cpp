// vsdm generate cube: a Kuhn-subdivided cube mesh for tests, demos and
// benchmarks, optionally with deliberately flipped tets.
#include <cstdio>

#include "cli/commands.h"
#include "cli/options.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "kernel/generate/cube_mesh.h"

namespace vsdm::cli {

int run_generate(const Args& args) {
  const Options o(args, command_spec("generate"));
  if (o.positional().size() != 2 || o.positional()[0] != "cube")
    throw UsageError{"generate takes a shape (cube) and an output file"};
  CubeMeshOptions c;
  c.n = static_cast<int>(o.int_value("n", 4, 1, 200));
  c.size = o.double_value("size", 1.0, 1e-300, 1e300);
  c.jitter = o.double_value("jitter", 0.0, 0.0, 1.0);
  c.seed = static_cast<std::uint64_t>(o.int_value("seed", 1, 0, INT64_MAX));
  c.label = static_cast<std::int32_t>(o.int_value("label", 1, INT32_MIN, INT32_MAX));
  TetMesh mesh = make_cube_mesh(c);
  for (const std::string& f : o.values("flip")) {
    const Options one({"--flip", f}, command_spec("generate"));
    const auto t = one.int_value("flip", 0, 0, static_cast<std::int64_t>(mesh.tets.size()) - 1);
    flip_tet(mesh, static_cast<std::size_t>(t));
  }
  WriteOptions wo;
  wo.vtu_binary = !o.flag("ascii");
  const std::string& out = o.positional()[1];
  try {
    write_mesh(out, mesh, {}, wo);
  } catch (const ParseError& e) {
    throw UsageError{e.what()};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsdm generate: %s\n", e.what());
    return kOutputError;
  }
  std::printf("wrote %s (%zu vertices, %zu tets)\n", out.c_str(), mesh.points.size(), mesh.tets.size());
  return kOk;
}

}  // namespace vsdm::cli
