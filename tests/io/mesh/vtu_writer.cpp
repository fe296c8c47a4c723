// Tests for io/mesh/vtu_writer.h and io/common/base64.h.

#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/common/base64.h"
#include "io/common/double_format.h"
#include "io/mesh/vtu_writer.h"
#include "kernel/generate/cube_mesh.h"

namespace {

using vsdm::TetMesh;

std::string b64(const std::string& s) { return vsdm::base64_encode(s.data(), s.size()); }

bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

std::size_t count_of(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}

/// One <DataArray> of a written file, found by its (escaped) Name.
struct DataArray {
  std::string tag;   ///< the opening tag, "<DataArray ... >"
  std::string body;  ///< its text content, trimmed
  std::string attribute(const std::string& key) const {
    const std::string k = " " + key + "=\"";
    const std::size_t p = tag.find(k);
    if (p == std::string::npos) return {};
    const std::size_t start = p + k.size();
    return tag.substr(start, tag.find('"', start) - start);
  }
};

DataArray find_array(const std::string& xml, const std::string& escaped_name) {
  const std::size_t at = xml.find("Name=\"" + escaped_name + "\"");
  REQUIRE(at != std::string::npos);
  const std::size_t open = xml.rfind("<DataArray", at);
  const std::size_t tag_end = xml.find('>', at);
  const std::size_t close = xml.find("</DataArray>", tag_end);
  REQUIRE(open != std::string::npos);
  REQUIRE(close != std::string::npos);
  DataArray a;
  a.tag = xml.substr(open, tag_end + 1 - open);
  std::string body = xml.substr(tag_end + 1, close - tag_end - 1);
  const std::size_t first = body.find_first_not_of(" \n");
  const std::size_t last = body.find_last_not_of(" \n");
  a.body = first == std::string::npos ? std::string() : body.substr(first, last + 1 - first);
  return a;
}

/// Little-endian unsigned integer of `size` bytes at p.
std::uint64_t le(const char* p, std::size_t size) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < size; ++i) v |= std::uint64_t{static_cast<unsigned char>(p[i])} << (8 * i);
  return v;
}

/// The raw bytes of a binary DataArray after checking its UInt64 header.
std::string binary_payload(const DataArray& a, std::size_t expected_bytes) {
  REQUIRE(a.attribute("format") == "binary");
  const std::optional<std::string> raw = vsdm::base64_decode(a.body);
  REQUIRE(raw.has_value());
  REQUIRE(raw->size() >= 8);
  CHECK(le(raw->data(), 8) == expected_bytes);
  REQUIRE(raw->size() == 8 + expected_bytes);
  return raw->substr(8);
}

std::vector<double> binary_doubles(const DataArray& a, std::size_t count) {
  const std::string bytes = binary_payload(a, 8 * count);
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t u = le(bytes.data() + 8 * i, 8);
    std::memcpy(&out[i], &u, 8);
  }
  return out;
}

std::vector<std::int64_t> binary_ints(const DataArray& a, std::size_t count, std::size_t size) {
  const std::string bytes = binary_payload(a, size * count);
  std::vector<std::int64_t> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t u = le(bytes.data() + size * i, size);
    // Sign-extend from `size` bytes (UInt8 arrays are never negative here).
    const std::uint64_t sign = std::uint64_t{1} << (8 * size - 1);
    out[i] = size == 8 || size == 1 ? static_cast<std::int64_t>(u)
                                    : static_cast<std::int64_t>((u ^ sign) - sign);
  }
  return out;
}

std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\n')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\n') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

std::vector<double> ascii_doubles(const DataArray& a) {
  REQUIRE(a.attribute("format") == "ascii");
  std::vector<double> out;
  for (const std::string& t : tokens(a.body)) {
    const std::optional<double> x = vsdm::parse_double(t);
    REQUIRE(x.has_value());
    out.push_back(*x);
  }
  return out;
}

std::vector<std::int64_t> ascii_ints(const DataArray& a) {
  REQUIRE(a.attribute("format") == "ascii");
  std::vector<std::int64_t> out;
  for (const std::string& t : tokens(a.body)) {
    std::int64_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    REQUIRE((r.ec == std::errc() && r.ptr == t.data() + t.size()));
    out.push_back(v);
  }
  return out;
}

