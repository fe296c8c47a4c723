#include "io/mesh/gmsh_mesh.h"

#include <algorithm>
#include <limits>

#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"

namespace vsdm::gmsh {
namespace {

constexpr std::int64_t kInt32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kInt32Max = std::numeric_limits<std::int32_t>::max();

// Fixed-size types only: polygons and polyhedra (34, 35) have no fixed node
// count and are reported as unknown, like any type missing here.
constexpr ElementType kElementTypes[] = {
    {1, 1, 2, "2-node line"},          {2, 2, 3, "3-node triangle"},
    {3, 2, 4, "4-node quadrangle"},    {4, 3, 4, "4-node tetrahedron"},
    {5, 3, 8, "8-node hexahedron"},    {6, 3, 6, "6-node prism"},
    {7, 3, 5, "5-node pyramid"},       {8, 1, 3, "3-node line"},
    {9, 2, 6, "6-node triangle"},      {10, 2, 9, "9-node quadrangle"},
    {11, 3, 10, "10-node tetrahedron"}, {12, 3, 27, "27-node hexahedron"},
    {13, 3, 18, "18-node prism"},      {14, 3, 14, "14-node pyramid"},
    {15, 0, 1, "1-node point"},        {16, 2, 8, "8-node quadrangle"},
    {17, 3, 20, "20-node hexahedron"}, {18, 3, 15, "15-node prism"},
    {19, 3, 13, "13-node pyramid"},    {20, 2, 9, "9-node triangle"},
    {21, 2, 10, "10-node triangle"},   {22, 2, 12, "12-node triangle"},
    {23, 2, 15, "15-node triangle"},   {24, 2, 15, "15-node incomplete triangle"},
    {25, 2, 21, "21-node triangle"},   {26, 1, 4, "4-node line"},
    {27, 1, 5, "5-node line"},         {28, 1, 6, "6-node line"},
    {29, 3, 20, "20-node tetrahedron"}, {30, 3, 35, "35-node tetrahedron"},
    {31, 3, 56, "56-node tetrahedron"}, {36, 2, 16, "16-node quadrangle"},
    {37, 2, 25, "25-node quadrangle"}, {38, 2, 36, "36-node quadrangle"},
    {39, 2, 12, "12-node quadrangle"}, {40, 2, 16, "16-node incomplete quadrangle"},
    {41, 2, 20, "20-node quadrangle"}, {42, 2, 28, "28-node triangle"},
    {43, 2, 36, "36-node triangle"},   {44, 2, 45, "45-node triangle"},
    {45, 2, 55, "55-node triangle"},   {46, 2, 66, "66-node triangle"},
    {47, 2, 49, "49-node quadrangle"}, {48, 2, 64, "64-node quadrangle"},
    {49, 2, 81, "81-node quadrangle"}, {50, 2, 100, "100-node quadrangle"},
    {51, 2, 121, "121-node quadrangle"}, {52, 2, 18, "18-node triangle"},
    {53, 2, 21, "21-node incomplete triangle"}, {54, 2, 24, "24-node triangle"},
    {55, 2, 27, "27-node triangle"},   {56, 2, 30, "30-node triangle"},
    {57, 2, 24, "24-node quadrangle"}, {58, 2, 28, "28-node quadrangle"},
    {59, 2, 32, "32-node quadrangle"}, {60, 2, 36, "36-node incomplete quadrangle"},
    {61, 2, 40, "40-node quadrangle"}, {62, 1, 7, "7-node line"},
    {63, 1, 8, "8-node line"},         {64, 1, 9, "9-node line"},
    {65, 1, 10, "10-node line"},       {66, 1, 11, "11-node line"},
    {92, 3, 64, "64-node hexahedron"}, {93, 3, 125, "125-node hexahedron"},
};

std::string quoted(std::int64_t v) { return TextScanner::quote(std::to_string(v)); }

}  // namespace

const ElementType* find_element_type(std::int64_t type) {
  for (const ElementType& et : kElementTypes)
    if (et.type == type) return &et;
  return nullptr;
}

std::string GmshMesh::at(std::size_t where) const {
  return binary_ ? "byte " + std::to_string(where) : "line " + std::to_string(where);
}

void GmshMesh::fail(std::size_t where, const std::string& message) const {
  if (binary_) throw ParseError(source_, 0, "at byte " + std::to_string(where) + ": " + message);
  throw ParseError(source_, where, message);
}

void GmshMesh::begin_nodes(std::size_t where) {
  if (have_nodes_) fail(where, "expected one $Nodes section, found a second one");
  have_nodes_ = true;
}

void GmshMesh::begin_entities(std::size_t where) {
  if (have_entities_) fail(where, "expected one $Entities section, found a second one");
  if (have_elements_) fail(where, "expected $Entities before $Elements, found '$Entities' after it");
  have_entities_ = true;
}

void GmshMesh::begin_elements(std::size_t where) {
  if (have_elements_) fail(where, "expected one $Elements section, found a second one");
  if (!have_nodes_) fail(where, "expected $Nodes before $Elements, found '$Elements'");
  have_elements_ = true;
}

void GmshMesh::skipped_section(const std::string& name) {
  if (name == "PhysicalNames") return;  // labels are the numeric tags
  auto it = std::find_if(skipped_sections_.begin(), skipped_sections_.end(),
                         [&](const auto& e) { return e.first == name; });
  if (it == skipped_sections_.end())
    skipped_sections_.emplace_back(name, 1);
  else
    ++it->second;
}

void GmshMesh::reserve_nodes(std::int64_t n, std::size_t where) {
  if (n > kInt32Max) fail(where, "expected at most " + std::to_string(kInt32Max) + " nodes, found " + quoted(n));
  mesh_.points.reserve(static_cast<std::size_t>(n));
  tags_.reserve(static_cast<std::size_t>(n));
  tag_where_.reserve(static_cast<std::size_t>(n));
}

void GmshMesh::add_node(std::int64_t tag, const Point3& p, std::size_t where) {
  if (tag < 1) fail(where, "expected node tag >= 1, found " + quoted(tag));
  if (mesh_.points.size() >= static_cast<std::size_t>(kInt32Max))
    fail(where, "expected at most " + std::to_string(kInt32Max) + " nodes");
  tags_.push_back(tag);
  tag_where_.push_back(where);
  mesh_.points.push_back(p);
}

// Node tag -> 0-based vertex index: a dense table when the tags are nearly
// contiguous (the usual case), a sorted table otherwise. Neither is larger
// than a small multiple of the number of nodes actually read. A repeated tag
// is reported where it first repeats.
void GmshMesh::end_nodes() {
  const std::size_t n = tags_.size();
  const auto repeated = [&](std::size_t later, std::size_t first) {
    fail(tag_where_[later], "expected distinct node tags, found tag " + std::to_string(tags_[later]) +
                                " again (first on " + at(tag_where_[first]) + ")");
  };
  if (n > 0) {
    min_tag_ = *std::min_element(tags_.begin(), tags_.end());
    const std::int64_t max = *std::max_element(tags_.begin(), tags_.end());
    // Tags are >= 1, so the span does not overflow.
    const std::uint64_t span = static_cast<std::uint64_t>(max - min_tag_) + 1;
    if (span <= 2 * static_cast<std::uint64_t>(n) + 64) {
      dense_.assign(static_cast<std::size_t>(span), -1);
      for (std::size_t i = 0; i < n; ++i) {
        std::int32_t& slot = dense_[static_cast<std::size_t>(tags_[i] - min_tag_)];
        if (slot >= 0) repeated(i, static_cast<std::size_t>(slot));
        slot = static_cast<std::int32_t>(i);
      }
    } else {
      sorted_.reserve(n);
      for (std::size_t i = 0; i < n; ++i) sorted_.emplace_back(tags_[i], static_cast<std::int32_t>(i));
      std::sort(sorted_.begin(), sorted_.end());
      std::size_t worst = n, first = 0;
      for (std::size_t k = 1; k < n; ++k) {
        if (sorted_[k].first != sorted_[k - 1].first) continue;
        const auto later = static_cast<std::size_t>(sorted_[k].second);
        if (later < worst) {
          worst = later;
          first = static_cast<std::size_t>(sorted_[k - 1].second);
        }
      }
      if (worst < n) repeated(worst, first);
    }
  }
  tags_ = {};
  tag_where_ = {};
}

void GmshMesh::add_volume(std::int64_t tag, std::int32_t label, std::int64_t num_physical, std::size_t where) {
  if (tag < kInt32Min || tag > kInt32Max) fail(where, "expected entity tag in the int32 range, found " + quoted(tag));
  volumes_.push_back({static_cast<std::int32_t>(tag), label, num_physical, where});
}

void GmshMesh::end_entities() {
  std::stable_sort(volumes_.begin(), volumes_.end(),
                   [](const VolumeEntity& a, const VolumeEntity& b) { return a.tag < b.tag; });
  for (std::size_t k = 1; k < volumes_.size(); ++k) {
    if (volumes_[k].tag != volumes_[k - 1].tag) continue;
    const VolumeEntity& a = volumes_[k - 1];
    const VolumeEntity& b = volumes_[k];
    fail(std::max(a.where, b.where), "expected distinct volume entity tags, found tag " + std::to_string(a.tag) +
                                         " again (first on " + at(std::min(a.where, b.where)) + ")");
  }
}

std::int32_t GmshMesh::volume_label(std::int64_t entity_tag, std::size_t where) {
  if (entity_tag < kInt32Min || entity_tag > kInt32Max)
    fail(where, "expected entity tag in the int32 range, found " + quoted(entity_tag));
  const auto tag = static_cast<std::int32_t>(entity_tag);
  if (!have_entities_) return tag;  // noted once in summary_notes()
  const auto it = std::lower_bound(volumes_.begin(), volumes_.end(), tag,
                                   [](const VolumeEntity& v, std::int32_t t) { return v.tag < t; });
  if (it == volumes_.end() || it->tag != tag)
    fail(where, "expected a volume entity defined in $Entities, found entity tag " + quoted(tag));
  if (!it->noted && it->num_physical != 1) {
    it->noted = true;
    if (it->num_physical == 0)
      notes_.push_back("volume entity " + std::to_string(tag) +
                       " has no physical tag: its tetrahedra are labelled by the entity tag " + std::to_string(tag));
    else
      notes_.push_back("volume entity " + std::to_string(tag) + " has " + std::to_string(it->num_physical) +
                       " physical tags: its tetrahedra are labelled by the first, " + std::to_string(it->label));
  }
  return it->label;
}

std::int32_t GmshMesh::label2(const std::int64_t* tags, std::int64_t ntags, int dim, std::size_t where) {
  const std::int64_t pick = ntags == 0 ? 0 : tags[0] != 0 || ntags == 1 ? tags[0] : tags[1];
  if (pick < kInt32Min || pick > kInt32Max)
    fail(where, std::string("expected ") + (ntags > 0 && tags[0] == 0 ? "elementary" : "physical") +
                    " tag in the int32 range, found " + quoted(pick));
  if (dim == 3) {
    if (ntags == 0) ++untagged_tets_;
    else if (tags[0] == 0 && ntags > 1 && tags[1] != 0) ++elementary_tets_;
  }
  return static_cast<std::int32_t>(pick);
}

const ElementType& GmshMesh::element_type(std::int64_t type, std::size_t where) const {
  const ElementType* et = find_element_type(type);
  if (et == nullptr) fail(where, "expected a known Gmsh element type, found element type " + quoted(type));
  if (et->dim == 3 && type != kTetType && type != kTet10Type)
    fail(where, "expected tetrahedra (element type 4 or 11), found element type " + std::to_string(type) + " (" +
                    et->name + ")");
  return *et;
}

std::int32_t GmshMesh::node_index(std::int64_t tag, std::size_t where) const {
  std::int32_t index = -1;
  if (!dense_.empty()) {
    if (tag >= min_tag_ && static_cast<std::uint64_t>(tag - min_tag_) < dense_.size())
      index = dense_[static_cast<std::size_t>(tag - min_tag_)];
  } else {
    const auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::pair<std::int64_t, std::int32_t>(tag, -1));
    if (it != sorted_.end() && it->first == tag) index = it->second;
  }
  if (index < 0) fail(where, "expected a node tag defined in $Nodes, found " + quoted(tag));
  return index;
}

