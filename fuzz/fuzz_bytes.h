#pragma once
// The fuzzer's input bytes, read front to back by every harness that builds
// its case from them; past the end every read is 0, so a short input still
// makes a (small) test.

#include <cstddef>
#include <cstdint>

namespace vsdm::fuzz {

class Bytes {
 public:
  Bytes(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  std::uint8_t u8() { return pos_ < n_ ? p_[pos_++] : 0; }
  std::int8_t s8() { return static_cast<std::int8_t>(u8()); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    return v;
  }
  /// A signed amount in [-1, 1): -1 for a zero byte, 0 for 128.
  double unit() { return (static_cast<int>(u8()) - 128) / 128.0; }
  /// A signed fraction in [-1, 1): 0 for a zero byte.
  double frac() { return s8() / 128.0; }
  bool done() const { return pos_ >= n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

}  // namespace vsdm::fuzz
