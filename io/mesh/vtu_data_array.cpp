#include "io/mesh/vtu_data_array.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/common/base64.h"
#include "io/common/double_format.h"
#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"
#include "io/common/zlib_stream.h"

namespace vsdm {

std::optional<VtuType> vtu_type(std::string_view name) {
  struct Name {
    const char* name;
    VtuType type;
  };
  // The second group is VTK 4's names (vtkXMLWriter before "Int32").
  static const Name kNames[] = {
      {"Int8", VtuType::Int8},         {"UInt8", VtuType::UInt8},        {"Int16", VtuType::Int16},
      {"UInt16", VtuType::UInt16},     {"Int32", VtuType::Int32},        {"UInt32", VtuType::UInt32},
      {"Int64", VtuType::Int64},       {"UInt64", VtuType::UInt64},      {"Float32", VtuType::Float32},
      {"Float64", VtuType::Float64},   {"Char", VtuType::Int8},          {"UnsignedChar", VtuType::UInt8},
      {"Short", VtuType::Int16},       {"UnsignedShort", VtuType::UInt16}, {"Int", VtuType::Int32},
      {"UnsignedInt", VtuType::UInt32}, {"Float", VtuType::Float32},     {"Double", VtuType::Float64}};
  for (const Name& n : kNames)
    if (name == n.name) return n.type;
  return std::nullopt;
}

const char* to_string(VtuType t) {
  switch (t) {
    case VtuType::Int8: return "Int8";
    case VtuType::UInt8: return "UInt8";
    case VtuType::Int16: return "Int16";
    case VtuType::UInt16: return "UInt16";
    case VtuType::Int32: return "Int32";
    case VtuType::UInt32: return "UInt32";
    case VtuType::Int64: return "Int64";
    case VtuType::UInt64: return "UInt64";
    case VtuType::Float32: return "Float32";
    case VtuType::Float64: return "Float64";
  }
  return "?";
}

std::size_t vtu_type_bytes(VtuType t) {
  switch (t) {
    case VtuType::Int8:
    case VtuType::UInt8: return 1;
    case VtuType::Int16:
    case VtuType::UInt16: return 2;
    case VtuType::Int32:
    case VtuType::UInt32:
    case VtuType::Float32: return 4;
    case VtuType::Int64:
    case VtuType::UInt64:
    case VtuType::Float64: return 8;
  }
  return 1;
}

bool vtu_type_is_integer(VtuType t) { return t != VtuType::Float32 && t != VtuType::Float64; }

namespace {

/// The unsigned word of n bytes at p in the given byte order.
std::uint64_t load_word(const unsigned char* p, std::size_t n, bool big_endian) {
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = big_endian ? i : n - 1 - i;
    w = (w << 8) | p[k];
  }
  return w;
}

// Decoding one array: the bytes come from a raw view or from base64 text,
// and every failure names the array, its line and, when appended, its offset.
class ArrayDecoder {
 public:
  ArrayDecoder(const VtuArrayRef& a, const VtuEncoding& e, std::int64_t count, const std::string& source,
               const std::string& what)
      : a_(a), e_(e), count_(count), source_(source), what_(what), word_(vtu_type_bytes(a.type)) {}

  VtuValues decode();

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw ParseError(source_, a_.line, what_ + ": " + message);
  }
  /// What a header says does not fit: for appended data, usually an offset
  /// that does not point at the array's header.
  [[noreturn]] void fail_header(const std::string& message) const {
    fail(message + (a_.format == VtuArrayRef::Format::Appended
                        ? " (is the offset " + std::to_string(a_.offset) + " right?)"
                        : std::string()));
  }
  std::string expected_bytes_text() const {
    return std::to_string(static_cast<std::uint64_t>(count_) * word_) + " bytes (" + std::to_string(count_) +
           " values of " + to_string(a_.type) + ")";
  }

  VtuValues ascii();
  // The values' bytes: a view of the file (raw data) or of owned_.
  std::string_view binary();
  std::string_view uncompressed();
  std::string_view compressed();
  /// n bytes from the current position of the stream, which advances.
  std::string take(std::uint64_t n, const char* what);
  /// The same without a copy of raw data: a view of the file, or of owned_.
  std::string_view take_view(std::uint64_t n, const char* what);
  /// Raw data: n bytes must be left, else a truncation error.
  void need(std::uint64_t n, const char* what) const;
  /// The next n bytes without consuming them.
  std::string peek(std::uint64_t n, const char* what);
  std::string peek_base64(std::uint64_t n);
  std::uint64_t header_word(const std::string& bytes, std::size_t k) const {
    return load_word(reinterpret_cast<const unsigned char*>(bytes.data()) + k * e_.header_bytes, e_.header_bytes,
                     e_.big_endian);
  }
  std::uint64_t left() const { return stream_.size() - pos_; }
  VtuValues values(std::string_view bytes) const;

