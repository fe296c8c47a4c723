// Tests for io/common/zlib_stream.h: gzip files and the exact zlib blocks of
// VTK XML data arrays.

#include <catch2/catch.hpp>

#include <random>
#include <string>

#include "io/common/parse_error.h"
#include "io/common/zlib_stream.h"

using vsdm::ParseError;

namespace {

std::string random_bytes(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::string s(n, '\0');
  // Half random, half repetitive: compressible and not.
  for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<char>(i % 2 ? rng() & 0xff : i % 7);
  return s;
}

std::string gunzip_error(const std::string& data, const std::string& name, std::size_t max = std::size_t(1) << 33) {
  try {
    vsdm::gunzip(data, name, max);
  } catch (const ParseError& e) {
    CHECK(e.file() == name);
    CHECK(e.line() == 0);
    return e.message();
  }
  FAIL("gunzip accepted the data");
  return {};
}

}  // namespace

TEST_CASE("gzip: round trip, concatenated members, and broken data", "[zlib]") {
  const std::string bytes = random_bytes(5000, 1);
  const std::string gz = vsdm::gzip(bytes);
  CHECK(vsdm::is_gzip(gz));
  CHECK_FALSE(vsdm::is_gzip(bytes.substr(0, 1)));
  CHECK(vsdm::gunzip(gz, "a.gz") == bytes);
  CHECK(vsdm::gzip(bytes) == gz);  // deterministic: no time stamp
  // Two concatenated gzip members are one file (as `cat a.gz b.gz` makes).
  CHECK(vsdm::gunzip(vsdm::gzip(bytes.substr(0, 100)) + vsdm::gzip(bytes.substr(100)), "two.gz") == bytes);
  CHECK(gunzip_error(gz.substr(0, gz.size() / 2), "half.gz") ==
        "expected more gzip data, found end of file (truncated .gz)");
  std::string broken = gz;
  broken[10] = static_cast<char>(broken[10] ^ 0x5a);
  broken[11] = static_cast<char>(broken[11] ^ 0x5a);
  CHECK(gunzip_error(broken, "broken.gz").rfind("corrupt gzip data: ", 0) == 0);
  CHECK(gunzip_error(gz + "trailing", "t.gz") == "expected the end of the file after the gzip data, found 8 more bytes");
  CHECK(gunzip_error(gz, "bomb.gz", 100) == "decompresses to more than 100 bytes");
}

TEST_CASE("zlib: a block inflates to exactly its announced size, or says why not", "[zlib]") {
  const std::string bytes = random_bytes(3000, 2);
  const std::string z = vsdm::deflate_zlib(bytes);
  const vsdm::Inflated ok = vsdm::inflate_zlib_exact(z, bytes.size());
  CHECK(ok.error.empty());
  CHECK(ok.bytes == bytes);
  CHECK(vsdm::inflate_zlib_exact(vsdm::deflate_zlib(""), 0).error.empty());

  CHECK_THAT(vsdm::inflate_zlib_exact(z, bytes.size() + 1).error,
             Catch::Matchers::Equals("it inflates to 3000 bytes, not the 3001 announced"));
  CHECK_THAT(vsdm::inflate_zlib_exact(z, bytes.size() - 1).error,
             Catch::Matchers::Equals("it inflates to 3000 bytes, not the 2999 announced"));
  CHECK_THAT(vsdm::inflate_zlib_exact(z, 2000).error,
             Catch::Matchers::Equals("it inflates to more than the 2000 bytes announced"));
  CHECK_THAT(vsdm::inflate_zlib_exact(z.substr(0, z.size() - 10), bytes.size()).error,
             Catch::Matchers::StartsWith("its zlib stream is truncated"));
  CHECK_THAT(vsdm::inflate_zlib_exact(z + "xy", bytes.size()).error,
             Catch::Matchers::Equals("2 bytes follow the end of its zlib stream"));
  std::string bad = z;
  bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 0xff);
  const vsdm::Inflated b = vsdm::inflate_zlib_exact(bad, bytes.size());
  CHECK_THAT(b.error, Catch::Matchers::StartsWith("it does not inflate (zlib: "));
  CHECK(b.bytes.empty());
  // gzip is not zlib.
  CHECK_THAT(vsdm::inflate_zlib_exact(vsdm::gzip(bytes), bytes.size()).error,
             Catch::Matchers::StartsWith("it does not inflate"));
}
