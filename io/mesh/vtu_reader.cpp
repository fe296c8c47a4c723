#include "io/mesh/vtu_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "io/common/double_format.h"
#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"
#include "io/common/xml_tree.h"
#include "io/mesh/label_arrays.h"
#include "io/mesh/vtk_cell_types.h"
#include "io/mesh/vtu_data_array.h"

namespace vsdm {
namespace {

constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string element_text(const XmlElement& e) { return "<" + e.name + "> (line " + std::to_string(e.line) + ")"; }

class VtuReader {
 public:
  VtuReader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}
  TetMesh read(ReadInfo* info);

 private:
  struct Piece {
    const XmlElement* element = nullptr;
    std::int64_t points = 0, cells = 0;
    const XmlElement* point_array = nullptr;
    const XmlElement *connectivity = nullptr, *offsets = nullptr, *types = nullptr;
    std::vector<const XmlElement*> cell_arrays;
  };

  [[noreturn]] void fail(const XmlElement& e, const std::string& message) const {
    throw ParseError(source_, e.line, message);
  }
  const XmlElement& element(int i) const { return tree_.elements[static_cast<std::size_t>(i)]; }
  void read_root();
  void read_appended();
  Piece read_piece(const XmlElement& e);
  std::int64_t count_attribute(const XmlElement& e, const char* key) const;
  VtuArrayRef array_ref(const XmlElement& e) const;
  std::string array_what(const VtuArrayRef& a, std::size_t piece) const;
  VtuValues decode(const XmlElement& e, std::int64_t count, std::size_t piece, const char* role = nullptr);
  void read_geometry(const Piece& p, std::size_t index, TetMesh& mesh);
  struct LabelArray {
    const XmlElement* element = nullptr;  ///< in the first piece; nullptr: none
    VtuValues values;                     ///< its values
  };
  LabelArray choose_label(const std::vector<Piece>& pieces);
  void read_labels(const std::vector<Piece>& pieces, LabelArray first, TetMesh& mesh);
  void check_extents() const;

