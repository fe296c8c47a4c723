#pragma once
// Helpers of the reader tests: notes of a read, text edits of a valid file.

#include <string>

#include <catch2/catch.hpp>

#include "io/mesh/mesh_io.h"

namespace vsdm::test {

/// Whether some note of the read contains `part`.
inline bool has_note(const ReadInfo& info, const std::string& part) {
  for (const std::string& n : info.notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

/// s with its first `from` replaced by `to` (which must be there).
inline std::string replace(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace vsdm::test
