// The Python module vsdm (docs/python.md): the tool's readers, exact
// census, check, prepare and vSDM map on numpy arrays. It only converts:
// the work and the reports are the libraries' and the tool's (cli/), so a
// Python user gets what `vsdm check`, `vsdm prepare` and `vsdm map` say,
// word for word. The GIL is released while the libraries work (reading,
// writing, census, check, prepare, map).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "cli/commands.h"
#include "cli/map_job.h"
#include "cli/map_output.h"
#include "cli/model_output.h"
#include "cli/options.h"
#include "cli/prepare_job.h"
#include "cli/target_input.h"
#include "io/common/file_util.h"
#include "io/common/parse_error.h"
#include "io/mesh/mesh_io.h"
#include "kernel/exact/census.h"
#include "mapping/pipeline/vsdm_pipeline.h"
#include "python/arrays.h"
#include "python/errors.h"
#include "vsdm_version.h"

namespace py = pybind11;

namespace vsdm::python {
namespace {

// A JSON report of the tool, as a dict.
py::dict json_dict(const std::string& json) { return py::module_::import("json").attr("loads")(json); }

// Progress of a long call on stderr, as the tool prints it when stderr is
// not a terminal: one plain line per message.
std::function<void(const std::string&, double, const std::string&)> progress_lines(const char* what) {
  const auto t0 = std::chrono::steady_clock::now();
  return [what, t0](const std::string& step, double, const std::string& text) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "%s: %6.1f s %s %s\n", what, t, step.c_str(), text.c_str());
    std::fflush(stderr);
  };
}

// v as a Python int when it is an integer (Python's or numpy's, not a bool,
// not an array), else nullopt.
std::optional<py::int_> as_integer(py::handle v) {
  if (py::isinstance<py::bool_>(v) || !PyIndex_Check(v.ptr())) return std::nullopt;
  PyObject* i = PyNumber_Index(v.ptr());  // an array of several values has __index__ and refuses
  if (!i) {
    PyErr_Clear();
    return std::nullopt;
  }
  return py::reinterpret_steal<py::int_>(i);
}

bool is_integer(py::handle v) { return as_integer(v).has_value(); }

// A label: an integer in int32 range (InputFailure otherwise).
std::int32_t label_of(py::handle v) {
  if (const auto i = as_integer(v)) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(i->ptr(), &overflow);
    if (!overflow && x >= INT32_MIN && x <= INT32_MAX) return static_cast<std::int32_t>(x);
  }
  throw InputFailure("inner: expected labels (int32) or lists of labels, found " + std::string(py::repr(v)));
}

// --inner label sets from Python: 12, [12, 51] (two structures) or
// [[4, 43], 12] (the first of two labels).
std::vector<std::vector<std::int32_t>> label_sets(py::handle inner) {
  std::vector<std::vector<std::int32_t>> sets;
  if (inner.is_none()) return sets;
  if (is_integer(inner)) return {{label_of(inner)}};
  if (!py::isinstance<py::iterable>(inner) || py::isinstance<py::str>(inner)) label_of(inner);  // throws
  for (py::handle item : inner) {
    std::vector<std::int32_t> s;
    if (is_integer(item) || !py::isinstance<py::iterable>(item) || py::isinstance<py::str>(item))
      s.push_back(label_of(item));
    else
      for (py::handle l : item) s.push_back(label_of(l));
    if (s.empty()) throw InputFailure("inner: an empty label set");
    sets.push_back(std::move(s));
  }
  return sets;
}

py::dict census_dict(const Census& c) {
  py::dict d;
  d["positive"] = c.positive;
  d["zero"] = c.zero;
  d["negative"] = c.negative;
  d["zero_ids"] = int_array(c.zero_ids);
  d["negative_ids"] = int_array(c.negative_ids);
  d["all_positive"] = c.all_positive();
  d["mirrored"] = c.mirrored();
  d["min_abs_volume_tet"] = c.min_abs_volume_tet;
  d["min_abs_volume"] = c.min_abs_volume;
  return d;
}

py::tuple read_mesh_py(const std::string& path) {
  TetMesh mesh;
  {
    py::gil_scoped_release unlocked;
    mesh = read_mesh(path);  // ParseError -> FileError (errors.cpp)
  }
  return py::make_tuple(points_array(mesh.points), tets_array(mesh.tets), int_array(mesh.labels));
}

