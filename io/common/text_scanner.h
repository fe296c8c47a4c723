#pragma once
// A tokenizer over a text buffer that knows its line number, so every reader
// can say "file:line: expected X, found Y". It never allocates in proportion
// to a count read from the file: readers call check_count() before they
// reserve anything.

#include <cstdint>
#include <string>
#include <string_view>

#include "io/common/parse_error.h"

namespace vsdm {

class TextScanner {
 public:
  /// text must outlive the scanner. comment: a character that starts a
  /// comment running to the end of the line ('\0' for none).
  TextScanner(std::string_view text, std::string source_name, char comment = '#');

  /// Skips blanks, newlines and comments. Returns false at the end of input.
  bool skip_space();
  /// True when only blanks and comments remain.
  bool at_end();
  /// Skips blanks (not newlines) and comments; true when the current line has
  /// no further token.
  bool at_eol();
  /// Moves past the end of the current line.
  void skip_line();
  /// The rest of the current line (without the newline), then moves past it.
  std::string_view rest_of_line();

  /// The next token (a run of non-blank characters), without consuming it;
  /// line() then names its line. Empty at the end of input.
  std::string_view peek_token();
  /// The next token; ParseError "expected <what>, found end of file" at the end.
  std::string_view next_token(std::string_view what);
  /// The next token on the current line; ParseError if the line has ended.
  std::string_view next_token_on_line(std::string_view what);

  /// Integers: the whole token, decimal, optional sign.
  std::int64_t next_int(std::string_view what);
  std::int64_t next_int_in(std::string_view what, std::int64_t lo, std::int64_t hi);
  /// A finite binary64 (NaN and infinities are errors).
  double next_double(std::string_view what);
  /// Same, but the token must be on the current line.
  std::int64_t next_int_on_line(std::string_view what);
  double next_double_on_line(std::string_view what);

  /// Expects the token `word` exactly (case-sensitive unless told otherwise).
  void expect_word(std::string_view word, bool case_sensitive = true);

  /// Guards against lying counts: a count of items that each need at least
  /// min_bytes_per_item characters cannot exceed what is left of the input.
  /// Throws "<what> N exceeds what the remaining M bytes can hold".
  void check_count(std::int64_t count, std::uint64_t min_bytes_per_item, std::string_view what);

  /// Throws ParseError at the line of the last token read (or the current
  /// line) with "expected <expected>, found <found>".
  [[noreturn]] void fail(std::string_view expected, std::string_view found) const;
  /// Throws ParseError at that line with a free message.
  [[noreturn]] void fail_message(const std::string& message) const;

  std::size_t line() const { return token_line_ ? token_line_ : line_; }
  std::size_t bytes_left() const { return text_.size() - pos_; }
  const std::string& source() const { return source_; }

  /// A printable, bounded rendering of a token for error messages.
  static std::string quote(std::string_view token);

 private:
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
  std::string_view take_token();

  std::string_view text_;
  std::string source_;
  char comment_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;        ///< line of pos_
  std::size_t token_line_ = 0;  ///< line of the last token taken
};

}  // namespace vsdm
