#include "io/common/text_scanner.h"

#include <charconv>
#include <cmath>

#include "io/common/double_format.h"

namespace vsdm {

TextScanner::TextScanner(std::string_view text, std::string source_name, char comment)
    : text_(text), source_(std::move(source_name)), comment_(comment) {}

bool TextScanner::skip_space() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (is_blank(c)) {
      ++pos_;
    } else if (comment_ != '\0' && c == comment_) {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      return true;
    }
  }
  return false;
}

bool TextScanner::at_end() { return !skip_space(); }

bool TextScanner::at_eol() {
  while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
  if (pos_ >= text_.size()) return true;
  if (comment_ != '\0' && text_[pos_] == comment_) {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  return pos_ >= text_.size() || text_[pos_] == '\n';
}

void TextScanner::skip_line() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  if (pos_ < text_.size()) {
    ++pos_;
    ++line_;
  }
}

std::string_view TextScanner::rest_of_line() {
  const std::size_t start = pos_;
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  std::string_view s = text_.substr(start, pos_ - start);
  token_line_ = line_;
  if (pos_ < text_.size()) {
    ++pos_;
    ++line_;
  }
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

std::string_view TextScanner::take_token() {
  const std::size_t start = pos_;
  while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n' &&
         !(comment_ != '\0' && text_[pos_] == comment_))
    ++pos_;
  token_line_ = line_;
  return text_.substr(start, pos_ - start);
}

std::string_view TextScanner::peek_token() {
  // A failure about the peeked token must name its line.
  const bool any = skip_space();
  token_line_ = line_;
  if (!any) return {};
  std::size_t end = pos_;
  while (end < text_.size() && !is_blank(text_[end]) && text_[end] != '\n' &&
         !(comment_ != '\0' && text_[end] == comment_))
    ++end;
  return text_.substr(pos_, end - pos_);
}

std::string_view TextScanner::next_token(std::string_view what) {
  if (!skip_space()) {
    token_line_ = line_;
    fail(what, "end of file");
  }
  return take_token();
}

std::string_view TextScanner::next_token_on_line(std::string_view what) {
  if (at_eol()) {
    token_line_ = line_;
    fail(what, pos_ >= text_.size() ? "end of file" : "end of line");
  }
  return take_token();
}

namespace {

bool parse_int(std::string_view tok, std::int64_t& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size();
}

}  // namespace

std::int64_t TextScanner::next_int(std::string_view what) {
  const std::string_view tok = next_token(what);
  std::int64_t v = 0;
  if (!parse_int(tok, v)) fail(what, quote(tok));
  return v;
}

std::int64_t TextScanner::next_int_on_line(std::string_view what) {
  const std::string_view tok = next_token_on_line(what);
  std::int64_t v = 0;
  if (!parse_int(tok, v)) fail(what, quote(tok));
  return v;
}

std::int64_t TextScanner::next_int_in(std::string_view what, std::int64_t lo, std::int64_t hi) {
  const std::string_view tok = next_token(what);
  std::int64_t v = 0;
  if (!parse_int(tok, v) || v < lo || v > hi)
    fail(std::string(what) + " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
         quote(tok));
  return v;
}

namespace {

double finite_or_fail(const TextScanner& s, std::string_view what, std::string_view tok) {
  const std::optional<double> v = parse_double(tok);
  if (!v) s.fail(what, TextScanner::quote(tok));
  if (!std::isfinite(*v)) s.fail(std::string("finite ") + std::string(what), TextScanner::quote(tok));
  return *v;
}

}  // namespace

double TextScanner::next_double(std::string_view what) {
  return finite_or_fail(*this, what, next_token(what));
}

double TextScanner::next_double_on_line(std::string_view what) {
  return finite_or_fail(*this, what, next_token_on_line(what));
}

void TextScanner::expect_word(std::string_view word, bool case_sensitive) {
  const std::string_view tok = next_token(std::string("'") + std::string(word) + "'");
  bool ok = tok.size() == word.size();
  for (std::size_t i = 0; ok && i < tok.size(); ++i) {
    char a = tok[i], b = word[i];
    if (!case_sensitive) {
      if (a >= 'A' && a <= 'Z') a = static_cast<char>(a - 'A' + 'a');
      if (b >= 'A' && b <= 'Z') b = static_cast<char>(b - 'A' + 'a');
    }
    ok = a == b;
  }
  if (!ok) fail(std::string("'") + std::string(word) + "'", quote(tok));
}

void TextScanner::check_count(std::int64_t count, std::uint64_t min_bytes_per_item,
                              std::string_view what) {
  if (count < 0) fail_message(std::string(what) + " must not be negative, found " + std::to_string(count));
  const std::uint64_t left = bytes_left();
  // The last item may lack its trailing separator: one byte of slack.
  if (min_bytes_per_item > 0 && static_cast<std::uint64_t>(count) > (left + 1) / min_bytes_per_item)
    fail_message(std::string(what) + " " + std::to_string(count) + " exceeds what the remaining " +
                 std::to_string(left) + " bytes of the file can hold");
}

void TextScanner::fail(std::string_view expected, std::string_view found) const {
  throw ParseError(source_, line(),
                   "expected " + std::string(expected) + ", found " + std::string(found));
}

void TextScanner::fail_message(const std::string& message) const {
  throw ParseError(source_, line(), message);
}

std::string TextScanner::quote(std::string_view token) {
  std::string out = "'";
  const std::size_t limit = 40;
  for (std::size_t i = 0; i < token.size() && i < limit; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (token.size() > limit) out += "...";
  out += "'";
  return out;
}

}  // namespace vsdm