  const VtuArrayRef& a_;
  const VtuEncoding& e_;
  std::int64_t count_;
  const std::string& source_;
  const std::string& what_;
  std::size_t word_;

  bool base64_ = false;
  std::string inline_text_;   // inline base64 without whitespace
  std::string owned_;         // decoded or inflated bytes
  std::string_view stream_;   // raw bytes or base64 characters
  std::uint64_t pos_ = 0;     // in stream_
  std::uint64_t base_ = 0;    // offset of stream_ in the appended section
};

std::uint64_t base64_chars(std::uint64_t bytes) { return (bytes + 2) / 3 * 4; }

std::string ArrayDecoder::peek_base64(std::uint64_t n) {
  const std::uint64_t chars = base64_chars(n);
  if (chars > left())
    fail("expected " + std::to_string(chars) + " more base64 characters, found " + std::to_string(left()) +
         " (truncated data)");
  const auto bytes = base64_decode(stream_.substr(static_cast<std::size_t>(pos_), static_cast<std::size_t>(chars)));
  if (!bytes || bytes->size() < n)
    fail("expected base64 data, found " +
         TextScanner::quote(stream_.substr(static_cast<std::size_t>(pos_), static_cast<std::size_t>(chars))) +
         (a_.format == VtuArrayRef::Format::Appended
              ? " at character " + std::to_string(base_ + pos_) + " of the appended data"
              : std::string()));
  return bytes->substr(0, static_cast<std::size_t>(n));
}

void ArrayDecoder::need(std::uint64_t n, const char* what) const {
  if (n > left())
    fail(std::string("expected ") + std::to_string(n) + " bytes of " + what + ", found " + std::to_string(left()) +
         (a_.format == VtuArrayRef::Format::Appended ? " before the end of the appended data (truncated?)"
                                                      : " (truncated?)"));
}

std::string ArrayDecoder::peek(std::uint64_t n, const char* what) {
  if (base64_) return peek_base64(n);
  need(n, what);
  return std::string(stream_.substr(static_cast<std::size_t>(pos_), static_cast<std::size_t>(n)));
}

std::string ArrayDecoder::take(std::uint64_t n, const char* what) { return std::string(take_view(n, what)); }

std::string_view ArrayDecoder::take_view(std::uint64_t n, const char* what) {
  std::string_view b;
  if (base64_) {
    owned_ = peek_base64(n);
    b = owned_;
  } else {
    need(n, what);
    b = stream_.substr(static_cast<std::size_t>(pos_), static_cast<std::size_t>(n));
  }
  pos_ += base64_ ? base64_chars(n) : n;
  return b;
}

// Uncompressed: [number of bytes] then the bytes, one base64 stream; a
// header encoded on its own ends in padding within its first quantum group.
std::string_view ArrayDecoder::uncompressed() {
  const std::size_t hs = e_.header_bytes;
  std::uint64_t nbytes = 0;
  if (base64_) {
    const std::uint64_t head_chars = base64_chars(hs);
    nbytes = header_word(peek_base64(hs), 0);
    const std::string_view head = stream_.substr(static_cast<std::size_t>(pos_), static_cast<std::size_t>(head_chars));
    if (head.find('=') != std::string_view::npos) {
      pos_ += head_chars;  // separate streams
    } else {
      if (count_ >= 0 && nbytes != static_cast<std::uint64_t>(count_) * word_)
        fail_header("its header announces " + std::to_string(nbytes) + " bytes, expected " + expected_bytes_text());
      if (nbytes > left()) fail_header("its header announces " + std::to_string(nbytes) + " bytes, more than the data holds");
      return take_view(hs + nbytes, "data").substr(hs);
    }
  } else {
    nbytes = header_word(take(hs, "header"), 0);
  }
  if (count_ >= 0 && nbytes != static_cast<std::uint64_t>(count_) * word_)
    fail_header("its header announces " + std::to_string(nbytes) + " bytes, expected " + expected_bytes_text());
  if (nbytes > left()) fail_header("its header announces " + std::to_string(nbytes) + " bytes, more than the data holds (" +
                            std::to_string(left()) + (base64_ ? " base64 characters left)" : " bytes left)"));
  return take_view(nbytes, "data");
}

