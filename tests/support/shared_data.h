#pragma once
// The path of a file of the project's real test data, ../shared/data beside
// the repository (never copied into it). VSDM_SOURCE_DIR is the repository
// root, set by tests/CMakeLists.txt (not __FILE__, which a compiler cache
// may make relative).

#include <string>

namespace vsdm::test {

inline std::string shared_data(const std::string& file) {
  return std::string(VSDM_SOURCE_DIR) + "/../shared/data/" + file;
}

}  // namespace vsdm::test