/// Two tets with coordinates that need all 17 digits, extreme labels, one
/// cell field (with a NaN) and one point field; names that need escaping.
struct Sample {
  TetMesh mesh;
  vsdm::MeshFields fields;
};

Sample make_sample() {
  Sample s;
  s.mesh.points = {{0.1, -0.0, 5e-324},
                   {1e300, 1e-300, -2.2250738585072014e-308},
                   {1.0 / 3.0, std::numeric_limits<double>::max(), -1.5},
                   {0.0, 0.0, 1.0},
                   {2.0, 2.0, 2.0}};
  std::mt19937_64 rng(42);
  for (int i = 0; i < 3; ++i) {
    double x = 0.0;
    do {
      const std::uint64_t bits = rng();
      std::memcpy(&x, &bits, sizeof x);
    } while (!std::isfinite(x));
    s.mesh.points[4][static_cast<std::size_t>(i)] = x;
  }
  s.mesh.tets = {{0, 1, 2, 3}, {4, 2, 1, 3}};
  s.mesh.labels = {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()};
  s.fields.cell_fields.push_back({"q<&>\"x\"", {0.1, std::numeric_limits<double>::quiet_NaN()}});
  s.fields.point_int_fields.push_back({"fixed", {1, -2, 3, -4, 5}});
  return s;
}

const char* const kEscapedField = "q&lt;&amp;&gt;&quot;x&quot;";

}  // namespace