// zlib: [blocks, block size, last partial size, compressed sizes...], then
// the blocks (two base64 streams when encoded).
std::string_view ArrayDecoder::compressed() {
  const std::size_t hs = e_.header_bytes;
  const std::uint64_t nblocks = header_word(peek(hs, "compression header"), 0);
  // Each block needs a header word and at least one compressed byte.
  const std::uint64_t room = base64_ ? left() / 4 * 3 : left();
  if (nblocks > room / (hs + 1))
    fail_header("its compression header announces " + std::to_string(nblocks) + " blocks, more than the " +
         std::to_string(room) + " bytes left can hold");
  const std::string h = take((3 + nblocks) * hs, "compression header");
  const std::uint64_t block_size = header_word(h, 1);
  const std::uint64_t last = header_word(h, 2);
  if (nblocks > 0 && block_size == 0) fail_header("its compression header announces blocks of 0 bytes");
  if (last > block_size) fail_header("its compression header announces a last block of " + std::to_string(last) +
                              " bytes, larger than the block size " + std::to_string(block_size));
  std::uint64_t csum = 0;
  for (std::uint64_t k = 0; k < nblocks; ++k) {
    csum += header_word(h, static_cast<std::size_t>(3 + k));
    if (csum > room)
      fail_header("its compression header announces blocks of more compressed bytes than the " + std::to_string(room) +
           " bytes left");
  }
  std::uint64_t total = 0;
  if (nblocks > 0) {
    if (block_size > std::numeric_limits<std::uint64_t>::max() / nblocks)
      fail_header("its compression header announces more bytes than can exist");
    total = (nblocks - 1) * block_size + (last != 0 ? last : block_size);
  }
  if (count_ >= 0 && total != static_cast<std::uint64_t>(count_) * word_)
    fail_header("its compression header announces " + std::to_string(total) + " bytes, expected " + expected_bytes_text());
  // zlib cannot inflate more than about 1032 bytes per compressed byte.
  if (total > 1032 * csum + 64 * nblocks)
    fail_header("its compression header announces " + std::to_string(total) + " bytes from " + std::to_string(csum) +
         " compressed bytes, more than zlib can inflate");
  const std::string blocks(take_view(csum, "compressed blocks"));
  std::string& out = owned_;
  out.clear();
  out.reserve(static_cast<std::size_t>(total));
  std::uint64_t at = 0;
  for (std::uint64_t k = 0; k < nblocks; ++k) {
    const std::uint64_t c = header_word(h, static_cast<std::size_t>(3 + k));
    const std::uint64_t size = k + 1 == nblocks && last != 0 ? last : block_size;
    const Inflated inf = inflate_zlib_exact(std::string_view(blocks).substr(static_cast<std::size_t>(at),
                                                                           static_cast<std::size_t>(c)),
                                            static_cast<std::size_t>(size));
    if (!inf.error.empty())
      fail("compressed block " + std::to_string(k + 1) + " of " + std::to_string(nblocks) + " (" +
           std::to_string(c) + " bytes): " + inf.error);
    out += inf.bytes;
    at += c;
  }
  return out;
}

std::string_view ArrayDecoder::binary() {
  if (a_.format == VtuArrayRef::Format::Binary) {
    base64_ = true;
    inline_text_.reserve(a_.text.size());
    for (const char c : a_.text)
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') inline_text_ += c;
    stream_ = inline_text_;
  } else {
    if (!e_.has_appended) fail("format=\"appended\", but the file has no <AppendedData> section");
    base64_ = e_.appended_base64;
    if (a_.offset > e_.appended.size())
      fail("its offset " + std::to_string(a_.offset) + " is beyond the end of the appended data (" +
           std::to_string(e_.appended.size()) + (base64_ ? " characters)" : " bytes)"));
    stream_ = e_.appended.substr(static_cast<std::size_t>(a_.offset));
    base_ = a_.offset;
  }
  const std::string_view bytes = e_.zlib ? compressed() : uncompressed();
  if (count_ < 0 && bytes.size() % word_ != 0)
    fail("its data hold " + std::to_string(bytes.size()) + " bytes, not a whole number of " + to_string(a_.type) +
         " values");
  return bytes;
}

