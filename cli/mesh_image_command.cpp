// vsdm mesh-image: a labelled tet mesh, ready for mapping, from a
// segmentation image: organ and internal structures selected, repaired,
// meshed with CGAL Mesh_3, then the written file validated and certified.
#include <sys/resource.h>

#include <cstdio>

#include "cli/commands.h"
#include "cli/model_output.h"
#include "cli/options.h"
#include "cli/report.h"
#include "io/common/file_util.h"
#include "io/json/json_writer.h"
#include "io/image/image_io.h"
#include "io/image/label_image.h"
#include "io/mesh/mesh_io.h"
#include "io/organ/organ_model.h"
#include "io/common/parse_error.h"
#include "io/common/sha256.h"
#include "kernel/exact/census.h"
#include "kernel/mesh/validation.h"
#include "vsdm_version.h"

namespace vsdm::cli {

// ---------------------------------------------------------------------------
// Shared with vsdm phantom (model_output.h).

Progress::Progress(std::string command, bool quiet)
    : command_(std::move(command)), quiet_(quiet), start_(std::chrono::steady_clock::now()) {}

double Progress::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::operator()(const std::string& stage) const {
  if (quiet_) return;
  std::fprintf(stderr, "vsdm %s: [%7.1f s, %6.0f MB] %s\n", command_.c_str(), seconds(), peak_rss_mib(),
               stage.c_str());
}

double peak_rss_mib() {
  struct rusage ru {};
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0;
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool same_mesh(const TetMesh& a, const TetMesh& b) {
  return a.points == b.points && a.tets == b.tets && a.labels == b.labels;
}

std::string structure_list(const std::vector<std::vector<std::int32_t>>& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i].front());
  return out;
}

}  // namespace