  std::string_view bytes_;
  const std::string& source_;
  XmlTree tree_;
  VtuEncoding enc_;
  std::string version_;
  std::vector<std::string> notes_;
  std::set<std::string> formats_used_;
  std::vector<std::vector<std::size_t>> tet_cells_;  // per piece: the cells that are tets
  std::map<std::int64_t, std::int64_t> skipped_;     // cell type -> count
  struct Extent {
    std::uint64_t begin, end;
    std::string what;
    std::size_t line;
  };
  std::vector<Extent> extents_;
};

void VtuReader::read_root() {
  const XmlElement& root = tree_.elements.front();
  if (root.name != "VTKFile") fail(root, "expected the root element <VTKFile>, found <" + root.name + ">");
  const std::string* type = root.attribute("type");
  if (!type) fail(root, "expected a type attribute on <VTKFile> (type=\"UnstructuredGrid\")");
  if (*type != "UnstructuredGrid")
    fail(root, "expected type=\"UnstructuredGrid\" (a volume mesh), found type=\"" + *type + "\"" +
                   (*type == "PUnstructuredGrid" ? ": a parallel .pvtu index; read each of its piece files" : ""));
  const std::string* version = root.attribute("version");
  version_ = version ? *version : "";
  if (const std::string* bo = root.attribute("byte_order")) {
    if (*bo == "BigEndian") enc_.big_endian = true;
    else if (*bo != "LittleEndian") fail(root, "expected byte_order=\"LittleEndian\" or \"BigEndian\", found \"" + *bo + "\"");
  }
  if (const std::string* ht = root.attribute("header_type")) {
    if (*ht == "UInt64") enc_.header_bytes = 8;
    else if (*ht != "UInt32") fail(root, "expected header_type=\"UInt32\" or \"UInt64\", found \"" + *ht + "\"");
  }
  if (const std::string* c = root.attribute("compressor")) {
    if (*c == "vtkZLibDataCompressor") enc_.zlib = true;
    else if (!c->empty())
      fail(root, "expected compressor=\"vtkZLibDataCompressor\" (zlib, the only compressor read), found \"" + *c +
                     "\"; write the file with zlib or no compression");
  }
}

// The appended section starts after '_' and whitespace following the start
// tag; raw data run to the last "</AppendedData>", base64 to the first.
void VtuReader::read_appended() {
  if (tree_.stopped_at < 0) return;
  const XmlElement& a = element(tree_.stopped_at);
  if (a.parent != 0) fail(a, "expected <AppendedData> directly inside <VTKFile>");
  const std::string* encoding = a.attribute("encoding");
  const bool raw = encoding && *encoding == "raw";
  if (encoding && !raw && *encoding != "base64")
    fail(a, "expected encoding=\"raw\" or \"base64\" on <AppendedData>, found \"" + *encoding + "\"");
  enc_.has_appended = true;
  enc_.appended_base64 = !raw;
  static constexpr std::string_view kEnd = "</AppendedData>";
  std::size_t pos = tree_.stop_byte;
  if (pos >= 2 && bytes_[pos - 2] == '/') return;  // <AppendedData/>: empty
  while (pos < bytes_.size() && is_space(bytes_[pos])) ++pos;
  if (pos >= bytes_.size() || bytes_[pos] != '_')
    fail(a, "expected '_' to start the appended data, found " +
                (pos >= bytes_.size() ? std::string("end of file") : TextScanner::quote(bytes_.substr(pos, 8))));
  const std::size_t start = pos + 1;
  std::size_t end = raw ? bytes_.rfind(kEnd) : bytes_.find(kEnd, start);
  if (end == std::string_view::npos || end < start)
    fail(a, "expected '</AppendedData>' after the appended data, found end of file (truncated appended section)");
  std::size_t tail = end + kEnd.size();
  while (tail < bytes_.size() && is_space(bytes_[tail])) ++tail;
  if (bytes_.substr(tail, 10) != "</VTKFile>")
    fail(a, "expected '</VTKFile>' after '</AppendedData>', found " +
                (tail >= bytes_.size() ? std::string("end of file") : TextScanner::quote(bytes_.substr(tail, 16))));
  for (tail += 10; tail < bytes_.size(); ++tail)
    if (!is_space(bytes_[tail])) fail(a, "expected the end of the file after '</VTKFile>'");
  if (!raw)
    while (end > start && is_space(bytes_[end - 1])) --end;
  enc_.appended = bytes_.substr(start, end - start);
}

std::int64_t VtuReader::count_attribute(const XmlElement& e, const char* key) const {
  const std::string* v = e.attribute(key);
  if (!v) fail(e, std::string("expected a ") + key + " attribute on " + element_text(e));
  std::int64_t n = -1;
  const auto r = std::from_chars(v->data(), v->data() + v->size(), n);
  if (r.ec != std::errc() || r.ptr != v->data() + v->size() || n < 0 || n > kMaxCount)
    fail(e, std::string("expected ") + key + " to be a count in [0, " + std::to_string(kMaxCount) + "], found \"" +
                *v + "\"");
  return n;
}

VtuArrayRef VtuReader::array_ref(const XmlElement& e) const {
  VtuArrayRef a;
  a.line = e.line;
  const std::string* name = e.attribute("Name");
  a.name = name ? *name : "";
  const std::string* type = e.attribute("type");
  if (!type) fail(e, "expected a type attribute on DataArray '" + a.name + "'");
  const auto t = vtu_type(*type);
  if (!t) fail(e, "expected DataArray '" + a.name + "' to have a numeric type (Int8 ... Float64), found \"" + *type + "\"");
  a.type = *t;
  const std::string* format = e.attribute("format");
  if (!format || *format == "ascii") {
    a.format = VtuArrayRef::Format::Ascii;
  } else if (*format == "binary") {
    a.format = VtuArrayRef::Format::Binary;
  } else if (*format == "appended") {
    a.format = VtuArrayRef::Format::Appended;
    const std::string* off = e.attribute("offset");
    if (!off) fail(e, "expected an offset attribute on appended DataArray '" + a.name + "'");
    const auto r = std::from_chars(off->data(), off->data() + off->size(), a.offset);
    if (off->empty() || r.ec != std::errc() || r.ptr != off->data() + off->size())
      fail(e, "expected the offset of DataArray '" + a.name + "' to be a whole number, found \"" + *off + "\"");
  } else {
    fail(e, "expected format=\"ascii\", \"binary\" or \"appended\" on DataArray '" + a.name + "', found \"" + *format + "\"");
  }
  a.text = e.text;
  return a;
}

std::string VtuReader::array_what(const VtuArrayRef& a, std::size_t piece) const {
  std::string w = "DataArray '" + a.name + "'";
  if (a.format == VtuArrayRef::Format::Appended) w += " (offset " + std::to_string(a.offset) + ")";
  if (tet_cells_.size() > 1) w += " of piece " + std::to_string(piece + 1);
  return w;
}

VtuValues VtuReader::decode(const XmlElement& e, std::int64_t count, std::size_t piece, const char* role) {
  const VtuArrayRef a = array_ref(e);
  if (role && vtu_type_is_integer(a.type) == false)
    fail(e, "expected an integer type for the " + std::string(role) + " array, found " + to_string(a.type));
  const std::string what = array_what(a, piece);
  VtuValues v = decode_vtu_array(a, enc_, count, source_, what);
  static const char* const kFormat[] = {"ascii", "inline base64", "appended"};
  formats_used_.insert(a.format == VtuArrayRef::Format::Appended
                           ? (enc_.appended_base64 ? "appended base64" : "appended raw")
                           : kFormat[static_cast<int>(a.format)]);
  if (a.format == VtuArrayRef::Format::Appended) extents_.push_back({v.begin, v.end, what, e.line});
  return v;
}

VtuReader::Piece VtuReader::read_piece(const XmlElement& e) {
  Piece p;
  p.element = &e;
  p.points = count_attribute(e, "NumberOfPoints");
  p.cells = count_attribute(e, "NumberOfCells");
  const XmlElement* points = nullptr;
  const XmlElement* cells = nullptr;
  const XmlElement* cell_data = nullptr;
  for (const int c : e.children) {
    const XmlElement& child = element(c);
    const XmlElement** slot = child.name == "Points" ? &points : child.name == "Cells" ? &cells
                              : child.name == "CellData" ? &cell_data : nullptr;
    if (!slot) continue;  // PointData, and elements VTK does not read either
    if (*slot) fail(child, "expected one <" + child.name + "> in the piece, found a second");
    *slot = &child;
  }
  if (!points) fail(e, "expected <Points> in the <Piece>");
  if (!cells) fail(e, "expected <Cells> in the <Piece>");
  for (const int c : points->children)
    if (element(c).name == "DataArray") {
      p.point_array = &element(c);
      break;
    }
  if (!p.point_array) fail(*points, "expected a DataArray in <Points>");
  for (const int c : cells->children) {
    const XmlElement& a = element(c);
    if (a.name != "DataArray") continue;
    const std::string* name = a.attribute("Name");
    if (!name) continue;
    const XmlElement** slot = *name == "connectivity" ? &p.connectivity : *name == "offsets" ? &p.offsets
                              : *name == "types" ? &p.types : nullptr;
    if (!slot) continue;  // faces, faceoffsets: polyhedra only, refused by their type
    if (*slot) fail(a, "expected one DataArray '" + *name + "' in <Cells>, found a second");
    *slot = &a;
  }
  if (!p.connectivity || !p.offsets || !p.types)
    fail(*cells, std::string("expected DataArrays 'connectivity', 'offsets' and 'types' in <Cells>, missing '") +
                     (!p.connectivity ? "connectivity" : !p.offsets ? "offsets" : "types") + "'");
  if (cell_data)
    for (const int c : cell_data->children)
      if (element(c).name == "DataArray") p.cell_arrays.push_back(&element(c));
  return p;
}

void VtuReader::read_geometry(const Piece& p, std::size_t index, TetMesh& mesh) {
  const std::int32_t base = static_cast<std::int32_t>(mesh.points.size());
  if (static_cast<std::int64_t>(mesh.points.size()) + p.points > kMaxCount)
    fail(*p.element, "expected at most " + std::to_string(kMaxCount) + " points in all");
  {
    const std::string* nc = p.point_array->attribute("NumberOfComponents");
    if (!nc || *nc != "3")
      fail(*p.point_array, "expected the points' DataArray to have NumberOfComponents=\"3\", found " +
                               (nc ? "\"" + *nc + "\"" : std::string("none (1)")));
    const VtuValues v = decode(*p.point_array, 3 * p.points, index);
    for (std::int64_t i = 0; i < p.points; ++i) {
      Point3 q;
      for (int k = 0; k < 3; ++k) {
        q[static_cast<std::size_t>(k)] = v.real(static_cast<std::size_t>(3 * i + k));
        if (!std::isfinite(q[static_cast<std::size_t>(k)]))
          fail(*p.point_array, "expected finite coordinates, found " + std::string(std::isnan(q[static_cast<std::size_t>(k)]) ? "NaN" : "an infinity") +
                                   " in point " + std::to_string(i));
        constexpr std::int64_t kExact = std::int64_t(1) << 53;
        const std::int64_t w = v.integer ? v.ints[static_cast<std::size_t>(3 * i + k)] : 0;
        if (w > kExact || w < -kExact)
          fail(*p.point_array, "expected integer coordinates within 2^53 (exact in binary64), found " +
                                   std::to_string(w) + " in point " + std::to_string(i));
      }
      mesh.points.push_back(q);
    }
  }
  const VtuValues offsets = decode(*p.offsets, p.cells, index, "offsets");
  std::int64_t prev = 0;
  for (std::int64_t c = 0; c < p.cells; ++c) {
    const std::int64_t o = offsets.ints[static_cast<std::size_t>(c)];
    if (o < prev)
      fail(*p.offsets, "expected offsets that never decrease, found offset " + std::to_string(o) + " of cell " +
                           std::to_string(c) + " after " + std::to_string(prev));
    prev = o;
  }
  // Each connectivity value takes at least one byte (or character), or a
  // thousandth of one when compressed (zlib inflates at most about 1032:1);
  // the decoder then checks the exact size.
  const std::uint64_t room = (enc_.zlib ? 1032 : 1) * static_cast<std::uint64_t>(bytes_.size());
  if (static_cast<std::uint64_t>(prev) > room)
    fail(*p.offsets, "the last offset " + std::to_string(prev) + " exceeds what the " + std::to_string(bytes_.size()) +
                         "-byte file can hold");
  const VtuValues conn = decode(*p.connectivity, prev, index, "connectivity");
  const VtuValues types = decode(*p.types, p.cells, index, "types");
  std::vector<std::size_t>& tets = tet_cells_[index];
  std::int64_t start = 0;
  for (std::int64_t c = 0; c < p.cells; ++c) {
    const std::int64_t end = offsets.ints[static_cast<std::size_t>(c)];
    const VtkCellUse use = vtk_cell_use(types.ints[static_cast<std::size_t>(c)], end - start, c);
    if (!use.error.empty())
      fail(*p.types, use.error + (tet_cells_.size() > 1 ? " of piece " + std::to_string(index + 1) : std::string()));
    for (std::int64_t k = start; k < end; ++k) {
      const std::int64_t v = conn.ints[static_cast<std::size_t>(k)];
      if (v < 0 || v >= p.points)
        fail(*p.connectivity, "expected point indices in [0, " + std::to_string(p.points) + "), found " +
                                  std::to_string(v) + " in cell " + std::to_string(c));
    }
    if (use.skip) {
      ++skipped_[types.ints[static_cast<std::size_t>(c)]];
    } else {
      const auto* q = conn.ints.data() + start;
      mesh.tets.push_back(Tet{static_cast<std::int32_t>(base + q[0]), static_cast<std::int32_t>(base + q[1]),
                              static_cast<std::int32_t>(base + q[2]), static_cast<std::int32_t>(base + q[3])});
      tets.push_back(static_cast<std::size_t>(c));
    }
    start = end;
  }
}

// The label array of the first piece: the best-ranked one-component cell
// array (io/mesh/label_arrays.h) whose values are whole numbers.
VtuReader::LabelArray VtuReader::choose_label(const std::vector<Piece>& pieces) {
  struct Candidate {
    int rank;
    std::size_t order;
    const XmlElement* e;
  };
  std::vector<Candidate> candidates;
  const Piece& p = pieces.front();
  for (std::size_t i = 0; i < p.cell_arrays.size(); ++i) {
    const XmlElement& e = *p.cell_arrays[i];
    const std::string* name = e.attribute("Name");
    const std::string* type = e.attribute("type");
    if (!name || !type) continue;
    const int rank = label_array_rank(*name);
    const auto t = vtu_type(*type);
    const std::string* nc = e.attribute("NumberOfComponents");
    if (nc && *nc != "1") {
      if (rank < kLabelFallbackRank)
        notes_.push_back("cell array '" + *name + "' has " + *nc + " components: not used as label");
      continue;
    }
    if (!t || (rank == kLabelFallbackRank && !vtu_type_is_integer(*t))) continue;
    candidates.push_back({rank, i, &e});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.rank < b.rank; });
  for (const Candidate& c : candidates) {
    VtuValues v = decode(*c.e, p.cells, 0);
    bool integral = true;
    for (const double x : v.reals)
      if (!(std::isfinite(x) && std::floor(x) == x)) integral = false;
    if (integral) return {c.e, std::move(v)};
    notes_.push_back("cell array '" + *c.e->attribute("Name") + "' has non-integral values: not used as label");
  }
  return {};
}