TEST_CASE("base64: RFC 4648 test vectors", "[base64]") {
  const char* const plain[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
  const char* const coded[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
  for (int i = 0; i < 7; ++i) {
    CHECK(b64(plain[i]) == coded[i]);
    const std::optional<std::string> d = vsdm::base64_decode(coded[i]);
    REQUIRE(d.has_value());
    CHECK(*d == plain[i]);
  }
  // All 64 characters and the high bit.
  CHECK(b64(std::string("\x00\x10\x83\x10\x51\x87\x20\x92\x8b\x30\xd3\x8f\x41\x14\x93\x51\x55\x97"
                        "\x61\x96\x9b\x71\xd7\x9f\x82\x18\xa3\x92\x59\xa7\xa2\x9a\xab\xb2\xdb\xaf"
                        "\xc3\x1c\xb3\xd3\x5d\xb7\xe3\x9e\xbb\xf3\xdf\xbf",
                        48)) == "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/");
}

TEST_CASE("base64: the decoder is strict", "[base64]") {
  for (const char* bad : {"Z", "Zg", "Zg=", "Zm9", "Zg=a", "Z===", "====", "Zg==Zg==", "Zm9v=",
                          "Zh==", "Zm9=", "Zm-v", "Zm_v", "Zm9v\n", " Zm9v", "Zm 9v"}) {
    INFO(bad);
    CHECK_FALSE(vsdm::base64_decode(bad).has_value());
  }
  CHECK_FALSE(vsdm::base64_decode(std::string_view("Zm9\0", 4)).has_value());
  CHECK(vsdm::base64_decode("+/+/").value() == "\xfb\xff\xbf");
}

TEST_CASE("base64: decode(encode(x)) == x on random bytes", "[base64]") {
  std::mt19937_64 rng(123);
  for (std::size_t n = 0; n < 300; ++n) {
    std::string bytes(n, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    const std::string coded = b64(bytes);
    CHECK(coded.size() == (n + 2) / 3 * 4);
    const std::optional<std::string> back = vsdm::base64_decode(coded);
    REQUIRE(back.has_value());
    CHECK(*back == bytes);
  }
}

TEST_CASE("vtu: the document structure follows the VTK XML format", "[vtu]") {
  const Sample s = make_sample();
  for (const bool binary : {true, false}) {
    const std::string xml = vsdm::write_vtu_string(s.mesh, s.fields, binary);
    CHECK(xml.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                    "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n    "
                    "<Piece NumberOfPoints=\"5\" NumberOfCells=\"2\">\n",
                    0) == 0);
    CHECK(xml.size() - xml.rfind("</VTKFile>\n") == 11);
    // Children of Piece in the order vtkXMLUnstructuredGridWriter writes them.
    const std::size_t pd = xml.find("<PointData>"), cd = xml.find("<CellData Scalars=\"label\">"),
                      pts = xml.find("<Points>"), cells = xml.find("<Cells>");
    REQUIRE(pd != std::string::npos);
    REQUIRE(cd != std::string::npos);
    CHECK(pd < cd);
    CHECK(cd < pts);
    CHECK(pts < cells);
    CHECK(cells < xml.find("</Piece>"));
    CHECK(count_of(xml, "<DataArray ") == 7);
    CHECK(count_of(xml, "</DataArray>") == 7);
    CHECK(count_of(xml, binary ? "format=\"binary\"" : "format=\"ascii\"") == 7);
    CHECK(find_array(xml, "Points").attribute("type") == "Float64");
    CHECK(find_array(xml, "Points").attribute("NumberOfComponents") == "3");
    CHECK(find_array(xml, "connectivity").attribute("type") == "Int64");
    CHECK(find_array(xml, "offsets").attribute("type") == "Int64");
    CHECK(find_array(xml, "types").attribute("type") == "UInt8");
    CHECK(find_array(xml, "label").attribute("type") == "Int32");
    CHECK(find_array(xml, kEscapedField).attribute("type") == "Float64");
    CHECK(find_array(xml, "fixed").attribute("type") == "Int32");
    // The raw name never appears: only its escaped form.
    CHECK(xml.find("q<&>") == std::string::npos);
    // No bare '&' or '<' outside markup: every '&' starts an entity.
    for (std::size_t p = xml.find('&'); p != std::string::npos; p = xml.find('&', p + 1))
      CHECK((xml.compare(p, 5, "&amp;") == 0 || xml.compare(p, 4, "&lt;") == 0 ||
             xml.compare(p, 4, "&gt;") == 0 || xml.compare(p, 6, "&quot;") == 0));
  }
}

TEST_CASE("vtu: binary arrays decode to the exact values", "[vtu]") {
  const Sample s = make_sample();
  const std::string xml = vsdm::write_vtu_string(s.mesh, s.fields, true);

  const std::vector<double> xyz = binary_doubles(find_array(xml, "Points"), 15);
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      INFO("point " << i << " coordinate " << k);
      CHECK(same_bits(xyz[3 * i + k], s.mesh.points[i][k]));
    }
  CHECK(std::signbit(xyz[1]));
  CHECK(xyz[2] == 5e-324);

  CHECK(binary_ints(find_array(xml, "connectivity"), 8, 8) ==
        std::vector<std::int64_t>{0, 1, 2, 3, 4, 2, 1, 3});
  CHECK(binary_ints(find_array(xml, "offsets"), 2, 8) == std::vector<std::int64_t>{4, 8});
  CHECK(binary_ints(find_array(xml, "types"), 2, 1) == std::vector<std::int64_t>{10, 10});
  CHECK(binary_ints(find_array(xml, "label"), 2, 4) ==
        std::vector<std::int64_t>{std::numeric_limits<std::int32_t>::min(),
                                  std::numeric_limits<std::int32_t>::max()});
  CHECK(binary_ints(find_array(xml, "fixed"), 5, 4) == std::vector<std::int64_t>{1, -2, 3, -4, 5});
  const std::vector<double> q = binary_doubles(find_array(xml, kEscapedField), 2);
  CHECK(q[0] == 0.1);
  CHECK(same_bits(q[1], s.fields.cell_fields[0].values[1]));  // the NaN, bit for bit
}

TEST_CASE("vtu: ascii arrays read back to the exact values", "[vtu]") {
  const Sample s = make_sample();
  const std::string xml = vsdm::write_vtu_string(s.mesh, s.fields, false);

  const std::vector<double> xyz = ascii_doubles(find_array(xml, "Points"));
  REQUIRE(xyz.size() == 15);
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t k = 0; k < 3; ++k) CHECK(same_bits(xyz[3 * i + k], s.mesh.points[i][k]));
  CHECK(std::signbit(xyz[1]));

  CHECK(ascii_ints(find_array(xml, "connectivity")) == std::vector<std::int64_t>{0, 1, 2, 3, 4, 2, 1, 3});
  CHECK(ascii_ints(find_array(xml, "offsets")) == std::vector<std::int64_t>{4, 8});
  CHECK(ascii_ints(find_array(xml, "types")) == std::vector<std::int64_t>{10, 10});
  CHECK(ascii_ints(find_array(xml, "label")) ==
        std::vector<std::int64_t>{std::numeric_limits<std::int32_t>::min(),
                                  std::numeric_limits<std::int32_t>::max()});
  CHECK(ascii_ints(find_array(xml, "fixed")) == std::vector<std::int64_t>{1, -2, 3, -4, 5});
  CHECK(find_array(xml, kEscapedField).body == "0.1 nan");
}

