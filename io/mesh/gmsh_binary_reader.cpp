#include "io/mesh/gmsh_binary_reader.h"

// The layout, as Gmsh writes it (GModelIO_MSH2.cpp, GModelIO_MSH4.cpp):
//
//   $MeshFormat\n <version> 1 <data-size>\n <int 1>\n $EndMeshFormat\n
//   2.2  $Nodes\n <n>\n  n x {int tag, double x y z}  \n$EndNodes\n
//        $Elements\n <n>\n  blocks {int type, int count, int ntags},
//        count x {int tag, int tags[ntags], int nodes[...]}  \n$EndElements\n
//   4.1  $Entities\n size_t counts[4]; points {int tag, double xyz[3],
//        size_t np, int phys[np]}; curves, surfaces, volumes {int tag,
//        double box[6], size_t np, int phys[np], size_t nb, int bound[nb]}
//        \n$EndEntities\n
//        $Nodes\n size_t blocks, nodes, min, max; per block {int dim, int tag,
//        int parametric, size_t n}, size_t tags[n], double coords[n][3 + u v w]
//        \n$EndNodes\n
//        $Elements\n size_t blocks, elements, min, max; per block {int dim,
//        int tag, int type, size_t n}, n x size_t {tag, nodes...}
//        \n$EndElements\n
//
// Every count is checked against the bytes left before anything is reserved.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"
#include "io/mesh/gmsh_mesh.h"

namespace vsdm {
namespace {

using gmsh::ElementType;
using gmsh::GmshMesh;

constexpr int kMaxElementNodes = 125;

class GmshBinaryReader {
 public:
  GmshBinaryReader(std::string_view bytes, const std::string& source, const GmshBinaryStart& start)
      : d_(bytes), source_(source), start_(start), pos_(start.offset), m_(source, true) {}

  TetMesh read(ReadInfo* info);

 private:
  [[noreturn]] void fail(const std::string& message) const { m_.fail(pos_, message); }
  [[noreturn]] void fail_at(std::size_t where, const std::string& message) const { m_.fail(where, message); }
  std::uint64_t left() const { return d_.size() - pos_; }
  /// count items of at least item_bytes bytes each must fit in what is left.
  void check_count(std::uint64_t count, std::uint64_t item_bytes, const std::string& what) const;

  void read_endianness();
  void skip_blank();
  std::string_view token();  ///< the next run of non-blank characters
  void expect_end(const std::string& name);
  std::int64_t text_count(const std::string& what);
  void skip_section(const std::string& name);

  std::uint64_t word(std::size_t n);
  std::int32_t i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(word(4))); }
  std::int64_t size(const char* what);
  double f64(const char* what);
  Point3 point(const char* what);

  void nodes2();
  void elements2();
  void entities4();
  void nodes4();
  void elements4();

  std::string_view d_;
  const std::string& source_;
  const GmshBinaryStart& start_;
  std::size_t pos_;
  GmshMesh m_;
  bool big_endian_ = false;
};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

void GmshBinaryReader::check_count(std::uint64_t count, std::uint64_t item_bytes, const std::string& what) const {
  if (item_bytes > 0 && count > left() / item_bytes)
    fail(what + " " + std::to_string(count) + " exceeds what the remaining " + std::to_string(left()) +
         " bytes can hold");
}

std::uint64_t GmshBinaryReader::word(std::size_t n) {
  if (n > left()) fail("expected " + std::to_string(n) + " more bytes, found end of file (truncated binary data)");
  std::uint64_t w = 0;
  const auto* p = reinterpret_cast<const unsigned char*>(d_.data() + pos_);
  for (std::size_t i = 0; i < n; ++i) w = (w << 8) | p[big_endian_ ? i : n - 1 - i];
  pos_ += n;
  return w;
}

