#pragma once
// Whole-file reads and atomic writes. Output files are written to a temporary
// file in the same folder and renamed over the target, so a reader never sees
// half a file, and an input is never overwritten.

#include <string>
#include <string_view>

namespace vsdm {

/// Reads a whole file. ParseError(path, 0, ...) when it cannot be opened or read.
std::string read_file(const std::string& path);

/// Writes content to path atomically (temp file + fsync + rename).
/// std::runtime_error with the path and the system's reason on failure.
void write_file_atomic(const std::string& path, std::string_view content);

/// True when both paths name the same existing file (same device and inode).
bool same_file(const std::string& a, const std::string& b);

/// The lower-cased extension including the dot (".mesh"), "" if none.
std::string lower_extension(const std::string& path);

}  // namespace vsdm
