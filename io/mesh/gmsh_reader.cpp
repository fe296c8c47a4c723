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

namespace vsdm {
namespace {

constexpr std::int64_t kInt32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kInt32Max = std::numeric_limits<std::int32_t>::max();

constexpr std::int64_t kTetType = 4;
constexpr std::int64_t kTet10Type = 11;

/// One fixed-size Gmsh element type (GmshDefines.h, MSH_*).
struct ElementType {
  int type;
  int dim;
  int nodes;
  const char* name;
};

// Fixed-size types only: polygons and polyhedra (34, 35) have no fixed node
// count and are reported as unknown, like any type missing here.
constexpr ElementType kElementTypes[] = {
    {1, 1, 2, "2-node line"},          {2, 2, 3, "3-node triangle"},
    {3, 2, 4, "4-node quadrangle"},    {4, 3, 4, "4-node tetrahedron"},
    {5, 3, 8, "8-node hexahedron"},    {6, 3, 6, "6-node prism"},
    {7, 3, 5, "5-node pyramid"},       {8, 1, 3, "3-node line"},
    {9, 2, 6, "6-node triangle"},      {10, 2, 9, "9-node quadrangle"},
    {11, 3, 10, "10-node tetrahedron"}, {12, 3, 27, "27-node hexahedron"},
    {13, 3, 18, "18-node prism"},      {14, 3, 14, "14-node pyramid"},
    {15, 0, 1, "1-node point"},        {16, 2, 8, "8-node quadrangle"},
    {17, 3, 20, "20-node hexahedron"}, {18, 3, 15, "15-node prism"},
    {19, 3, 13, "13-node pyramid"},    {20, 2, 9, "9-node triangle"},
    {21, 2, 10, "10-node triangle"},   {22, 2, 12, "12-node triangle"},
    {23, 2, 15, "15-node triangle"},   {24, 2, 15, "15-node incomplete triangle"},
    {25, 2, 21, "21-node triangle"},   {26, 1, 4, "4-node line"},
    {27, 1, 5, "5-node line"},         {28, 1, 6, "6-node line"},
    {29, 3, 20, "20-node tetrahedron"}, {30, 3, 35, "35-node tetrahedron"},
    {31, 3, 56, "56-node tetrahedron"}, {36, 2, 16, "16-node quadrangle"},
    {37, 2, 25, "25-node quadrangle"}, {38, 2, 36, "36-node quadrangle"},
    {39, 2, 12, "12-node quadrangle"}, {40, 2, 16, "16-node incomplete quadrangle"},
    {41, 2, 20, "20-node quadrangle"}, {42, 2, 28, "28-node triangle"},
    {43, 2, 36, "36-node triangle"},   {44, 2, 45, "45-node triangle"},
    {45, 2, 55, "55-node triangle"},   {46, 2, 66, "66-node triangle"},
    {47, 2, 49, "49-node quadrangle"}, {48, 2, 64, "64-node quadrangle"},
    {49, 2, 81, "81-node quadrangle"}, {50, 2, 100, "100-node quadrangle"},
    {51, 2, 121, "121-node quadrangle"}, {52, 2, 18, "18-node triangle"},
    {53, 2, 21, "21-node incomplete triangle"}, {54, 2, 24, "24-node triangle"},
    {55, 2, 27, "27-node triangle"},   {56, 2, 30, "30-node triangle"},
    {57, 2, 24, "24-node quadrangle"}, {58, 2, 28, "28-node quadrangle"},
    {59, 2, 32, "32-node quadrangle"}, {60, 2, 36, "36-node incomplete quadrangle"},
    {61, 2, 40, "40-node quadrangle"}, {62, 1, 7, "7-node line"},
    {63, 1, 8, "8-node line"},         {64, 1, 9, "9-node line"},
    {65, 1, 10, "10-node line"},       {66, 1, 11, "11-node line"},
    {92, 3, 64, "64-node hexahedron"}, {93, 3, 125, "125-node hexahedron"},
};

const ElementType* find_element_type(std::int64_t type) {
  for (const ElementType& et : kElementTypes)
    if (et.type == type) return &et;
  return nullptr;
}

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

/// Node tag -> 0-based vertex index. Tags are collected in order of
/// appearance, then indexed: a dense table when the tags are nearly
/// contiguous (the usual case), a sorted table otherwise. Neither is larger
/// than a small multiple of the number of nodes actually read.
class NodeTagIndex {
 public:
  void reserve(std::size_t n) {
    tags_.reserve(n);
    lines_.reserve(n);
  }
  void add(std::int64_t tag, std::size_t line) {
    tags_.push_back(tag);
    lines_.push_back(line);
  }