std::int64_t GmshBinaryReader::size(const char* what) {
  const std::size_t at = pos_;
  const std::uint64_t w = word(static_cast<std::size_t>(start_.data_size));
  if (w > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    fail_at(at, std::string("expected a ") + what + ", found " + std::to_string(w));
  return static_cast<std::int64_t>(w);
}

double GmshBinaryReader::f64(const char* what) {
  const std::size_t at = pos_;
  const std::uint64_t w = word(8);
  double x;
  std::memcpy(&x, &w, sizeof x);
  if (!std::isfinite(x))
    fail_at(at, std::string("expected a finite ") + what + ", found " + (std::isnan(x) ? "NaN" : "an infinity"));
  return x;
}

Point3 GmshBinaryReader::point(const char* what) {
  Point3 p;
  for (double& x : p) x = f64(what);
  return p;
}

// After the format line: "\n", the integer 1 in the writer's byte order, "\n".
void GmshBinaryReader::read_endianness() {
  if (start_.major == 2 && start_.data_size != 8)
    throw ParseError(source_, start_.line, "expected data size 8 (binary64 coordinates), found " +
                                               TextScanner::quote(std::to_string(start_.data_size)));
  if (start_.major == 4 && start_.data_size != 4 && start_.data_size != 8)
    throw ParseError(source_, start_.line, "expected data size 4 or 8 (the size_t of a binary 4.1 file), found " +
                                               TextScanner::quote(std::to_string(start_.data_size)));
  if (pos_ < d_.size() && d_[pos_] == '\r') ++pos_;
  if (pos_ >= d_.size() || d_[pos_] != '\n') fail("expected the end of the format line");
  ++pos_;
  const std::size_t at = pos_;
  const std::uint64_t one = word(4);
  if (one == 0x01000000u) {
    big_endian_ = true;
  } else if (one != 1) {
    fail_at(at, "expected the binary integer 1 (the byte-order check of a binary .msh file), found bytes " +
                    TextScanner::quote(d_.substr(at, 4)));
  }
  expect_end("MeshFormat");
}

void GmshBinaryReader::skip_blank() {
  while (pos_ < d_.size() && is_blank(d_[pos_])) ++pos_;
}

std::string_view GmshBinaryReader::token() {
  skip_blank();
  const std::size_t start = pos_;
  while (pos_ < d_.size() && !is_blank(d_[pos_])) ++pos_;
  return d_.substr(start, pos_ - start);
}

// Binary data end with "\n" before the end tag.
void GmshBinaryReader::expect_end(const std::string& name) {
  const std::size_t at = (skip_blank(), pos_);
  const std::string_view t = token();
  if (t != "$End" + name)
    fail_at(at, "expected '$End" + name + "', found " + (t.empty() ? std::string("end of file") : TextScanner::quote(t)));
}

// A count written as text on its own line (2.2's $Nodes and $Elements).
std::int64_t GmshBinaryReader::text_count(const std::string& what) {
  const std::size_t at = (skip_blank(), pos_);
  const std::string_view t = token();
  std::int64_t n = -1;
  const char* end = t.data() + t.size();
  bool ok = !t.empty();
  n = 0;
  for (const char* c = t.data(); ok && c != end; ++c) {
    if (*c < '0' || *c > '9' || n > (std::numeric_limits<std::int64_t>::max() - 9) / 10) ok = false;
    else n = 10 * n + (*c - '0');
  }
  if (!ok) fail_at(at, "expected the " + what + ", found " + (t.empty() ? std::string("end of file") : TextScanner::quote(t)));
  if (pos_ < d_.size() && d_[pos_] == '\r') ++pos_;
  if (pos_ >= d_.size() || d_[pos_] != '\n') fail("expected the end of the line after the " + what);
  ++pos_;
  return n;
}

// As Gmsh does: read past everything up to a line "$End<name>". Binary
// sections Gmsh writes ($NodeData, $Periodic, ...) hold that text only there.
void GmshBinaryReader::skip_section(const std::string& name) {
  const std::string end = "$End" + name;
  for (std::size_t at = pos_;;) {
    at = d_.find(end, at);
    if (at == std::string_view::npos) fail("expected '" + end + "', found end of file");
    const std::size_t after = at + end.size();
    if ((at == 0 || d_[at - 1] == '\n') && (after == d_.size() || is_blank(d_[after]))) {
      pos_ = after;
      return;
    }
    at = after;
  }
}

void GmshBinaryReader::nodes2() {
  m_.begin_nodes(pos_);
  const std::int64_t n = text_count("number of nodes");
  check_count(static_cast<std::uint64_t>(n), 28, "number of nodes");
  m_.reserve_nodes(n, pos_);
  for (std::int64_t i = 0; i < n; ++i) {
    const std::size_t at = pos_;
    const std::int64_t tag = i32();
    m_.add_node(tag, point("coordinate"), at);
  }
  expect_end("Nodes");
  m_.end_nodes();
}

void GmshBinaryReader::elements2() {
  m_.begin_elements(pos_);
  const std::int64_t n = text_count("number of elements");
  check_count(static_cast<std::uint64_t>(n), 12, "number of elements");
  std::int32_t nodes[kMaxElementNodes];
  for (std::int64_t done = 0; done < n;) {
    const std::size_t at = pos_;
    const ElementType& et = m_.element_type(i32(), at);
    const std::int64_t count = i32();
    const std::int64_t ntags = i32();
    if (count < 1 || count > n - done)
      fail_at(at, "expected an element block of 1 to " + std::to_string(n - done) + " elements (the $Elements "
                  "count announces " + std::to_string(n) + "), found " + std::to_string(count));
    if (ntags < 0) fail_at(at, "expected a number of tags >= 0, found " + std::to_string(ntags));
    check_count(static_cast<std::uint64_t>(count), 4 * (1 + static_cast<std::uint64_t>(ntags) + static_cast<std::uint64_t>(et.nodes)),
                "element block of");
    for (std::int64_t e = 0; e < count; ++e) {
      const std::size_t eat = pos_;
      i32();  // element tag
      std::int64_t tags[2] = {0, 0};
      for (std::int64_t k = 0; k < ntags; ++k) {
        const std::int32_t t = i32();  // physical, elementary, partitions...
        if (k < 2) tags[k] = t;
      }
      const std::int32_t label = m_.label2(tags, ntags, et.dim, eat);
      for (int k = 0; k < et.nodes; ++k) {
        const std::size_t nat = pos_;
        nodes[k] = m_.node_index(i32(), nat);
      }
      m_.add_element(et, nodes, label);
    }
    done += count;
  }
  expect_end("Elements");
}

void GmshBinaryReader::entities4() {
  m_.begin_entities(pos_);
  const std::size_t ss = static_cast<std::size_t>(start_.data_size);
  std::int64_t counts[4];
  for (std::int64_t& c : counts) c = size("number of entities");
  for (int d = 0; d < 4; ++d)
    check_count(static_cast<std::uint64_t>(counts[d]), d == 0 ? 4 + 24 + ss : 4 + 48 + 2 * ss, "number of entities");
  for (int d = 0; d < 4; ++d) {
    for (std::int64_t i = 0; i < counts[d]; ++i) {
      const std::size_t at = pos_;
      const std::int32_t tag = i32();
      for (int k = 0; k < (d == 0 ? 3 : 6); ++k) f64("entity coordinate");
      const std::int64_t nphys = size("number of physical tags");
      check_count(static_cast<std::uint64_t>(nphys), 4, "number of physical tags");
      std::int32_t first = tag;
      for (std::int64_t k = 0; k < nphys; ++k) {
        const std::int32_t p = i32();
        if (k == 0) first = p;
      }
      if (d > 0) {
        const std::int64_t nbound = size("number of bounding entities");
        check_count(static_cast<std::uint64_t>(nbound), 4, "number of bounding entities");
        pos_ += static_cast<std::size_t>(nbound) * 4;
      }
      if (d == 3) m_.add_volume(tag, first, nphys, at);
    }
  }
  expect_end("Entities");
  m_.end_entities();
}

void GmshBinaryReader::nodes4() {
  m_.begin_nodes(pos_);
  const std::size_t ss = static_cast<std::size_t>(start_.data_size);
  const std::int64_t nblocks = size("number of node blocks");
  const std::int64_t n = size("number of nodes");
  size("minimum node tag");
  size("maximum node tag");
  check_count(static_cast<std::uint64_t>(nblocks), 12 + ss, "number of node blocks");
  check_count(static_cast<std::uint64_t>(n), ss + 24, "number of nodes");
  m_.reserve_nodes(n, pos_);
  std::vector<std::int64_t> tags;
  std::int64_t total = 0;
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::size_t at = pos_;
    const std::int32_t dim = i32();
    i32();  // entity tag
    const std::int32_t parametric = i32();
    const std::int64_t nb = size("number of nodes in the block");
    if (dim < 0 || dim > 3) fail_at(at, "expected entity dimension in [0, 3], found " + std::to_string(dim));
    if (parametric != 0 && parametric != 1) fail_at(at, "expected parametric flag 0 or 1, found " + std::to_string(parametric));
    if (nb > n - total)
      fail_at(at, "expected at most " + std::to_string(n - total) + " more nodes (the $Nodes header announces " +
                      std::to_string(n) + "), found " + std::to_string(nb));
    const std::size_t params = parametric ? static_cast<std::size_t>(dim) : 0;
    check_count(static_cast<std::uint64_t>(nb), ss + 8 * (3 + params), "number of nodes in the block");
    tags.resize(static_cast<std::size_t>(nb));
    std::vector<std::size_t> where(static_cast<std::size_t>(nb));
    for (std::int64_t j = 0; j < nb; ++j) {
      where[static_cast<std::size_t>(j)] = pos_;
      tags[static_cast<std::size_t>(j)] = size("node tag");
    }
    for (std::int64_t j = 0; j < nb; ++j) {
      const Point3 p = point("coordinate");
      for (std::size_t k = 0; k < params; ++k) f64("parametric coordinate");
      m_.add_node(tags[static_cast<std::size_t>(j)], p, where[static_cast<std::size_t>(j)]);
    }
    total += nb;
  }
  if (total != n) fail(std::to_string(n) + " nodes announced by the $Nodes header, " + std::to_string(total) + " found");
  expect_end("Nodes");
  m_.end_nodes();
}

