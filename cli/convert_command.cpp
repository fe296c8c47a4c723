// vsdm convert: between the mesh formats, optionally undoing a consistent
// mirror (every tet negative) found by the exact census.
#include <cstdio>

#include "cli/commands.h"
#include "cli/options.h"
#include "io/common/file_util.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "kernel/exact/census.h"
#include "kernel/repair/reorient.h"
#include "kernel/mesh/validation.h"

namespace vsdm::cli {
int run_convert(const Args& args) {
  const Options o(args, command_spec("convert"));
  if (o.positional().size() != 2) throw UsageError{"convert takes an input and an output file"};
  const std::string& in = o.positional()[0];
  const std::string& out = o.positional()[1];
  const std::vector<std::string> in_files = mesh_files(in), out_files = mesh_files(out);
  for (const std::string& a : in_files)
    for (const std::string& b : out_files)
      if (a == b || same_file(a, b)) throw UsageError{"the output " + b + " would overwrite the input"};

  TetMesh mesh;
  ReadInfo info;
  try {
    mesh = read_mesh(in, &info);
  } catch (const ParseError& e) {
    std::fprintf(stderr, "vsdm convert: %s\n", e.what());
    return kUnreadable;
  }
  for (const std::string& n : info.notes) std::printf("note: %s\n", n.c_str());

  if (o.flag("reorient")) {
    const MeshValidation v = validate_mesh(mesh);
    for (const ValidationIssue& i : v.issues)
      if (i.code == "index_out_of_range" || i.code == "repeated_index" || i.code == "non_finite_coordinate" ||
          i.code == "label_count" || i.code == "non_manifold_face" || i.code == "duplicate_tet" ||
          i.code == "no_tets") {
        std::fprintf(stderr, "vsdm convert: cannot reorient: %s\n", i.message.c_str());
        return kInvalidMesh;
      }
    const ReorientResult rr = reorient_consistently(mesh);
    if (!rr.orientable) {
      std::fprintf(stderr, "vsdm convert: cannot reorient: no consistent vertex order exists (non-orientable)\n");
      return kInvalidMesh;
    }
    const Census c = exact_census(mesh);
    std::printf("reoriented: %zu of %zu tets reordered (%zu component%s); now %zu positive, %zu zero, %zu negative\n",
                rr.reordered, mesh.tets.size(), rr.components, rr.components == 1 ? "" : "s", c.positive, c.zero,
                c.negative);
  }

  WriteOptions wo;
  wo.vtu_binary = !o.flag("ascii");
  try {
    write_mesh(out, mesh, {}, wo);
  } catch (const ParseError& e) {
    throw UsageError{e.what()};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsdm convert: %s\n", e.what());
    return kOutputError;
  }
  std::printf("wrote %s (%s, %zu vertices, %zu tets)\n", out.c_str(), to_string(format_from_path(out)),
              mesh.points.size(), mesh.tets.size());
  return kOk;
}

}  // namespace vsdm::cli