  /// Throws ParseError at the line of the first repeated tag.
  void build(const std::string& source) {
    const std::size_t n = tags_.size();
    if (n == 0) return;
    min_ = *std::min_element(tags_.begin(), tags_.end());
    const std::int64_t max = *std::max_element(tags_.begin(), tags_.end());
    // Tags are >= 1, so the span does not overflow.
    const std::uint64_t span = static_cast<std::uint64_t>(max - min_) + 1;
    if (span <= 2 * static_cast<std::uint64_t>(n) + 64) {
      dense_.assign(static_cast<std::size_t>(span), -1);
      for (std::size_t i = 0; i < n; ++i) {
        std::int32_t& slot = dense_[static_cast<std::size_t>(tags_[i] - min_)];
        if (slot >= 0) repeated(source, i, static_cast<std::size_t>(slot));
        slot = static_cast<std::int32_t>(i);
      }
    } else {
      sorted_.reserve(n);
      for (std::size_t i = 0; i < n; ++i)
        sorted_.emplace_back(tags_[i], static_cast<std::int32_t>(i));
      std::sort(sorted_.begin(), sorted_.end());
      // Report the repetition that comes first in the file.
      std::size_t worst = n;
      std::size_t first = 0;
      for (std::size_t k = 1; k < n; ++k) {
        if (sorted_[k].first != sorted_[k - 1].first) continue;
        const auto later = static_cast<std::size_t>(sorted_[k].second);
        if (later < worst) {
          worst = later;
          first = static_cast<std::size_t>(sorted_[k - 1].second);
        }
      }
      if (worst < n) repeated(source, worst, first);
    }
    tags_ = {};
    lines_ = {};
  }

  /// The vertex index of a tag, -1 when no node has it.
  std::int32_t find(std::int64_t tag) const {
    if (!dense_.empty()) {
      if (tag < min_ || static_cast<std::uint64_t>(tag - min_) >= dense_.size()) return -1;
      return dense_[static_cast<std::size_t>(tag - min_)];
    }
    const auto it = std::lower_bound(sorted_.begin(), sorted_.end(),
                                     std::pair<std::int64_t, std::int32_t>(tag, -1));
    return it != sorted_.end() && it->first == tag ? it->second : -1;
  }

 private:
  [[noreturn]] void repeated(const std::string& source, std::size_t later,
                             std::size_t first) const {
    throw ParseError(source, lines_[later],
                     "expected distinct node tags, found tag " + std::to_string(tags_[later]) +
                         " again (first on line " + std::to_string(lines_[first]) + ")");
  }

  std::vector<std::int64_t> tags_;
  std::vector<std::size_t> lines_;
  std::int64_t min_ = 0;
  std::vector<std::int32_t> dense_;
  std::vector<std::pair<std::int64_t, std::int32_t>> sorted_;
};

/// A volume entity of a 4.1 $Entities section.
struct VolumeEntity {
  std::int32_t tag;
  std::int32_t label;          ///< first physical tag, or the entity tag
  std::int64_t num_physical;   ///< physical tags listed
  std::size_t line;
  bool noted = false;          ///< its labelling note was added
};

class GmshReader {
 public:
  GmshReader(std::string_view text, const std::string& source_name)
      : s_(text, source_name, '\0') {}

  TetMesh read(ReadInfo* info);

 private:
  void read_mesh_format();
  void skip_section(const std::string& name);
  void begin_nodes();
  void begin_elements();
  void check_vertex_count(std::int64_t n);
  void read_nodes2();
  void read_elements2();
  void read_entities4();
  void read_nodes4();
  void read_elements4();
  const ElementType& element_type(std::int64_t type);
  void read_element_nodes(const ElementType& et, std::int32_t label);
  std::int32_t volume_label(std::int64_t entity_tag);
  std::vector<std::string> summary_notes() const;