void VtuReader::read_labels(const std::vector<Piece>& pieces, LabelArray first, TetMesh& mesh) {
  mesh.labels.reserve(mesh.tets.size());
  if (!first.element) {
    mesh.labels.assign(mesh.tets.size(), 0);
    notes_.push_back("no label array: all tets labelled 0");
    return;
  }
  const std::string name = *first.element->attribute("Name");
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const XmlElement* e = i == 0 ? first.element : nullptr;
    for (const XmlElement* a : pieces[i].cell_arrays)
      if (const std::string* n = a->attribute("Name"); i > 0 && n && *n == name) e = a;
    if (!e) fail(*pieces[i].element, "expected cell array '" + name + "' (the label) in piece " + std::to_string(i + 1));
    const VtuValues v = i == 0 ? std::move(first.values) : decode(*e, pieces[i].cells, i);
    for (const std::size_t c : tet_cells_[i]) {
      const double x = v.real(c);
      const std::string shown = v.integer ? std::to_string(v.ints[c]) : format_double(x);
      if (!(std::isfinite(x) && std::floor(x) == x))
        fail(*e, "expected whole-number labels, found " + shown + " for cell " + std::to_string(c));
      if (x < std::numeric_limits<std::int32_t>::min() || x > std::numeric_limits<std::int32_t>::max())
        fail(*e, "expected labels in the int32 range, found " + shown + " for cell " + std::to_string(c));
      mesh.labels.push_back(static_cast<std::int32_t>(x));
    }
  }
  notes_.push_back("label: cell array '" + name + "' (" + *first.element->attribute("type") + ")");
}

