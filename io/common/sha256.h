#pragma once
// SHA-256 (FIPS 180-4), for the input and output digests in reports.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace vsdm {

class Sha256 {
 public:
  Sha256();
  void update(const void* data, std::size_t size);
  void update(std::string_view s) { update(s.data(), s.size()); }
  /// The digest; the object must not be updated afterwards (std::logic_error).
  std::array<std::uint8_t, 32> finish();

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_ = 0;
  bool finished_ = false;
};

/// Lower-case hex digest of data.
std::string sha256_hex(std::string_view data);

}  // namespace vsdm