int emit_model_report(const char* command, const std::string& text, const ModelOutcome& r, bool quiet,
                      const std::optional<std::string>& report, const std::string& json) {
  if (!quiet) std::fputs(text.c_str(), stdout);
  else std::printf("%s\n", r.verdict.c_str());
  if (report) {
    try {
      write_file_atomic(*report, json + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vsdm %s: %s\n", command, e.what());
      return kOutputError;
    }
  }
  if (r.exit_code != kOk) std::fprintf(stderr, "vsdm %s: %s\n", command, r.verdict.c_str());
  return r.exit_code;
}

ModelOutcome finish_model(const TetMesh& mesh, const std::string& path,
                          const std::vector<std::vector<std::int32_t>>& structures, std::size_t max_ids,
                          JsonWriter& j, const Progress& progress) {
  ModelOutcome out;
  progress("exact census of the mesh in memory");
  const Census mem = exact_census(mesh);
  if (!mem.all_positive()) {
    // Mesh_3's cells are positive by construction: this is a bug, and the
    // mesh is not written.
    out.exit_code = kNotCertified;
    out.verdict = "NOT WRITTEN: the mesher produced " + std::to_string(mem.negative) + " inverted and " +
                  std::to_string(mem.zero) + " degenerate tets (a bug: please report it)";
    out.text = census_text(mem, max_ids);
    j.key("output").null();
    j.key("census");
    write_census_json(j, mem, max_ids);
    return out;
  }

  progress("writing " + path);
  auto t0 = std::chrono::steady_clock::now();
  try {
    write_mesh(path, mesh);
  } catch (const std::exception& e) {
    out.exit_code = kOutputError;
    out.verdict = std::string("NOT WRITTEN: ") + e.what();
    j.key("output").null();
    return out;
  }
  out.write_ms = ms_since(t0);

  // Certify the file, not the memory: read it back and check what was read.
  progress("validating the file written");
  t0 = std::chrono::steady_clock::now();
  const MeshFormat format = format_from_path(path);
  TetMesh back;
  std::string sha;
  std::size_t bytes = 0;
  try {
    const std::string data = read_file(path);
    bytes = data.size();
    sha = sha256_hex(data);
    back = read_mesh(path);
  } catch (const ParseError& e) {
    out.exit_code = kInternal;
    out.verdict = std::string("NOT CERTIFIED: the file written cannot be read back: ") + e.what();
    j.key("output").null();
    return out;
  }
  if (!same_mesh(back, mesh)) {
    out.exit_code = kInternal;
    out.verdict = "NOT CERTIFIED: " + path + " does not read back as written (a bug: please report it)";
    j.key("output").null();
    return out;
  }
  const TetMesh& file_mesh = back;
  ValidationOptions vo;
  vo.structures = structures;
  vo.max_ids = max_ids;
  const MeshValidation val = validate_mesh(file_mesh, vo);
  out.validate_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  const Census census = exact_census(file_mesh);
  out.census_ms = ms_since(t0);

  j.key("output").begin_object();
  j.key("path").value(path);
  j.key("format").value(to_string(format));
  j.key("bytes").value(static_cast<std::uint64_t>(bytes));
  j.key("sha256").value(sha);
  j.key("read_back").value(true);
  j.end_object();
  j.key("validation");
  write_validation_json(j, val);
  j.key("topology");
  write_topology_json(j, val);
  j.key("census");
  write_census_json(j, census, max_ids);

  out.text = "  output     " + path + ": " + to_string(format) + ", " + std::to_string(bytes) + " bytes, sha256 " +
             sha.substr(0, 16) + "... (read back bit for bit)\n";
  out.text += validation_text(val);
  out.text += census_text(census, max_ids);
  if (!val.valid()) {
    out.exit_code = kInvalidMesh;
    out.verdict = "NOT MAPPABLE: the mesh written is not a valid tet mesh (" + std::to_string(val.error_count()) +
                  " error" + (val.error_count() == 1 ? "" : "s") + ", listed above)";
  } else if (!census.all_positive()) {
    out.exit_code = kNotCertified;
    out.verdict = "NOT CERTIFIED: " + std::to_string(census.negative) + " inverted and " +
                  std::to_string(census.zero) + " degenerate tets in the file";
  } else if (!val.mappable_to_ball()) {
    out.exit_code = kInvalidMesh;
    out.verdict = "WRITTEN, NOT MAPPABLE to a ball: " + val.obstacles.front() +
                  (val.obstacles.size() > 1 ? " (and " + std::to_string(val.obstacles.size() - 1) + " more)" : "");
  } else {
    out.exit_code = kOk;
    out.verdict = "MAPPABLE: " + std::to_string(census.total()) +
                  " tets, all strictly positive by exact predicates; one component, genus-0 outer surface" +
                  (structures.empty() ? std::string()
                                      : ", structures " + structure_list(structures) +
                                            " genus 0 and strictly inside");
  }
  return out;
}

// ---------------------------------------------------------------------------

namespace {

void topology_json(JsonWriter& j, const VoxelTopology& t) {
  j.begin_object();
  j.key("voxels").value(static_cast<std::uint64_t>(t.voxels));
  j.key("components").value(static_cast<std::uint64_t>(t.components));
  j.key("cavities").value(static_cast<std::uint64_t>(t.cavities));
  j.key("tunnels").value(t.tunnels());
  j.key("euler").value(t.euler);
  j.key("ball").value(t.is_ball());
  j.end_object();
}

std::string topology_line(const VoxelTopology& t) {
  return std::to_string(t.voxels) + " voxels, " + std::to_string(t.components) + " component" +
         (t.components == 1 ? "" : "s") + ", " + std::to_string(t.cavities) + " cavit" +
         (t.cavities == 1 ? "y" : "ies") + ", " + std::to_string(t.tunnels()) + " tunnel" +
         (t.tunnels() == 1 ? "" : "s");
}

std::string label_list(const std::vector<std::int32_t>& labels) {
  std::string s;
  for (std::size_t i = 0; i < labels.size(); ++i) s += (i ? "," : "") + std::to_string(labels[i]);
  return s;
}

struct Input {
  std::string path;
  ImageInfo info;
  LabelImage image;
};

std::string affine_text(const Affine3& a) {
  std::string t;
  for (std::size_t r = 0; r < 3; ++r) {
    t += r ? ", [" : "[[";
    for (std::size_t c = 0; c < 4; ++c) t += (c ? ", " : "") + fmt("%.6g", a[r][c]);
    t += "]";
  }
  return t + "]";
}

void input_json(JsonWriter& j, const Input& in, const std::string& error) {
  j.key("input").begin_object();
  j.key("path").value(in.path);
  // The file named (of a pair, the header is read first).
  const ImageInfo::File* named = nullptr;
  for (const ImageInfo::File& f : in.info.files)
    if (f.path == in.path) named = &f;
  j.key("bytes").value(static_cast<std::uint64_t>(named ? named->bytes : 0));
  j.key("sha256").value(named ? named->sha256 : std::string());
  j.key("files").begin_array();
  for (const ImageInfo::File& f : in.info.files) {
    j.begin_object();
    j.key("path").value(f.path);
    j.key("bytes").value(static_cast<std::uint64_t>(f.bytes));
    j.key("sha256").value(f.sha256);
    j.end_object();
  }
  j.end_array();
  if (!error.empty()) {
    j.key("error").value(error);
  } else {
    j.key("format").value(in.info.format);
    j.key("gzip").value(in.info.gzip);
    j.key("type").value(in.info.type);
    j.key("bits").value(in.info.bits);
    j.key("big_endian").value(in.info.big_endian);
    j.key("dims").begin_array().value(in.image.nx).value(in.image.ny).value(in.image.nz).end_array();
    j.key("spacing").begin_array();
    for (double s : in.image.spacing) j.value(s);
    j.end_array();
    j.key("origin").begin_array();
    for (double s : in.image.origin) j.value(s);
    j.end_array();
    // Voxel index -> world mm, as a 4 x 4 matrix (rows).
    j.key("affine").begin_array();
    for (const auto& row : in.image.affine) {
      j.begin_array();
      for (double x : row) j.value(x);
      j.end_array();
    }
    j.begin_array().value(0.0).value(0.0).value(0.0).value(1.0).end_array();
    j.end_array();
    j.key("affine_source").value(in.info.affine_source);
    j.key("notes").begin_array();
    for (const std::string& n : in.info.notes) j.value(n);
    j.end_array();
  }
  j.end_object();
}

// Ends the report for a run that stopped early.
int stop(JsonWriter& j, const std::optional<std::string>& report, int code, const std::string& verdict,
         const std::string& text, bool quiet) {
  j.key("mappable_to_ball").value(false);
  j.key("verdict").value(verdict);
  j.key("exit_code").value(code);
  j.end_object();
  if (!quiet) std::printf("%s  verdict    %s\n", text.c_str(), verdict.c_str());
  else std::printf("%s\n", verdict.c_str());
  std::fprintf(stderr, "vsdm mesh-image: %s\n", verdict.c_str());
  if (report) {
    try {
      write_file_atomic(*report, j.str() + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vsdm mesh-image: %s\n", e.what());
      return kOutputError;
    }
  }
  return code;
}

}  // namespace

int run_mesh_image(const Args& args) {
  const Options o(args, command_spec("mesh-image"));
  if (o.positional().size() != 2)
    throw UsageError{"mesh-image takes an image (.inr, .nii, .hdr/.img, .mgh, .mgz; .gz too) and an output mesh"};
  const std::string& image_path = o.positional()[0];
  const std::string& out_path = o.positional()[1];
  OrganModelOptions mo;
  for (const std::string& s : o.values("organ"))
    for (std::int32_t l : parse_label_list("organ", s)) mo.spec.organ.push_back(l);
  for (const std::string& s : o.values("inner")) mo.spec.inner.push_back(parse_label_list("inner", s));
  mo.spec.bulk_label = static_cast<std::int32_t>(o.int_value("bulk-label", 1, INT32_MIN, INT32_MAX));
  mo.size = o.double_value("size", 0.0, 1e-3, 1e4);
  mo.facet_distance = o.double_value("facet-distance", 0.0, 1e-4, 1e4);
  mo.inner_size = o.double_value("inner-size", 0.0, 1e-3, 1e4);
  mo.seed = static_cast<std::uint64_t>(o.int_value("seed", 1, 0, INT64_MAX));
  mo.repair.repair = !o.flag("no-repair");
  mo.repair.detach_inner = o.flag("detach-inner");
  mo.repair.closing_radius = static_cast<int>(o.int_value("closing", -1, 0, 64));
  mo.repair.max_closing_radius = static_cast<int>(o.int_value("max-closing", 8, 0, 64));
  mo.max_vertices = static_cast<std::size_t>(o.int_value("max-vertices", 4000000, 0, 1000000000));
  const std::size_t max_ids = static_cast<std::size_t>(o.int_value("max-ids", 20, 0, 1000000));
  const std::optional<ChordSplitOptions> chords = parse_chords_option(o.value("chords"));  // before any work
  const bool quiet = o.flag("quiet");
  const auto report = o.value("report");
  if (same_file(out_path, image_path)) throw UsageError{"the output would overwrite the input " + image_path};
  if (report && (same_file(*report, image_path) || *report == out_path))
    throw UsageError{"--report must name a file other than the input and the output"};
  try {
    format_from_path(out_path);
  } catch (const ParseError& e) {
    throw UsageError{e.what()};
  }

  const Progress progress("mesh-image", quiet);
  JsonWriter j;
  j.begin_object();
  j.key("tool").value("vsdm");
  j.key("version").value(VSDM_VERSION_STRING);
  j.key("command").value("mesh-image");
  std::string text = "vsdm mesh-image " + image_path + " " + out_path + "\n";

  // Read: the digest is of the bytes read, the image parsed from them.
  progress("reading " + image_path);
  auto t0 = std::chrono::steady_clock::now();
  Input in;
  in.path = image_path;
  in.info.want_sha256 = true;
  try {
    in.image = read_image(image_path, &in.info);
  } catch (const ParseError& e) {
    input_json(j, in, e.what());
    return stop(j, report, kUnreadable, std::string("NOT WRITTEN: the image cannot be read: ") + e.what(), text,
                quiet);
  }
  const double read_ms = ms_since(t0);
  input_json(j, in, "");
  std::string sha;
  for (const ImageInfo::File& f : in.info.files)
    if (f.path == image_path) sha = f.sha256;
  text += "  image      " + std::to_string(in.image.nx) + " x " + std::to_string(in.image.ny) + " x " +
          std::to_string(in.image.nz) + " voxels of " + fmt("%g", in.image.spacing[0]) + " x " +
          fmt("%g", in.image.spacing[1]) + " x " + fmt("%g", in.image.spacing[2]) + " mm, " + in.info.format + " " +
          in.info.type + (in.info.format == "INR" ? " " + std::to_string(in.info.bits) + " bits" : std::string()) +
          (in.info.gzip ? ", gzip" : "") + ", sha256 " + sha.substr(0, 16) + "...\n";
  if (!world_is_grid(in.image))
    text += "  affine     " + in.info.affine_source + ": voxel -> world mm " + affine_text(in.image.affine) + "\n";
  else if (in.info.format != "INR")
    text += "  affine     " + in.info.affine_source + ": the grid frame is the world\n";
  for (const std::string& n : in.info.notes) text += "  note       " + n + "\n";
  progress("read " + std::to_string(in.image.nx) + " x " + std::to_string(in.image.ny) + " x " +
           std::to_string(in.image.nz) + " voxels");

  j.key("options").begin_object();
  j.key("organ").begin_array();
  for (std::int32_t l : mo.spec.organ) j.value(static_cast<std::int64_t>(l));
  j.end_array();
  j.key("inner").begin_array();
  for (const auto& s : mo.spec.inner) {
    j.begin_array();
    for (std::int32_t l : s) j.value(static_cast<std::int64_t>(l));
    j.end_array();
  }
  j.end_array();
  j.key("bulk_label").value(static_cast<std::int64_t>(mo.spec.bulk_label));
  j.key("seed").value(static_cast<std::uint64_t>(mo.seed));
  j.key("repair").value(mo.repair.repair);
  j.key("closing").value(mo.repair.closing_radius);
  j.key("max_closing").value(mo.repair.max_closing_radius);
  j.key("detach_inner").value(mo.repair.detach_inner);
  j.key("max_vertices").value(static_cast<std::uint64_t>(mo.max_vertices));
  j.end_object();

  t0 = std::chrono::steady_clock::now();
  OrganModel model;
  try {
    model = build_organ_model(in.image, mo, image_path, [&](const std::string& s) { progress(s); });
  } catch (const OrganSpecError& e) {
    return stop(j, report, kUsage, std::string("NOT WRITTEN: ") + e.what(), text, quiet);
  } catch (const OrganDataError& e) {
    return stop(j, report, kInvalidMesh, std::string("NOT WRITTEN: ") + e.what(), text, quiet);
  }
  const double model_ms = ms_since(t0);
  const OrganImage& prep = model.prepared;

  std::vector<std::vector<std::int32_t>> structures;
  for (std::int32_t l : prep.structure_labels) structures.push_back({l});
  text += "  organ      " +
          (mo.spec.organ.empty() ? std::string("every non-zero label") : "labels " + label_list(mo.spec.organ)) +
          ", " + std::to_string(prep.organ_input_voxels) + " voxels; bulk label " +
          std::to_string(mo.spec.bulk_label) + "\n";
  for (std::size_t s = 0; s < structures.size(); ++s)
    text += "  inner      " + label_list(mo.spec.inner[s]) + " -> label " + std::to_string(prep.structure_labels[s]) +
            ", " + std::to_string(prep.input_voxels[s]) + " voxels\n";
  text += "  voxels     organ before the repairs: " + topology_line(prep.organ_before) + "\n";
  if (!mo.repair.repair) text += "  repair     none (--no-repair)\n";
  else if (prep.steps.empty()) text += "  repair     none needed\n";
  for (const RepairStep& s : prep.steps) text += "  repair     " + s.message + "\n";
  text += "  voxels     organ after: " + topology_line(prep.organ_after) + "\n";
  for (std::size_t s = 0; s < structures.size(); ++s) {
    const StructureContacts& c = prep.contacts[s];
    std::string touch = c.touching_outside ? std::to_string(c.touching_outside) + " voxels touch the outside"
                                           : std::string("strictly inside");
    for (const auto& t : c.touching)
      touch += ", " + std::to_string(t.second) + " voxels touch structure " + std::to_string(t.first);
    text += "  voxels     structure " + std::to_string(prep.structure_labels[s]) + ": " +
            topology_line(prep.structures_after[s]) + "; " + touch + "\n";
  }
  for (const std::string& w : prep.warnings) text += "  warning    " + w + "\n";
  const MesherStats& st = model.stats;
  text += "  meshing    CGAL Mesh_3, size " + fmt("%g", model.criteria.cell_size) + " mm, facet distance " +
          fmt("%g", model.criteria.facet_distance) + " mm" +
          (mo.inner_size > 0 ? ", structures " + fmt("%g", mo.inner_size) + " mm" : std::string()) +
          (model.manifold ? ", manifold" : ", not manifold (surfaces meet)") + ", seed " + std::to_string(mo.seed) +
          "; seeded from " + std::to_string(st.seed_components) + " image components (" +
          std::to_string(st.initial_points) + " initial points)\n";
  if (model.world.applied)
    text += "  world      meshed in the grid frame, then carried into world mm by the affine (determinant " +
            fmt("%.6g", model.world.determinant) +
            (model.world.reoriented ? " < 0, a mirror: vertices 2 and 3 of every tet swapped to keep it positive)\n"
                                    : ")\n");

  j.key("repairs").begin_object();
  j.key("organ_before");
  topology_json(j, prep.organ_before);
  j.key("organ_after");
  topology_json(j, prep.organ_after);
  j.key("steps").begin_array();
  for (const RepairStep& s : prep.steps) {
    j.begin_object();
    j.key("target").value(s.target);
    j.key("action").value(s.action);
    j.key("voxels_added").value(static_cast<std::uint64_t>(s.added));
    j.key("voxels_removed").value(static_cast<std::uint64_t>(s.removed));
    if (s.radius >= 0) j.key("radius_voxels").value(s.radius);
    j.key("message").value(s.message);
    j.end_object();
  }
  j.end_array();
  j.key("structures").begin_array();
  for (std::size_t s = 0; s < structures.size(); ++s) {
    const StructureContacts& c = prep.contacts[s];
    j.begin_object();
    j.key("label").value(static_cast<std::int64_t>(prep.structure_labels[s]));
    j.key("input_voxels").value(static_cast<std::uint64_t>(prep.input_voxels[s]));
    j.key("topology");
    topology_json(j, prep.structures_after[s]);
    j.key("touching_outside_voxels").value(static_cast<std::uint64_t>(c.touching_outside));
    j.key("touching").begin_array();
    for (const auto& t : c.touching) {
      j.begin_object();
      j.key("label").value(static_cast<std::int64_t>(t.first));
      j.key("voxels").value(static_cast<std::uint64_t>(t.second));
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.end_array();
  j.key("warnings").begin_array();
  for (const std::string& w : prep.warnings) j.value(w);
  j.end_array();
  j.end_object();
  j.key("meshing").begin_object();
  j.key("mesher").value("CGAL Mesh_3, seeded from the image's connected components");
  j.key("facet_angle").value(model.criteria.facet_angle);
  j.key("facet_size").value(model.criteria.facet_size);
  j.key("facet_distance").value(model.criteria.facet_distance);
  j.key("cell_radius_edge_ratio").value(model.criteria.cell_radius_edge_ratio);
  j.key("cell_size").value(model.criteria.cell_size);
  j.key("inner_size").value(mo.inner_size > 0 ? mo.inner_size : model.criteria.cell_size);
  j.key("manifold").value(model.manifold);
  j.key("image_dims").begin_array().value(prep.image.nx).value(prep.image.ny).value(prep.image.nz).end_array();
  j.key("seed_components").value(static_cast<std::uint64_t>(st.seed_components));
  j.key("initial_points").value(static_cast<std::uint64_t>(st.initial_points));
  j.key("tets").value(static_cast<std::uint64_t>(model.mesh.tets.size()));
  j.key("vertices").value(static_cast<std::uint64_t>(model.mesh.points.size()));
  j.key("reordered_tets").value(static_cast<std::uint64_t>(st.reordered));
  j.key("world").begin_object();
  j.key("affine_applied").value(model.world.applied);
  j.key("determinant").value(model.world.determinant);
  j.key("reoriented").value(model.world.reoriented);
  j.end_object();
  j.end_object();

  progress("meshed: " + std::to_string(model.mesh.points.size()) + " vertices, " +
           std::to_string(model.mesh.tets.size()) + " tets");
  if (chords) text += split_chords_for_output(model.mesh, structures, *chords, j, progress);
  ModelOutcome r = finish_model(model.mesh, out_path, structures, max_ids, j, progress);
  if (r.exit_code == kInvalidMesh) {
    // Say what would fix it: the voxels usually showed it already.
    if (!prep.warnings.empty()) r.verdict += "; the voxels show why: " + prep.warnings.front();
    else r.verdict += "; the mesh size does not resolve the shape: try a smaller --size";
  }
  text += r.text;
  const double total = progress.seconds();
  j.key("timings_ms").begin_object();
  j.key("read").value(read_ms);
  j.key("repairs_and_meshing").value(model_ms);
  j.key("mesh_init").value(st.init_ms);
  j.key("mesh_refine").value(st.refine_ms);
  j.key("write").value(r.write_ms);
  j.key("validate").value(r.validate_ms);
  j.key("census").value(r.census_ms);
  j.key("total").value(total * 1000);
  j.end_object();
  j.key("peak_rss_mib").value(peak_rss_mib());
  j.key("mappable_to_ball").value(r.exit_code == kOk);
  j.key("verdict").value(r.verdict);
  j.key("exit_code").value(r.exit_code);
  j.end_object();
  text += "  time       read " + fmt("%.1f", read_ms / 1000) + " s, repairs + meshing " +
          fmt("%.1f", model_ms / 1000) + " s (Mesh_3 " + fmt("%.1f", (st.init_ms + st.refine_ms) / 1000) +
          " s), validate + census " + fmt("%.1f", (r.validate_ms + r.census_ms) / 1000) + " s; total " +
          fmt("%.1f", total) + " s, peak memory " + fmt("%.0f", peak_rss_mib()) + " MB\n";
  text += "  verdict    " + r.verdict + "\n";
  progress("done");
  return emit_model_report("mesh-image", text, r, quiet, report, j.str());
}

}  // namespace vsdm::cli
