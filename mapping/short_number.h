#pragma once
// A figure in the notes and verdicts of the mapping stages: three
// significant digits ("%.3g"), as every report of vsdm prints them.

#include <cstdio>
#include <string>

namespace vsdm {

inline std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace vsdm