  TextScanner s_;
  int major_ = 0;
  std::string version_;
  TetMesh mesh_;
  NodeTagIndex nodes_;
  bool have_nodes_ = false;
  bool have_elements_ = false;
  bool have_entities_ = false;
  std::vector<VolumeEntity> volumes_;  ///< sorted by tag
  std::int64_t skipped_[3] = {0, 0, 0};  ///< lower-dimensional elements by dimension
  std::int64_t untagged_tets_ = 0;
  std::int64_t tet10_ = 0;
  std::vector<std::pair<std::string, std::int64_t>> skipped_sections_;
  std::vector<std::string> notes_;  ///< notes in order of discovery
};

void GmshReader::read_mesh_format() {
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
  const std::int64_t file_type = s_.next_int_on_line("file type");
  if (file_type != 0)
    s_.fail("file type 0 (ASCII; binary .msh files are not supported)", quoted(file_type));
  int_in_on_line(s_, "data size", 1, 16);
  end_of_line(s_, "the format line");
  s_.expect_word("$EndMeshFormat");
  end_of_line(s_, "'$EndMeshFormat'");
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

void GmshReader::begin_nodes() {
  if (have_nodes_) s_.fail("one $Nodes section", "a second one");
  have_nodes_ = true;
}

void GmshReader::begin_elements() {
  if (have_elements_) s_.fail("one $Elements section", "a second one");
  if (!have_nodes_) s_.fail("$Nodes before $Elements", "'$Elements'");
  have_elements_ = true;
}

void GmshReader::check_vertex_count(std::int64_t n) {
  if (n > kInt32Max) s_.fail("at most " + std::to_string(kInt32Max) + " nodes", quoted(n));
}

// 2.x: "$Nodes", n, n lines "tag x y z", "$EndNodes".
void GmshReader::read_nodes2() {
  begin_nodes();
  const std::int64_t n = s_.next_int("number of nodes");
  end_of_line(s_, "the number of nodes");
  s_.check_count(n, 8, "number of nodes");  // "1 0 0 0\n"
  check_vertex_count(n);
  mesh_.points.reserve(static_cast<std::size_t>(n));
  nodes_.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t tag = s_.next_int("node tag");
    if (tag < 1) s_.fail("node tag >= 1", quoted(tag));
    nodes_.add(tag, s_.line());
    Point3 p;
    p[0] = s_.next_double_on_line("x coordinate");
    p[1] = s_.next_double_on_line("y coordinate");
    p[2] = s_.next_double_on_line("z coordinate");
    end_of_line(s_, "the node coordinates");
    mesh_.points.push_back(p);
  }
  s_.expect_word("$EndNodes");
  end_of_line(s_, "'$EndNodes'");
  nodes_.build(s_.source());
}

const ElementType& GmshReader::element_type(std::int64_t type) {
  const ElementType* et = find_element_type(type);
  if (et == nullptr) s_.fail("a known Gmsh element type", "element type " + quoted(type));
  if (et->dim == 3 && type != kTetType && type != kTet10Type)
    s_.fail("tetrahedra (element type 4 or 11)",
            "element type " + std::to_string(type) + " (" + et->name + ")");
  return *et;
}

// The node tags of one element, on the current line. Every tag must name a
// node; tets keep their first 4 (the corners, for type 11 too).
void GmshReader::read_element_nodes(const ElementType& et, std::int32_t label) {
  Tet t{};
  for (int k = 0; k < et.nodes; ++k) {
    const std::int64_t tag = s_.next_int_on_line("node tag");
    const std::int32_t index = nodes_.find(tag);
    if (index < 0) s_.fail("a node tag defined in $Nodes", quoted(tag));
    if (k < 4) t[static_cast<std::size_t>(k)] = index;
  }
  if (et.dim < 3) {
    ++skipped_[et.dim];
    return;
  }
  if (et.type == kTet10Type) ++tet10_;
  mesh_.tets.push_back(t);
  mesh_.labels.push_back(label);
}

// 2.x: "$Elements", n, n lines "tag type ntags tag... node...", "$EndElements".
// The first tag is the physical one, the label.
void GmshReader::read_elements2() {
  begin_elements();
  const std::int64_t n = s_.next_int("number of elements");
  end_of_line(s_, "the number of elements");
  s_.check_count(n, 8, "number of elements");  // "1 15 0 1\n"
  for (std::int64_t i = 0; i < n; ++i) {
    s_.next_int("element tag");
    const ElementType& et = element_type(s_.next_int_on_line("element type"));
    const std::int64_t ntags = count_on_line(s_, "number of tags");
    std::int32_t label = 0;
    for (std::int64_t k = 0; k < ntags; ++k) {
      if (k == 0)
        label = static_cast<std::int32_t>(int_in_on_line(s_, "physical tag", kInt32Min, kInt32Max));
      else
        s_.next_int_on_line("element tag");
    }
    if (ntags == 0 && et.dim == 3) ++untagged_tets_;
    read_element_nodes(et, label);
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
  if (have_entities_) s_.fail("one $Entities section", "a second one");
  if (have_elements_) s_.fail("$Entities before $Elements", "'$Entities' after it");
  have_entities_ = true;
  static const char* const kWhat[4] = {"number of point entities", "number of curve entities",
                                       "number of surface entities", "number of volume entities"};
  std::int64_t counts[4];
  counts[0] = s_.next_int(kWhat[0]);
  if (counts[0] < 0) s_.fail(std::string(kWhat[0]) + " >= 0", quoted(counts[0]));
  for (int d = 1; d < 4; ++d) counts[d] = count_on_line(s_, kWhat[d]);
  end_of_line(s_, "the entity counts");
  for (int d = 0; d < 4; ++d) s_.check_count(counts[d], 10, kWhat[d]);  // "1 0 0 0 0\n"
  volumes_.reserve(static_cast<std::size_t>(counts[3]));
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
      if (d == 3) volumes_.push_back({static_cast<std::int32_t>(tag), first, nphys, line});
    }
  }
  s_.expect_word("$EndEntities");
  end_of_line(s_, "'$EndEntities'");
  std::stable_sort(volumes_.begin(), volumes_.end(),
                   [](const VolumeEntity& a, const VolumeEntity& b) { return a.tag < b.tag; });
  for (std::size_t k = 1; k < volumes_.size(); ++k) {
    if (volumes_[k].tag != volumes_[k - 1].tag) continue;
    const VolumeEntity& a = volumes_[k - 1];
    const VolumeEntity& b = volumes_[k];
    throw ParseError(s_.source(), std::max(a.line, b.line),
                     "expected distinct volume entity tags, found tag " + std::to_string(a.tag) +
                         " again (first on line " + std::to_string(std::min(a.line, b.line)) +
                         ")");
  }
}

// 4.1: "numEntityBlocks numNodes minNodeTag maxNodeTag", then per block
// "entityDim entityTag parametric numNodesInBlock", that many tag lines, that
// many coordinate lines "x y z [u [v [w]]]".
void GmshReader::read_nodes4() {
  begin_nodes();
  const std::int64_t nblocks = s_.next_int("number of node blocks");
  if (nblocks < 0) s_.fail("number of node blocks >= 0", quoted(nblocks));
  const std::int64_t n = count_on_line(s_, "number of nodes");
  count_on_line(s_, "minimum node tag");
  count_on_line(s_, "maximum node tag");
  end_of_line(s_, "the $Nodes header");
  s_.check_count(nblocks, 8, "number of node blocks");  // "0 1 0 0\n"
  s_.check_count(n, 8, "number of nodes");              // "1\n0 0 0\n"
  check_vertex_count(n);
  mesh_.points.reserve(static_cast<std::size_t>(n));
  nodes_.reserve(static_cast<std::size_t>(n));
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
    for (std::int64_t j = 0; j < nb; ++j) {
      const std::int64_t tag = s_.next_int("node tag");
      if (tag < 1) s_.fail("node tag >= 1", quoted(tag));
      nodes_.add(tag, s_.line());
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
      mesh_.points.push_back(p);
    }
    total += nb;
  }
  s_.expect_word("$EndNodes");
  if (total != n)
    s_.fail(std::to_string(n) + " nodes as the $Nodes header announces", quoted(total));
  end_of_line(s_, "'$EndNodes'");
  nodes_.build(s_.source());
}

