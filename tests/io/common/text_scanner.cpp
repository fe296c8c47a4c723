// io/common/text_scanner.h: tokens, line numbers, strict numbers, lying counts.
#include "io/common/text_scanner.h"

#include <catch2/catch.hpp>

using vsdm::ParseError;
using vsdm::TextScanner;

TEST_CASE("tokens and line numbers across comments and blank lines", "[text_scanner]") {
  TextScanner s("# header\n\n  alpha 12 # trailing\r\n-3.5\tbeta\n", "f.txt");
  CHECK(s.next_token("word") == "alpha");
  CHECK(s.line() == 3);
  CHECK(s.next_int("int") == 12);
  CHECK(s.next_double("double") == -3.5);
  CHECK(s.line() == 4);
  CHECK(s.peek_token() == "beta");
  CHECK(s.next_token("word") == "beta");
  CHECK(s.at_end());
  try {
    s.next_int("a count");
    FAIL("no throw");
  } catch (const ParseError& e) {
    CHECK(e.line() == 5);
    CHECK(std::string(e.what()) == "f.txt:5: expected a count, found end of file");
  }
}

TEST_CASE("numbers are whole tokens, finite, in range", "[text_scanner]") {
  TextScanner s("12x nan 7 99999999999999999999 inf", "g");
  try {
    s.next_int("an integer");
    FAIL("no throw");
  } catch (const ParseError& e) {
    CHECK(e.message() == "expected an integer, found '12x'");
  }
  try {
    s.next_double("x coordinate");
    FAIL("no throw");
  } catch (const ParseError& e) {
    CHECK(e.message() == "expected finite x coordinate, found 'nan'");
  }
  try {
    s.next_int_in("an index", 1, 5);
    FAIL("no throw");
  } catch (const ParseError& e) {
    CHECK(e.message() == "expected an index in [1, 5], found '7'");
  }
  CHECK_THROWS_AS(s.next_int("big"), ParseError);
  CHECK_THROWS_AS(s.next_double("x"), ParseError);
}

TEST_CASE("line-bound tokens and raw lines", "[text_scanner]") {
  TextScanner s("a b\nc\n  title line  \n", "h");
  CHECK(s.next_token_on_line("x") == "a");
  CHECK(s.next_token_on_line("x") == "b");
  CHECK(s.at_eol());
  CHECK_THROWS_AS(s.next_token_on_line("another token"), ParseError);
  s.skip_line();
  CHECK(s.next_token("x") == "c");
  s.skip_line();
  CHECK(s.rest_of_line() == "  title line  ");
  CHECK(s.at_end());
}

TEST_CASE("a lying count fails before any allocation", "[text_scanner]") {
  TextScanner s("1000000000000\n0 0 0\n", "lie.mesh");
  const auto n = s.next_int("count");
  try {
    s.check_count(n, 6, "vertex count");
    FAIL("no throw");
  } catch (const ParseError& e) {
    CHECK(e.line() == 1);
    CHECK(e.message().find("exceeds what the remaining 7 bytes") != std::string::npos);
  }
  TextScanner ok("1\n0 0 0 0", "ok");
  ok.next_int("count");
  CHECK_NOTHROW(ok.check_count(1, 8, "vertex count"));  // no trailing newline is fine
  CHECK_THROWS_AS(ok.check_count(-1, 8, "count"), ParseError);
}

TEST_CASE("quoting keeps error messages printable and bounded", "[text_scanner]") {
  CHECK(TextScanner::quote("ab\x01") == "'ab\\x01'");
  CHECK(TextScanner::quote(std::string(100, 'z')).size() == 40 + 2 + 3);
}

TEST_CASE("expect_word, case-insensitively when asked", "[text_scanner]") {
  TextScanner s("ASCII dataset", "v");
  CHECK_NOTHROW(s.expect_word("ascii", false));
  CHECK_THROWS_AS(s.expect_word("DATASET", true), ParseError);
}
