#include "io/mesh/vtk_legacy_reader.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/common/double_format.h"
#include "io/common/text_scanner.h"
#include "io/mesh/label_arrays.h"
#include "io/mesh/vtk_cell_types.h"

namespace vsdm {
namespace {

// ---------------------------------------------------------------------------
// Vocabulary of the format (VTK "File Formats" document, legacy section, and
// vtkDataReader / vtkCellType.h for the names VTK itself writes).

char lower_char(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = lower_char(c);
  return out;
}

/// VTK keywords are case-insensitive.
bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower_char(a[i]) != lower_char(b[i])) return false;
  return true;
}

enum class ValueKind { Integer, Real, String };

/// The data type names of vtkDataWriter (and the vtktype* aliases of 5.1).
std::optional<ValueKind> kind_of_type(std::string_view type) {
  static const char* const kIntegers[] = {
      "bit",          "char",          "signed_char",  "unsigned_char", "short",
      "unsigned_short", "int",         "unsigned_int", "long",          "unsigned_long",
      "long_long",    "unsigned_long_long", "vtkidtype", "vtktypeint8",  "vtktypeuint8",
      "vtktypeint16", "vtktypeuint16", "vtktypeint32", "vtktypeuint32", "vtktypeint64",
      "vtktypeuint64"};
  static const char* const kReals[] = {"float", "double", "vtktypefloat32", "vtktypefloat64"};
  for (const char* t : kIntegers)
    if (iequals(type, t)) return ValueKind::Integer;
  for (const char* t : kReals)
    if (iequals(type, t)) return ValueKind::Real;
  if (iequals(type, "string") || iequals(type, "utf8_string")) return ValueKind::String;
  return std::nullopt;
}

constexpr const char* kTypeExpectation = "a VTK data type (int, float, double, vtktypeint64, ...)";

/// Rank of the fallback: the first integer-typed one-component cell array
/// whose name is not in the list of label names (io/mesh/label_arrays.h).
constexpr int kFallbackRank = kLabelFallbackRank;
constexpr int kNoRank = kLabelFallbackRank + 1;

/// A cell array that could become the label: its values as int32, or the
/// first value that does not fit (reported only if this array is chosen).
struct LabelCandidate {
  int rank = kNoRank;
  std::string description;
  std::vector<std::int32_t> values;
  std::size_t bad_line = 0;  ///< non-zero: a value does not fit int32
  std::string bad_message;
};

enum class Section { Geometry, CellData, PointData };

class VtkLegacyReader {
 public:
  VtkLegacyReader(std::string_view text, const std::string& source_name)
      : s_(text, source_name, '\0') {}

  TetMesh read(ReadInfo* info);

 private:
  void read_header();
  void read_points();
  void read_cells();
  void read_classic_cells(std::int64_t n, std::int64_t size, std::size_t header_line);
  void read_offsets_form(std::int64_t n_offsets, std::int64_t n_conn);
  void read_cell_types();
  void start_cell_data();
  void start_point_data();
  void read_attribute(std::string_view keyword);
  void read_field();
  void read_scalars(std::int64_t items);
  void skip_metadata();
  void skip_metadata_if_present();
  std::int32_t read_point_index();
  std::int64_t read_count_on_line(std::string_view what);
  ValueKind read_type_on_line();
  std::int64_t value_count(std::int64_t items, std::int64_t per_item, ValueKind kind,
                           const std::string& what);
  void read_values(ValueKind kind, std::int64_t count, const std::string& what);
  void consider_label(ValueKind kind, std::int64_t ncomp, std::int64_t ntuples,
                      const std::string& name, const std::string& description,
                      std::int64_t count, const std::string& what);
  void read_label_values(ValueKind kind, std::int64_t count, const std::string& what,
                         LabelCandidate& c);
  void note(std::string text) { notes_.push_back(std::move(text)); }

  TextScanner s_;
  std::string version_;
  std::vector<std::string> notes_;
  Section section_ = Section::Geometry;

