#include "io/mesh/gmsh_reader.h"

// Gmsh .msh ASCII, formats 2.0/2.1/2.2 and 4.1 (gmsh.info, "MSH file format").
//
// The reader is line-oriented: a node, an element, an entity and every count
// line is one line of the file, as Gmsh writes them, so a short or long
// record is reported at its own line instead of shifting every token after
// it. Sections are read in any order except that $Nodes comes before
// $Elements, and (4.1) $Entities before $Elements, as the format requires.
//
// Decisions:
//   - 10-node tetrahedra (type 11) keep their 4 corner nodes (Gmsh numbers the
//     corners first); the 6 edge nodes stay in the point list, unused by any
//     tet, and a note says so. Every other 3D type is an error naming it.
//   - 0D, 1D and 2D elements of any fixed-size type are checked (node tags
//     must exist) and skipped, counted in a note.
//   - Parametric nodes (4.1, parametric == 1) are accepted; their entityDim
//     parametric coordinates are read and dropped.
//   - Unknown sections ($NodeData, $Periodic, ...) are skipped with a note;
//     $PhysicalNames is skipped silently (labels are the numeric tags).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/common/double_format.h"
#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"
#include "io/mesh/gmsh_binary_reader.h"
#include "io/mesh/gmsh_mesh.h"

namespace vsdm {
namespace {

using gmsh::ElementType;
using gmsh::GmshMesh;

// The most nodes of a fixed-size element type (the 125-node hexahedron).
constexpr int kMaxElementNodes = 125;

constexpr std::int64_t kInt32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kInt32Max = std::numeric_limits<std::int32_t>::max();

std::string quoted(std::int64_t v) { return TextScanner::quote(std::to_string(v)); }

/// The current line must have no further token.
void end_of_line(TextScanner& s, std::string_view after) {
  if (!s.at_eol())
    s.fail("end of line after " + std::string(after), TextScanner::quote(s.peek_token()));
}

std::int64_t int_in_on_line(TextScanner& s, std::string_view what, std::int64_t lo,
                            std::int64_t hi) {
  const std::int64_t v = s.next_int_on_line(what);
  if (v < lo || v > hi)
    s.fail(std::string(what) + " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
           quoted(v));
  return v;
}

/// A count that starts a line (or follows on it), never negative.
std::int64_t count_on_line(TextScanner& s, std::string_view what) {
  return int_in_on_line(s, what, 0, std::numeric_limits<std::int64_t>::max());
}

class GmshReader {
 public:
  GmshReader(std::string_view text, const std::string& source_name)
      : text_(text), s_(text, source_name, '\0'), m_(source_name, false) {}

  TetMesh read(ReadInfo* info);

 private:
  /// false: the file is binary (file type 1), for read_gmsh_binary.
  bool read_mesh_format();
  void skip_section(const std::string& name);
  void read_nodes2();
  void read_elements2();
  void read_entities4();
  void read_nodes4();
  void read_elements4();
  void read_element_nodes(const ElementType& et, std::int32_t label);

