#pragma once
// The rules the pipeline puts on moves of constrained (OMS and IMS)
// vertices, beside each stage's own exact tests:
// - ConstrainedTets: mSDM's validator in v1 and v5. A tet whose four
//   vertices are all constrained has no free vertex for Correction method
//   1 (DESIGN.md, hard cases), so a surface move may not raise the number
//   of non-positive ones around the moving vertex.
// - SurfaceFloor: Correction method 2's validator in v3 and v7, the
//   surface floor of issue 13, m4's rule (mapping/surface/msdm.h): a slide
//   never takes a surface triangle around the vertex below the floor, and
//   where one is below it already, never lowers the worst of them. (Until
//   stop 22 a vertex on a triangle below the floor could slide anywhere:
//   on brain_tetgen_q12 v7 left 7 putamen triangles below 1/100 of their
//   area share where v5 had left 2.)

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/metrics/surface_distortion.h"
#include "mapping/surface/msdm.h"
#include "mapping/volume/surface_correction.h"

namespace vsdm {

/// A surface of the mesh (global ids) as a compact surface for mSDM.
struct SubSurface {
  std::vector<std::int32_t> global;  ///< local -> global
  std::vector<std::int32_t> local;   ///< global -> local or -1
  std::vector<Triangle> triangles;   ///< local ids
};

/// The vertices of `tris` numbered in the order they first appear.
SubSurface sub_surface(std::size_t vertices, const std::vector<Triangle>& tris);

class ConstrainedTets {
 public:
  /// The tets around each constrained vertex whose four vertices are
  /// constrained, in `mesh` as it is.
  ConstrainedTets(const TetMesh& mesh, const MeshTopology& topo, const std::vector<std::uint8_t>& constrained);

  /// The validator of one mSDM run on `s`: positions of its vertices in
  /// the run's own array, the others from the mesh, which must not change
  /// while the run lasts.
  MoveValidator validator(const SubSurface& s) const;

  /// Those tets that are non-positive now (exact), each counted once.
  std::size_t non_positive() const;

 private:
  const TetMesh& mesh_;
  std::vector<std::vector<std::int32_t>> ball_;
};

class SurfaceFloor {
 public:
  /// The floor of `floor` (area_floor, angle_floor) against the model's
  /// shapes; the mapped totals are those of `mapped` as it is (a slide
  /// changes them by one ring's worth).
  SurfaceFloor(const TetMesh& model, const TetMesh& mapped, const std::vector<ConstrainedSurface>& surfaces,
               const AngleAreaOptions& floor);

  /// Whether moving v to p (x: the current positions) keeps every
  /// triangle around v at or above the floor or, where v's ring is below
  /// it already, does not lower its worst triangle's ratio.
  bool accepts(std::int32_t v, const Point3& p, const std::vector<Point3>& x) const;

 private:
  double ring(std::int32_t v, const Point3& p, const std::vector<Point3>& x) const;

  const std::vector<ConstrainedSurface>& surfaces_;
  double area_floor_, angle_floor_;
  std::vector<std::vector<FaceShape>> shape0_;  // per surface: model shapes, areas as shares
  std::vector<double> total1_;                  // per surface: mapped area
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> refs_;  // per vertex: (surface, triangle)
};

}  // namespace vsdm
