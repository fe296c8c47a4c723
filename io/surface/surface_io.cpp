#include "io/surface/surface_io.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "io/common/double_format.h"
#include "io/common/file_util.h"
#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"

namespace vsdm {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

void append_point(std::string& out, const Point3& p) {
  append_double(out, p[0]);
  out += ' ';
  append_double(out, p[1]);
  out += ' ';
  append_double(out, p[2]);
}

// A triangle naming one vertex twice is not a surface face.
bool repeats(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

std::string triangle_text(const Triangle& t, std::int64_t base) {
  return std::to_string(t[0] + base) + " " + std::to_string(t[1] + base) + " " + std::to_string(t[2] + base);
}

// Welds STL vertices: exactly equal coordinates (as values: -0 equals +0)
// are one vertex, numbered in order of first appearance.
class Welder {
 public:
  std::int32_t add(const Point3& p, SurfaceMesh& m) {
    Key k{};
    for (int i = 0; i < 3; ++i) {
      const double x = p[i] == 0.0 ? 0.0 : p[i];  // -0 -> +0
      std::memcpy(&k.bits[i], &x, sizeof x);
    }
    const auto it = index_.find(k);
    if (it != index_.end()) return it->second;
    const auto id = static_cast<std::int32_t>(m.points.size());
    m.points.push_back(p);
    index_.emplace(k, id);
    return id;
  }

 private:
  struct Key {
    std::uint64_t bits[3];
    bool operator==(const Key& o) const { return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2]; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ULL;
      for (const std::uint64_t b : k.bits) {
        h ^= b + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
        h *= 0xff51afd7ed558ccdULL;
      }
      return static_cast<std::size_t>(h ^ (h >> 33));
    }
  };
  std::unordered_map<Key, std::int32_t, Hash> index_;
};

void weld_note(SurfaceReadInfo& ri, std::size_t corners, std::size_t vertices) {
  ri.notes.push_back("welded " + std::to_string(corners) + " STL facet corners into " + std::to_string(vertices) +
                     " vertices (exactly equal coordinates)");
}

SurfaceMesh read_stl_ascii(std::string_view text, const std::string& source_name, SurfaceReadInfo& ri) {
  TextScanner s(text, source_name, '\0');
  SurfaceMesh m;
  Welder w;
  ri.format = SurfaceFormat::StlAscii;
  auto keyword = [&](std::string_view word) {
    const std::string_view tok = s.next_token(std::string("'") + std::string(word) + "'");
    if (!iequals(tok, word)) s.fail(std::string("'") + std::string(word) + "'", TextScanner::quote(tok));
  };
  std::size_t solids = 0;
  while (!s.at_end()) {
    keyword("solid");
    s.rest_of_line();  // the solid's name
    ++solids;
    while (true) {
      const std::string_view tok = s.next_token("'facet' or 'endsolid'");
      if (iequals(tok, "endsolid")) {
        s.rest_of_line();
        break;
      }
      if (!iequals(tok, "facet")) s.fail("'facet' or 'endsolid'", TextScanner::quote(tok));
      const std::size_t facet_line = s.line();
      keyword("normal");
      for (int i = 0; i < 3; ++i) s.next_double("normal component");
      keyword("outer");
      keyword("loop");
      Triangle t{};
      for (int c = 0; c < 3; ++c) {
        keyword("vertex");
        Point3 p;
        for (int i = 0; i < 3; ++i) p[i] = s.next_double("vertex coordinate");
        t[c] = w.add(p, m);
      }
      const std::string_view end = s.next_token("'endloop'");
      if (iequals(end, "vertex")) s.fail("'endloop' (STL facets are triangles)", "a fourth vertex");
      if (!iequals(end, "endloop")) s.fail("'endloop'", TextScanner::quote(end));
      keyword("endfacet");
      if (repeats(t))
        throw ParseError(source_name, facet_line,
                         "expected a facet with three distinct vertices, found two equal vertices");
      m.triangles.push_back(t);
    }
  }
  if (solids == 0) s.fail("'solid'", "end of file");
  if (m.triangles.empty()) s.fail_message("the file has no facet");
  weld_note(ri, 3 * m.triangles.size(), m.points.size());
  return m;
}

std::uint32_t le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

float le_float(const unsigned char* p) {
  const std::uint32_t u = le32(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

void put_le32(std::string& out, std::uint32_t u) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((u >> (8 * i)) & 0xff);
}

void put_le_float(std::string& out, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  put_le32(out, u);
}

SurfaceMesh read_stl_binary(std::string_view data, const std::string& source_name, std::uint32_t n,
                            SurfaceReadInfo& ri) {
  ri.format = SurfaceFormat::StlBinary;
  SurfaceMesh m;
  Welder w;
  if (n == 0) throw ParseError(source_name, 0, "the binary STL file has no triangle");
  m.triangles.reserve(n);  // the size was checked: 84 + 50 n bytes are there
  const auto* base = reinterpret_cast<const unsigned char*>(data.data());
  for (std::uint32_t i = 0; i < n; ++i) {
    const unsigned char* rec = base + 84 + 50 * static_cast<std::size_t>(i);
    Triangle t{};
    for (int c = 0; c < 3; ++c) {
      Point3 p;
      for (int k = 0; k < 3; ++k) {
        const float f = le_float(rec + 12 + 12 * c + 4 * k);
        if (!std::isfinite(f))
          throw ParseError(source_name, 0,
                           "triangle " + std::to_string(i) + " (byte " + std::to_string(84 + 50 * std::size_t(i)) +
                               "): expected a finite vertex coordinate, found " + (std::isnan(f) ? "nan" : "inf"));
        p[k] = static_cast<double>(f);
      }
      t[c] = w.add(p, m);
    }
    if (repeats(t))
      throw ParseError(source_name, 0,
                       "triangle " + std::to_string(i) + " (byte " + std::to_string(84 + 50 * std::size_t(i)) +
                           "): expected three distinct vertices, found two equal vertices");
    m.triangles.push_back(t);
  }
  weld_note(ri, 3 * m.triangles.size(), m.points.size());
  return m;
}

}  // namespace

const char* to_string(SurfaceFormat f) {
  switch (f) {
    case SurfaceFormat::Off: return "OFF";
    case SurfaceFormat::Obj: return "OBJ";
    case SurfaceFormat::StlAscii: return "STL (ASCII)";
    case SurfaceFormat::StlBinary: return "STL (binary)";
  }
  return "?";
}

bool is_surface_path(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == ".off" || e == ".obj" || e == ".stl";
}

SurfaceMesh read_off(std::string_view text, const std::string& source_name, SurfaceReadInfo* info) {
  TextScanner s(text, source_name, '#');
  SurfaceReadInfo local;
  SurfaceReadInfo& ri = info ? *info : local;
  ri.format = SurfaceFormat::Off;
  SurfaceMesh m;

  const std::string_view head = s.next_token("'OFF'");
  if (head != "OFF") s.fail("'OFF' (plain ASCII OFF)", TextScanner::quote(head));
  if (s.peek_token() == "BINARY") s.fail("an ASCII OFF file", "'OFF BINARY' (binary OFF is not supported)");
  const std::int64_t nv = s.next_int_in("vertex count", 0, INT32_MAX);
  const std::int64_t nf = s.next_int_in("face count", 0, INT32_MAX);
  s.next_int_in("edge count", 0, INT64_MAX);
  if (!s.at_eol()) s.fail("end of line after the counts 'V F E'", TextScanner::quote(s.peek_token()));
  s.check_count(nv, 6, "vertex count");
  m.points.resize(static_cast<std::size_t>(nv));
  for (Point3& p : m.points) {
    p[0] = s.next_double("x coordinate");
    p[1] = s.next_double_on_line("y coordinate");
    p[2] = s.next_double_on_line("z coordinate");
    if (!s.at_eol()) s.fail("end of line after a vertex's three coordinates", TextScanner::quote(s.peek_token()));
  }
  s.check_count(nf, 8, "face count");
  m.triangles.resize(static_cast<std::size_t>(nf));
  for (Triangle& t : m.triangles) {
    const std::int64_t k = s.next_int("vertex count of a face");
    if (k != 3) s.fail("3 (a triangle: mSDM needs triangle faces)", std::to_string(k));
    for (int i = 0; i < 3; ++i) {
      const std::int64_t v = s.next_int_on_line("vertex index");
      if (v < 0 || v >= nv) s.fail("a vertex index in [0, " + std::to_string(nv - 1) + "]", std::to_string(v));
      t[i] = static_cast<std::int32_t>(v);
    }
    // OFF allows a colour after the indices: up to four numbers.
    for (int extra = 0; !s.at_eol(); ++extra) {
      if (extra == 4) s.fail("end of line after a face's colour", TextScanner::quote(s.peek_token()));
      s.next_double_on_line("a colour component");
    }
    if (repeats(t)) s.fail("a triangle with three distinct vertices", "'" + triangle_text(t, 0) + "'");
  }
  if (!s.at_end()) s.fail("end of file after " + std::to_string(nf) + " faces", TextScanner::quote(s.peek_token()));
  if (m.triangles.empty()) s.fail_message("the file has no triangle");
  return m;
}

namespace {

// Parses the vertex index of an OBJ face corner "i", "i/t", "i//n", "i/t/n"
// (t and n are texture and normal indices, read past but checked).
bool obj_corner_index(std::string_view tok, std::int64_t& index) {
  std::string_view parts[3];
  std::size_t count = 0;
  while (true) {
    const std::size_t slash = tok.find('/');
    if (count == 3) return false;
    parts[count++] = tok.substr(0, slash);
    if (slash == std::string_view::npos) break;
    tok = tok.substr(slash + 1);
  }
  auto integer = [](std::string_view f, std::int64_t& x) {
    const auto r = std::from_chars(f.data(), f.data() + f.size(), x);
    return !f.empty() && r.ec == std::errc() && r.ptr == f.data() + f.size();
  };
  if (!integer(parts[0], index)) return false;
  std::int64_t unused = 0;
  if (count == 2 && !integer(parts[1], unused)) return false;
  if (count == 3 && ((!parts[1].empty() && !integer(parts[1], unused)) || !integer(parts[2], unused))) return false;
  return true;
}

}  // namespace

SurfaceMesh read_obj(std::string_view text, const std::string& source_name, SurfaceReadInfo* info) {
  TextScanner s(text, source_name, '#');
  SurfaceReadInfo local;
  SurfaceReadInfo& ri = info ? *info : local;
  ri.format = SurfaceFormat::Obj;
  SurfaceMesh m;
  struct Forward {
    std::size_t line;
    std::int64_t index;  // 1-based as written
  };
  std::vector<Forward> forward;  // faces naming a vertex not yet defined
  std::size_t skipped_attributes = 0, skipped_groups = 0, skipped_elements = 0;

  while (s.skip_space()) {
    const std::string_view kw = s.next_token("an OBJ statement");
    if (kw == "v") {
      Point3 p;
      p[0] = s.next_double_on_line("x coordinate");
      p[1] = s.next_double_on_line("y coordinate");
      p[2] = s.next_double_on_line("z coordinate");
      // "v x y z w" (w must be 1: no homogeneous division) or "v x y z r g b".
      int extra = 0;
      double first_extra = 1.0;
      while (!s.at_eol()) {
        if (extra == 3) s.fail("end of line after 'v x y z' (with an optional w or r g b)", TextScanner::quote(s.peek_token()));
        const double x = s.next_double_on_line("a vertex weight or colour");
        if (extra == 0) first_extra = x;
        ++extra;
      }
      if (extra == 2) s.fail("'v x y z', 'v x y z w' or 'v x y z r g b'", "five numbers");
      if (extra == 1 && first_extra != 1.0)
        s.fail("a vertex weight w = 1 (homogeneous vertices are not supported)", format_double(first_extra));
      if (m.points.size() >= static_cast<std::size_t>(INT32_MAX)) s.fail_message("too many vertices");
      m.points.push_back(p);
    } else if (kw == "f") {
      Triangle t{};
      int corners = 0;
      while (!s.at_eol()) {
        const std::string_view tok = s.next_token_on_line("a face corner");
        std::int64_t k = 0;
        if (!obj_corner_index(tok, k)) s.fail("a face corner 'i', 'i/t', 'i//n' or 'i/t/n'", TextScanner::quote(tok));
        if (corners == 3) s.fail("a triangle (mSDM needs triangle faces)", "a face with more than 3 corners");
        const auto nv = static_cast<std::int64_t>(m.points.size());
        std::int64_t idx;
        if (k > 0) {
          if (k > INT32_MAX) s.fail("a vertex index in int32 range", std::to_string(k));
          idx = k - 1;
          if (idx >= nv) forward.push_back({s.line(), k});
        } else if (k < 0) {
          idx = nv + k;
          if (idx < 0) s.fail("a relative vertex index in [-" + std::to_string(nv) + ", -1]", std::to_string(k));
        } else {
          s.fail("a vertex index (1-based, or negative relative)", "0");
        }
        t[corners++] = static_cast<std::int32_t>(idx);
      }
      if (corners < 3) s.fail("3 face corners", std::to_string(corners));
      if (repeats(t)) s.fail("a triangle with three distinct vertices", "'" + triangle_text(t, 1) + "'");
      m.triangles.push_back(t);
    } else if (kw == "vn" || kw == "vt" || kw == "vp") {
      s.rest_of_line();
      ++skipped_attributes;
    } else if (kw == "g" || kw == "o" || kw == "s" || kw == "usemtl" || kw == "mtllib") {
      s.rest_of_line();
      ++skipped_groups;
    } else if (kw == "l" || kw == "p") {
      s.rest_of_line();
      ++skipped_elements;
    } else if (kw == "curv" || kw == "curv2" || kw == "surf" || kw == "cstype" || kw == "deg" || kw == "bmat" ||
               kw == "step" || kw == "parm" || kw == "trim" || kw == "hole" || kw == "scrv" || kw == "sp" ||
               kw == "end" || kw == "con") {
      s.fail("a polygonal OBJ statement (free-form geometry is not supported)", TextScanner::quote(kw));
    } else {
      s.fail("an OBJ statement (v, f, vn, vt, vp, g, o, s, usemtl, mtllib, l, p)", TextScanner::quote(kw));
    }
  }
  const auto nv = static_cast<std::int64_t>(m.points.size());
  for (const Forward& f : forward)
    if (f.index > nv)
      throw ParseError(source_name, f.line,
                       "expected a vertex index in [1, " + std::to_string(nv) + "], found " + std::to_string(f.index));
  if (m.triangles.empty()) throw ParseError(source_name, s.line(), "the file has no triangle ('f' statement)");
  if (skipped_attributes) ri.notes.push_back("read past " + std::to_string(skipped_attributes) + " vn/vt/vp statements");
  if (skipped_groups) ri.notes.push_back("read past " + std::to_string(skipped_groups) + " g/o/s/usemtl/mtllib statements");
  if (skipped_elements) ri.notes.push_back("read past " + std::to_string(skipped_elements) + " line and point elements");
  return m;
}

SurfaceMesh read_stl(std::string_view data, const std::string& source_name, SurfaceReadInfo* info) {
  SurfaceReadInfo local;
  SurfaceReadInfo& ri = info ? *info : local;
  if (data.size() >= 84) {
    const std::uint32_t n = le32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
    if (84 + 50 * static_cast<std::uint64_t>(n) == data.size()) return read_stl_binary(data, source_name, n, ri);
  }
  std::size_t i = 0;
  while (i < data.size() && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
  if (data.size() - i >= 5 && iequals(data.substr(i, 5), "solid")) return read_stl_ascii(data, source_name, ri);
  if (data.size() < 84)
    throw ParseError(source_name, 0,
                     "expected an STL file ('solid ...' or an 84-byte binary header), found " +
                         std::to_string(data.size()) + " bytes");
  const std::uint32_t n = le32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
  throw ParseError(source_name, 0,
                   "expected 84 + 50 x " + std::to_string(n) + " = " + std::to_string(84 + 50 * std::uint64_t(n)) +
                       " bytes for a binary STL file announcing " + std::to_string(n) + " triangles, found " +
                       std::to_string(data.size()) + " bytes");
}

SurfaceMesh read_surface(const std::string& path, SurfaceReadInfo* info) {
  const std::string e = lower_extension(path);
  if (e != ".off" && e != ".obj" && e != ".stl")
    throw ParseError(path, 0, "expected a surface file (.off, .obj, .stl), found extension '" + e + "'");
  const std::string data = read_file(path);
  if (e == ".off") return read_off(data, path, info);
  if (e == ".obj") return read_obj(data, path, info);
  return read_stl(data, path, info);
}

std::string write_off_string(const SurfaceMesh& mesh) {
  std::string out;
  out.reserve(32 + mesh.points.size() * 64 + mesh.triangles.size() * 24);
  out += "OFF\n";
  append_int(out, static_cast<std::int64_t>(mesh.points.size()));
  out += ' ';
  append_int(out, static_cast<std::int64_t>(mesh.triangles.size()));
  out += " 0\n";
  for (const Point3& p : mesh.points) {
    append_point(out, p);
    out += '\n';
  }
  for (const Triangle& t : mesh.triangles) {
    out += '3';
    for (const std::int32_t v : t) {
      out += ' ';
      append_int(out, v);
    }
    out += '\n';
  }
  return out;
}

std::string write_obj_string(const SurfaceMesh& mesh) {
  std::string out;
  out.reserve(32 + mesh.points.size() * 64 + mesh.triangles.size() * 24);
  out += "# vsdm surface: ";
  append_int(out, static_cast<std::int64_t>(mesh.points.size()));
  out += " vertices, ";
  append_int(out, static_cast<std::int64_t>(mesh.triangles.size()));
  out += " triangles\n";
  for (const Point3& p : mesh.points) {
    out += "v ";
    append_point(out, p);
    out += '\n';
  }
  for (const Triangle& t : mesh.triangles) {
    out += 'f';
    for (const std::int32_t v : t) {
      out += ' ';
      append_int(out, static_cast<std::int64_t>(v) + 1);
    }
    out += '\n';
  }
  return out;
}

namespace {

Point3 unit_normal(const SurfaceMesh& m, const Triangle& t) {
  const Point3& a = m.points.at(t[0]);
  const Point3& b = m.points.at(t[1]);
  const Point3& c = m.points.at(t[2]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  Point3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(l > 0.0) || !std::isfinite(l)) return {0.0, 0.0, 0.0};
  for (double& x : n) x /= l;
  return n;
}

}  // namespace

std::string write_stl_ascii_string(const SurfaceMesh& mesh, std::string_view solid_name) {
  std::string out;
  out.reserve(64 + mesh.triangles.size() * 260);
  out += "solid ";
  out += solid_name;
  out += '\n';
  for (const Triangle& t : mesh.triangles) {
    out += "facet normal ";
    append_point(out, unit_normal(mesh, t));
    out += "\n outer loop\n";
    for (const std::int32_t v : t) {
      out += "  vertex ";
      append_point(out, mesh.points.at(v));
      out += '\n';
    }
    out += " endloop\nendfacet\n";
  }
  out += "endsolid ";
  out += solid_name;
  out += '\n';
  return out;
}

std::string write_stl_binary_string(const SurfaceMesh& mesh) {
  if (mesh.triangles.size() > 0xffffffffULL) throw std::runtime_error("binary STL holds at most 2^32-1 triangles");
  std::string out;
  out.reserve(84 + 50 * mesh.triangles.size());
  // The header must not start with "solid", or readers take it for ASCII.
  std::string header = "binary STL written by vsdm";
  header.resize(80, ' ');
  out += header;
  put_le32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const Triangle& t : mesh.triangles) {
    const Point3 n = unit_normal(mesh, t);
    for (const double x : n) put_le_float(out, static_cast<float>(x));
    for (const std::int32_t v : t)
      for (const double x : mesh.points.at(v)) put_le_float(out, static_cast<float>(x));
    out += '\0';
    out += '\0';
  }
  return out;
}

void write_surface(const std::string& path, const SurfaceMesh& mesh) {
  const std::string e = lower_extension(path);
  if (e == ".off") return write_file_atomic(path, write_off_string(mesh));
  if (e == ".obj") return write_file_atomic(path, write_obj_string(mesh));
  if (e == ".stl") return write_file_atomic(path, write_stl_ascii_string(mesh));
  throw ParseError(path, 0, "expected a surface file (.off, .obj, .stl), found extension '" + e + "'");
}

}  // namespace vsdm
