#pragma once
// Bad input is reported as "file:line: expected X, found Y". Readers throw
// ParseError (never crash, exit or abort); the CLI turns it into exit code 4.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace vsdm {

class ParseError : public std::runtime_error {
 public:
  /// line 0 means "the file as a whole" (e.g. it cannot be opened).
  ParseError(std::string file, std::size_t line, std::string message)
      : std::runtime_error(format(file, line, message)),
        file_(std::move(file)), line_(line), message_(std::move(message)) {}

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  /// The message without the "file:line: " prefix.
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& f, std::size_t line, const std::string& m) {
    return line == 0 ? f + ": " + m : f + ":" + std::to_string(line) + ": " + m;
  }
  std::string file_;
  std::size_t line_;
  std::string message_;
};

}  // namespace vsdm