// Two arrays read from one stretch of the appended section: an offset is
// wrong (the sizes happened to agree).
void VtuReader::check_extents() const {
  std::vector<Extent> e = extents_;
  std::sort(e.begin(), e.end(), [](const Extent& a, const Extent& b) { return a.begin < b.begin; });
  for (std::size_t i = 1; i < e.size(); ++i)
    if (e[i].begin < e[i - 1].end)
      throw ParseError(source_, e[i].line,
                       e[i].what + " starts inside " + e[i - 1].what + " (line " + std::to_string(e[i - 1].line) +
                           "), which runs to " + std::to_string(e[i - 1].end) + ": a wrong offset");
}

TetMesh VtuReader::read(ReadInfo* info) {
  tree_ = parse_xml(bytes_, source_, "AppendedData");
  read_root();
  read_appended();
  const XmlElement& root = tree_.elements.front();
  const XmlElement* grid = nullptr;
  for (const int c : root.children)
    if (element(c).name == "UnstructuredGrid") {
      if (grid) fail(element(c), "expected one <UnstructuredGrid>, found a second");
      grid = &element(c);
    }
  if (!grid) fail(root, "expected <UnstructuredGrid> inside <VTKFile>");
  std::vector<Piece> pieces;
  for (const int c : grid->children)
    if (element(c).name == "Piece") pieces.push_back(read_piece(element(c)));
  if (pieces.empty()) fail(*grid, "expected at least one <Piece> in <UnstructuredGrid>");
  tet_cells_.resize(pieces.size());

  TetMesh mesh;
  for (std::size_t i = 0; i < pieces.size(); ++i) read_geometry(pieces[i], i, mesh);
  if (mesh.tets.empty()) {
    std::int64_t cells = 0;
    for (const Piece& p : pieces) cells += p.cells;
    fail(*grid, "expected at least one tetra cell, found " + std::to_string(cells) + " cells, none of them tetra");
  }
  read_labels(pieces, choose_label(pieces), mesh);
  check_extents();

  if (!skipped_.empty()) notes_.push_back(vtk_skipped_cells_note(skipped_));
  std::string data;
  for (const std::string& f : formats_used_) data += (data.empty() ? "" : ", ") + f;
  if (formats_used_.size() != 1 || *formats_used_.begin() != "ascii")
    data += std::string(enc_.zlib ? ", zlib" : "") + (enc_.header_bytes == 8 ? ", UInt64" : ", UInt32") +
            " headers, " + (enc_.big_endian ? "big" : "little") + " endian";
  notes_.insert(notes_.begin(), "data: " + data + (pieces.size() > 1 ? "; " + std::to_string(pieces.size()) + " pieces" : ""));
  if (info) {
    info->format = MeshFormat::Vtu;
    info->version = version_;
    info->notes = std::move(notes_);
  }
  return mesh;
}

}  // namespace

TetMesh read_vtu(std::string_view bytes, const std::string& source_name, ReadInfo* info) {
  return VtuReader(bytes, source_name).read(info);
}

}  // namespace vsdm