std::int32_t GmshReader::volume_label(std::int64_t entity_tag) {
  if (entity_tag < kInt32Min || entity_tag > kInt32Max)
    s_.fail("entity tag in the int32 range", quoted(entity_tag));
  const auto tag = static_cast<std::int32_t>(entity_tag);
  if (!have_entities_) return tag;  // noted once in summary_notes()
  const auto it = std::lower_bound(
      volumes_.begin(), volumes_.end(), tag,
      [](const VolumeEntity& v, std::int32_t t) { return v.tag < t; });
  if (it == volumes_.end() || it->tag != tag)
    s_.fail("a volume entity defined in $Entities", "entity tag " + quoted(tag));
  if (!it->noted && it->num_physical != 1) {
    it->noted = true;
    if (it->num_physical == 0)
      notes_.push_back("volume entity " + std::to_string(tag) +
                       " has no physical tag: its tetrahedra are labelled by the entity tag " +
                       std::to_string(tag));
    else
      notes_.push_back("volume entity " + std::to_string(tag) + " has " +
                       std::to_string(it->num_physical) +
                       " physical tags: its tetrahedra are labelled by the first, " +
                       std::to_string(it->label));
  }
  return it->label;
}

// 4.1: "numEntityBlocks numElements minElementTag maxElementTag", then per
// block "entityDim entityTag elementType numElementsInBlock" and that many
// lines "tag node...".
void GmshReader::read_elements4() {
  begin_elements();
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
    const ElementType& et = element_type(type);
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
    const std::int32_t label = et.dim == 3 ? volume_label(entity_tag) : 0;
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

std::vector<std::string> GmshReader::summary_notes() const {
  std::vector<std::string> notes = notes_;
  const std::int64_t skipped = skipped_[0] + skipped_[1] + skipped_[2];
  if (skipped > 0) {
    static const char* const kNames[3] = {"points", "line elements", "surface elements"};
    std::string parts;
    for (int d = 0; d < 3; ++d) {
      if (skipped_[d] == 0) continue;
      if (!parts.empty()) parts += ", ";
      parts += std::to_string(skipped_[d]) + " " + kNames[d];
    }
    notes.push_back("skipped " + std::to_string(skipped) + " lower-dimensional elements (" +
                    parts + ")");
  }
  if (untagged_tets_ > 0)
    notes.push_back(std::to_string(untagged_tets_) + " tetrahedra have no tags: labelled 0");
  if (major_ == 4 && !have_entities_ && !mesh_.tets.empty())
    notes.push_back("no $Entities section: tetrahedra are labelled by their volume entity tag");
  if (tet10_ > 0)
    notes.push_back(std::to_string(tet10_) +
                    " 10-node tetrahedra (type 11): kept the 4 corner nodes; their edge nodes "
                    "remain as vertices that no tetrahedron uses");
  for (const auto& [name, count] : skipped_sections_)
    notes.push_back("skipped section $" + name +
                    (count > 1 ? " (" + std::to_string(count) + " times)" : std::string()));
  return notes;
}

TetMesh GmshReader::read(ReadInfo* info) {
  read_mesh_format();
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
      if (name != "PhysicalNames") {
        auto it = std::find_if(skipped_sections_.begin(), skipped_sections_.end(),
                               [&](const auto& e) { return e.first == name; });
        if (it == skipped_sections_.end())
          skipped_sections_.emplace_back(name, 1);
        else
          ++it->second;
      }
    }
  }
  if (mesh_.tets.empty()) {
    const std::int64_t skipped = skipped_[0] + skipped_[1] + skipped_[2];
    s_.fail("at least one tetrahedron",
            !have_elements_ ? std::string("no $Elements section")
                            : "none (" + std::to_string(skipped) +
                                  " lower-dimensional elements skipped)");
  }
  if (info != nullptr) {
    info->format = MeshFormat::Gmsh;
    info->version = version_;
    for (std::string& note : summary_notes()) info->notes.push_back(std::move(note));
  }
  return std::move(mesh_);
}

}  // namespace

TetMesh read_gmsh(std::string_view text, const std::string& source_name, ReadInfo* info) {
  return GmshReader(text, source_name).read(info);
}

}  // namespace vsdm