TEST_CASE("vtu: a cube mesh in both modes", "[vtu]") {
  vsdm::CubeMeshOptions o;
  o.n = 4;
  o.jitter = 0.12;
  o.seed = 9;
  o.label = 3;
  const TetMesh mesh = vsdm::make_cube_mesh(o);
  const std::size_t nv = mesh.points.size(), nt = mesh.tets.size();
  REQUIRE(nv == 125);
  REQUIRE(nt == 384);
  std::vector<std::int64_t> conn, offsets;
  for (std::size_t t = 0; t < nt; ++t) {
    for (const std::int32_t v : mesh.tets[t]) conn.push_back(v);
    offsets.push_back(4 * static_cast<std::int64_t>(t) + 4);
  }

  const std::string bin = vsdm::write_vtu_string(mesh, {}, true);
  CHECK(bin.find("<Piece NumberOfPoints=\"125\" NumberOfCells=\"384\">") != std::string::npos);
  const std::vector<double> xb = binary_doubles(find_array(bin, "Points"), 3 * nv);
  const std::string asc = vsdm::write_vtu_string(mesh, {}, false);
  const std::vector<double> xa = ascii_doubles(find_array(asc, "Points"));
  REQUIRE(xa.size() == 3 * nv);
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < nv; ++i)
    for (std::size_t k = 0; k < 3; ++k)
      mismatches += !same_bits(xb[3 * i + k], mesh.points[i][k]) + !same_bits(xa[3 * i + k], mesh.points[i][k]);
  CHECK(mismatches == 0);
  CHECK(binary_ints(find_array(bin, "connectivity"), 4 * nt, 8) == conn);
  CHECK(ascii_ints(find_array(asc, "connectivity")) == conn);
  CHECK(binary_ints(find_array(bin, "offsets"), nt, 8) == offsets);
  CHECK(ascii_ints(find_array(asc, "offsets")) == offsets);
  CHECK(binary_ints(find_array(bin, "label"), nt, 4) == std::vector<std::int64_t>(nt, 3));
  CHECK(ascii_ints(find_array(asc, "types")) == std::vector<std::int64_t>(nt, 10));
  // No fields given: empty PointData, CellData with the label only.
  CHECK(count_of(bin, "<DataArray ") == 5);
}

TEST_CASE("vtu: an empty mesh has zero-length arrays", "[vtu]") {
  const std::string xml = vsdm::write_vtu_string(TetMesh{}, {}, true);
  CHECK(xml.find("<Piece NumberOfPoints=\"0\" NumberOfCells=\"0\">") != std::string::npos);
  CHECK(find_array(xml, "Points").body == "AAAAAAAAAAA=");  // the 8-byte header 0
  CHECK(binary_payload(find_array(xml, "connectivity"), 0).empty());
  CHECK(find_array(vsdm::write_vtu_string(TetMesh{}, {}, false), "Points").body.empty());
}

TEST_CASE("vtu: field sizes are checked", "[vtu]") {
  Sample s = make_sample();
  CHECK_NOTHROW(vsdm::write_vtu_string(s.mesh, s.fields, true));
  Sample a = s;
  a.fields.cell_fields[0].values.push_back(1.0);
  CHECK_THROWS_AS(vsdm::write_vtu_string(a.mesh, a.fields, true), std::invalid_argument);
  Sample b = s;
  b.fields.point_int_fields[0].values.pop_back();
  CHECK_THROWS_AS(vsdm::write_vtu_string(b.mesh, b.fields, false), std::invalid_argument);
  Sample c = s;
  c.mesh.labels.pop_back();
  CHECK_THROWS_AS(vsdm::write_vtu_string(c.mesh, c.fields, true), std::invalid_argument);
  Sample d = s;
  d.mesh.tets[1][2] = 5;
  CHECK_THROWS_AS(vsdm::write_vtu_string(d.mesh, d.fields, true), std::invalid_argument);
}
