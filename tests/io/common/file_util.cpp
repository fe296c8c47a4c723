// io/common/file_util.h: atomic writes, same-file detection, read errors.
#include "io/common/file_util.h"

#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "tests/support/temp_dir.h"

#include "io/common/parse_error.h"

namespace fs = std::filesystem;

using vsdm::test::TempDir;


TEST_CASE("atomic write replaces the file and leaves no temporary", "[file_util]") {
  TempDir d;
  const std::string p = d.path + "/out.txt";
  vsdm::write_file_atomic(p, "first");
  vsdm::write_file_atomic(p, "second, longer");
  CHECK(vsdm::read_file(p) == "second, longer");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(d.path)) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 1);
}

TEST_CASE("write into a missing folder fails with the path", "[file_util]") {
  TempDir d;
  try {
    vsdm::write_file_atomic(d.path + "/no/such/dir/x.mesh", "x");
    FAIL("no throw");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("x.mesh") != std::string::npos);
  }
}

TEST_CASE("read errors name the file", "[file_util]") {
  TempDir d;
  try {
    vsdm::read_file(d.path + "/missing.mesh");
    FAIL("no throw");
  } catch (const vsdm::ParseError& e) {
    CHECK(e.line() == 0);
    CHECK(std::string(e.what()).find("missing.mesh: cannot open") != std::string::npos);
  }
  CHECK_THROWS_AS(vsdm::read_file(d.path), vsdm::ParseError);  // a directory
}

TEST_CASE("same_file sees through different spellings", "[file_util]") {
  TempDir d;
  const std::string p = d.path + "/a.mesh";
  vsdm::write_file_atomic(p, "x");
  CHECK(vsdm::same_file(p, d.path + "/./a.mesh"));
  CHECK_FALSE(vsdm::same_file(p, d.path + "/b.mesh"));
  CHECK(vsdm::lower_extension("dir.v2/A.MESH") == ".mesh");
  CHECK(vsdm::lower_extension("dir.v2/noext") == "");
}
