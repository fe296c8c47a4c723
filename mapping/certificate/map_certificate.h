#pragma once
// The certificate of a volume map (vSDM output, issue 6 item 4), computed
// on the doubles of the file as written (read back, then certify):
//
//   1. zero non-positive tets, by the exact census (kernel/exact/census.h);
//   2. every OMS vertex on the OTS and every IMS vertex on its ITS: the
//      largest distances, against relative_tolerance x the target's size
//      (binary64 figures with a tolerance, as in mapping/certificate/surface_certificate.h);
//   3. the boundary mapped bijectively onto the OTS: certify_surface_map of
//      the boundary triangles (every face positive about the star centre and
//      a generic ray crossing once, exact predicates); the same for each
//      IMS about its ITS's centre;
//   4. each mapped IMS inside its own inner target and outside the others:
//      inside: every IMS vertex has level |diag(1/axes) R^T (p - c)| <=
//      1 + relative_tolerance x size / thickness in its own ellipsoid (the
//      level a vertex within the on-target tolerance can have), so (the
//      ellipsoid being convex) the polyhedron they span lies in the
//      slightly enlarged ellipsoid; outside: for each other
//      inner target j a separating plane is found (binary64) with every
//      vertex of IMS i strictly on one side and ellipsoid j (by its support
//      function, with a relative safety margin for rounding) on the other,
//      which puts the whole polyhedron of IMS i outside ellipsoid j.
//
// Besides, each structure's triangles must be exactly the surface of its
// labels in the mapped mesh (label_set_surface), so that what is certified
// is the structure named, and every coordinate must be finite.
//
// 1 and 3 are exact; 2 and 4 are binary64 with stated tolerances; all of
// it is reported, nothing is certified unless all of it holds.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/exact/census.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/ellipsoid_target.h"
#include "mapping/certificate/surface_certificate.h"
#include "mapping/target/target_surface.h"

namespace vsdm {

/// One internal structure of the map and its inner target.
struct InnerStructure {
  std::vector<std::int32_t> labels;  ///< the model labels of the structure
  std::vector<Triangle> triangles;   ///< its surface (label_set_surface: outward from the structure)
  const EllipsoidTarget* target = nullptr;
};

/// A plane n.x = offset (n a unit vector) with every point of a set on the
/// side n.x > offset and an ellipsoid on the side n.x < offset, found in
/// binary64 and accepted only with room for rounding (see
/// separate_from_ellipsoid).
struct SeparatingPlane {
  bool found = false;
  Point3 normal{};      ///< unit, pointing from the ellipsoid towards the points
  double offset = 0.0;  ///< the ellipsoid's support value h(n) = max over the ellipsoid of n.x
  /// min over the points of n.x minus h(n): the width of the empty slab
  /// between them along n, a lower bound on the distance between the
  /// points' convex hull and the ellipsoid when positive (best candidate's
  /// value when not found).
  double gap = -HUGE_VAL;
  double margin = 0.0;  ///< the gap required: 1e-12 relative to the coordinates, plus rounding room
};

/// Item 4, outside: a plane separating the convex hull of `points` from
/// the solid ellipsoid {p : |diag(1/axes) R^T (p - c)| <= 1} of `e`. The
/// candidate normals are the difference of the centroid of the points and
/// the ellipsoid's centre, its image in the ellipsoid's metric, and the
/// nearest point of the hull to the centre in the frame where the ellipsoid
/// is the unit ball (Gilbert's algorithm, a few dozen steps); the one with
/// the widest gap is kept. A non-finite point: not found. It is accepted when its gap exceeds the margin,
/// which covers the rounding of n.x and of the support function
/// h(n) = n.c + |diag(axes) R^{-1} n| (R^{-1} = R^T up to the rotation's
/// measured departure from orthonormality, which the margin also covers).
/// No points: not found.
SeparatingPlane separate_from_ellipsoid(const std::vector<Point3>& points, const EllipsoidTarget& e);

struct InnerCheck {
  std::vector<std::int32_t> labels;  ///< copied from the structure, for the verdict
  /// The triangles given are exactly label_set_surface of the labels
  /// (orientation included, up to rotation of each triangle and order):
  /// the surface certified is the structure's.
  bool matches_labels = false;
  /// IMS on ITS, radial bijection about the ITS centre. farthest_vertex is
  /// a mesh vertex id; face ids index the structure's triangles.
  SurfaceCertificate surface;
  double max_level = 0.0;           ///< largest level |diag(1/axes) R^T (p - c)| of its vertices in its own ellipsoid
  std::int32_t max_level_vertex = -1;  ///< a mesh vertex id
  /// relative_tolerance x size / thickness: a vertex within the on-target
  /// tolerance of the ellipsoid has at most this level above 1.
  double level_tolerance = 0.0;
  bool inside_own = false;          ///< max_level <= 1 + level_tolerance
  /// Per other inner target j (index into the structures; -1 for itself):
  /// whether a separating plane was certified (1) or not (0).
  std::vector<std::int8_t> outside_other;
  std::vector<SeparatingPlane> separation;  ///< per j (default for itself)
  bool outside_others = false;
  bool certified() const { return matches_labels && surface.certified() && inside_own && outside_others; }
};

struct VolumeMapCertificate {
  /// A mesh vertex with a non-finite coordinate (-1: none). Then nothing
  /// else is computed and the map is not certified.
  std::int32_t non_finite_vertex = -1;
  Census census;                     ///< 1.
  /// 2. and 3. for the OMS, on topo.boundary_triangles() (oriented
  /// outwards). farthest_vertex is a mesh vertex id; face ids index
  /// topo.boundary_triangles().
  SurfaceCertificate boundary;
  std::vector<InnerCheck> inner;     ///< 2., 3. and 4. per IMS, in the order given
  bool certified() const;
  /// Lines, the first starting with CERTIFIED or NOT CERTIFIED, then one
  /// per failed check saying what and where.
  std::vector<std::string> verdict() const;
};

/// Certifies `mapped` (valid mesh; topo built on it). outer must have a
/// star centre for 3. to hold. Each structure's target must be set and its
/// triangles' ids in range (std::invalid_argument otherwise). Surfaces are certified on compact
/// copies (certify_surface_map wants every point used); ids in the result
/// are translated back to the mesh's.
VolumeMapCertificate certify_volume_map(const TetMesh& mapped, const MeshTopology& topo, const TargetSurface& outer,
                                        const std::vector<InnerStructure>& inner,
                                        double relative_tolerance = 1e-9);

}  // namespace vsdm
