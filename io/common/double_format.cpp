#include "io/common/double_format.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace vsdm {

void append_double(std::string& out, double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

void append_int(std::string& out, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string format_double(double x) {
  std::string s;
  append_double(s, x);
  return s;
}

std::optional<double> parse_double(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return std::nullopt;
  double x = 0.0;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  const auto r = std::from_chars(first, last, x, std::chars_format::general);
  if (r.ptr != last) return std::nullopt;
  if (r.ec == std::errc::result_out_of_range) {
    // libstdc++ reports underflow and overflow as out of range: underflow
    // rounds to a signed zero, overflow is not a number we accept.
    const bool negative = token.front() == '-';
    std::string_view digits = negative ? token.substr(1) : token;
    const auto e = digits.find_first_of("eE");
    if (e == std::string_view::npos) return std::nullopt;
    // A mantissa that is all zeros never overflows; a negative exponent underflows.
    if (e + 1 < digits.size() && digits[e + 1] == '-') return negative ? -0.0 : 0.0;
    return std::nullopt;
  }
  if (r.ec != std::errc()) return std::nullopt;
  return x;
}

}  // namespace vsdm