void write_mesh_py(const std::string& path, py::handle points, py::handle tets, py::handle labels, py::handle cell_data) {
  const TetMesh mesh = mesh_from_arrays(points, tets, labels);
  // A file that readers refuse is never written.
  if (mesh.tets.empty()) throw InputFailure("tets: a mesh file needs at least one tet");
  require_indices_in_range_and_finite(mesh);
  MeshFields fields;
  if (!cell_data.is_none()) {
    for (const auto& kv : cell_data.cast<py::dict>()) {
      auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(kv.second);
      const std::string name = py::str(kv.first);
      if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.size()) != mesh.tets.size())
        throw InputFailure("cell_data['" + name + "']: expected one number per tet (" + std::to_string(mesh.tets.size()) +
                           ")");
      fields.cell_fields.push_back({name, std::vector<double>(a.data(), a.data() + a.size())});
    }
  }
  MeshFormat format;
  try {
    format = format_from_path(path);
  } catch (const ParseError& e) {
    throw InputFailure(e.what());
  }
  if (!fields.cell_fields.empty() && format != MeshFormat::Vtu && format != MeshFormat::VtkLegacy)
    throw InputFailure("cell_data: " + path + " cannot hold fields (only .vtu and .vtk can)");
  py::gil_scoped_release unlocked;
  try {
    write_mesh(path, mesh, fields);
  } catch (const std::exception& e) {
    throw FileFailure(e.what(), path, 0);
  }
}

py::dict census_py(py::handle points, py::handle tets) {
  const TetMesh mesh = mesh_from_arrays(points, tets, py::none());
  require_indices_in_range_and_finite(mesh);
  Census c;
  {
    py::gil_scoped_release unlocked;
    c = exact_census(mesh);
  }
  return census_dict(c);
}

py::dict check_py(py::handle mesh_or_path, py::handle tets, py::handle labels, py::handle inner, bool require_ball,
                  std::int64_t max_ids) {
  cli::CheckOptions opt;
  opt.structures = label_sets(inner);
  opt.require_ball = require_ball;
  if (max_ids < 0) throw InputFailure("max_ids: expected a count >= 0, found " + std::to_string(max_ids));
  opt.max_ids = static_cast<std::size_t>(max_ids);
  cli::CheckOutcome out;
  if (py::isinstance<py::str>(mesh_or_path) || py::hasattr(mesh_or_path, "__fspath__")) {
    if (!tets.is_none() || !labels.is_none()) throw InputFailure("check(path) takes no tets or labels");
    const std::string path = py::str(py::module_::import("os").attr("fspath")(mesh_or_path));
    {
      py::gil_scoped_release unlocked;
      out = cli::check_mesh_file(path, opt);
    }
    if (out.exit_code == cli::kUnreadable) throw FileFailure(out.read_error, path, out.read_error_line);
  } else {
    if (tets.is_none()) throw InputFailure("check(points, tets, labels): tets missing");
    const TetMesh mesh = mesh_from_arrays(mesh_or_path, tets, labels);
    const std::string digest = arrays_digest(mesh);
    py::gil_scoped_release unlocked;
    out = cli::check_mesh(mesh, "the arrays given", digest, opt);
  }
  py::dict d = json_dict(out.json);
  d["text"] = out.text;
  return d;
}

// A number as the tool's option reads it: an integer (Python's or numpy's)
// in decimal, a float as its repr, the shortest decimal that reads back as
// the same double.
std::string number_text(py::handle v, const std::string& key) {
  if (const auto i = as_integer(v)) return py::str(py::handle(*i));
  if (!py::isinstance<py::bool_>(v) && (PyFloat_Check(v.ptr()) || py::hasattr(v, "__float__")))
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(v)));
  throw InputFailure(key + ": expected a number, found " + std::string(py::repr(v)));
}

// A path argument: a str or an os.PathLike.
std::string path_text(py::handle p, const char* what) {
  if (py::isinstance<py::str>(p) || py::hasattr(p, "__fspath__"))
    return py::str(py::module_::import("os").attr("fspath")(p));
  throw InputFailure(std::string(what) + ": expected a path (str or os.PathLike), found " + std::string(py::repr(p)));
}

