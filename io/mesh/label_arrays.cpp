#include "io/mesh/label_arrays.h"

namespace vsdm {
namespace {

constexpr const char* kLabelNames[] = {"label",      "labels",    "ref",      "medit:ref", "gmsh:physical",
                                       "cell_tags",  "tetgen:ref", "MeshDomain", "material", "materialid",
                                       "region",     "subdomain", "cell_label", "CellEntityIds"};
static_assert(sizeof kLabelNames / sizeof kLabelNames[0] == kLabelFallbackRank, "kLabelFallbackRank counts the names");

char lower_char(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower_char(a[i]) != lower_char(b[i])) return false;
  return true;
}

}  // namespace

int label_array_rank(std::string_view name) {
  for (int i = 0; i < kLabelFallbackRank; ++i)
    if (iequals(name, kLabelNames[i])) return i;
  return kLabelFallbackRank;
}

}  // namespace vsdm
