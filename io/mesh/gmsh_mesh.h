#pragma once
// What a Gmsh reader (ASCII or binary, io/mesh/gmsh_reader.h) builds: nodes
// by tag, the volume entities of a 4.1 file, elements checked and either kept
// (tetrahedra) or counted (lower-dimensional), the order of sections, and the
// notes. Both readers feed it, so the two encodings of one file give one mesh,
// one set of notes and the same errors.
//
// A position is a line of an ASCII file or a byte offset of a binary one;
// errors read "file:line: ..." or "file: at byte N: ...".

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "io/mesh/mesh_io.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm::gmsh {

/// One fixed-size Gmsh element type (GmshDefines.h, MSH_*).
struct ElementType {
  int type;
  int dim;
  int nodes;
  const char* name;
};

/// nullptr for a type that is not a fixed-size Gmsh element type.
const ElementType* find_element_type(std::int64_t type);

inline constexpr std::int64_t kTetType = 4;
inline constexpr std::int64_t kTet10Type = 11;

class GmshMesh {
 public:
  GmshMesh(std::string source, bool binary) : source_(std::move(source)), binary_(binary) {}

  [[noreturn]] void fail(std::size_t where, const std::string& message) const;

  /// Sections: at most one $Nodes, $Elements, $Entities; $Nodes (and, 4.1,
  /// $Entities) before $Elements.
  void begin_nodes(std::size_t where);
  void begin_entities(std::size_t where);
  void begin_elements(std::size_t where);
  void skipped_section(const std::string& name);
  bool have_entities() const { return have_entities_; }

  /// Nodes in file order; tags must be >= 1 and distinct (checked at end_nodes).
  void reserve_nodes(std::int64_t n, std::size_t where);
  void add_node(std::int64_t tag, const Point3& p, std::size_t where);
  void end_nodes();

  /// A 4.1 volume entity: its tag, its first physical tag (or its own tag when
  /// it has none) and how many physical tags it lists.
  void add_volume(std::int64_t tag, std::int32_t label, std::int64_t num_physical, std::size_t where);
  void end_entities();
  /// The label of the tets of 4.1 volume entity entity_tag.
  std::int32_t volume_label(std::int64_t entity_tag, std::size_t where);

  /// The element type, refused when unknown or a volume element other than
  /// a 4- or 10-node tetrahedron.
  const ElementType& element_type(std::int64_t type, std::size_t where) const;
  /// The vertex index of a node tag; an error when no node has it.
  std::int32_t node_index(std::int64_t tag, std::size_t where) const;
  /// One element by the vertex indices of its nodes (et.nodes of them): tets
  /// keep their first 4 (the corners, type 11 too), the others are counted.
  void add_element(const ElementType& et, const std::int32_t* nodes, std::int32_t label);
  /// The label of a 2.x element from its tags: the physical tag (the
  /// first); physical 0 (in no physical group) with an elementary tag (the
  /// second): the elementary tag, as 4.1 labels a volume without physical
  /// tag by its entity; no tags: 0. Both counted for the notes (tets only).
  std::int32_t label2(const std::int64_t* tags, std::int64_t ntags, int dim, std::size_t where);

  /// The mesh, after the last section; refused when it has no tetrahedron.
  /// info gets format Gmsh, the version and the notes.
  TetMesh finish(const std::string& version, int major, std::size_t where, ReadInfo* info);

 private:
  struct VolumeEntity {
    std::int32_t tag;
    std::int32_t label;
    std::int64_t num_physical;
    std::size_t where;
    bool noted = false;
  };
  std::string at(std::size_t where) const;
  std::vector<std::string> summary_notes(int major) const;

  std::string source_;
  bool binary_;
  TetMesh mesh_;
  bool have_nodes_ = false, have_elements_ = false, have_entities_ = false;
  // Node tags and where they were, until end_nodes() indexes them.
  std::vector<std::int64_t> tags_;
  std::vector<std::size_t> tag_where_;
  std::int64_t min_tag_ = 0;
  std::vector<std::int32_t> dense_;                              ///< tag - min_tag_ -> index, -1
  std::vector<std::pair<std::int64_t, std::int32_t>> sorted_;    ///< (tag, index), when sparse
  std::vector<VolumeEntity> volumes_;                            ///< sorted by tag at end_entities()
  std::int64_t skipped_[3] = {0, 0, 0};                          ///< lower-dimensional elements by dimension
  std::int64_t untagged_tets_ = 0;
  std::int64_t elementary_tets_ = 0;  ///< 2.x tets labelled by their elementary tag
  std::int64_t tet10_ = 0;
  std::vector<std::pair<std::string, std::int64_t>> skipped_sections_;
  std::vector<std::string> notes_;                               ///< in order of discovery
};

}  // namespace vsdm::gmsh
