#pragma once
// Derived topology of a tet mesh, built in linear (expected) time from the
// flat arrays of TetMesh: the vertex -> tets adjacency (compressed rows), the
// unique faces with the tets on either side, tet neighbours, the boundary
// faces (oriented outwards), and the paper's 1-ball and link polyhedron of a
// vertex.
//
// Building requires every index to be in range (validate_mesh() reports
// those); MeshTopology::build throws std::invalid_argument otherwise.

#include <array>
#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

using Triangle = std::array<std::int32_t, 3>;

/// One unique triangle of the mesh. v is oriented outwards from tet0 (the
/// face kFaceOpposite[local0] of tet0); tet1 is -1 on the boundary.
struct MeshFace {
  Triangle v;
  std::int32_t tet0 = -1, tet1 = -1;
  std::int8_t local0 = -1, local1 = -1;
  bool on_boundary() const { return tet1 < 0; }
};

/// A face found in more than two tets (a non-manifold face): the sorted
/// vertex triple and every tet holding it.
struct OvershareFace {
  Triangle sorted_vertices;
  std::vector<std::int32_t> tets;
};

/// A pointer range over int32 ids.
struct IdRange {
  const std::int32_t* first = nullptr;
  const std::int32_t* last = nullptr;
  const std::int32_t* begin() const { return first; }
  const std::int32_t* end() const { return last; }
  std::size_t size() const { return static_cast<std::size_t>(last - first); }
  bool empty() const { return first == last; }
};

class MeshTopology {
 public:
  static MeshTopology build(const TetMesh& mesh);

  std::size_t num_vertices() const { return ball_offsets_.size() - 1; }
  std::size_t num_tets() const { return tet_faces_.size(); }

  /// The tets containing vertex v: its 1-ball B_v, ascending tet ids.
  IdRange one_ball(std::int32_t v) const {
    return {ball_tets_.data() + ball_offsets_[v], ball_tets_.data() + ball_offsets_[v + 1]};
  }

  const std::vector<MeshFace>& faces() const { return faces_; }
  /// Face id of local face i (opposite local vertex i) of tet t.
  std::int32_t tet_face(std::size_t t, int i) const { return tet_faces_[t][i]; }
  /// The tet across local face i of tet t, -1 on the boundary (and for the
  /// extra tets of an overshared face).
  std::int32_t neighbor(std::size_t t, int i) const;
  /// Ids (into faces()) of the boundary faces, ascending.
  const std::vector<std::int32_t>& boundary_faces() const { return boundary_faces_; }
  /// The boundary triangles, oriented outwards from the mesh.
  std::vector<Triangle> boundary_triangles() const;
  /// Faces held by three or more tets. Empty for a valid mesh.
  const std::vector<OvershareFace>& overshared_faces() const { return overshared_; }
  /// Whether vertex v lies on a boundary face.
  bool on_boundary(std::int32_t v) const { return on_boundary_[v] != 0; }

  /// The link polyhedron of v: the faces of its 1-ball opposite v, oriented
  /// so that orientation(f0, f1, f2, p) is the sign of the tet with v moved
  /// to p (kLinkFace). v lies in the open kernel region exactly when all of
  /// them are positive for p = v. One triangle per tet of one_ball(v), in
  /// the same order.
  std::vector<Triangle> link_faces(const TetMesh& mesh, std::int32_t v) const;

 private:
  std::vector<std::int64_t> ball_offsets_;  // size nv + 1
  std::vector<std::int32_t> ball_tets_;
  std::vector<MeshFace> faces_;
  std::vector<std::array<std::int32_t, 4>> tet_faces_;
  std::vector<std::int32_t> boundary_faces_;
  std::vector<OvershareFace> overshared_;
  std::vector<std::uint8_t> on_boundary_;
};

/// The paper's vertex classes (section 3): OMS on the outer boundary, IMS on
/// the surface of a selected internal structure, inner the rest.
enum class VertexClass : std::int8_t { Inner = 0, Ims = 1, Oms = 2 };

const char* to_string(VertexClass c);

struct VertexClasses {
  std::vector<VertexClass> cls;
  /// For IMS vertices, the index (into the selected structures) of the first
  /// structure whose surface holds the vertex; -1 otherwise.
  std::vector<std::int32_t> structure;
  std::size_t count(VertexClass c) const;
};

/// Classifies vertices. structures[k] is the label set of internal structure
/// k; the surface of a structure is every face between a tet of the set and
/// a tet outside it or the boundary. OMS takes precedence over IMS (a
/// structure touching the outer surface is reported by validation).
VertexClasses classify_vertices(const TetMesh& mesh, const MeshTopology& topo,
                                const std::vector<std::vector<std::int32_t>>& structures);

/// The vertices of the link of v (every other vertex of its 1-ball's
/// tets), ascending, each once.
std::vector<std::int32_t> link_vertices(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v);

/// The closed surface of a label set, oriented outwards from the set: every
/// face with exactly one side in the set (a boundary face counts when its
/// tet is in the set).
std::vector<Triangle> label_set_surface(const TetMesh& mesh, const MeshTopology& topo,
                                        const std::vector<std::int32_t>& labels);

}  // namespace vsdm