void GmshMesh::add_element(const ElementType& et, const std::int32_t* nodes, std::int32_t label) {
  if (et.dim < 3) {
    ++skipped_[et.dim];
    return;
  }
  if (et.type == kTet10Type) ++tet10_;
  mesh_.tets.push_back(Tet{nodes[0], nodes[1], nodes[2], nodes[3]});
  mesh_.labels.push_back(label);
}

std::vector<std::string> GmshMesh::summary_notes(int major) const {
  std::vector<std::string> notes = notes_;
  const std::int64_t skipped = skipped_[0] + skipped_[1] + skipped_[2];
  if (skipped > 0) {
    static const char* const kNames[3] = {"points", "line elements", "surface elements"};
    std::string parts;
    for (int d = 0; d < 3; ++d) {
      if (skipped_[d] == 0) continue;
      if (!parts.empty()) parts += ", ";
      parts += std::to_string(skipped_[d]) + " " + kNames[d];
    }
    notes.push_back("skipped " + std::to_string(skipped) + " lower-dimensional elements (" + parts + ")");
  }
  if (untagged_tets_ > 0) notes.push_back(std::to_string(untagged_tets_) + " tetrahedra have no tags: labelled 0");
  if (elementary_tets_ > 0)
    notes.push_back(std::to_string(elementary_tets_) +
                    " tetrahedra have physical tag 0 (in no physical group): labelled by their elementary tag");
  if (major == 4 && !have_entities_ && !mesh_.tets.empty())
    notes.push_back("no $Entities section: tetrahedra are labelled by their volume entity tag");
  if (tet10_ > 0)
    notes.push_back(std::to_string(tet10_) +
                    " 10-node tetrahedra (type 11): kept the 4 corner nodes; their edge nodes "
                    "remain as vertices that no tetrahedron uses");
  for (const auto& [name, count] : skipped_sections_)
    notes.push_back("skipped section $" + name + (count > 1 ? " (" + std::to_string(count) + " times)" : std::string()));
  return notes;
}

TetMesh GmshMesh::finish(const std::string& version, int major, std::size_t where, ReadInfo* info) {
  if (mesh_.tets.empty()) {
    const std::int64_t skipped = skipped_[0] + skipped_[1] + skipped_[2];
    fail(where, "expected at least one tetrahedron, found " +
                    (!have_elements_ ? std::string("no $Elements section")
                                     : "none (" + std::to_string(skipped) + " lower-dimensional elements skipped)"));
  }
  if (info != nullptr) {
    info->format = MeshFormat::Gmsh;
    info->version = version;
    for (std::string& note : summary_notes(major)) info->notes.push_back(std::move(note));
  }
  return std::move(mesh_);
}

}  // namespace vsdm::gmsh
