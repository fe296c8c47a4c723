#pragma once
// Numbers <-> text. Binary64 without losing a bit: the shortest decimal that reads
// back to the same double (std::to_chars), and a strict parser
// (std::from_chars, the whole token, finite values only unless asked).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vsdm {

/// Shortest round-trip decimal of x ("0.1", "5e-324", "-0"). Non-finite
/// values give "nan", "inf", "-inf" (never used for coordinates).
std::string format_double(double x);

/// Appends format_double(x) to out without a temporary string.
void append_double(std::string& out, double x);

/// Appends the decimal text of v (std::to_chars) to out.
void append_int(std::string& out, std::int64_t v);

/// Parses the whole token as a double; std::nullopt when the token is not
/// exactly one decimal number (a leading '+' is accepted). "nan"/"inf" parse
/// to non-finite values: the caller decides whether they are allowed.
std::optional<double> parse_double(std::string_view token);

}  // namespace vsdm
