#pragma once
// One <DataArray> of a VTK XML file, decoded (the "VTK File Formats"
// document, XML section, and vtkXMLDataParser for what VTK accepts):
//
//   format="ascii"     whitespace-separated values in the element
//   format="binary"    base64 in the element
//   format="appended"  at byte `offset` of the <AppendedData> section, raw
//                      bytes or base64 (offsets count base64 characters then)
//
// Binary data start with a header of UInt32 or UInt64 words (the VTKFile's
// header_type), in the file's byte order:
//   uncompressed: [number of bytes], then the bytes; base64 encodes header
//                 and data as one stream (a header encoded on its own, as
//                 some writers do, is recognised by its padding)
//   zlib (compressor="vtkZLibDataCompressor"): [number of blocks, block
//                 size, size of the last block if partial (0: full),
//                 compressed size of each block], then the blocks, each one
//                 zlib stream; base64 encodes the header and the blocks as
//                 two streams.
// Every size is checked against what the file holds before anything is
// allocated, every block must inflate to exactly its announced size, and
// every failure is a ParseError at the DataArray's line naming the array
// (and its offset).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vsdm {

enum class VtuType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

/// The type named by a DataArray's type attribute (Int8 ... Float64, and
/// the old names Char, UnsignedChar, Short, ..., Float, Double of VTK 4).
std::optional<VtuType> vtu_type(std::string_view name);
const char* to_string(VtuType t);
std::size_t vtu_type_bytes(VtuType t);
bool vtu_type_is_integer(VtuType t);

/// How binary data are stored in the file: the attributes of <VTKFile> and
/// the appended section.
struct VtuEncoding {
  bool big_endian = false;
  std::size_t header_bytes = 4;  ///< 4 (UInt32) or 8 (UInt64)
  bool zlib = false;
  std::string_view appended;     ///< the appended data after its '_', to the end tag
  bool appended_base64 = false;
  bool has_appended = false;
};

/// A DataArray as the XML says it.
struct VtuArrayRef {
  std::string name;
  VtuType type = VtuType::Float64;
  enum class Format { Ascii, Binary, Appended } format = Format::Ascii;
  std::string_view text;       ///< the element's text (ascii, binary)
  std::uint64_t offset = 0;    ///< appended
  std::size_t line = 0;
};

/// Decoded values: integers (every integer type; a UInt64 above INT64_MAX
/// is an error) or reals (Float32 widened exactly, Float64).
struct VtuValues {
  bool integer = false;
  std::vector<std::int64_t> ints;
  std::vector<double> reals;
  /// The part of the appended section that was read: [begin, end) in its
  /// bytes or base64 characters (0, 0 for inline data).
  std::uint64_t begin = 0, end = 0;
  std::size_t size() const { return integer ? ints.size() : reals.size(); }
  double real(std::size_t i) const { return integer ? static_cast<double>(ints[i]) : reals[i]; }
};

/// Decodes the array. count >= 0: it must hold exactly count values;
/// count < 0: any whole number of values. what names it in messages.
VtuValues decode_vtu_array(const VtuArrayRef& array, const VtuEncoding& encoding, std::int64_t count,
                           const std::string& source, const std::string& what);

}  // namespace vsdm
