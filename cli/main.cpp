// vsdm: certified volumetric mapping of organ meshes. A thin layer over the
// libraries: parse the command line, dispatch, map errors to exit codes.
#include <cstdio>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "vsdm_version.h"

namespace {

const char* kUsageText =
    "usage: vsdm <command> [options]\n"
    "\n"
    "commands:\n"
    "  check MESH [--json REPORT] [--inner LABELS]... [--require-ball] [--max-ids N] [--threads N]\n"
    "        [--quiet]\n"
    "      validate a tet mesh and certify its orientation with exact predicates\n"
    "  convert IN OUT [--reorient] [--ascii]\n"
    "      convert between formats (.mesh .vtk .msh .node/.ele; .vtu write only);\n"
    "      --reorient makes the tets' vertex order consistent, most tets positive\n"
    "  generate cube OUT [--n N] [--size S] [--jitter J] [--seed S] [--flip T]... [--label L]\n"
    "      write a generated cube mesh (6 n^3 tets); --jitter moves inner vertices\n"
    "      (tangling it above ~0.3), --flip swaps two vertices of a tet (mixed order)\n"
    "  untangle IN OUT [--fix boundary|interfaces|labels:L,..|none]... [--report R.json]\n"
    "           [--max-rounds N] [--max-ids N] [--quiet]\n"
    "      remove inverted tets by moving free vertices into their kernel regions\n"
    "      (Correction method 1); exit 0 only when OUT certifies clean\n"
    "  mesh-image IMAGE OUT [--organ LABELS] [--inner LABELS]... [--size MM] [--bulk-label L]\n"
    "             [--seed S] [--report R.json] [--no-repair] [--detach-inner] [--quiet] ...\n"
    "      a labelled tet mesh from a segmentation (.inr, .inr.gz): repairs (largest\n"
    "      component, closing, cavities), CGAL Mesh_3, then the file is certified;\n"
    "      exit 0 only when it is mappable to a ball\n"
    "  phantom OUT [--size TETS] [--seed S] [--report R.json] [--quiet]\n"
    "      the built-in brain-like phantom with two putamina (labels 1, 12, 51)\n"
    "  split-chords IN OUT --inner LABELS [--inner LABELS]... [--report R.json] [--quiet]\n"
    "      split every edge outside a structure joining two of its surface vertices (an\n"
    "      outer chord, which vSDM cannot map onto a convex target); mesh-image and\n"
    "      phantom do it by default\n"
    "  demo [--keep DIR]\n"
    "      the main job on built-in input: phantom -> map -> certified map and Table 1\n"
    "  map-surface MODEL TARGET OUT [--landmarks F] [--report R.json] [--seed S] [--mu-s M]\n"
    "              [--psi-s P] [--no-m4] [--m1-iterations K] [--m2-max-sweeps N] [--m4-sweeps N]\n"
    "              [--threads N] [--quiet]\n"
    "      map a closed genus-0 surface (.off .obj .stl, or a tet mesh's boundary) onto a target\n"
    "      (sphere or ellipsoid as .json, or a surface file) without foldovers (mSDM m1-m4);\n"
    "      writes OUT, reads it back and certifies it with exact predicates\n"
    "  map MODEL --target T.json|TARGET.mesh -o OUT [--report R.json] [--vtu V.vtu] [--seed S]\n"
    "      [--threads N] [--mu-v X] [--sweeps N] [--search gradient|pattern] [--fill F]\n"
    "      [--inner-margin M] [--inner-attempts N] [--quiet]\n"
    "      vSDM (steps v1-v8): map a labelled tet mesh onto a ball holding ellipsoids, its\n"
    "      outer surface onto the outer target and each inner structure onto its own;\n"
    "      writes OUT, reads it back and certifies it (zero inverted tets, exact predicates)\n"
    "  help | --help, version | --version\n"
    "\n"
    "exit status: 0 certified, 1 inverted or degenerate tets, 2 usage, 3 invalid mesh,\n"
    "             4 unreadable input, 5 output error, 6 internal error\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace vsdm::cli;
  if (argc < 2) {
    std::fputs(kUsageText, stderr);
    return kUsage;
  }
  const std::string cmd = argv[1];
  const Args args(argv + 2, argv + argc);
  try {
    if (cmd == "check") return run_check(args);
    if (cmd == "convert") return run_convert(args);
    if (cmd == "generate") return run_generate(args);
    if (cmd == "demo") return run_demo(args);
    if (cmd == "untangle") return run_untangle(args);
    if (cmd == "map-surface") return run_map_surface(args);
    if (cmd == "map") return run_map(args);
    if (cmd == "mesh-image") return run_mesh_image(args);
    if (cmd == "phantom") return run_phantom(args);
    if (cmd == "split-chords") return run_split_chords(args);
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
      std::fputs(kUsageText, stdout);
      return kOk;
    }
    if (cmd == "version" || cmd == "--version") {
      std::printf("vsdm %s\n", VSDM_VERSION_STRING);
      return kOk;
    }
    std::fprintf(stderr, "vsdm: unknown command '%s'\n\n%s", cmd.c_str(), kUsageText);
    return kUsage;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "vsdm %s: %s\n\n%s", cmd.c_str(), e.message.c_str(), kUsageText);
    return kUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsdm %s: internal error: %s\n", cmd.c_str(), e.what());
    return kInternal;
  }
}
