#pragma once
// Checks shared by the reader harnesses. A reader may reject its input with a
// ParseError; what it accepts must be a mesh the certifier can run on, and
// must survive the matching writer and the reader again bit for bit. Any
// failure here is a bug: it prints what broke and traps, so libFuzzer keeps
// the input.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "io/common/parse_error.h"
#include "kernel/exact/census.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm::fuzz {

[[noreturn]] inline void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "\nvsdm fuzz check failed: %s%s%s\n", what, detail.empty() ? "" : ": ",
               detail.c_str());
  __builtin_trap();
}

/// What a reader returns: labels parallel to tets, finite coordinates, every
/// index in range; and the exact census runs on it and counts every tet.
inline void check_well_formed(const TetMesh& m) {
  if (m.labels.size() != m.tets.size())
    fail("labels and tets differ in size",
         std::to_string(m.labels.size()) + " vs " + std::to_string(m.tets.size()));
  for (const Point3& p : m.points)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      fail("reader returned a non-finite coordinate");
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (const std::int32_t v : m.tets[t])
      if (v < 0 || static_cast<std::size_t>(v) >= m.points.size())
        fail("reader returned an out-of-range vertex index",
             "tet " + std::to_string(t) + " vertex " + std::to_string(v) + " of " +
                 std::to_string(m.points.size()));
  const Census c = exact_census(m);
  if (c.total() != m.tets.size()) fail("census does not count every tet");
}

/// a and b hold the same points (bitwise), tets and labels.
inline void check_same_mesh(const TetMesh& a, const TetMesh& b) {
  if (a.points.size() != b.points.size())
    fail("round trip changed the number of points",
         std::to_string(a.points.size()) + " -> " + std::to_string(b.points.size()));
  if (!a.points.empty() &&
      std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(Point3)) != 0)
    fail("round trip changed coordinate bits");
  if (a.tets != b.tets) fail("round trip changed the tets");
  if (a.labels != b.labels) fail("round trip changed the labels");
}

/// Reads back what the writer produced; a ParseError there is the writer's
/// (or the reader's) bug, not bad input.
template <typename Read>
TetMesh read_back(Read&& read) {
  try {
    return read();
  } catch (const ParseError& e) {
    fail("writer output does not read back", e.what());
  }
}

}  // namespace vsdm::fuzz
