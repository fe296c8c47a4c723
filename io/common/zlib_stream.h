#pragma once
// zlib and gzip streams (Debian's zlib): whole .gz files (images, .nii.gz,
// .mgz) and the zlib blocks of compressed VTK XML data arrays.

#include <cstddef>
#include <string>
#include <string_view>

namespace vsdm {

/// Decompresses gzip (one or more members) or zlib data. ParseError(name, 0,
/// ...) for corrupt or truncated data, bytes after the end of the stream, or
/// output above max_bytes.
std::string gunzip(std::string_view data, const std::string& name,
                   std::size_t max_bytes = std::size_t(1) << 33);

/// gzip-compresses data (deterministic: no name, no time stamp).
std::string gzip(std::string_view data);

/// True when data starts with the gzip magic bytes 1f 8b.
bool is_gzip(std::string_view data);

/// One zlib stream (RFC 1950) that must inflate to exactly expected_size
/// bytes and end exactly at the end of data (a VTK XML compressed block).
struct Inflated {
  std::string bytes;
  std::string error;  ///< empty on success, else what went wrong
};
Inflated inflate_zlib_exact(std::string_view data, std::size_t expected_size);

/// zlib-compresses data (compress2 at the default level): a block as
/// vtkZLibDataCompressor writes it.
std::string deflate_zlib(std::string_view data);

}  // namespace vsdm
