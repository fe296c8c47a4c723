#include "python/arrays.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "io/common/sha256.h"
#include "python/errors.h"

namespace py = pybind11;

namespace vsdm::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// An integer array of the given trailing width (0: one dimension), as
// int64; with int32_only, every value must fit int32.
py::array_t<std::int64_t, py::array::c_style> integer_array(py::handle h, const char* name, py::ssize_t width,
                                                            const char* expected, bool int32_only = true) {
  py::array a = py::array::ensure(h);
  if (!a) throw InputFailure(std::string(name) + ": expected " + expected + ", found a " + std::string(py::str(py::type::of(h))));
  if (a.size() > 0 && a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
    throw InputFailure(std::string(name) + ": expected " + expected + ", found dtype " + std::string(py::str(a.dtype())) +
                       " (vertex ids and labels are never rounded)");
  const bool ok = width == 0 ? a.ndim() == 1 : (a.ndim() == 2 && a.shape(1) == width) || (a.ndim() == 1 && a.size() == 0);
  if (!ok) throw InputFailure(std::string(name) + ": expected " + expected + ", found shape " + shape_text(a));
  // Integer dtypes widen to int64 without loss (an empty array of any
  // dtype converts); uint64 does not, and is refused.
  py::array_t<std::int64_t, py::array::c_style> out;
  if (a.size() == 0) out = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  else out = py::array_t<std::int64_t, py::array::c_style>::ensure(a);
  if (!out)
    throw InputFailure(std::string(name) + ": expected " + expected + ", found dtype " + std::string(py::str(a.dtype())) +
                       " (convert it to int32 or int64)");
  const std::int64_t* v = out.data();
  if (int32_only)
    for (py::ssize_t i = 0; i < out.size(); ++i)
      if (v[i] < std::numeric_limits<std::int32_t>::min() || v[i] > std::numeric_limits<std::int32_t>::max())
        throw InputFailure(std::string(name) + ": value " + std::to_string(v[i]) + " at flat index " +
                           std::to_string(i) + " does not fit int32");
  return out;
}

}  // namespace

TetMesh mesh_from_arrays(py::handle points, py::handle tets, py::handle labels) {
  TetMesh mesh;
  {
    py::array a = py::array::ensure(points);
    if (!a) throw InputFailure("points: expected an (n, 3) array of float64, found a " + std::string(py::str(py::type::of(points))));
    const char kind = a.dtype().kind();
    if (a.size() > 0 && kind != 'f' && kind != 'i' && kind != 'u')
      throw InputFailure("points: expected an (n, 3) array of float64, found dtype " + std::string(py::str(a.dtype())));
    if (!(a.ndim() == 2 && a.shape(1) == 3) && !(a.ndim() == 1 && a.size() == 0))
      throw InputFailure("points: expected an (n, 3) array of float64, found shape " + shape_text(a));
    if (kind == 'f' && a.dtype().itemsize() > 8)
      throw InputFailure("points: expected float64, found " + std::string(py::str(a.dtype())) + " (it would be rounded)");
    if (kind != 'f' && a.size() > 0) {
      // Integers become doubles only when they are exact in binary64.
      const auto i = integer_array(a, "points", 3, "an (n, 3) array of float64", false);
      for (py::ssize_t k = 0; k < i.size(); ++k)
        if (i.data()[k] > (std::int64_t(1) << 53) || i.data()[k] < -(std::int64_t(1) << 53))
          throw InputFailure("points: integer " + std::to_string(i.data()[k]) + " is not exact in float64");
    }
    auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!d) throw InputFailure("points: cannot be read as float64");
    const auto n = static_cast<std::size_t>(d.size() / 3);
    mesh.points.resize(n);
    if (n) std::memcpy(mesh.points.data(), d.data(), n * sizeof(Point3));
  }
  {
    const auto t = integer_array(tets, "tets", 4, "an (m, 4) array of int32 vertex ids");
    const auto m = static_cast<std::size_t>(t.size() / 4);
    mesh.tets.resize(m);
    for (std::size_t i = 0; i < m; ++i)
      for (int k = 0; k < 4; ++k) mesh.tets[i][k] = static_cast<std::int32_t>(t.data()[4 * i + k]);
  }
  if (labels.is_none()) {
    mesh.labels.assign(mesh.tets.size(), 0);
  } else {
    const auto l = integer_array(labels, "labels", 0, "an (m,) array of int32 labels");
    if (static_cast<std::size_t>(l.size()) != mesh.tets.size())
      throw InputFailure("labels: expected one label per tet (" + std::to_string(mesh.tets.size()) + "), found " +
                         std::to_string(l.size()));
    mesh.labels.resize(mesh.tets.size());
    for (std::size_t i = 0; i < mesh.labels.size(); ++i) mesh.labels[i] = static_cast<std::int32_t>(l.data()[i]);
  }
  return mesh;
}

void require_indices_in_range_and_finite(const TetMesh& mesh) {
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (const std::int32_t v : mesh.tets[t])
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.points.size())
        throw InputFailure("tets: tet " + std::to_string(t) + " names vertex " + std::to_string(v) + ", outside [0, " +
                           std::to_string(mesh.points.size()) + ")");
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    for (const double x : mesh.points[i])
      if (!std::isfinite(x)) throw InputFailure("points: vertex " + std::to_string(i) + " has a non-finite coordinate");
}

py::array_t<double> points_array(const std::vector<Point3>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t(3)});
  if (!points.empty()) std::memcpy(a.mutable_data(), points.data(), points.size() * sizeof(Point3));
  return a;
}

py::array_t<std::int32_t> tets_array(const std::vector<Tet>& tets) {
  py::array_t<std::int32_t> a({static_cast<py::ssize_t>(tets.size()), py::ssize_t(4)});
  if (!tets.empty()) std::memcpy(a.mutable_data(), tets.data(), tets.size() * sizeof(Tet));
  return a;
}

py::array_t<std::int32_t> int_array(const std::vector<std::int32_t>& values) {
  py::array_t<std::int32_t> a(static_cast<py::ssize_t>(values.size()));
  if (!values.empty()) std::memcpy(a.mutable_data(), values.data(), values.size() * sizeof(std::int32_t));
  return a;
}

py::array_t<double> double_array(const std::vector<double>& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  if (!values.empty()) std::memcpy(a.mutable_data(), values.data(), values.size() * sizeof(double));
  return a;
}

std::string arrays_digest(const TetMesh& mesh) {
  // The arrays' bytes are the vectors' bytes on a little-endian machine
  // (Point3 and Tet are packed arrays); a big-endian one would need swaps.
  static_assert(sizeof(Point3) == 3 * sizeof(double) && sizeof(Tet) == 4 * sizeof(std::int32_t));
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the digest is of little-endian bytes");
  Sha256 h;
  h.update(mesh.points.data(), mesh.points.size() * sizeof(Point3));
  h.update(mesh.tets.data(), mesh.tets.size() * sizeof(Tet));
  h.update(mesh.labels.data(), mesh.labels.size() * sizeof(std::int32_t));
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const std::uint8_t b : h.finish()) {
    out += hex[b >> 4];
    out += hex[b & 15];
  }
  return out;
}

}  // namespace vsdm::python