void GmshBinaryReader::elements4() {
  m_.begin_elements(pos_);
  const std::size_t ss = static_cast<std::size_t>(start_.data_size);
  const std::int64_t nblocks = size("number of element blocks");
  const std::int64_t n = size("number of elements");
  size("minimum element tag");
  size("maximum element tag");
  check_count(static_cast<std::uint64_t>(nblocks), 12 + ss, "number of element blocks");
  check_count(static_cast<std::uint64_t>(n), 2 * ss, "number of elements");
  std::int32_t nodes[kMaxElementNodes];
  std::int64_t total = 0;
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::size_t at = pos_;
    const std::int32_t dim = i32();
    const std::int32_t entity = i32();
    const ElementType& et = m_.element_type(i32(), at);
    const std::int64_t nb = size("number of elements in the block");
    if (et.dim != dim)
      fail_at(at, "expected an element type of dimension " + std::to_string(dim) + ", found element type " +
                      std::to_string(et.type) + " (" + et.name + ")");
    if (nb > n - total)
      fail_at(at, "expected at most " + std::to_string(n - total) + " more elements (the $Elements header announces " +
                      std::to_string(n) + "), found " + std::to_string(nb));
    check_count(static_cast<std::uint64_t>(nb), ss * (1 + static_cast<std::uint64_t>(et.nodes)),
                "number of elements in the block");
    const std::int32_t label = et.dim == 3 ? m_.volume_label(entity, at) : 0;
    for (std::int64_t j = 0; j < nb; ++j) {
      size("element tag");
      for (int k = 0; k < et.nodes; ++k) {
        const std::size_t nat = pos_;
        nodes[k] = m_.node_index(size("node tag"), nat);
      }
      m_.add_element(et, nodes, label);
    }
    total += nb;
  }
  if (total != n)
    fail(std::to_string(n) + " elements announced by the $Elements header, " + std::to_string(total) + " found");
  expect_end("Elements");
}

