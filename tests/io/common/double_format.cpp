// io/common/double_format.h: every double written reads back to the same bits.
#include "io/common/double_format.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

void require_round_trip(double x) {
  const std::string s = vsdm::format_double(x);
  const auto back = vsdm::parse_double(s);
  INFO("value " << s);
  REQUIRE(back.has_value());
  REQUIRE(bits(*back) == bits(x));
}

}  // namespace

TEST_CASE("shortest round-trip text for known values", "[double_format]") {
  CHECK(vsdm::format_double(0.1) == "0.1");
  CHECK(vsdm::format_double(1.0) == "1");
  CHECK(vsdm::format_double(-0.0) == "-0");
  CHECK(vsdm::format_double(5e-324) == "5e-324");
  CHECK(vsdm::format_double(1e300) == "1e+300");
  CHECK(vsdm::format_double(0.30000000000000004) == "0.30000000000000004");
}

TEST_CASE("round trips bit for bit", "[double_format]") {
  const double specials[] = {0.0, -0.0, 0.1, -0.1, 1.0 / 3.0, 1e-300, 1e300,
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::min(),
                             std::nextafter(std::numeric_limits<double>::min(), 0.0),
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::lowest(),
                             std::numeric_limits<double>::epsilon(), 123456789.123456789};
  for (double x : specials) require_round_trip(x);
  std::mt19937_64 rng(1);
  int n = 0;
  while (n < 100000) {
    const std::uint64_t b = rng();
    double x;
    std::memcpy(&x, &b, sizeof x);
    if (!std::isfinite(x)) continue;
    require_round_trip(x);
    ++n;
  }
  // Denormals specifically.
  for (int i = 0; i < 2000; ++i) {
    const std::uint64_t b = rng() & ((std::uint64_t(1) << 52) - 1);
    double x;
    std::memcpy(&x, &b, sizeof x);
    require_round_trip(x);
    require_round_trip(-x);
  }
}

TEST_CASE("the parser is strict", "[double_format]") {
  CHECK(vsdm::parse_double("+1.5") == 1.5);
  CHECK(vsdm::parse_double("1e-400") == 0.0);  // underflow rounds to zero
  CHECK(std::signbit(*vsdm::parse_double("-1e-400")));
  CHECK_FALSE(vsdm::parse_double("1e400"));    // overflow is not a number we take
  CHECK_FALSE(vsdm::parse_double(""));
  CHECK_FALSE(vsdm::parse_double("1.5x"));
  CHECK_FALSE(vsdm::parse_double("1,5"));
  CHECK_FALSE(vsdm::parse_double("0x1p3"));
  CHECK_FALSE(vsdm::parse_double("++1"));
  CHECK_FALSE(vsdm::parse_double(" 1"));
  // NaN and infinities parse; callers decide (readers reject them).
  CHECK(std::isnan(*vsdm::parse_double("nan")));
  CHECK(std::isinf(*vsdm::parse_double("-inf")));
}
