#include "io/mesh/tetgen_reader.h"

// TetGen .node / .ele (TetGen manual, section 5.2). '#' starts a comment.
//
//   .node: "npoints dim nattr nmarkers", then "index x y z attr... [marker]"
//   .ele:  "ntets nodes_per_tet nattr",  then "index n1 .. nk attr..."
//
// As in TetGen, trailing header fields may be omitted (dim 3, nodes_per_tet
// 4, no attributes, no markers). Data lines are strict: exactly the
// announced columns, one record per line, indices consecutive from the first
// one (0 or 1), and nothing after the last record. The first point index sets
// the base of the node references in the .ele file; the .ele file's own
// indices have their own base.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "io/common/double_format.h"
#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"

namespace vsdm {
namespace {

constexpr std::int64_t kInt32Max = std::numeric_limits<std::int32_t>::max();

std::string quoted(std::int64_t v) { return TextScanner::quote(std::to_string(v)); }

void end_of_line(TextScanner& s, std::string_view after) {
  if (!s.at_eol())
    s.fail("end of line after " + std::string(after), TextScanner::quote(s.peek_token()));
}

/// The next header field on the line, or `fallback` when the line has ended.
std::int64_t optional_field(TextScanner& s, std::string_view what, std::int64_t fallback) {
  return s.at_eol() ? fallback : s.next_int_on_line(what);
}

/// A column whose value is not used (point or extra tet attributes): any
/// number will do.
void skip_number_on_line(TextScanner& s, std::string_view what) {
  const std::string_view tok = s.next_token_on_line(what);
  if (!parse_double(tok)) s.fail(what, TextScanner::quote(tok));
}

/// Record i of a file must carry index base + i; the first one sets base (0 or 1).
void check_index(TextScanner& s, std::string_view what, std::int64_t i, std::int64_t index,
                 std::int64_t& base) {
  if (i == 0) {
    if (index != 0 && index != 1) s.fail("first " + std::string(what) + " 0 or 1", quoted(index));
    base = index;
  } else if (index != base + i) {
    s.fail(std::string(what) + " " + std::to_string(base + i) + " (indices are consecutive)",
           quoted(index));
  }
}

void expect_end(TextScanner& s, std::int64_t n, std::string_view items) {
  if (s.at_end()) return;
  const std::string_view tok = s.next_token("end of file");  // the error's line is this token's
  s.fail("end of file after " + std::to_string(n) + " " + std::string(items),
         TextScanner::quote(tok));
}

}  // namespace

TetMesh read_tetgen(std::string_view node_text, const std::string& node_name,
                    std::string_view ele_text, const std::string& ele_name, ReadInfo* info) {
  TetMesh mesh;
  std::int64_t base = 0;
  std::int64_t npoints = 0;
  {
    TextScanner s(node_text, node_name, '#');
    npoints = s.next_int("number of points");
    if (npoints < 1) s.fail("at least one point", quoted(npoints));
    const std::int64_t dim = optional_field(s, "dimension", 3);
    if (dim != 3) s.fail("dimension 3", quoted(dim));
    const std::int64_t nattr = optional_field(s, "number of point attributes", 0);
    if (nattr < 0) s.fail("number of point attributes >= 0", quoted(nattr));
    const std::int64_t nmarkers = optional_field(s, "number of boundary markers", 0);
    if (nmarkers != 0 && nmarkers != 1) s.fail("number of boundary markers 0 or 1", quoted(nmarkers));
    end_of_line(s, "the .node header");
    s.check_count(npoints, 8, "number of points");  // "1 0 0 0\n"
    if (npoints > kInt32Max) s.fail("at most " + std::to_string(kInt32Max) + " points", quoted(npoints));
    mesh.points.reserve(static_cast<std::size_t>(npoints));
    for (std::int64_t i = 0; i < npoints; ++i) {
      check_index(s, "point index", i, s.next_int("point index"), base);
      Point3 p;
      p[0] = s.next_double_on_line("x coordinate");
      p[1] = s.next_double_on_line("y coordinate");
      p[2] = s.next_double_on_line("z coordinate");
      for (std::int64_t k = 0; k < nattr; ++k) skip_number_on_line(s, "point attribute");
      if (nmarkers == 1) s.next_int_on_line("boundary marker");
      end_of_line(s, "the point");
      mesh.points.push_back(p);
    }
    expect_end(s, npoints, "points");
  }

  std::vector<std::string> notes;
  {
    TextScanner s(ele_text, ele_name, '#');
    const std::int64_t ntets = s.next_int("number of tetrahedra");
    if (ntets < 1) s.fail("at least one tetrahedron", quoted(ntets));
    const std::int64_t corners = optional_field(s, "number of nodes per tetrahedron", 4);
    if (corners != 4 && corners != 10) s.fail("4 or 10 nodes per tetrahedron", quoted(corners));
    const std::int64_t nattr = optional_field(s, "number of tetrahedron attributes", 0);
    if (nattr < 0) s.fail("number of tetrahedron attributes >= 0", quoted(nattr));
    end_of_line(s, "the .ele header");
    // "1 1 2 3 4\n": two bytes per column at least.
    s.check_count(ntets, 2 * static_cast<std::uint64_t>(1 + corners), "number of tetrahedra");
    mesh.tets.reserve(static_cast<std::size_t>(ntets));
    mesh.labels.reserve(static_cast<std::size_t>(ntets));
    const std::int64_t last = base + npoints - 1;
    const std::string range =
        "a point index in [" + std::to_string(base) + ", " + std::to_string(last) + "]";
    std::int64_t ele_base = 0;
    for (std::int64_t i = 0; i < ntets; ++i) {
      check_index(s, "tetrahedron index", i, s.next_int("tetrahedron index"), ele_base);
      Tet t{};
      for (std::int64_t k = 0; k < corners; ++k) {
        const std::int64_t v = s.next_int_on_line("point index");
        if (v < base || v > last) s.fail(range, quoted(v));
        // The first 4 nodes of a 10-node tet are its corners.
        if (k < 4) t[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(v - base);
      }
      std::int32_t label = 0;
      for (std::int64_t k = 0; k < nattr; ++k) {
        if (k > 0) {
          skip_number_on_line(s, "tetrahedron attribute");
          continue;
        }
        // TetGen writes the region attribute as a double ("1", "-2", "1.0").
        const std::string_view tok = s.next_token_on_line("region attribute");
        const std::optional<double> a = parse_double(tok);
        if (!a || !(*a >= -2147483648.0 && *a <= 2147483647.0) || *a != std::floor(*a))
          s.fail("an integral region attribute in the int32 range", TextScanner::quote(tok));
        label = static_cast<std::int32_t>(*a);
      }
      end_of_line(s, "the tetrahedron");
      mesh.tets.push_back(t);
      mesh.labels.push_back(label);
    }
    expect_end(s, ntets, "tetrahedra");
    if (nattr == 0) notes.push_back("no region attribute: all tetrahedra labelled 0");
    if (nattr > 1)
      notes.push_back(std::to_string(nattr) +
                      " tetrahedron attributes: the first (region) is the label, the others are "
                      "ignored");
    if (corners == 10)
      notes.push_back(
          "10-node tetrahedra: kept the 4 corner nodes; their edge nodes remain as vertices "
          "that no tetrahedron uses");
  }

  if (info != nullptr) {
    info->format = MeshFormat::TetGen;
    info->version.clear();
    for (std::string& note : notes) info->notes.push_back(std::move(note));
  }
  return mesh;
}

void tetgen_pair_paths(const std::string& path, std::string& node_path, std::string& ele_path) {
  const auto ends_with = [&](std::string_view suffix) {
    return path.size() >= suffix.size() &&
           std::string_view(path).substr(path.size() - suffix.size()) == suffix;
  };
  std::string stem;
  if (ends_with(".node"))
    stem = path.substr(0, path.size() - 5);
  else if (ends_with(".ele"))
    stem = path.substr(0, path.size() - 4);
  else
    throw ParseError(path, 0, "expected a .node or .ele file");
  node_path = stem + ".node";
  ele_path = stem + ".ele";
}

}  // namespace vsdm
