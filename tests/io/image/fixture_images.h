#pragma once
// The committed label-image fixtures of tests/io/image/fixtures/, written by
// nibabel (make_fixtures.py regenerates them), each with what nibabel reads
// in it (NAME.expected: dimensions, the affine as C99 hex floats, the labels).

#include <cstdlib>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "io/common/file_util.h"
#include "io/image/label_image.h"

namespace vsdm::test {

inline std::string image_fixture_path(const std::string& name) {
  return std::string(VSDM_SOURCE_DIR) + "/tests/io/image/fixtures/" + name;
}

inline std::string image_fixture_bytes(const std::string& name) { return read_file(image_fixture_path(name)); }

/// The expected image of fixture `name` (NAME.expected): dims, affine, labels.
inline LabelImage expected_fixture_image(const std::string& name) {
  std::ifstream in(image_fixture_path(name + ".expected"));
  REQUIRE(in.good());
  std::string line, word;
  std::getline(in, line);  // the comment naming the reader
  LabelImage img;
  in >> word >> img.nx >> img.ny >> img.nz;
  REQUIRE(word == "dims");
  in >> word;
  REQUIRE(word == "affine");
  for (auto& row : img.affine)
    for (double& x : row) {
      std::string hex;
      in >> hex;
      char* end = nullptr;
      x = std::strtod(hex.c_str(), &end);  // exact
      REQUIRE(end == hex.c_str() + hex.size());
    }
  std::size_t n = 0;
  in >> word >> n;
  REQUIRE(word == "labels");
  img.labels.resize(n);
  for (std::int32_t& l : img.labels) in >> l;
  REQUIRE(in.good());
  REQUIRE(n == img.size());
  return img;
}

}  // namespace vsdm::test
