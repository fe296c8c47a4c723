#pragma once
// Runs the vsdm executable (VSDM_EXE, set by tests/CMakeLists.txt) as a user
// runs it, returning its exit status and everything it printed.

#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <catch2/catch.hpp>

namespace vsdm::test {

struct Run {
  int status;
  std::string output;  // stdout and stderr
};

inline Run run(const std::string& args) {
  const std::string cmd = std::string(VSDM_EXE) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = ::pclose(p);
  INFO(cmd << "\n" << out);
  REQUIRE(WIFEXITED(st));
  return {WEXITSTATUS(st), out};
}

}  // namespace vsdm::test