// vsdm prepare IN OUT with the keyword arguments as its options (cli/prepare_job.h):
// inner=[12, [4, 43]] is --inner 12 --inner 4,43, max_relabel_share=0.02 is
// --max-relabel-share 0.02; the tool's option reader checks them, with its
// messages.
py::dict prepare_py(py::handle input, py::handle output, py::handle inner, py::handle max_relabel_share,
                    py::handle chords, py::handle max_ids, bool quiet, py::handle report, bool blunt_tips,
                    bool corner_cut) {
  cli::Args args{path_text(input, "input"), path_text(output, "output")};
  for (const std::vector<std::int32_t>& s : label_sets(inner)) {
    std::string labels;
    for (const std::int32_t l : s) labels += (labels.empty() ? "" : ",") + std::to_string(l);
    args.insert(args.end(), {"--inner", labels});
  }
  if (!max_relabel_share.is_none())
    args.insert(args.end(), {"--max-relabel-share", number_text(max_relabel_share, "max_relabel_share")});
  if (!chords.is_none()) {
    if (!py::isinstance<py::str>(chords)) throw InputFailure("chords: expected 'both', 'outer' or 'none'");
    args.insert(args.end(), {"--chords", std::string(py::str(chords))});
  }
  if (!max_ids.is_none()) {
    if (!is_integer(max_ids)) throw InputFailure("max_ids: expected a count, found " + std::string(py::repr(max_ids)));
    args.insert(args.end(), {"--max-ids", std::string(py::str(max_ids))});
  }
  if (quiet) args.push_back("--quiet");
  if (!blunt_tips) args.push_back("--keep-tips");
  if (!corner_cut) args.push_back("--no-corner-cut");
  if (!report.is_none()) args.insert(args.end(), {"--report", path_text(report, "report")});
  const cli::PrepareJob job = cli::prepare_job(cli::Options(args, cli::command_spec("prepare")));  // UsageError: InputError
  cli::PrepareOutcome out;
  {
    py::gil_scoped_release unlocked;
    out = cli::run_prepare_job(job);
    if (job.report) {  // as the tool: also when refused or unreadable
      try {
        write_file_atomic(*job.report, out.json + "\n");
      } catch (const std::exception& e) {
        throw FileFailure(e.what(), *job.report, 0);
      }
    }
  }
  if (out.exit_code == cli::kUnreadable) throw FileFailure(out.read_error, job.in, out.read_error_line);
  if (out.exit_code == cli::kOutputError) throw FileFailure(out.verdict, job.out, 0);
  py::dict d = json_dict(out.json);
  d["text"] = out.text;
  return d;
}

// The keyword arguments of map() as the options of `vsdm map`
// (cli/map_job.h): seed=3 is --seed 3, mu_v=0.4 is --mu-v 0.4, quiet=True
// is --quiet. The tool checks them, with its messages.
cli::MapSettings map_settings_from(const py::kwargs& kwargs) {
  const std::vector<std::string>& values = cli::map_setting_values();
  const std::vector<std::string>& flags = cli::map_setting_flags();
  cli::Args args;
  for (const auto& kv : kwargs) {
    const std::string key = py::str(kv.first);
    std::string option = key;
    for (char& c : option)
      if (c == '_') c = '-';
    if (std::find(flags.begin(), flags.end(), option) != flags.end()) {
      if (!py::isinstance<py::bool_>(kv.second)) throw InputFailure(key + ": expected True or False");
      if (kv.second.cast<bool>()) args.push_back("--" + option);
    } else if (std::find(values.begin(), values.end(), option) != values.end()) {
      args.push_back("--" + option);
      // A word (search="pattern") as it is; the tool checks it as it checks --search.
      args.push_back(py::isinstance<py::str>(kv.second) ? std::string(py::str(kv.second)) : number_text(kv.second, key));
    } else {
      std::string known;
      for (const auto& list : {values, flags})
        for (std::string k : list) {
          for (char& c : k)
            if (c == '-') c = '_';
          known += (known.empty() ? "" : ", ") + k;
        }
      throw py::type_error("map() got an unexpected keyword argument '" + key + "' (options: " + known + ")");
    }
  }
  return cli::map_settings(cli::Options(args, cli::command_spec("map")));
}

