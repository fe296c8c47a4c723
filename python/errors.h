#pragma once
// The module's exceptions (docs/python.md, "Errors"):
//
//   vsdm.Error                        every error of the module
//   vsdm.FileError(Error, OSError)    a file that cannot be read or written;
//                                     .path and .line (0: the file as a whole)
//   vsdm.InputError(Error, ValueError)  input vsdm cannot use: arrays of the
//                                     wrong shape or type, an invalid or
//                                     unmappable mesh, a bad option or target
//
// Their messages are the tool's ("file:line: expected X, found Y", "--mu-v
// expects a number in [0, 1], found '2'"). The C++ side throws FileFailure
// or InputFailure (or lets vsdm::ParseError, VsdmInputError and the CLI's
// UsageError through); the translator registered here raises the Python
// exception.

#include <cstddef>
#include <stdexcept>
#include <string>

#include <pybind11/pybind11.h>

namespace vsdm::python {

/// A file that cannot be read or written.
class FileFailure : public std::runtime_error {
 public:
  FileFailure(const std::string& message, std::string path, std::size_t line)
      : std::runtime_error(message), path_(std::move(path)), line_(line) {}
  const std::string& path() const { return path_; }
  std::size_t line() const { return line_; }

 private:
  std::string path_;
  std::size_t line_;
};

/// Input the module cannot use.
class InputFailure : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Adds Error, FileError and InputError to the module and registers the
/// translator (once, at import).
void register_errors(pybind11::module_& m);

}  // namespace vsdm::python
