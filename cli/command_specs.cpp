#include "cli/command_specs.h"

#include <algorithm>
#include <stdexcept>

namespace vsdm::cli {
namespace {

// Options several commands share, worded once.
constexpr OptionSpec kQuiet{"quiet", nullptr, "print only the verdict line (no progress, no report text)"};
constexpr OptionSpec kMaxIds{"max-ids", "N", "offender ids listed in the text and JSON reports (default 20)"};
constexpr OptionSpec kReport{"report", "R.json", "write the JSON report there, atomically"};
constexpr OptionSpec kInner{"inner", "LABELS",
                            "one internal structure per option (repeatable): a label or a set, 12 or 4,43"};
constexpr OptionSpec kChords{"chords", "both|outer|none",
                             "split chords after meshing: the structures' inner and outer ones and the outer "
                             "boundary's (both, the default); outer: not the structures' inner chords; none: no split"};

std::vector<CommandSpec> make_specs() {
  return {
      {"check", "MESH [options]", "validate a tet mesh and certify its orientation with exact predicates",
       "Reads MESH (.mesh .vtk .vtu .msh .node/.ele), validates it, runs the exact census on the doubles read and "
       "prints the verdict: CERTIFIED only when the mesh is valid and every tet is strictly positive.",
       {{"json", "REPORT", "write the JSON report there, atomically (not the input)"},
        kInner,
        {"require-ball", nullptr, "exit 3 when the mesh cannot be mapped to a ball (components, cavities, genus, "
                                  "structures not strictly inside)"},
        {"quality", nullptr, "add the quality figures: mean ratios, inversion margins, the float32 census "
                             "(docs/quality.md)"},
        {"model", "M", "with --quality: MESH is a map of M (the same tets); adds volume and area shares against M"},
        {"threads", "N", "threads of the validation, the census and the quality figures; 0: every core (default 0)"},
        kMaxIds,
        kQuiet}},
      {"convert", "IN OUT [options]", "convert a tet mesh between formats",
       "Reads IN and writes OUT (.mesh .vtk .vtu .msh .node/.ele) atomically; refuses when OUT is IN.",
       {{"reorient", nullptr, "make the tets' vertex order consistent, most tets positive per component (no vertex moves)"},
        {"ascii", nullptr, ".vtu with ASCII data arrays instead of inline base64"}}},
      {"generate", "cube OUT [options]", "write a generated cube mesh (6 n^3 tets)",
       "A cube of n x n x n cells, each split into the 6 tets of the Kuhn subdivision, all positive.",
       {{"n", "N", "cells per axis, 1 to 200 (default 4)"},
        {"size", "S", "edge length of the cube (default 1)"},
        {"jitter", "J", "move interior vertices by up to J cells per axis, 0 to 1 (default 0; above ~0.3 tets invert)"},
        {"seed", "S", "the jitter's random seed (default 1)"},
        {"flip", "T", "swap vertices 2 and 3 of tet T, a mixed vertex order (repeatable)"},
        {"label", "L", "the label of every tet (default 1)"},
        {"ascii", nullptr, ".vtu with ASCII data arrays instead of inline base64"}}},
      {"untangle", "IN OUT [options]", "remove inverted tets by moving free vertices (Correction method 1)",
       "Moves free vertices into the kernel regions of their link polyhedra until no tet is inverted or degenerate, "
       "writes OUT and certifies the file; exit 0 only when OUT certifies clean.",
       {{"fix", "SET", "fixed vertices: boundary (default), interfaces, labels:L1,L2 or none (repeatable, united)"},
        kReport,
        {"max-rounds", "N", "rounds over the inverted tets, 1 to 100000 (default 200)"},
        kMaxIds,
        kQuiet}},
      {"mesh-image", "IMAGE OUT [options]", "a labelled tet mesh, mappable to a ball, from a segmentation image",
       "IMAGE is INR (.inr), NIfTI-1/2 (.nii), a NIfTI or Analyze 7.5 pair (.hdr + .img) or FreeSurfer MGH (.mgh, "
       ".mgz), each also gzip-compressed; the mesh is in the image's world millimetres (its qform/sform or "
       "vox2ras). The organ and its structures are selected, repaired (largest component, closing, cavities), "
       "meshed with CGAL Mesh_3, written, read back and certified; exit 0 only when it is mappable to a ball.",
       {{"organ", "LABELS", "the labels that form the organ (repeatable; default every non-zero label)"},
        kInner,
        {"size", "MM", "Mesh_3's facet and cell size (default three times the largest voxel spacing)"},
        {"inner-size", "MM", "the same for the structures and their surfaces (default --size)"},
        {"facet-distance", "MM", "the surface approximation error (default size / 4)"},
        {"bulk-label", "L", "the label of every other organ tet (default 1)"},
        {"seed", "S", "CGAL's random generators (default 1)"},
        kReport,
        {"no-repair", nullptr, "no repair at all (the voxel facts are still reported)"},
        {"closing", "R", "close with a ball of radius R voxels (default: the smallest that gives a ball)"},
        {"max-closing", "R", "the largest closing radius tried, in voxels (default 8)"},
        {"detach-inner", nullptr, "move structure voxels touching the outside or another structure to the bulk"},
        {"max-vertices", "N", "Mesh_3 stops there and the run is an error (default 4000000, 0: no limit)"},
        kChords,
        kMaxIds,
        kQuiet}},
      {"phantom", "OUT [options]", "the built-in brain-like phantom with two putamina (labels 1, 12, 51)",
       "A folded, non-convex outer surface holding two putamen-like structures, meshed with CGAL Mesh_3, written and "
       "certified as mesh-image does.",
       {{"size", "TETS", "about that many tets, 2000 to 5000000 (default 5000)"},
        {"seed", "S", "the shape's seed (default 1)"},
        {"cell-size", "MM", "Mesh_3's size directly, 0.5 to 100 mm (instead of --size)"},
        kChords,
        kReport,
        kMaxIds,
        kQuiet}},
      {"split-chords", "IN OUT --inner LABELS [options]", "split the chords of internal structures of a mesh made elsewhere",
       "Splits every edge joining two surface vertices of a structure that is not a surface edge (a chord) at its "
       "midpoint, then a face of every tet still holding four surface vertices, so that every tet in or around a "
       "structure has a free vertex; writes and certifies OUT as mesh-image does.",
       {kInner,
        {"chords", "both|outer", "which chords: inner and outer (default), or outer only"},
        {"boundary", nullptr, "the outer boundary's chords too, and the tets with four boundary vertices"},
        kReport,
        kMaxIds,
        kQuiet}},
      {"prepare", "IN OUT [options]", "make a labelled tet mesh made elsewhere mappable by vsdm map",
       "Changes as little as it can and reports every change: the vertex order made consistent and positive, each "
       "--inner structure's surface repaired by relabelling the fewest tets (non-manifold edges and vertices, pieces, "
       "handles, cavities, contact with the boundary or another structure), then the chords of the structures and "
       "of the outer boundary split; written, read back and certified as mesh-image does; nothing written when "
       "refused (docs/prepare.md).",
       {kInner,
        {"max-relabel-share", "S", "the largest share of any label's volume the repairs may relabel, 0 to 1 "
                                   "(default 0.01)"},
        {"no-corner-cut", nullptr, "when the repairs are refused, do not try again with the corners of a "
                                   "structure's tets cut off where it touches the boundary at one vertex only "
                                   "(default: try, so that only the corners are relabelled)"},
        {"corner-fraction", "S", "where a corner's edges are split, as a share of their length from the boundary "
                                 "vertex, 0 to 1 exclusive (default 0.25)"},
        {"blunt-tips", nullptr, "where a structure's tets fill less than a tenth of the sphere around a surface "
                                "vertex (a sharp tip), they leave it, in up to 4 rounds, within the budget "
                                "(the default; docs/prepare.md)"},
        {"keep-tips", nullptr, "keep the structures' sharp tips as they are (default: --blunt-tips)"},
        {"keep-stubs", nullptr, "keep the stubs a repair leaves: structure tets held by one face next to tets that "
                                "left the structure (default: they leave too, within the budget; docs/prepare.md)"},
        {"chords", "both|outer|none", "both: the structures' inner and outer chords and the boundary's (default); "
                                      "outer: not the structures' inner chords; none: no split"},
        kReport,
        kMaxIds,
        kQuiet}},
      {"demo", "[options]", "the main job on built-in input: phantom, map, certificate and Table 1",
       "Makes the phantom, a target volume (the unit sphere holding two automatic ellipsoids), runs vsdm map on it "
       "and prints the stage table, the paper's Table 1 and the certificate; everything goes to a temporary folder.",
       {{"keep", "DIR", "keep the files there instead of a removed temporary folder"},
        {"size", "TETS", "the phantom's size, 2000 to 5000000 tets (default 5000)"},
        {"seed", "S", "the phantom's and the map's seed (default 1)"}}},
      {"map-surface", "MODEL TARGET OUT [options]", "map a closed genus-0 surface onto a target without foldovers (mSDM)",
       "MODEL is a surface (.off .obj .stl) or a tet mesh whose boundary is taken; TARGET a sphere, ellipsoid or mesh "
       "as .json, or a surface file. Steps m1-m4 of the paper; OUT is written, read back and certified by exact "
       "predicates.",
       {{"landmarks", "F", "feature vertices and their target points (JSON or text lines: vertex x y z)"},
        kReport,
        {"seed", "S", "every random choice (default 1)"},
        {"mu-s", "M", "Eq. (2)'s weight of angle against area, 0 to 1 (default 0.5)"},
        {"psi-s", "P", "Eq. (2)'s weight of the target term (default 3 / (pi F))"},
        {"no-m4", nullptr, "skip m4, the angle- and area-preserving optimisation"},
        {"m1-iterations", "K", "m1 control points per vertex (default 12)"},
        {"m2-max-sweeps", "N", "m2 foldover removal sweeps at most (default 3000)"},
        {"m4-sweeps", "N", "m4 sweeps (default 12)"},
        {"threads", "N", "threads that rank m4's trials per colour class; 0: every core (default 0); the result does "
                         "not depend on it"},
        kMaxIds,
        kQuiet}},
      {"map", "MODEL --target T -o OUT [options]", "vSDM (steps v1-v8, then v9 raises the worst tets): map a labelled tet mesh onto a ball with ellipsoids",
       "Maps MODEL's outer surface onto the outer target and each inner structure onto its own, the tets along; "
       "writes OUT (same vertices, tets and labels), reads it back and certifies it: zero inverted tets by exact "
       "predicates.",
       {{"target", "T", "the target volume: JSON (outer sphere or ellipsoid, inner targets) or a labelled tet mesh"},
        {"output", "OUT", "the mapped mesh (any writable mesh format), written atomically"},
        kReport,
        {"vtu", "V.vtu", "the mapped mesh with per-tet e_angle, e_vol, label and per-vertex class, for ParaView"},
        {"seed", "S", "every random choice (default 1)"},
        {"threads", "N", "threads of the census, the validation, m4, v2/v6, the v4/v8 and v9 colour classes, the v5 "
                         "mSDMs and the quality figures; 0: every core (default 0); results do not depend on it"},
        {"search", "pattern|gradient", "v4/v8 trial directions: the paper's seven pattern directions (default), or "
                                       "the local energy's descent directions (faster per visit, lower r_angle)"},
        {"mu-v", "X", "Eq. (7): 0 preserves angles only, 1 volumes only (default 0.5)"},
        {"fill", "F", "after alignment the model fills this share of the outer target (default 0.95)"},
        {"sweeps", "N", "sweeps of the v4 and v8 preserving maps (default 12)"},
        {"inner-margin", "M", "relative clearance between automatic inner targets (default 0.05)"},
        {"no-shell-fit", nullptr, "keep each automatic inner target where PCA places it (v5), not fitted to the room "
                                  "of the model's shell"},
        {"no-side-check", nullptr, "when v7 leaves non-positive tets, do not run it again from v6 with the free "
                                   "vertices on the wrong side of an IMS or the OMS moved across it"},
        {"no-untangle", nullptr, "when the final corrections still leave non-positive tets, do not try the last "
                                 "resort: a global untangling of every free vertex from each attempt's v6 output, "
                                 "then v7, v8 and the final corrections again"},
        {"inner-attempts", "N", "v5-v7 attempts with other mSDM seeds when v7 leaves non-positive tets (default 3)"},
        {"final-corrections", "N", "while v8 leaves non-positive tets, up to N rounds of v7 again from v8's output "
                                   "and v8 again in another vertex order; 0: none (default 4)"},
        {"quality-passes", "N", "passes of v9, the max-min quality optimisation after v8, then 20 more at a time while the elements below the floors get fewer, up to 5 N; 0: no v9 (default 40)"},
        {"quality-goal", "G", "v9 works on the tets and surface triangles whose score (figure over floor) is below G "
                              "(default 2)"},
        kMaxIds,
        kQuiet}},
  };
}

// The words of text in lines of at most `width` columns; the first line
// continues at first_column, the others start with `indent` spaces.
std::string wrap(std::string_view text, std::size_t first_column, std::size_t indent, std::size_t width = 79) {
  std::string out;
  std::size_t column = first_column;
  for (std::size_t i = 0; i < text.size();) {
    while (i < text.size() && text[i] == ' ') ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ') ++j;
    if (j == i) break;
    if (!out.empty()) {
      if (column + 1 + (j - i) > width) {
        out += "\n" + std::string(indent, ' ');
        column = indent;
      } else {
        out += ' ';
        ++column;
      }
    }
    out += text.substr(i, j - i);
    column += j - i;
    i = j;
  }
  return out;
}

constexpr const char* kExitStatus =
    "exit status: 0 success (certified), 1 inverted or degenerate tets,\n"
    "             2 usage, 3 invalid mesh, 4 unreadable input,\n"
    "             5 an output cannot be written, 6 internal error\n";

}  // namespace

const OptionSpec* CommandSpec::option(std::string_view key) const {
  for (const OptionSpec& o : options)
    if (key == o.name) return &o;
  return nullptr;
}

const std::vector<CommandSpec>& command_specs() {
  static const std::vector<CommandSpec> specs = make_specs();
  return specs;
}

const CommandSpec* find_command_spec(std::string_view name) {
  for (const CommandSpec& s : command_specs())
    if (name == s.name) return &s;
  return nullptr;
}

const CommandSpec& command_spec(std::string_view name) {
  const CommandSpec* s = find_command_spec(name);
  if (!s) throw std::logic_error("no usage declared for command '" + std::string(name) + "' in cli/command_specs.cpp");
  return *s;
}

std::string command_help(const CommandSpec& spec) {
  std::string out = "usage: vsdm " + std::string(spec.name) + " " + spec.synopsis + "\n\n";
  std::string about = std::string(spec.summary) + ".";
  about[0] = static_cast<char>(about[0] >= 'a' && about[0] <= 'z' ? about[0] - 'a' + 'A' : about[0]);
  if (spec.description && *spec.description) about += std::string(" ") + spec.description;
  out += wrap(about, 0, 0) + "\n";
  // Column of the option help: after the longest "--name VALUE".
  const auto left = [](const OptionSpec& o) {
    std::string l = std::string(std::string_view(o.name) == "output" ? "-o, " : "") + "--" + o.name;
    if (o.value) l += std::string(" ") + o.value;
    return l;
  };
  std::size_t width = std::string("-h, --help").size();
  for (const OptionSpec& o : spec.options) width = std::max(width, left(o).size());
  out += "\noptions:\n";
  for (const OptionSpec& o : spec.options) {
    const std::string l = left(o);
    out += "  " + l + std::string(width - l.size() + 2, ' ') + wrap(o.help, width + 4, width + 4) + "\n";
  }
  out += "  -h, --help" + std::string(width - 10 + 2, ' ') + "this help\n\n";
  out += "Options take their value as --key value or --key=value. Details: docs/cli.md.\n";
  return out + kExitStatus;
}

std::string overview_help() {
  std::string out = "usage: vsdm <command> [options]\n\ncommands:\n";
  for (const CommandSpec& s : command_specs()) {
    out += "  " + std::string(s.name) + " " + s.synopsis + "\n";
    out += "      " + std::string(s.summary) + "\n";
  }
  out += "  help | --help, version | --version\n\n";
  out += "`vsdm <command> --help` prints a command's options.\n";
  return out + kExitStatus;
}

bool wants_help(const std::vector<std::string>& args) {
  return std::any_of(args.begin(), args.end(), [](const std::string& a) { return a == "--help" || a == "-h"; });
}

}  // namespace vsdm::cli
