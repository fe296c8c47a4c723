#include "cli/target_input.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "io/common/double_format.h"
#include "io/common/file_util.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "io/common/sha256.h"
#include "kernel/mesh/topology.h"
#include "kernel/mesh/validation.h"

namespace vsdm::cli {
Point3 json_point(const JsonValue& v, std::string_view what, const std::string& src) {
  const std::vector<double> x = json_numbers(v, 3, what, src);
  return {x[0], x[1], x[2]};
}

namespace {

// A label: a JSON integer in the int32 range.
std::int32_t json_label(const JsonValue& v, const std::string& src) {
  const double x = json_number(v, "a label", src);
  if (!(x >= -2147483648.0 && x <= 2147483647.0) || x != std::floor(x))
    throw ParseError(src, v.line(), "expected a label (an integer), found " + format_double(x));
  return static_cast<std::int32_t>(x);
}

// Fits the surface whose vertices are pts (mapping/target/inner_target.h); a
// sphere when the three semi-axes agree to 1e-3.
Quadric fit_quadric(const std::vector<Point3>& pts, double& deviation) {
  Quadric q;
  q.pose = fit_ellipsoid_to_surface(pts, deviation);
  q.sphere = false;
  if (!std::isfinite(deviation)) return q;
  const double amax = *std::max_element(q.pose.axes.begin(), q.pose.axes.end());
  const double amin = *std::min_element(q.pose.axes.begin(), q.pose.axes.end());
  if (amax - amin <= 1e-3 * amax) {
    q.sphere = true;
    const double r = (q.pose.axes[0] + q.pose.axes[1] + q.pose.axes[2]) / 3;
    q.pose.axes = {r, r, r};
    q.pose.rotation = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    deviation = 0;
    for (const Point3& p : pts) deviation = std::max(deviation, std::fabs(q.pose.level(p) - 1.0));
  }
  return q;
}

VolumeTargetSpec read_target_mesh(const std::string& path, std::vector<std::pair<std::string, std::string>>& files,
                                  std::vector<std::string>& notes) {
  ReadInfo info;
  info.want_sha256 = true;
  const TetMesh mesh = read_mesh(path, &info);
  for (const ReadInfo::File& f : info.files) files.emplace_back(f.path, f.sha256);
  const MeshValidation val = validate_mesh(mesh);
  if (!val.valid() || !val.has_topology)
    throw ParseError(path, 0, "expected a valid labelled target tet mesh, found one that does not validate (run vsdm check on it)");
  const MeshTopology topo = MeshTopology::build(mesh);
  const std::vector<Triangle> boundary = topo.boundary_triangles();
  // The label at the boundary is the outer region's.
  std::map<std::int32_t, std::size_t> at_boundary;
  for (const std::int32_t f : topo.boundary_faces()) ++at_boundary[mesh.labels[topo.faces()[f].tet0]];
  if (at_boundary.size() != 1)
    throw ParseError(path, 0, "expected one label at the target mesh's boundary (the outer region), found " +
                                  std::to_string(at_boundary.size()));
  const std::int32_t outer_label = at_boundary.begin()->first;
  auto fit = [&](const std::vector<Triangle>& tris, const std::string& what) {
    std::vector<std::uint8_t> seen(mesh.points.size(), 0);
    std::vector<Point3> pts;
    for (const Triangle& t : tris)
      for (const std::int32_t v : t)
        if (!seen[v]) {
          seen[v] = 1;
          pts.push_back(mesh.points[v]);
        }
    if (pts.size() < 9) throw ParseError(path, 0, what + " has " + std::to_string(pts.size()) + " vertices: too few to fit an ellipsoid");
    double dev = 0;
    const Quadric q = fit_quadric(pts, dev);
    if (!(dev <= 0.02))
      throw ParseError(path, 0, "expected " + what + " to be a sphere or an ellipsoid, found a surface " +
                                    (std::isfinite(dev) ? format_double(dev * 100) + " % away from its best-fitting ellipsoid"
                                                        : std::string("no ellipsoid fits")) +
                                    " (give the target as JSON instead)");
    notes.push_back(what + ": " + describe(q) + " fitted to " + std::to_string(pts.size()) +
                    " vertices, largest deviation " + format_double(dev * 100) + " %");
    return q;
  };
  VolumeTargetSpec spec;
  const Quadric outer = fit(boundary, "the outer surface");
  spec.sphere = outer.sphere;
  spec.outer = outer.pose;
  for (const auto& lc : val.label_counts) {
    if (lc.first == outer_label) continue;
    InnerTargetSpec in;
    in.labels = {lc.first};
    in.automatic = false;
    const std::vector<Triangle> tris = label_set_surface(mesh, topo, {lc.first});
    const Quadric q = fit(tris, "the region of label " + std::to_string(lc.first));
    in.pose = q.pose;
    spec.inner.push_back(in);
  }
  return spec;
}

}  // namespace

std::string describe(const Quadric& q) {
  const EllipsoidPose& e = q.pose;
  if (q.sphere) return "sphere centre " + point_text(e.centre) + " radius " + format_double(e.axes[0]);
  return "ellipsoid centre " + point_text(e.centre) + " semi-axes " + format_double(e.axes[0]) + ", " +
         format_double(e.axes[1]) + ", " + format_double(e.axes[2]);
}

Quadric parse_quadric(const JsonValue& doc, const std::string& path) {
  if (!doc.is_object())
    throw ParseError(path, doc.line(), std::string("expected a sphere or ellipsoid object, found ") + to_string(doc.kind()));
  const std::string& type = json_string(json_member(doc, "type", path), "\"type\"", path);
  Quadric q;
  if (type == "sphere") {
    json_only_members(doc, {"type", "center", "radius"}, path);
    q.pose.centre = json_point(json_member(doc, "center", path), "\"center\"", path);
    const JsonValue& rv = json_member(doc, "radius", path);
    const double r = json_number(rv, "\"radius\"", path);
    if (!(r > 0.0 && std::isfinite(r))) throw ParseError(path, rv.line(), "expected a positive radius, found " + format_double(r));
    q.pose.axes = {r, r, r};
    return q;
  }
  if (type == "ellipsoid") {
    json_only_members(doc, {"type", "center", "axes", "rotation"}, path);
    q.sphere = false;
    q.pose.centre = json_point(json_member(doc, "center", path), "\"center\"", path);
    const JsonValue& axes_value = json_member(doc, "axes", path);
    const Point3 axes = json_point(axes_value, "\"axes\"", path);
    for (const double a : axes)
      if (!(a > 0.0 && std::isfinite(a)))
        throw ParseError(path, axes_value.line(), "expected positive semi-axes, found " + format_double(a));
    q.pose.axes = {axes[0], axes[1], axes[2]};
    Matrix3 rot{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    if (const JsonValue* r = doc.find("rotation")) {
      if (!r->is_array() || r->items().size() != 3)
        throw ParseError(path, r->line(), "expected \"rotation\" as 3 rows of 3 numbers (row-major)");
      for (int i = 0; i < 3; ++i) rot[i] = json_point(r->items()[i], "a row of \"rotation\"", path);
      try {
        EllipsoidTarget check(q.pose.centre, q.pose.axes, rot);  // orthonormal, det +1
      } catch (const std::invalid_argument& e) {
        throw ParseError(path, r->line(), e.what());
      }
    }
    // EllipsoidPose keeps the axes' directions as rows: R^T.
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) q.pose.rotation[i][k] = rot[k][i];
    return q;
  }
  throw ParseError(path, json_member(doc, "type", path).line(),
                   "expected \"type\" \"sphere\" or \"ellipsoid\", found \"" + type + "\"");
}

VolumeTargetSpec read_volume_target(const std::string& path, std::vector<std::pair<std::string, std::string>>& files,
                                    std::vector<std::string>& notes) {
  if (lower_extension(path) != ".json") {
    format_from_path(path);  // ParseError naming the supported extensions
    return read_target_mesh(path, files, notes);
  }
  const std::string text = read_file(path);
  files.emplace_back(path, sha256_hex(text));
  return parse_volume_target(text, path);
}

VolumeTargetSpec parse_volume_target(std::string_view text, const std::string& path) {
  const JsonValue doc = parse_json(text, path);
  if (!doc.is_object())
    throw ParseError(path, doc.line(), std::string("expected an object {\"outer\": ..., \"inner\": [...]}, found ") +
                                           to_string(doc.kind()));
  json_only_members(doc, {"outer", "inner"}, path);
  VolumeTargetSpec spec;
  const Quadric outer = parse_quadric(json_member(doc, "outer", path), path);
  spec.sphere = outer.sphere;
  spec.outer = outer.pose;
  if (const JsonValue* inner = doc.find("inner")) {
    if (!inner->is_array())
      throw ParseError(path, inner->line(), std::string("expected \"inner\" as an array, found ") + to_string(inner->kind()));
    for (const JsonValue& e : inner->items()) {
      if (!e.is_object())
        throw ParseError(path, e.line(), std::string("expected an inner target {\"label\": l, \"shape\": \"auto\" | {...}}, found ") +
                                             to_string(e.kind()));
      json_only_members(e, {"label", "labels", "shape"}, path);
      InnerTargetSpec in;
      const JsonValue* one = e.find("label");
      const JsonValue* many = e.find("labels");
      if ((one != nullptr) == (many != nullptr))
        throw ParseError(path, e.line(), "expected exactly one of \"label\" (an integer) and \"labels\" (an array)");
      if (one) in.labels.push_back(json_label(*one, path));
      if (many) {
        if (!many->is_array() || many->items().empty())
          throw ParseError(path, many->line(), "expected \"labels\" as a non-empty array of integers");
        for (const JsonValue& l : many->items()) in.labels.push_back(json_label(l, path));
      }
      const JsonValue& shape = json_member(e, "shape", path);
      if (shape.is_string()) {
        if (shape.string() != "auto")
          throw ParseError(path, shape.line(), "expected \"shape\" \"auto\" or an ellipsoid object, found \"" + shape.string() + "\"");
        in.automatic = true;
      } else {
        const Quadric q = parse_quadric(shape, path);
        in.automatic = false;
        in.pose = q.pose;
      }
      for (const InnerTargetSpec& prev : spec.inner)
        for (const std::int32_t l : in.labels)
          if (std::find(prev.labels.begin(), prev.labels.end(), l) != prev.labels.end())
            throw ParseError(path, e.line(), "label " + std::to_string(l) + " is in two inner targets");
      spec.inner.push_back(in);
    }
  }
  return spec;
}

}  // namespace vsdm::cli
