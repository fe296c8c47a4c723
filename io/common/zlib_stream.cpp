#include "io/common/zlib_stream.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <zlib.h>

#include "io/common/parse_error.h"

namespace vsdm {

std::string gunzip(std::string_view data, const std::string& name, std::size_t max_bytes) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw std::runtime_error("gunzip: zlib initialisation failed");
  std::string out;
  std::size_t in_pos = 0;
  char buf[1 << 16];
  int ret = Z_OK;
  for (;;) {
    const std::size_t chunk = std::min<std::size_t>(data.size() - in_pos, 1u << 30);
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data() + in_pos));
    zs.avail_in = static_cast<uInt>(chunk);
    do {
      zs.next_out = reinterpret_cast<Bytef*>(buf);
      zs.avail_out = sizeof buf;
      ret = inflate(&zs, Z_NO_FLUSH);
      if (ret == Z_NEED_DICT || ret == Z_DATA_ERROR || ret == Z_MEM_ERROR || ret == Z_STREAM_ERROR) {
        const std::string why = zs.msg ? zs.msg : "invalid data";
        inflateEnd(&zs);
        throw ParseError(name, 0, "corrupt gzip data: " + why);
      }
      const std::size_t got = sizeof buf - zs.avail_out;
      if (out.size() + got > max_bytes) {
        inflateEnd(&zs);
        throw ParseError(name, 0, "decompresses to more than " + std::to_string(max_bytes) + " bytes");
      }
      out.append(buf, got);
    } while (zs.avail_out == 0 && ret != Z_STREAM_END);
    in_pos += chunk - zs.avail_in;
    if (ret == Z_STREAM_END) {
      if (in_pos == data.size()) break;
      // Another gzip member follows (concatenated .gz files); anything
      // else after the end of the stream is an error.
      if (is_gzip(data.substr(in_pos))) {
        inflateReset(&zs);
        continue;
      }
      inflateEnd(&zs);
      throw ParseError(name, 0, "expected the end of the file after the gzip data, found " +
                                    std::to_string(data.size() - in_pos) + " more bytes");
    }
    if (in_pos == data.size()) {
      inflateEnd(&zs);
      throw ParseError(name, 0, "expected more gzip data, found end of file (truncated .gz)");
    }
  }
  inflateEnd(&zs);
  return out;
}

std::string gzip(std::string_view data) {
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("gzip: zlib initialisation failed");
  std::string out;
  char buf[1 << 16];
  std::size_t in_pos = 0;
  int ret = Z_OK;
  do {
    const std::size_t chunk = std::min<std::size_t>(data.size() - in_pos, 1u << 30);
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data() + in_pos));
    zs.avail_in = static_cast<uInt>(chunk);
    in_pos += chunk;
    const int flush = in_pos == data.size() ? Z_FINISH : Z_NO_FLUSH;
    do {
      zs.next_out = reinterpret_cast<Bytef*>(buf);
      zs.avail_out = sizeof buf;
      ret = deflate(&zs, flush);
      out.append(buf, sizeof buf - zs.avail_out);
    } while (zs.avail_out == 0);
  } while (ret != Z_STREAM_END);
  deflateEnd(&zs);
  return out;
}

bool is_gzip(std::string_view data) {
  return data.size() >= 2 && static_cast<unsigned char>(data[0]) == 0x1f &&
         static_cast<unsigned char>(data[1]) == 0x8b;
}

Inflated inflate_zlib_exact(std::string_view data, std::size_t expected_size) {
  Inflated r;
  // A VTK block is at most a few MB; zlib's counters are 32 bits.
  if (data.size() > std::numeric_limits<uInt>::max() || expected_size >= std::numeric_limits<uInt>::max()) {
    r.error = "a compressed block larger than 4 GB";
    return r;
  }
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) throw std::runtime_error("inflate: zlib initialisation failed");
  // One byte more than announced: output beyond the announced size is
  // detected, not cut off.
  r.bytes.resize(expected_size + 1);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(r.bytes.data());
  zs.avail_out = static_cast<uInt>(expected_size + 1);
  const int ret = inflate(&zs, Z_FINISH);
  const std::size_t produced = expected_size + 1 - zs.avail_out;
  if (ret == Z_STREAM_END) {
    if (produced != expected_size)
      r.error = "it inflates to " + std::to_string(produced) + " bytes, not the " + std::to_string(expected_size) +
                " announced";
    else if (zs.avail_in != 0)
      r.error = std::to_string(zs.avail_in) + " bytes follow the end of its zlib stream";
  } else if (ret == Z_DATA_ERROR || ret == Z_NEED_DICT || ret == Z_STREAM_ERROR || ret == Z_MEM_ERROR) {
    r.error = std::string("it does not inflate (zlib: ") + (zs.msg ? zs.msg : "invalid data") + ")";
  } else if (produced > expected_size) {
    r.error = "it inflates to more than the " + std::to_string(expected_size) + " bytes announced";
  } else {
    r.error = "its zlib stream is truncated (it inflates to " + std::to_string(produced) + " of " +
              std::to_string(expected_size) + " bytes and does not end)";
  }
  inflateEnd(&zs);
  if (r.error.empty())
    r.bytes.resize(expected_size);
  else
    r.bytes.clear();
  return r;
}

std::string deflate_zlib(std::string_view data) {
  if (data.size() > std::numeric_limits<uLong>::max()) throw std::length_error("deflate_zlib: input too large");
  uLongf n = compressBound(static_cast<uLong>(data.size()));
  std::string out(n, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(data.data()),
                static_cast<uLong>(data.size()), Z_DEFAULT_COMPRESSION) != Z_OK)
    throw std::runtime_error("deflate_zlib: compression failed");
  out.resize(n);
  return out;
}

}  // namespace vsdm