  std::string_view text_;
  TextScanner s_;
  GmshMesh m_;
  int major_ = 0;
  std::string version_;
  GmshBinaryStart binary_;
};

bool GmshReader::read_mesh_format() {
  s_.expect_word("$MeshFormat");
  end_of_line(s_, "'$MeshFormat'");
  const std::string_view vtok = s_.next_token("format version");
  const std::optional<double> v = parse_double(vtok);
  // Gmsh itself reads the version as a number, so "2.20" is 2.2.
  if (v && (*v == 2.0 || *v == 2.1 || *v == 2.2)) {
    major_ = 2;
    version_ = *v == 2.0 ? "2.0" : *v == 2.1 ? "2.1" : "2.2";
  } else if (v && *v == 4.1) {
    major_ = 4;
    version_ = "4.1";
  } else {
    s_.fail("format version 2.0, 2.1, 2.2 or 4.1", TextScanner::quote(vtok));
  }
  const std::int64_t file_type = int_in_on_line(s_, "file type (0 ASCII, 1 binary)", 0, 1);
  const std::int64_t data_size = int_in_on_line(s_, "data size", 1, 16);
  end_of_line(s_, "the format line");
  if (file_type == 1) {
    binary_ = {major_, version_, static_cast<int>(data_size), text_.size() - s_.bytes_left(), s_.line()};
    return false;
  }
  s_.expect_word("$EndMeshFormat");
  end_of_line(s_, "'$EndMeshFormat'");
  return true;
}

void GmshReader::skip_section(const std::string& name) {
  const std::string end = "$End" + name;
  for (;;) {
    const std::string_view tok = s_.next_token("'" + end + "'");
    if (tok == end) break;
    s_.skip_line();
  }
  end_of_line(s_, "'" + end + "'");
}

// 2.x: "$Nodes", n, n lines "tag x y z", "$EndNodes".
void GmshReader::read_nodes2() {
  m_.begin_nodes(s_.line());
  const std::int64_t n = s_.next_int("number of nodes");
  end_of_line(s_, "the number of nodes");
  s_.check_count(n, 8, "number of nodes");  // "1 0 0 0\n"
  m_.reserve_nodes(n, s_.line());
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t tag = s_.next_int("node tag");
    if (tag < 1) s_.fail("node tag >= 1", quoted(tag));
    const std::size_t line = s_.line();
    Point3 p;
    p[0] = s_.next_double_on_line("x coordinate");
    p[1] = s_.next_double_on_line("y coordinate");
    p[2] = s_.next_double_on_line("z coordinate");
    end_of_line(s_, "the node coordinates");
    m_.add_node(tag, p, line);
  }
  s_.expect_word("$EndNodes");
  end_of_line(s_, "'$EndNodes'");
  m_.end_nodes();
}

// The node tags of one element, on the current line. Every tag must name a
// node; tets keep their first 4 (the corners, for type 11 too).
void GmshReader::read_element_nodes(const ElementType& et, std::int32_t label) {
  std::int32_t nodes[kMaxElementNodes];
  for (int k = 0; k < et.nodes; ++k) nodes[k] = m_.node_index(s_.next_int_on_line("node tag"), s_.line());
  m_.add_element(et, nodes, label);
}

// 2.x: "$Elements", n, n lines "tag type ntags tag... node...", "$EndElements".
// The first tag is the physical one, the label.
void GmshReader::read_elements2() {
  m_.begin_elements(s_.line());
  const std::int64_t n = s_.next_int("number of elements");
  end_of_line(s_, "the number of elements");
  s_.check_count(n, 8, "number of elements");  // "1 15 0 1\n"
  for (std::int64_t i = 0; i < n; ++i) {
    s_.next_int("element tag");
    const ElementType& et = m_.element_type(s_.next_int_on_line("element type"), s_.line());
    const std::int64_t ntags = count_on_line(s_, "number of tags");
    std::int64_t tags[2] = {0, 0};
    for (std::int64_t k = 0; k < ntags; ++k) {
      const std::int64_t t =
          k == 0 ? int_in_on_line(s_, "physical tag", kInt32Min, kInt32Max) : s_.next_int_on_line("element tag");
      if (k < 2) tags[k] = t;
    }
    read_element_nodes(et, m_.label2(tags, ntags, et.dim, s_.line()));
    end_of_line(s_, "the element's nodes");
  }
  s_.expect_word("$EndElements");
  end_of_line(s_, "'$EndElements'");
}

// 4.1: "numPoints numCurves numSurfaces numVolumes", then one line per entity:
//   point:  tag x y z numPhysical phys...
//   others: tag minx miny minz maxx maxy maxz numPhysical phys... numBounding bound...
// Only the volumes are kept: their first physical tag labels their tets.
void GmshReader::read_entities4() {
  m_.begin_entities(s_.line());
  static const char* const kWhat[4] = {"number of point entities", "number of curve entities",
                                       "number of surface entities", "number of volume entities"};
  std::int64_t counts[4];
  counts[0] = s_.next_int(kWhat[0]);
  if (counts[0] < 0) s_.fail(std::string(kWhat[0]) + " >= 0", quoted(counts[0]));
  for (int d = 1; d < 4; ++d) counts[d] = count_on_line(s_, kWhat[d]);
  end_of_line(s_, "the entity counts");
  for (int d = 0; d < 4; ++d) s_.check_count(counts[d], 10, kWhat[d]);  // "1 0 0 0 0\n"
  for (int d = 0; d < 4; ++d) {
    for (std::int64_t i = 0; i < counts[d]; ++i) {
      const std::int64_t tag = s_.next_int("entity tag");
      if (tag < kInt32Min || tag > kInt32Max) s_.fail("entity tag in the int32 range", quoted(tag));
      const std::size_t line = s_.line();
      // The bounding box (or the point) does not matter here, only that it is numbers.
      for (int k = 0; k < (d == 0 ? 3 : 6); ++k) {
        const std::string_view tok = s_.next_token_on_line("entity coordinate");
        if (!parse_double(tok)) s_.fail("entity coordinate", TextScanner::quote(tok));
      }
      const std::int64_t nphys = count_on_line(s_, "number of physical tags");
      std::int32_t first = static_cast<std::int32_t>(tag);
      for (std::int64_t k = 0; k < nphys; ++k) {
        const auto p =
            static_cast<std::int32_t>(int_in_on_line(s_, "physical tag", kInt32Min, kInt32Max));
        if (k == 0) first = p;
      }
      if (d > 0) {
        const std::int64_t nbound = count_on_line(s_, "number of bounding entities");
        for (std::int64_t k = 0; k < nbound; ++k) s_.next_int_on_line("bounding entity tag");
      }
      end_of_line(s_, "the entity");
      if (d == 3) m_.add_volume(tag, first, nphys, line);
    }
  }
  s_.expect_word("$EndEntities");
  end_of_line(s_, "'$EndEntities'");
  m_.end_entities();
}

// 4.1: "numEntityBlocks numNodes minNodeTag maxNodeTag", then per block
// "entityDim entityTag parametric numNodesInBlock", that many tag lines, that
// many coordinate lines "x y z [u [v [w]]]".
void GmshReader::read_nodes4() {
  m_.begin_nodes(s_.line());
  const std::int64_t nblocks = s_.next_int("number of node blocks");
  if (nblocks < 0) s_.fail("number of node blocks >= 0", quoted(nblocks));
  const std::int64_t n = count_on_line(s_, "number of nodes");
  count_on_line(s_, "minimum node tag");
  count_on_line(s_, "maximum node tag");
  end_of_line(s_, "the $Nodes header");
  s_.check_count(nblocks, 8, "number of node blocks");  // "0 1 0 0\n"
  s_.check_count(n, 8, "number of nodes");              // "1\n0 0 0\n"
  m_.reserve_nodes(n, s_.line());
  std::vector<std::pair<std::int64_t, std::size_t>> block_tags;
  std::int64_t total = 0;
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::int64_t dim = s_.next_int("entity dimension");
    if (dim < 0 || dim > 3) s_.fail("entity dimension in [0, 3]", quoted(dim));
    s_.next_int_on_line("entity tag");
    const std::int64_t parametric = int_in_on_line(s_, "parametric flag", 0, 1);
    const std::int64_t nb = count_on_line(s_, "number of nodes in the block");
    end_of_line(s_, "the node block header");
    if (nb > n - total)
      s_.fail("at most " + std::to_string(n - total) + " more nodes (the $Nodes header announces " +
                  std::to_string(n) + ")",
              quoted(nb));
    s_.check_count(nb, 8, "number of nodes in the block");
    block_tags.clear();
    for (std::int64_t j = 0; j < nb; ++j) {
      const std::int64_t tag = s_.next_int("node tag");
      if (tag < 1) s_.fail("node tag >= 1", quoted(tag));
      block_tags.emplace_back(tag, s_.line());
      end_of_line(s_, "the node tag");
    }
    for (std::int64_t j = 0; j < nb; ++j) {
      Point3 p;
      p[0] = s_.next_double("x coordinate");
      p[1] = s_.next_double_on_line("y coordinate");
      p[2] = s_.next_double_on_line("z coordinate");
      // u if dim >= 1, v if dim >= 2, w if dim == 3: not needed for a tet mesh.
      for (std::int64_t k = 0; parametric == 1 && k < dim; ++k)
        s_.next_double_on_line("parametric coordinate");
      end_of_line(s_, "the node coordinates");
      m_.add_node(block_tags[static_cast<std::size_t>(j)].first, p, block_tags[static_cast<std::size_t>(j)].second);
    }
    total += nb;
  }
  s_.expect_word("$EndNodes");
  if (total != n)
    s_.fail(std::to_string(n) + " nodes as the $Nodes header announces", quoted(total));
  end_of_line(s_, "'$EndNodes'");
  m_.end_nodes();
}