VtuValues ArrayDecoder::values(std::string_view bytes) const {
  VtuValues v;
  v.integer = vtu_type_is_integer(a_.type);
  const std::size_t n = bytes.size() / word_;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (v.integer) v.ints.resize(n);
  else v.reals.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t w = load_word(p + i * word_, word_, e_.big_endian);
    switch (a_.type) {
      case VtuType::Int8: v.ints[i] = static_cast<std::int8_t>(w); break;
      case VtuType::UInt8: v.ints[i] = static_cast<std::uint8_t>(w); break;
      case VtuType::Int16: v.ints[i] = static_cast<std::int16_t>(w); break;
      case VtuType::UInt16: v.ints[i] = static_cast<std::uint16_t>(w); break;
      case VtuType::Int32: v.ints[i] = static_cast<std::int32_t>(w); break;
      case VtuType::UInt32: v.ints[i] = static_cast<std::uint32_t>(w); break;
      case VtuType::Int64: v.ints[i] = static_cast<std::int64_t>(w); break;
      case VtuType::UInt64:
        if (w > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
          fail("value " + std::to_string(i) + " is " + std::to_string(w) + ", larger than any index or label");
        v.ints[i] = static_cast<std::int64_t>(w);
        break;
      case VtuType::Float32: {
        const auto u = static_cast<std::uint32_t>(w);
        float f;
        std::memcpy(&f, &u, sizeof f);
        v.reals[i] = f;
        break;
      }
      case VtuType::Float64: {
        double d;
        std::memcpy(&d, &w, sizeof d);
        v.reals[i] = d;
        break;
      }
    }
  }
  return v;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// ASCII: every token one value of the array's type, exactly count of them.
VtuValues ArrayDecoder::ascii() {
  VtuValues v;
  v.integer = vtu_type_is_integer(a_.type);
  const std::string_view t = a_.text;
  // Each value needs at least two characters (a digit and a separator),
  // bar the last: a lying count fails here, before any allocation.
  if (count_ >= 0 && static_cast<std::uint64_t>(count_) > t.size() / 2 + 1)
    fail("expected " + std::to_string(count_) + " values, but its text has only " + std::to_string(t.size()) +
         " characters");
  if (count_ >= 0) {
    if (v.integer) v.ints.reserve(static_cast<std::size_t>(count_));
    else v.reals.reserve(static_cast<std::size_t>(count_));
  }
  std::int64_t lo = 0;
  std::uint64_t hi = 0;
  switch (a_.type) {
    case VtuType::Int8: lo = -128, hi = 127; break;
    case VtuType::UInt8: hi = 255; break;
    case VtuType::Int16: lo = -32768, hi = 32767; break;
    case VtuType::UInt16: hi = 65535; break;
    case VtuType::Int32: lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max(); break;
    case VtuType::UInt32: hi = std::numeric_limits<std::uint32_t>::max(); break;
    case VtuType::Int64:
    case VtuType::UInt64:
      lo = a_.type == VtuType::Int64 ? std::numeric_limits<std::int64_t>::min() : 0;
      hi = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
      break;
    default: break;
  }
  std::size_t i = 0, index = 0;
  while (i < t.size()) {
    while (i < t.size() && is_space(t[i])) ++i;
    if (i == t.size()) break;
    std::size_t j = i;
    while (j < t.size() && !is_space(t[j])) ++j;
    const std::string_view tok = t.substr(i, j - i);
    i = j;
    if (count_ >= 0 && index >= static_cast<std::size_t>(count_))
      fail("expected " + std::to_string(count_) + " values, found more");
    if (v.integer) {
      std::int64_t x = 0;
      const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), x);
      if (r.ec != std::errc() || r.ptr != tok.data() + tok.size() || x < lo ||
          (x > 0 && static_cast<std::uint64_t>(x) > hi))
        fail("expected value " + std::to_string(index) + " to be an integer of type " + to_string(a_.type) +
             ", found " + TextScanner::quote(tok));
      v.ints.push_back(x);
    } else if (a_.type == VtuType::Float32) {
      float f = 0;
      const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), f);
      if (r.ec == std::errc() && r.ptr == tok.data() + tok.size()) {
        v.reals.push_back(f);
      } else {
        // Out of float's range: underflow rounds to zero, the rest is an error.
        const std::optional<double> d = parse_double(tok);
        if (!d || (*d != 0 && std::abs(*d) > 1e38))
          fail("expected value " + std::to_string(index) + " to be a Float32 number, found " + TextScanner::quote(tok));
        v.reals.push_back(static_cast<float>(*d));
      }
    } else {
      const std::optional<double> d = parse_double(tok);
      if (!d) fail("expected value " + std::to_string(index) + " to be a number, found " + TextScanner::quote(tok));
      v.reals.push_back(*d);
    }
    ++index;
  }
  if (count_ >= 0 && index != static_cast<std::size_t>(count_))
    fail("expected " + std::to_string(count_) + " values, found " + std::to_string(index));
  return v;
}

VtuValues ArrayDecoder::decode() {
  if (a_.format == VtuArrayRef::Format::Ascii) return ascii();
  VtuValues v = values(binary());
  if (a_.format == VtuArrayRef::Format::Appended) {
    v.begin = base_;
    v.end = base_ + pos_;
  }
  return v;
}

}  // namespace

VtuValues decode_vtu_array(const VtuArrayRef& array, const VtuEncoding& encoding, std::int64_t count,
                           const std::string& source, const std::string& what) {
  return ArrayDecoder(array, encoding, count, source, what).decode();
}

}  // namespace vsdm
