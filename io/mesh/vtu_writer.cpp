#include "io/mesh/vtu_writer.h"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/common/base64.h"
#include "io/common/double_format.h"

namespace vsdm {
namespace {

// The VTK XML file format ("VTK File Formats", XML section): one Piece with
// PointData, CellData, Points, Cells in this order, as vtkXMLWriter writes
// them. Inline binary data is base64 of one stream per DataArray: a UInt64
// byte count (header_type="UInt64"), then the raw little-endian values.

/// Attribute-value escaping (XML 1.0 section 2.3): markup characters and
/// the quote, plus tab / newline / carriage return as character references
/// so that attribute normalization keeps them. Other control characters are
/// not allowed in XML 1.0 at all and become '_'.
std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default: out += static_cast<unsigned char>(c) < 0x20 ? '_' : c;
    }
  }
  return out;
}

/// Little-endian bytes of v, whatever the host's byte order.
template <class U>
void append_le(std::string& bytes, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i) bytes += static_cast<char>((v >> (8 * i)) & 0xff);
}

void append_le_double(std::string& bytes, double x) {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  append_le(bytes, u);
}

/// Writes one DataArray. `count` values; `put(i, out, binary)` appends value
/// i as text (binary false) or as little-endian bytes (binary true).
template <class Put>
void data_array(std::string& out, const char* type, const std::string& name, int components,
                std::size_t count, std::size_t value_bytes, bool binary, std::size_t per_line,
                Put put) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\" Name=\"" + xml_escape(name) + "\"";
  if (components != 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  out += binary ? " format=\"binary\">\n" : " format=\"ascii\">\n";
  if (binary) {
    std::string bytes;
    bytes.reserve(8 + count * value_bytes);
    append_le(bytes, static_cast<std::uint64_t>(count * value_bytes));
    for (std::size_t i = 0; i < count; ++i) put(i, bytes, true);
    out += "          ";
    out += base64_encode(bytes.data(), bytes.size());
    out += '\n';
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      out += i % per_line == 0 ? "          " : " ";
      put(i, out, false);
      if (i % per_line == per_line - 1 || i + 1 == count) out += '\n';
    }
  }
  out += "        </DataArray>\n";
}

void check_sizes(const TetMesh& mesh, const MeshFields& fields) {
  const std::size_t nv = mesh.points.size();
  if (mesh.labels.size() != mesh.tets.size())
    throw std::invalid_argument("write_vtu: " + std::to_string(mesh.labels.size()) + " labels for " +
                                std::to_string(mesh.tets.size()) + " tets");
  for (const Tet& t : mesh.tets)
    for (const std::int32_t v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw std::invalid_argument("write_vtu: tet vertex " + std::to_string(v) +
                                    " out of range for " + std::to_string(nv) + " points");
  for (const auto& f : fields.cell_fields)
    if (f.values.size() != mesh.tets.size())
      throw std::invalid_argument("write_vtu: cell field '" + f.name + "' has " +
                                  std::to_string(f.values.size()) + " values for " +
                                  std::to_string(mesh.tets.size()) + " tets");
  for (const auto& f : fields.point_int_fields)
    if (f.values.size() != nv)
      throw std::invalid_argument("write_vtu: point field '" + f.name + "' has " +
                                  std::to_string(f.values.size()) + " values for " +
                                  std::to_string(nv) + " points");
}

}  // namespace

std::string write_vtu_string(const TetMesh& mesh, const MeshFields& fields, bool binary) {
  check_sizes(mesh, fields);
  const std::size_t nv = mesh.points.size();
  const std::size_t nt = mesh.tets.size();

  const auto put_double = [](std::string& o, double x, bool bin) {
    if (bin)
      append_le_double(o, x);
    else
      append_double(o, x);
  };
  const auto put_int32 = [](std::string& o, std::int32_t v, bool bin) {
    if (bin)
      append_le(o, static_cast<std::uint32_t>(v));
    else
      append_int(o, v);
  };
  const auto put_int64 = [](std::string& o, std::int64_t v, bool bin) {
    if (bin)
      append_le(o, static_cast<std::uint64_t>(v));
    else
      append_int(o, v);
  };

  std::string out;
  out.reserve(1024 + nv * 80 + nt * 100);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n";
  out += "  <UnstructuredGrid>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" +
         std::to_string(nt) + "\">\n";

  if (fields.point_int_fields.empty()) {
    out += "      <PointData>\n      </PointData>\n";
  } else {
    out += "      <PointData>\n";
    for (const auto& f : fields.point_int_fields)
      data_array(out, "Int32", f.name, 1, nv, 4, binary, 8,
                 [&](std::size_t i, std::string& o, bool bin) { put_int32(o, f.values[i], bin); });
    out += "      </PointData>\n";
  }

  out += "      <CellData Scalars=\"label\">\n";
  data_array(out, "Int32", "label", 1, nt, 4, binary, 8,
             [&](std::size_t i, std::string& o, bool bin) { put_int32(o, mesh.labels[i], bin); });
  for (const auto& f : fields.cell_fields)
    data_array(out, "Float64", f.name, 1, nt, 8, binary, 4,
               [&](std::size_t i, std::string& o, bool bin) { put_double(o, f.values[i], bin); });
  out += "      </CellData>\n";

  out += "      <Points>\n";
  data_array(out, "Float64", "Points", 3, 3 * nv, 8, binary, 3,
             [&](std::size_t i, std::string& o, bool bin) { put_double(o, mesh.points[i / 3][i % 3], bin); });
  out += "      </Points>\n";

  out += "      <Cells>\n";
  data_array(out, "Int64", "connectivity", 1, 4 * nt, 8, binary, 4,
             [&](std::size_t i, std::string& o, bool bin) { put_int64(o, mesh.tets[i / 4][i % 4], bin); });
  // VTK XML offsets are the end of each cell in connectivity (no leading 0).
  data_array(out, "Int64", "offsets", 1, nt, 8, binary, 8,
             [&](std::size_t i, std::string& o, bool bin) {
               put_int64(o, 4 * static_cast<std::int64_t>(i) + 4, bin);
             });
  data_array(out, "UInt8", "types", 1, nt, 1, binary, 16, [](std::size_t, std::string& o, bool bin) {
    if (bin)
      o += static_cast<char>(10);  // VTK_TETRA
    else
      o += "10";
  });
  out += "      </Cells>\n";

  out += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

}  // namespace vsdm
