// Tests for io/common/sha256.h: the NIST FIPS 180-4 example vectors, the padding
// boundaries, and incremental updates in random chunk sizes.

#include "io/common/sha256.h"

#include <catch2/catch.hpp>

#include <random>
#include <stdexcept>
#include <string>

namespace {

std::string hex(const std::array<std::uint8_t, 32>& d) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (const auto b : d) {
    s.push_back(kHex[b >> 4]);
    s.push_back(kHex[b & 0xf]);
  }
  return s;
}

}  // namespace

TEST_CASE("sha256: NIST example vectors", "[sha256]") {
  CHECK(vsdm::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(vsdm::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 448 bits: the padding needs a second block.
  CHECK(vsdm::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(vsdm::sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmno"
                         "ijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu") ==
        "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  CHECK(vsdm::sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("sha256: lengths around the padding boundaries", "[sha256]") {
  // Reference digests from coreutils sha256sum of n 'a' characters: 55 bytes
  // is the longest message padded within one block, 56..63 spill into a
  // second one, 64 is exactly one block.
  CHECK(vsdm::sha256_hex(std::string(55, 'a')) ==
        "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  CHECK(vsdm::sha256_hex(std::string(56, 'a')) ==
        "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  CHECK(vsdm::sha256_hex(std::string(63, 'a')) ==
        "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34");
  CHECK(vsdm::sha256_hex(std::string(64, 'a')) ==
        "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
  CHECK(vsdm::sha256_hex(std::string(119, 'a')) ==
        "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb");
  CHECK(vsdm::sha256_hex(std::string(120, 'a')) ==
        "2f3d335432c70b580af0e8e1b3674a7c020d683aa5f73aaaedfdc55af904c21c");
}

TEST_CASE("sha256: incremental updates in random chunks equal one shot", "[sha256]") {
  std::mt19937_64 rng(20240611);
  for (int round = 0; round < 50; ++round) {
    const std::size_t length = std::uniform_int_distribution<std::size_t>(0, 5000)(rng);
    std::string data(length, '\0');
    for (auto& c : data) c = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
    const std::string expected = vsdm::sha256_hex(data);

    vsdm::Sha256 sha;
    std::size_t pos = 0;
    while (pos < data.size()) {
      // Chunks of 0..130 bytes: empty updates, sub-block and multi-block ones.
      const std::size_t n =
          std::min(data.size() - pos, std::uniform_int_distribution<std::size_t>(0, 130)(rng));
      sha.update(data.data() + pos, n);
      pos += n;
    }
    INFO("length " << length);
    CHECK(hex(sha.finish()) == expected);
  }
}

TEST_CASE("sha256: the million-a vector fed byte by byte", "[sha256]") {
  vsdm::Sha256 sha;
  for (int i = 0; i < 1000000; ++i) sha.update("a", 1);
  CHECK(hex(sha.finish()) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("sha256: no update or finish after finish", "[sha256]") {
  vsdm::Sha256 sha;
  sha.update("abc");
  CHECK(hex(sha.finish()) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK_THROWS_AS(sha.update("x"), std::logic_error);
  CHECK_THROWS_AS(sha.finish(), std::logic_error);
}