// The target: a dict in the JSON form of `vsdm map --target` (docs/cli.md),
// or the path of such a file or of a labelled target mesh.
VolumeTargetSpec target_spec(py::handle target, cli::MapRun& run) {
  if (py::isinstance<py::str>(target) || py::hasattr(target, "__fspath__")) {
    run.target_path = py::str(py::module_::import("os").attr("fspath")(target));
    return cli::read_volume_target(run.target_path, run.target_files, run.target_notes);  // ParseError: FileError
  }
  if (!py::isinstance<py::dict>(target))
    throw InputFailure("target: expected a dict (the JSON form of vsdm map --target) or a path, found " +
                       std::string(py::repr(target)));
  run.target_path = "the target dict";
  // numpy numbers and arrays become plain numbers and lists.
  py::cpp_function plain([](py::handle o) -> py::object {
    if (py::hasattr(o, "tolist")) return o.attr("tolist")();
    throw InputFailure("target: " + std::string(py::repr(o)) + " is not a number, list, dict or string");
  });
  const std::string text = py::str(py::module_::import("json").attr("dumps")(target, py::arg("default") = plain));
  try {
    return cli::parse_volume_target(text, run.target_path);
  } catch (const ParseError& e) {
    throw InputFailure(e.what());
  }
}

py::tuple map_py(py::handle points, py::handle tets, py::handle labels, py::handle target, const py::kwargs& kwargs) {
  const cli::MapSettings settings = map_settings_from(kwargs);
  const TetMesh model = mesh_from_arrays(points, tets, labels);
  cli::MapRun run;
  run.spec = target_spec(target, run);
  run.model_path = "the arrays given";
  run.model_format = "arrays";
  run.model_sha256 = arrays_digest(model);
  run.out_path = "the returned points";
  run.certified_what = "the returned arrays (binary64, bit for bit)";
  run.options = settings.pipeline;
  run.max_ids = settings.max_ids;
  if (!settings.quiet) run.options.progress = progress_lines("vsdm.map");

  VsdmResult result;
  {
    py::gil_scoped_release unlocked;
    const auto t0 = std::chrono::steady_clock::now();
    result = run_vsdm(model, run.spec, run.options);  // VsdmInputError: InputError
    // The certificate is of the doubles returned: the array below is a copy
    // of result.mapped.points, bit for bit.
    cli::certify_map(model, result.mapped, result, run);
    if (run.certificate.certified() && !result.all_positive)
      throw std::logic_error("internal inconsistency: the pipeline reports non-positive tets, the certificate none");
    run.out_sha256 = arrays_digest(result.mapped);
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.peak_mib = cli::peak_rss_mib();
  }
  const int code = run.certified ? cli::kOk : cli::kNotCertified;
  py::dict report = json_dict(cli::map_json(run, result, code));
  report["text"] = cli::map_text(run, result);
  // The per-tet and per-vertex fields of `vsdm map --vtu`.
  const MeshFields fields = cli::map_fields(result, run.quality);
  py::dict cell_data, point_data;
  for (const MeshFields::CellField& f : fields.cell_fields) cell_data[py::str(f.name)] = double_array(f.values);
  for (const MeshFields::PointIntField& f : fields.point_int_fields) point_data[py::str(f.name)] = int_array(f.values);
  report["cell_data"] = cell_data;
  report["point_data"] = point_data;
  return py::make_tuple(points_array(result.mapped.points), report);
}

}  // namespace
}  // namespace vsdm::python

