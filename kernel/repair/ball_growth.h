#pragma once
// Growing a region of tets that stays a ball: the topological core of the
// structure repairs of vsdm prepare (structure_repair.h).
//
// A region R (a set of tets, a union of closed tets) grows by one tet t at
// a time, and only when t is *simple* for R: the part of t's boundary that
// R already holds, t ∩ R, is a disk made of one, two or three faces of t
// and nothing else of t (no further vertex or edge of t in R):
//
//   faces of t in R   simple when
//   0 or 4            never (a new component; a filled cavity)
//   1, opposite v     v is not in R (else t would touch R at a point too)
//   2, opposite v, w  edge v w is not in R (else a loop closes)
//   3                 always
//
// Gluing a 3-ball to a 3-ball along a disk of both boundaries gives a
// 3-ball (PL topology), so a region grown from one tet by simple tets is a
// PL 3-ball whatever the order: its surface is one closed 2-manifold of
// genus 0, and no structure grown this way can be pinched, holed or in
// pieces. The tets of a structure that never become simple are exactly
// those a repair must take out of it (its handles, islands and pinches).
//
// The complement side uses the same test on the 3-sphere made of the mesh
// and a cone over its boundary (a ball when the boundary is a sphere): a
// region grown from that cone by simple tets stays a ball of the 3-sphere,
// so what it leaves is a ball too (Alexander's theorem), and the tets it
// cannot take are exactly those a repair must add to the structure (its
// cavities and tunnels). In that mode the boundary faces, edges and
// vertices of the mesh count as lying in R from the start.

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

/// A region of tets with the simple-tet test. The mesh and topology must
/// outlive it; the mesh must be valid (a manifold, every face in at most
/// two tets).
class BallRegion {
 public:
  /// An empty region; with_cone: the region starts as the cone over the
  /// mesh's boundary (the outside of the mesh).
  BallRegion(const TetMesh& mesh, const MeshTopology& topo, bool with_cone);

  bool contains(std::int32_t t) const { return in_[t] != 0; }
  /// Whether vertex v / edge (u, w) / face i of tet t lies in the region.
  bool vertex_in(std::int32_t v) const;
  bool edge_in(std::int32_t u, std::int32_t w) const;
  bool face_in(std::int32_t t, int i) const;
  /// Whether t (not in the region) is simple for it (the table above). The
  /// first tet of a region without cone is simple by definition.
  bool simple(std::int32_t t) const;
  /// Adds t (the caller checks simple() when the region must stay a ball).
  void add(std::int32_t t);
  std::size_t size() const { return size_; }

 private:
  const TetMesh& mesh_;
  const MeshTopology& topo_;
  bool cone_;
  std::size_t size_ = 0;
  std::vector<std::uint8_t> in_;
  std::vector<std::int32_t> vertex_count_;  // tets of the region holding each vertex
};

/// Grows a ball over the tets with allowed[t] != 0, from seed (a tet id), or
/// from the cone over the boundary when seed < 0: whenever a tet joins, its
/// allowed face neighbours become candidates, and the candidate with the
/// largest priority[t] (ties: smaller id) that is simple joins next; a
/// candidate that is not simple waits until another face neighbour joins.
/// Returns the region's flags (1: in the ball). O(n log n) in the tets
/// reached.
std::vector<std::uint8_t> grow_ball(const TetMesh& mesh, const MeshTopology& topo,
                                    const std::vector<std::uint8_t>& allowed, const std::vector<double>& priority,
                                    std::int32_t seed);

}  // namespace vsdm