TetMesh GmshBinaryReader::read(ReadInfo* info) {
  read_endianness();
  for (;;) {
    const std::size_t at = (skip_blank(), pos_);
    if (pos_ == d_.size()) break;
    const std::string_view tok = token();
    if (tok.size() < 2 || tok[0] != '$' || tok.substr(0, 4) == "$End")
      fail_at(at, "expected a section header such as '$Nodes', found " + TextScanner::quote(tok));
    const std::string name(tok.substr(1));
    if (pos_ < d_.size() && d_[pos_] == '\r') ++pos_;
    if (pos_ < d_.size() && d_[pos_] == '\n') ++pos_;  // binary data start after this newline
    if (name == "Nodes") {
      if (start_.major == 2) nodes2();
      else nodes4();
    } else if (name == "Elements") {
      if (start_.major == 2) elements2();
      else elements4();
    } else if (name == "Entities" && start_.major == 4) {
      entities4();
    } else if (name == "MeshFormat") {
      fail_at(at, "expected one $MeshFormat section, found a second one");
    } else {
      skip_section(name);
      m_.skipped_section(name);
    }
  }
  TetMesh mesh = m_.finish(start_.version, start_.major, pos_, info);
  if (info != nullptr)
    info->notes.insert(info->notes.begin(), std::string("binary, ") + (big_endian_ ? "big" : "little") + " endian");
  return mesh;
}

}  // namespace

TetMesh read_gmsh_binary(std::string_view bytes, const std::string& source, const GmshBinaryStart& start,
                         ReadInfo* info) {
  return GmshBinaryReader(bytes, source, start).read(info);
}

}  // namespace vsdm