PYBIND11_MODULE(vsdm, m) {
  using namespace vsdm::python;
  m.doc() =
      "vsdm: certified volumetric mapping of labelled tet meshes (the vSDM paper), exact census and checks, "
      "on numpy arrays. See docs/python.md.";
  m.attr("__version__") = VSDM_VERSION_STRING;
  register_errors(m);

  m.def("read_mesh", &read_mesh_py, py::arg("path"),
        R"(read_mesh(path) -> (points, tets, labels)

Reads a labelled tet mesh in any format vsdm reads (.mesh, .vtk, .msh,
.node/.ele, ...; docs/formats.md): points (n, 3) float64, tets (m, 4) int32
(0-based), labels (m,) int32. FileError (an OSError) with the tool's message
when the file cannot be read or parsed.)");

  m.def("write_mesh", &write_mesh_py, py::arg("path"), py::arg("points"), py::arg("tets"),
        py::arg("labels") = py::none(), py::arg("cell_data") = py::none(),
        R"(write_mesh(path, points, tets, labels=None, cell_data=None)

Writes a labelled tet mesh atomically (a temporary file renamed), the format
from the extension; doubles are written so that they read back bit for bit.
cell_data: {name: one number per tet}, for .vtu and .vtk. InputError for
arrays that would make a file readers refuse (a vertex id out of range, a
non-finite coordinate); FileError when it cannot be written.)");

  m.def("census", &census_py, py::arg("points"), py::arg("tets"),
        R"(census(points, tets) -> dict

The exact census of every tet, by exact predicates on the doubles given:
positive, zero, negative (counts), zero_ids, negative_ids (int32 arrays,
ascending), all_positive, mirrored, and the tet with the smallest |volume| in
binary64 (information only). A tet (a, b, c, d) is positive when
det(b - a, c - a, d - a) > 0. InputError for a vertex id out of range or a
non-finite coordinate. The GIL is released while it runs.)");

  m.def("check", &check_py, py::arg("mesh"), py::arg("tets") = py::none(), py::arg("labels") = py::none(),
        py::kw_only(), py::arg("inner") = py::none(), py::arg("require_ball") = false, py::arg("max_ids") = 20,
        R"(check(path, *, inner=None, require_ball=False, max_ids=20) -> dict
check(points, tets, labels, *, inner=None, ...) -> dict

What `vsdm check` reports (its --json report as a dict, with 'text' the
terminal report): validation, topology, the exact census, 'certified',
'verdict' and 'exit_code' (0 certified, 1 inverted or degenerate tets,
3 invalid mesh). inner: the structures, e.g. [12, 51] or [[4, 43]]. A file
that cannot be read raises FileError with the tool's message (the tool's
exit status 4).)");

  m.def("prepare", &prepare_py, py::arg("input"), py::arg("output"), py::kw_only(), py::arg("inner") = py::none(),
        py::arg("max_relabel_share") = py::none(), py::arg("chords") = py::none(), py::arg("max_ids") = py::none(),
        py::arg("quiet") = false, py::arg("report") = py::none(), py::arg("blunt_tips") = true,
        py::arg("corner_cut") = true,
        R"(prepare(input, output, *, inner=None, max_relabel_share=None, chords=None, max_ids=None, quiet=False,
        report=None, blunt_tips=True, corner_cut=True) -> dict

What `vsdm prepare INPUT OUTPUT` does (docs/prepare.md): a labelled tet mesh
made elsewhere made mappable by vsdm map, changing as little as it can: the
vertex order, where a structure touches the boundary at one vertex only the
corners of its tets there cut off (corner_cut=False: --no-corner-cut; the
report's 'corners'), each inner structure's surface repaired by relabelling within
the budget max_relabel_share (default 0.01), the tets at a structure's
sharp tips taken out of it (blunt_tips=False: --keep-tips), the chords split (chords:
'both', the default, 'outer' or 'none'); OUTPUT written, read back and
certified, only when mappable. inner: the structures, e.g. [12, 51] or
[[4, 43]]. Returns its JSON report as a dict (with 'text' the terminal
report): 'verdict', 'exit_code' (0 written and mappable, 3 refused: nothing
written), every relabelled tet, the chords, the census of the file written.
A refusal is a report, not an exception. FileError when INPUT cannot be read
or OUTPUT (or report, the JSON file) cannot be written; InputError for a bad
option, with the tool's message. The GIL is released while it runs.)");

  m.def("map", &map_py, py::arg("points"), py::arg("tets"), py::arg("labels"), py::arg("target"),
        R"(map(points, tets, labels, target, **options) -> (points, report)

vSDM, steps v1-v8, as `vsdm map`: maps the model's outer surface onto the
outer target and each inner structure onto its own inner target, then
certifies the result. target: a dict in the JSON form of `vsdm map --target`
(docs/cli.md), e.g. {"outer": {"type": "sphere", "center": [0, 0, 0],
"radius": 1}, "inner": [{"label": 12, "shape": "auto"}]}, or the path of a
target file. options: seed, threads, mu_v, fill, sweeps, inner_margin,
inner_attempts, final_corrections, quality_passes, quality_goal, max_ids (the tool's --seed,
... with its defaults and ranges), and the flags no_shell_fit (the inner
targets as PCA places them), no_side_check (no second v7 after the side check),
no_untangle (no last resort of the global untangling) and
quiet (no progress lines on stderr).

Returns the mapped points ((n, 3) float64; the tets and labels are the
model's) and the report: the JSON report of `vsdm map` as a dict ('certified',
'verdict', 'table1', 'certificate', 'stages', ...), with 'text' the terminal
report, 'cell_data' (e_angle, e_vol, label per tet) and 'point_data' (class
per vertex). The certificate is of the doubles returned, bit for bit, as the
tool's is of the file it writes: report['output']['sha256'] is their digest
(docs/python.md). A map that does not certify is returned with
report['certified'] False, never raised. InputError for a model or target
that cannot be mapped, with the tool's message. The GIL is released while it
runs.)");
}