// 4.1: "numEntityBlocks numElements minElementTag maxElementTag", then per
// block "entityDim entityTag elementType numElementsInBlock" and that many
// lines "tag node...".
void GmshReader::read_elements4() {
  m_.begin_elements(s_.line());
  const std::int64_t nblocks = s_.next_int("number of element blocks");
  if (nblocks < 0) s_.fail("number of element blocks >= 0", quoted(nblocks));
  const std::int64_t n = count_on_line(s_, "number of elements");
  count_on_line(s_, "minimum element tag");
  count_on_line(s_, "maximum element tag");
  end_of_line(s_, "the $Elements header");
  s_.check_count(nblocks, 8, "number of element blocks");  // "0 1 15 0\n"
  s_.check_count(n, 4, "number of elements");              // "1 1\n"
  std::int64_t total = 0;
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::int64_t dim = s_.next_int("entity dimension");
    if (dim < 0 || dim > 3) s_.fail("entity dimension in [0, 3]", quoted(dim));
    const std::int64_t entity_tag = s_.next_int_on_line("entity tag");
    const std::int64_t type = s_.next_int_on_line("element type");
    const ElementType& et = m_.element_type(type, s_.line());
    if (et.dim != dim)
      s_.fail("an element type of dimension " + std::to_string(dim),
              "element type " + std::to_string(type) + " (" + et.name + ")");
    const std::int64_t nb = count_on_line(s_, "number of elements in the block");
    end_of_line(s_, "the element block header");
    if (nb > n - total)
      s_.fail("at most " + std::to_string(n - total) +
                  " more elements (the $Elements header announces " + std::to_string(n) + ")",
              quoted(nb));
    s_.check_count(nb, 2 * (1 + static_cast<std::uint64_t>(et.nodes)),
                   "number of elements in the block");
    const std::int32_t label = et.dim == 3 ? m_.volume_label(entity_tag, s_.line()) : 0;
    for (std::int64_t j = 0; j < nb; ++j) {
      s_.next_int("element tag");
      read_element_nodes(et, label);
      end_of_line(s_, "the element's nodes");
    }
    total += nb;
  }
  s_.expect_word("$EndElements");
  if (total != n)
    s_.fail(std::to_string(n) + " elements as the $Elements header announces", quoted(total));
  end_of_line(s_, "'$EndElements'");
}

TetMesh GmshReader::read(ReadInfo* info) {
  if (!read_mesh_format()) return read_gmsh_binary(text_, s_.source(), binary_, info);
  while (!s_.at_end()) {
    const std::string_view tok = s_.next_token("section header");
    if (tok.size() < 2 || tok[0] != '$' || tok.substr(0, 4) == "$End")
      s_.fail("a section header such as '$Nodes'", TextScanner::quote(tok));
    const std::string name(tok.substr(1));
    end_of_line(s_, TextScanner::quote(tok));
    if (name == "Nodes") {
      if (major_ == 2)
        read_nodes2();
      else
        read_nodes4();
    } else if (name == "Elements") {
      if (major_ == 2)
        read_elements2();
      else
        read_elements4();
    } else if (name == "Entities" && major_ == 4) {
      read_entities4();
    } else if (name == "MeshFormat") {
      s_.fail("one $MeshFormat section", "a second one");
    } else {
      skip_section(name);
      m_.skipped_section(name);
    }
  }
  return m_.finish(version_, major_, s_.line(), info);
}

}  // namespace

TetMesh read_gmsh(std::string_view text, const std::string& source_name, ReadInfo* info) {
  return GmshReader(text, source_name).read(info);
}

}  // namespace vsdm