  bool have_points_ = false, have_cells_ = false, have_types_ = false;
  bool have_cell_data_ = false, have_point_data_ = false;
  std::vector<Point3> points_;
  std::int64_t num_cells_ = 0;
  std::vector<std::int64_t> offsets_;   ///< num_cells_ + 1 entries, into conn_
  std::vector<std::int32_t> conn_;
  std::vector<std::uint8_t> types_;     ///< validated cell types, one per cell
  std::map<std::int64_t, std::int64_t> skipped_;  ///< cell type -> count
  LabelCandidate label_;
};

// ---------------------------------------------------------------------------

void VtkLegacyReader::read_header() {
  // Line 1: "# vtk DataFile Version X.Y" (vtkDataReader only looks at this
  // prefix; we also want a version we know).
  const bool empty = s_.bytes_left() == 0;
  const std::string_view line1 = s_.rest_of_line();
  constexpr const char* kHeader = "'# vtk DataFile Version X.Y'";
  if (empty) s_.fail(kHeader, "end of file");
  std::vector<std::string_view> words;
  for (std::size_t i = 0; i < line1.size();) {
    while (i < line1.size() && (line1[i] == ' ' || line1[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line1.size() && line1[i] != ' ' && line1[i] != '\t') ++i;
    if (i > start) words.push_back(line1.substr(start, i - start));
  }
  if (words.size() < 5 || words[0] != "#" || !iequals(words[1], "vtk") ||
      !iequals(words[2], "DataFile") || !iequals(words[3], "Version"))
    s_.fail(kHeader, TextScanner::quote(line1));
  const std::string_view v = words[4];
  const bool shape = v.size() == 3 && v[0] >= '0' && v[0] <= '9' && v[1] == '.' && v[2] >= '0' &&
                     v[2] <= '9';
  const int major = shape ? v[0] - '0' : 0;
  const int minor = shape ? v[2] - '0' : 0;
  if (!shape || major < 2 || major > 5 || (major == 5 && minor > 1))
    s_.fail("a DataFile version from 2.0 to 5.1", TextScanner::quote(v));
  version_ = std::string(v);

  // Line 2: the title, free text. VTK keeps its first 256 characters and
  // ignores the rest of a longer line; so do we (we do not keep it at all).
  if (s_.bytes_left() == 0) s_.fail("a title line", "end of file");
  s_.rest_of_line();

  const std::string_view format = s_.next_token("'ASCII'");
  if (iequals(format, "BINARY"))
    s_.fail_message("expected ASCII, found " + TextScanner::quote(format) +
                    " (binary legacy VTK is not supported)");
  if (!iequals(format, "ASCII")) s_.fail("ASCII", TextScanner::quote(format));

  s_.expect_word("DATASET", false);
  const std::string_view dataset = s_.next_token_on_line("a dataset type");
  if (!iequals(dataset, "UNSTRUCTURED_GRID"))
    s_.fail_message("expected DATASET UNSTRUCTURED_GRID, found " + TextScanner::quote(dataset) +
                    " (only unstructured grids hold tetrahedra)");
}

std::int64_t VtkLegacyReader::read_count_on_line(std::string_view what) {
  const std::int64_t n = s_.next_int_on_line(what);
  if (n < 0) s_.fail(std::string("a non-negative ") + std::string(what), std::to_string(n));
  return n;
}

ValueKind VtkLegacyReader::read_type_on_line() {
  const std::string_view type = s_.next_token_on_line("a data type");
  const std::optional<ValueKind> kind = kind_of_type(type);
  if (!kind) s_.fail(kTypeExpectation, TextScanner::quote(type));
  return *kind;
}

// items * per_item values follow; checked against the bytes left right after
// the header line (before the scanner looks past its end): a number needs
// "0 " (the header's newline counts as the first separator), a string a line.
std::int64_t VtkLegacyReader::value_count(std::int64_t items, std::int64_t per_item, ValueKind kind,
                                          const std::string& what) {
  s_.check_count(items, 1, what + " tuple count");
  s_.check_count(per_item, 1, what + " component count");
  // Both are now below the file size: the product cannot overflow.
  const std::int64_t count = items * per_item;
  s_.check_count(count, kind == ValueKind::String ? 1 : 2, what + " value count");
  return count;
}

std::int32_t VtkLegacyReader::read_point_index() {
  const std::int64_t v = s_.next_int("a point index");
  if (v < 0 || v >= static_cast<std::int64_t>(points_.size()))
    s_.fail("a point index in [0, " + std::to_string(points_.size()) + ")", std::to_string(v));
  return static_cast<std::int32_t>(v);
}

void VtkLegacyReader::read_points() {
  if (have_points_) s_.fail_message("duplicate POINTS section");
  const std::int64_t n = read_count_on_line("POINTS count");
  const ValueKind kind = read_type_on_line();
  if (kind == ValueKind::String) s_.fail("a numeric POINTS type", "string");
  // A point needs at least "0 0 0 "; tet corners are int32 indices.
  s_.check_count(n, 6, "POINTS count");
  if (n > std::numeric_limits<std::int32_t>::max())
    s_.fail("a POINTS count that fits int32", std::to_string(n));
  points_.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    Point3 p;
    for (double& x : p) x = s_.next_double("point coordinate");
    points_.push_back(p);
  }
  have_points_ = true;
}

void VtkLegacyReader::read_cells() {
  if (have_cells_) s_.fail_message("duplicate CELLS section");
  if (!have_points_) s_.fail("POINTS before CELLS", "CELLS");
  const std::size_t header_line = s_.line();
  const std::int64_t a = read_count_on_line("CELLS count");
  const std::int64_t b = read_count_on_line("CELLS size");
  // Either form needs at least two characters per integer that follows.
  s_.check_count(a, 2, "CELLS count");
  s_.check_count(b, 2, "CELLS size");
  if (iequals(s_.peek_token(), "OFFSETS")) {
    // a + b integers, and the OFFSETS / CONNECTIVITY lines more than make
    // up for the separator before the first one.
    s_.check_count(a + b, 2, "CELLS offsets + connectivity");
    read_offsets_form(a, b);
  } else {
    read_classic_cells(a, b, header_line);
  }
  have_cells_ = true;
}

// "CELLS n size" then n lists "k i1 .. ik"; size = sum of (k + 1).
void VtkLegacyReader::read_classic_cells(std::int64_t n, std::int64_t size, std::size_t header_line) {
  if (n > size)
    s_.fail_message("CELLS size " + std::to_string(size) + " cannot hold " + std::to_string(n) +
                    " cells (each needs at least its point count)");
  num_cells_ = n;
  offsets_.reserve(static_cast<std::size_t>(n) + 1);
  conn_.reserve(static_cast<std::size_t>(size - n));
  offsets_.push_back(0);
  std::int64_t used = 0;
  for (std::int64_t c = 0; c < n; ++c) {
    const std::int64_t k = s_.next_int("a cell point count");
    if (k < 0) s_.fail("a non-negative cell point count", std::to_string(k));
    // This cell needs k + 1 values and each cell still to come at least one.
    const std::int64_t room = size - used - (n - c - 1);
    if (k >= room)
      s_.fail_message("CELLS size " + std::to_string(size) + " is smaller than the cells listed: cell " +
                      std::to_string(c) + " has " + std::to_string(k) + " points");
    used += k + 1;
    for (std::int64_t j = 0; j < k; ++j) conn_.push_back(read_point_index());
    offsets_.push_back(static_cast<std::int64_t>(conn_.size()));
  }
  if (used != size)
    throw ParseError(s_.source(), header_line,
                     "expected CELLS size " + std::to_string(used) +
                         " (the sum of k + 1 over the cells), found " + std::to_string(size));
}

// VTK 5.1: "CELLS nOffsets nConn", "OFFSETS type" + nOffsets integers,
// "CONNECTIVITY type" + nConn point indices.
void VtkLegacyReader::read_offsets_form(std::int64_t n_offsets, std::int64_t n_conn) {
  s_.expect_word("OFFSETS", false);
  const std::string_view offsets_type = s_.next_token_on_line("an OFFSETS type");
  if (kind_of_type(offsets_type) != ValueKind::Integer)
    s_.fail("an integer OFFSETS type", TextScanner::quote(offsets_type));
  num_cells_ = n_offsets > 0 ? n_offsets - 1 : 0;
  offsets_.reserve(static_cast<std::size_t>(num_cells_) + 1);
  if (n_offsets == 0) offsets_.push_back(0);
  for (std::int64_t i = 0; i < n_offsets; ++i) {
    const std::int64_t o = s_.next_int("an offset");
    if (i == 0 && o != 0) s_.fail("first offset 0", std::to_string(o));
    if (i > 0 && o < offsets_.back())
      s_.fail("non-decreasing offsets (previous " + std::to_string(offsets_.back()) + ")",
              std::to_string(o));
    if (o > n_conn)
      s_.fail("an offset at most the connectivity size " + std::to_string(n_conn), std::to_string(o));
    if (i == n_offsets - 1 && o != n_conn)
      s_.fail("last offset equal to the connectivity size " + std::to_string(n_conn),
              std::to_string(o));
    offsets_.push_back(o);
  }
  skip_metadata_if_present();
  s_.expect_word("CONNECTIVITY", false);
  const std::string_view conn_type = s_.next_token_on_line("a CONNECTIVITY type");
  if (kind_of_type(conn_type) != ValueKind::Integer)
    s_.fail("an integer CONNECTIVITY type", TextScanner::quote(conn_type));
  if (n_offsets == 0 && n_conn != 0)
    s_.fail("connectivity size 0 for no offsets", std::to_string(n_conn));
  conn_.reserve(static_cast<std::size_t>(n_conn));
  for (std::int64_t i = 0; i < n_conn; ++i) conn_.push_back(read_point_index());
  skip_metadata_if_present();
}

void VtkLegacyReader::read_cell_types() {
  if (have_types_) s_.fail_message("duplicate CELL_TYPES section");
  if (!have_cells_) s_.fail("CELLS before CELL_TYPES", "CELL_TYPES");
  const std::int64_t n = read_count_on_line("CELL_TYPES count");
  if (n != num_cells_)
    s_.fail("CELL_TYPES " + std::to_string(num_cells_) + " (one type per cell)", std::to_string(n));
  types_.reserve(static_cast<std::size_t>(n));
  for (std::int64_t c = 0; c < n; ++c) {
    const std::int64_t t = s_.next_int("a cell type");
    const std::int64_t k = offsets_[static_cast<std::size_t>(c) + 1] - offsets_[static_cast<std::size_t>(c)];
    const VtkCellUse use = vtk_cell_use(t, k, c);
    if (!use.error.empty()) s_.fail_message(use.error);
    if (use.skip) ++skipped_[t];
    types_.push_back(static_cast<std::uint8_t>(t));
  }
  have_types_ = true;
}

void VtkLegacyReader::start_cell_data() {
  if (have_cell_data_) s_.fail_message("duplicate CELL_DATA section");
  if (!have_cells_) s_.fail("CELLS before CELL_DATA", "CELL_DATA");
  const std::int64_t n = read_count_on_line("CELL_DATA count");
  if (n != num_cells_)
    s_.fail("CELL_DATA " + std::to_string(num_cells_) + " (the number of cells)", std::to_string(n));
  section_ = Section::CellData;
  have_cell_data_ = true;
}

void VtkLegacyReader::start_point_data() {
  if (have_point_data_) s_.fail_message("duplicate POINT_DATA section");
  if (!have_points_) s_.fail("POINTS before POINT_DATA", "POINT_DATA");
  const std::int64_t n = read_count_on_line("POINT_DATA count");
  if (n != static_cast<std::int64_t>(points_.size()))
    s_.fail("POINT_DATA " + std::to_string(points_.size()) + " (the number of points)",
            std::to_string(n));
  section_ = Section::PointData;
  have_point_data_ = true;
}

// VTK 5.1 writes "METADATA" after an array, then lines of information keys,
// ended by an empty line. Nothing in it concerns us.
void VtkLegacyReader::skip_metadata() {
  s_.skip_line();
  while (s_.bytes_left() > 0) {
    const std::string_view line = s_.rest_of_line();
    if (line.find_first_not_of(" \t\r\f\v") == std::string_view::npos) break;
  }
}

void VtkLegacyReader::skip_metadata_if_present() {
  while (iequals(s_.peek_token(), "METADATA")) {
    s_.next_token("METADATA");
    skip_metadata();
  }
}

// Consumes `count` values (checked by value_count) without keeping them:
// numbers must parse (NaN and infinities are fine in data arrays), strings
// are one per line (vtkDataWriter encodes blanks in them).
void VtkLegacyReader::read_values(ValueKind kind, std::int64_t count, const std::string& what) {
  if (kind == ValueKind::String) {
    s_.skip_line();
    for (std::int64_t i = 0; i < count; ++i) {
      if (s_.bytes_left() == 0) s_.fail("a string value of " + what, "end of file");
      s_.rest_of_line();
    }
    return;
  }
  for (std::int64_t i = 0; i < count; ++i) {
    const std::string_view tok = s_.next_token("a value of " + what);
    const std::optional<double> v = parse_double(tok);
    if (!v) s_.fail("a value of " + what, TextScanner::quote(tok));
    if (kind == ValueKind::Integer && !(std::isfinite(*v) && std::floor(*v) == *v))
      s_.fail("an integer value of " + what, TextScanner::quote(tok));
  }
}

// Reads a one-component cell array as label candidate. Integer-typed arrays
// must hold integers (anything else is a malformed file); a real-typed array
// qualifies only if all its values are integral (c.rank set to kNoRank
// otherwise). Values outside int32 are remembered, not thrown: they matter
// only if this array ends up chosen.
void VtkLegacyReader::read_label_values(ValueKind kind, std::int64_t count, const std::string& what,
                                        LabelCandidate& c) {
  c.values.reserve(static_cast<std::size_t>(count));
  bool integral = true;
  for (std::int64_t i = 0; i < count; ++i) {
    const std::string_view tok = s_.next_token("a value of " + what);
    const std::optional<double> v = parse_double(tok);
    if (!v) s_.fail("a value of " + what, TextScanner::quote(tok));
    const bool is_int = std::isfinite(*v) && std::floor(*v) == *v;
    if (!is_int) {
      if (kind == ValueKind::Integer) s_.fail("an integer value of " + what, TextScanner::quote(tok));
      integral = false;
      continue;
    }
    if (*v < std::numeric_limits<std::int32_t>::min() || *v > std::numeric_limits<std::int32_t>::max()) {
      if (c.bad_line == 0) {
        c.bad_line = s_.line();
        c.bad_message = "expected a label value in the int32 range, found " + TextScanner::quote(tok) +
                        " in " + c.description;
      }
      c.values.push_back(0);
      continue;
    }
    c.values.push_back(static_cast<std::int32_t>(*v));
  }
  if (!integral) {
    note(c.description + " has non-integral values: not used as label");
    c.rank = kNoRank;
  }
}

// A cell or point array's values: cell arrays may become the label.
void VtkLegacyReader::consider_label(ValueKind kind, std::int64_t ncomp, std::int64_t ntuples,
                                     const std::string& name, const std::string& description,
                                     std::int64_t count, const std::string& what) {
  int rank = kNoRank;
  if (section_ == Section::CellData && kind != ValueKind::String) {
    rank = label_array_rank(name);
    if (rank == kFallbackRank && kind != ValueKind::Integer) rank = kNoRank;
    if (rank < kFallbackRank && (ncomp != 1 || ntuples != num_cells_)) {
      note(description + " has " + std::to_string(ncomp) + " components and " +
           std::to_string(ntuples) + " tuples: not used as label");
      rank = kNoRank;
    } else if (ncomp != 1 || ntuples != num_cells_) {
      rank = kNoRank;
    }
  }
  if (rank >= label_.rank) {
    read_values(kind, count, what);
    return;
  }
  LabelCandidate c;
  c.rank = rank;
  c.description = description;
  read_label_values(kind, count, what, c);
  if (c.rank < label_.rank) label_ = std::move(c);
}

// "SCALARS name type [ncomp]", optional "LOOKUP_TABLE name", items * ncomp values.
void VtkLegacyReader::read_scalars(std::int64_t items) {
  const std::string name(s_.next_token_on_line("a SCALARS name"));
  const std::string_view type = s_.next_token_on_line("a data type");
  const std::optional<ValueKind> kind = kind_of_type(type);
  if (!kind) s_.fail(kTypeExpectation, TextScanner::quote(type));
  if (*kind == ValueKind::String) s_.fail("a numeric SCALARS type", TextScanner::quote(type));
  std::int64_t ncomp = 1;
  if (!s_.at_eol()) {
    ncomp = s_.next_int_on_line("a number of components");
    if (ncomp < 1) s_.fail("a positive number of components", std::to_string(ncomp));
  }
  const std::string what = "SCALARS " + TextScanner::quote(name);
  const std::int64_t count = value_count(items, ncomp, *kind, what);
  if (iequals(s_.peek_token(), "LOOKUP_TABLE")) {
    s_.next_token("LOOKUP_TABLE");
    s_.next_token_on_line("a lookup table name");
  }
  consider_label(*kind, ncomp, items, name, "cell array " + what + " (" + lower(type) + ")", count,
                 what);
}

// "FIELD name narrays", then per array "name ncomp ntuples type" + values.
void VtkLegacyReader::read_field() {
  s_.next_token_on_line("a FIELD name");
  const std::int64_t narrays = read_count_on_line("FIELD array count");
  s_.check_count(narrays, 2, "FIELD array count");
  for (std::int64_t a = 0; a < narrays; ++a) {
    skip_metadata_if_present();
    const std::string name(s_.next_token("a FIELD array name"));
    if (name == "NULL_ARRAY") continue;  // vtkDataWriter's placeholder for a null array
    const std::int64_t ncomp = s_.next_int_on_line("a number of components");
    if (ncomp < 1) s_.fail("a positive number of components", std::to_string(ncomp));
    const std::int64_t ntuples = read_count_on_line("a number of tuples");
    const std::string_view type = s_.next_token_on_line("a data type");
    const std::optional<ValueKind> kind = kind_of_type(type);
    if (!kind) s_.fail(kTypeExpectation, TextScanner::quote(type));
    const std::string what = "FIELD array " + TextScanner::quote(name);
    const std::int64_t count = value_count(ntuples, ncomp, *kind, what);
    if (section_ == Section::Geometry)
      read_values(*kind, count, what);
    else
      consider_label(*kind, ncomp, ntuples, name, "cell array " + what + " (" + lower(type) + ")",
                     count, what);
  }
}

void VtkLegacyReader::read_attribute(std::string_view keyword) {
  const std::int64_t items =
      section_ == Section::CellData ? num_cells_ : static_cast<std::int64_t>(points_.size());
  const std::string key = lower(keyword);
  if (key == "scalars") return read_scalars(items);
  if (key == "field") return read_field();
  // The other attributes are skipped; what matters is their value count.
  const std::string name(s_.next_token_on_line("an attribute name"));
  const std::string what = std::string(keyword) + " " + TextScanner::quote(name);
  std::int64_t per_item = 0;
  ValueKind kind = ValueKind::Real;
  if (key == "vectors" || key == "normals") {
    per_item = 3;
    kind = read_type_on_line();
  } else if (key == "tensors") {
    per_item = 9;
    kind = read_type_on_line();
  } else if (key == "tensors6") {
    per_item = 6;
    kind = read_type_on_line();
  } else if (key == "color_scalars") {
    per_item = s_.next_int_on_line("a number of color values");
    if (per_item < 1) s_.fail("a positive number of color values", std::to_string(per_item));
  } else if (key == "texture_coordinates") {
    per_item = s_.next_int_on_line("a texture dimension");
    if (per_item < 1 || per_item > 3) s_.fail("a texture dimension 1 to 3", std::to_string(per_item));
    kind = read_type_on_line();
  } else if (key == "global_ids" || key == "pedigree_ids" || key == "edge_flags") {
    per_item = 1;
    kind = read_type_on_line();
  } else if (key == "lookup_table") {
    // A lookup table on its own: "LOOKUP_TABLE name size", size RGBA rows.
    const std::int64_t size = read_count_on_line("a lookup table size");
    read_values(ValueKind::Real, value_count(size, 4, ValueKind::Real, what), what);
    return;
  } else {
    s_.fail("an attribute keyword (SCALARS, FIELD, VECTORS, NORMALS, TENSORS, COLOR_SCALARS, "
            "LOOKUP_TABLE, TEXTURE_COORDINATES, CELL_DATA, POINT_DATA)",
            TextScanner::quote(keyword));
  }
  if ((key == "vectors" || key == "normals" || key == "tensors" || key == "tensors6") &&
      kind == ValueKind::String)
    s_.fail("a numeric type for " + what, "string");
  read_values(kind, value_count(items, per_item, kind, what), what);
}

TetMesh VtkLegacyReader::read(ReadInfo* info) {
  read_header();
  while (!s_.at_end()) {
    const std::string_view keyword = s_.next_token("a keyword");
    const std::string key = lower(keyword);
    if (key == "metadata") {
      skip_metadata();
    } else if (key == "cell_data") {
      start_cell_data();
    } else if (key == "point_data") {
      start_point_data();
    } else if (section_ != Section::Geometry) {
      read_attribute(keyword);
    } else if (key == "points") {
      read_points();
    } else if (key == "cells") {
      read_cells();
    } else if (key == "cell_types") {
      read_cell_types();
    } else if (key == "field") {
      read_field();  // field data of the whole data set (e.g. TIME)
    } else {
      s_.fail("a dataset keyword (POINTS, CELLS, CELL_TYPES, CELL_DATA, POINT_DATA, FIELD)",
              TextScanner::quote(keyword));
    }
  }
  if (!have_points_) s_.fail("POINTS", "end of file");
  if (!have_cells_) s_.fail("CELLS", "end of file");
  if (!have_types_) s_.fail("CELL_TYPES", "end of file");

  TetMesh mesh;
  mesh.points = std::move(points_);
  std::int64_t skipped_total = 0;
  for (const auto& [type, count] : skipped_) skipped_total += count;
  const std::size_t num_tets = static_cast<std::size_t>(num_cells_ - skipped_total);
  if (num_tets == 0)
    s_.fail("at least one tetra cell", std::to_string(num_cells_) + " cells, none of them tetra");
  if (label_.bad_line != 0) throw ParseError(s_.source(), label_.bad_line, label_.bad_message);

  const bool labelled = label_.rank < kNoRank;
  mesh.tets.reserve(num_tets);
  mesh.labels.reserve(num_tets);
  for (std::size_t c = 0; c < types_.size(); ++c) {
    if (types_[c] != kVtkTetra) continue;
    const std::int32_t* v = conn_.data() + offsets_[c];
    mesh.tets.push_back(Tet{v[0], v[1], v[2], v[3]});
    mesh.labels.push_back(labelled ? label_.values[c] : 0);
  }

  if (labelled)
    note("label: " + label_.description);
  else
    note("no label field: all tets labelled 0");
  if (skipped_total > 0) notes_.push_back(vtk_skipped_cells_note(skipped_));
  if (info) {
    info->format = MeshFormat::VtkLegacy;
    info->version = version_;
    info->notes = std::move(notes_);
  }
  return mesh;
}

}  // namespace

TetMesh read_vtk_legacy(std::string_view text, const std::string& source_name, ReadInfo* info) {
  // A UTF-8 byte order mark is not part of the header line.
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  VtkLegacyReader reader(text, source_name);
  return reader.read(info);
}

}  // namespace vsdm
