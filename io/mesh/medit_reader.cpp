#include "io/mesh/medit_reader.h"

#include <cstring>

#include "io/common/text_scanner.h"

namespace vsdm {
namespace {

bool iequals(std::string_view a, const char* b) {
  const std::size_t n = std::strlen(b);
  if (a.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// Sections we read past: name, numbers per item, and whether they are 3D
// elements of another kind (an error: silently dropping them would lose
// part of the volume).
struct SkippedSection {
  const char* name;
  int numbers;
  bool foreign_volume;
};
constexpr SkippedSection kSkipped[] = {
    {"Edges", 3, false},          {"Triangles", 4, false},       {"Quadrilaterals", 5, false},
    {"Corners", 1, false},        {"Ridges", 1, false},          {"RequiredVertices", 1, false},
    {"RequiredEdges", 1, false},  {"RequiredTriangles", 1, false}, {"RequiredQuadrilaterals", 1, false},
    {"RequiredTetrahedra", 1, false}, {"Normals", 3, false},     {"NormalAtVertices", 2, false},
    {"Tangents", 3, false},       {"TangentAtVertices", 2, false}, {"Crack", 2, false},
    {"Hexahedra", 9, true},       {"Prisms", 7, true},           {"Pyramids", 6, true},
};

}  // namespace

TetMesh read_medit(std::string_view text, const std::string& source_name, ReadInfo* info) {
  TextScanner s(text, source_name, '#');
  TetMesh m;
  ReadInfo local;
  ReadInfo& ri = info ? *info : local;
  ri.format = MeshFormat::Medit;

  std::string_view kw = s.next_token("'MeshVersionFormatted'");
  if (!iequals(kw, "MeshVersionFormatted")) s.fail("'MeshVersionFormatted'", TextScanner::quote(kw));
  const std::int64_t version = s.next_int("MeshVersionFormatted 1 or 2");
  if (version != 1 && version != 2) s.fail("MeshVersionFormatted 1 or 2", std::to_string(version));
  ri.version = std::to_string(version);

  bool have_dimension = false, have_vertices = false, have_tets = false;
  while (!s.at_end()) {
    kw = s.next_token("a section keyword");
    if (iequals(kw, "End")) break;
    if (iequals(kw, "Dimension")) {
      const std::int64_t dim = s.next_int("dimension 3");
      if (dim != 3) s.fail("Dimension 3", std::to_string(dim));
      have_dimension = true;
      continue;
    }
    if (!have_dimension) s.fail("'Dimension 3' before the first section", TextScanner::quote(kw));
    if (iequals(kw, "Vertices")) {
      if (have_vertices) s.fail_message("a second Vertices section");
      const std::int64_t n = s.next_int_in("vertex count", 0, INT32_MAX);
      s.check_count(n, 8, "vertex count");
      m.points.resize(static_cast<std::size_t>(n));
      for (auto& p : m.points) {
        p[0] = s.next_double("x coordinate");
        p[1] = s.next_double("y coordinate");
        p[2] = s.next_double("z coordinate");
        s.next_int_in("vertex ref", INT32_MIN, INT32_MAX);
      }
      have_vertices = true;
    } else if (iequals(kw, "Tetrahedra")) {
      if (have_tets) s.fail_message("a second Tetrahedra section");
      if (!have_vertices) s.fail("a Vertices section before Tetrahedra", TextScanner::quote(kw));
      const std::int64_t n = s.next_int_in("tetrahedron count", 0, INT32_MAX);
      s.check_count(n, 10, "tetrahedron count");
      const auto nv = static_cast<std::int64_t>(m.points.size());
      m.tets.resize(static_cast<std::size_t>(n));
      m.labels.resize(static_cast<std::size_t>(n));
      for (std::size_t t = 0; t < m.tets.size(); ++t) {
        for (int i = 0; i < 4; ++i)
          m.tets[t][i] = static_cast<std::int32_t>(s.next_int_in("vertex index (1-based)", 1, nv) - 1);
        m.labels[t] = static_cast<std::int32_t>(s.next_int_in("tetrahedron ref", INT32_MIN, INT32_MAX));
      }
      have_tets = true;
    } else {
      const SkippedSection* sec = nullptr;
      for (const auto& k : kSkipped)
        if (iequals(kw, k.name)) sec = &k;
      if (!sec) s.fail("a MEDIT section keyword (Vertices, Tetrahedra, Triangles, ..., End)", TextScanner::quote(kw));
      const std::int64_t n = s.next_int_in(std::string(sec->name) + " count", 0, INT32_MAX);
      if (sec->foreign_volume && n > 0)
        s.fail_message(std::string(sec->name) + " are not supported: vsdm reads tetrahedral meshes only");
      s.check_count(n, 2 * static_cast<std::uint64_t>(sec->numbers), std::string(sec->name) + " count");
      for (std::int64_t i = 0; i < n; ++i)
        for (int j = 0; j < sec->numbers; ++j) s.next_double(std::string("a number of ") + sec->name);
      if (n > 0) ri.notes.push_back("read past " + std::to_string(n) + " " + sec->name);
    }
  }
  if (!have_tets) s.fail("a Tetrahedra section", "end of file");
  if (m.tets.empty()) s.fail_message("the Tetrahedra section is empty");
  return m;
}

}  // namespace vsdm
